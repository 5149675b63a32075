# citybake: a thin main over city_bake's runBatch.
add_executable(citybake main.cpp)
target_link_libraries(citybake PRIVATE city_bake cxxopts::cxxopts)
target_compile_definitions(citybake PRIVATE CITY_VERSION="${PROJECT_VERSION}")
city_warnings(citybake)
