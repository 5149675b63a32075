city_add_test(runtime_test
  SOURCES gl_basics_test.cpp column_renderer_test.cpp traversal_options_test.cpp exact_pitch_test.cpp terrain_test.cpp compute_pipeline_test.cpp long_ray_test.cpp scene_fixture.cpp
  LIBS city_runtime glm::glm
  LABELS gl)
