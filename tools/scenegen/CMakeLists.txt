# city_scenegen: procedural test scenes (thesis chapter 5) and OBJ / Barcelona-style writers; citygen: its CLI.
add_library(city_scenegen src/scene_generator.cpp src/scene_writer.cpp)
target_include_directories(city_scenegen PUBLIC include)
target_link_libraries(city_scenegen PUBLIC city_bake city_formats glm::glm)
city_warnings(city_scenegen)

add_executable(citygen citygen/main.cpp)
target_link_libraries(citygen PRIVATE city_scenegen cxxopts::cxxopts)
city_warnings(citygen)
