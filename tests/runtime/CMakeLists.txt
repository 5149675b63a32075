city_add_test(runtime_test
  SOURCES gl_basics_test.cpp column_renderer_test.cpp traversal_options_test.cpp exact_pitch_test.cpp terrain_test.cpp compute_pipeline_test.cpp long_ray_test.cpp height_pyramid_test.cpp scene_fixture.cpp
  LIBS city_runtime glm::glm
  LABELS gl)

# cityplay's player library without a GL context: the window title, camera paths, the --record folder.
city_add_test(player_test
  SOURCES window_title_test.cpp camera_path_test.cpp frame_recorder_test.cpp
  LIBS city_runtime glm::glm
  LABELS unit)

# The Frame uniform block's contract against linked programs.
city_add_test(frame_uniforms_test SOURCES frame_uniforms_test.cpp LIBS city_runtime glm::glm LABELS gl)

# Textures resampled to one size (the natural look's surfaces array).
city_add_test(image_resample_test SOURCES image_resample_test.cpp LIBS city_runtime LABELS unit)
city_add_test(wedge_fan_test SOURCES wedge_fan_test.cpp LIBS city_runtime LABELS unit)

# Recorded paths rendered offscreen (issue 12).
city_add_test(record_test
  SOURCES record_test.cpp scene_fixture.cpp
  LIBS city_runtime glm::glm
  LABELS gl)

# The CPU mirror of one ray's walk: GL-free against a brute-force oracle, and against the renderer (gl).
city_add_test(ray_walk_test SOURCES ray_walk_test.cpp scene_fixture.cpp LIBS city_runtime glm::glm)
city_add_test(ray_walk_gl_test SOURCES ray_walk_gl_test.cpp scene_fixture.cpp
  LIBS city_runtime city_bake city_scenegen glm::glm LABELS gl)
# The far-field residual of runtime/README.md, reproduced (about 25 s).
city_add_test(far_field_residual_test SOURCES far_field_residual_test.cpp ../render/test_scenes.cpp
  LIBS city_bench city_runtime city_bake city_scenegen glm::glm LABELS gl)
target_include_directories(far_field_residual_test PRIVATE ../render)

# Building identity (issue 13): a baked city of named buildings picked at pixels known from geometry.
city_add_test(picking_test SOURCES picking_test.cpp LIBS city_runtime city_bake glm::glm LABELS gl)
# Issue 12, the picture: the ground layout from the walls (CPU), and the natural and classic looks (gl).
city_add_test(ground_layout_test SOURCES ground_layout_test.cpp scene_fixture.cpp LIBS city_runtime glm::glm)
city_add_test(natural_look_test SOURCES natural_look_test.cpp scene_fixture.cpp LIBS city_runtime city_bake glm::glm LABELS gl)
# The cell lists in the trace's order (GL-free), and a wall listed behind a lower one drawn (gl).
city_add_test(list_order_test SOURCES list_order_test.cpp scene_fixture.cpp LIBS city_runtime glm::glm LABELS gl)
