# The bad-input catalogue (catalogue.md): black-box runs of the real citybake and cityplay binaries.
city_add_test(bad_input_test
  SOURCES bad_input_test.cpp
  LIBS city_formats nlohmann_json::nlohmann_json
  LABELS cli) # one label: gtest_discover_tests drops all but the first of a list
target_compile_definitions(bad_input_test PRIVATE CITYBAKE="$<TARGET_FILE:citybake>")
add_dependencies(bad_input_test citybake)
if(TARGET cityplay)
  target_compile_definitions(bad_input_test PRIVATE CITYPLAY="$<TARGET_FILE:cityplay>")
  add_dependencies(bad_input_test cityplay)
endif()
