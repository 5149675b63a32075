# citybake-bench: the bake benchmark (stage times, segments per second, peak memory).
add_library(city_bakebench bake_benchmark.cpp parsing_benchmark.cpp)
target_include_directories(city_bakebench PUBLIC include)
target_link_libraries(city_bakebench PUBLIC city_bake PRIVATE city_scenegen simdjson::simdjson nlohmann_json::nlohmann_json)
city_warnings(city_bakebench)
add_executable(citybake-bench main.cpp)
target_link_libraries(citybake-bench PRIVATE city_bakebench cxxopts::cxxopts)
target_compile_definitions(citybake-bench PRIVATE CITY_LINZ_TILE="${PROJECT_SOURCE_DIR}/../shared/data/linz/linz_a_00_10.obj"
                           CITY_CITYJSON_SAMPLE="${PROJECT_SOURCE_DIR}/../shared/data/cityjson/zurich_subset_lod2.json")
city_warnings(citybake-bench)
