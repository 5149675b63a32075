city_add_test(runtime_test
  SOURCES gl_basics_test.cpp column_renderer_test.cpp traversal_options_test.cpp exact_pitch_test.cpp terrain_test.cpp compute_pipeline_test.cpp long_ray_test.cpp scene_fixture.cpp
  LIBS city_runtime glm::glm
  LABELS gl)

# The CPU mirror of one ray's walk: GL-free against a brute-force oracle, and against the renderer (gl).
city_add_test(ray_walk_test SOURCES ray_walk_test.cpp scene_fixture.cpp LIBS city_runtime glm::glm)
city_add_test(ray_walk_gl_test SOURCES ray_walk_gl_test.cpp LIBS city_runtime city_bake city_scenegen glm::glm LABELS gl)
