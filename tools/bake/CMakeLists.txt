# city_bake: input readers, wall extraction, grid rasterization, texture packing, the bake pipeline.
find_package(ZLIB REQUIRED)
# The GLU tessellator triangulates roof polygons (non-convex, self-touching) in plan; no GL context needed.
find_library(CITY_GLU_LIBRARY GLU REQUIRED)
find_path(CITY_GLU_INCLUDE_DIR GL/glu.h REQUIRED)
file(GLOB CITY_BAKE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(city_bake ${CITY_BAKE_SOURCES})
target_include_directories(city_bake PUBLIC include)
target_link_libraries(city_bake PUBLIC city_formats glm::glm PRIVATE OpenMeshCore ZLIB::ZLIB Threads::Threads
                      simdjson::simdjson nlohmann_json::nlohmann_json ${CITYGML_LIBRARY} ${CITY_GLU_LIBRARY})
target_include_directories(city_bake SYSTEM PRIVATE ${CITYGML_INCLUDE_DIR} ${CITY_GLU_INCLUDE_DIR})
target_compile_definitions(city_bake PRIVATE CITY_VERSION="${PROJECT_VERSION}")
city_warnings(city_bake)
