# city_runtime (GL context, render target, images, camera, the column renderer, the player) and cityplay.
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_package(glfw3 3 REQUIRED)

# Shaders are embedded at build time, each prefixed with gpu_layout.h so that C++ and GLSL share one
# definition of every constant; the program never reads shader files at run time.
file(GLOB CITY_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(CITY_GPU_LAYOUT ${PROJECT_SOURCE_DIR}/formats/include/city/gpu_layout.h)
set(CITY_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${CITY_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders -DLAYOUT=${CITY_GPU_LAYOUT}
          -DOUTPUT=${CITY_SHADER_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${CITY_SHADERS} ${CITY_GPU_LAYOUT} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding shaders"
  VERBATIM)

file(GLOB CITY_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(city_runtime ${CITY_RUNTIME_SOURCES} ${CITY_SHADER_CPP})
target_include_directories(city_runtime PUBLIC include PRIVATE src)
target_link_libraries(city_runtime
  PUBLIC city_formats glm::glm
  PRIVATE PkgConfig::EPOXY PkgConfig::EGL glfw PNG::PNG)
city_warnings(city_runtime)

add_executable(cityplay cityplay/main.cpp)
target_link_libraries(cityplay PRIVATE city_runtime cxxopts::cxxopts)
target_compile_definitions(cityplay PRIVATE CITY_VERSION="${PROJECT_VERSION}")
city_warnings(cityplay)
