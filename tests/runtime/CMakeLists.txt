city_add_test(runtime_test
  SOURCES gl_basics_test.cpp
  LIBS city_runtime
  LABELS gl)
