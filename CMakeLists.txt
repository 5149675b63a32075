cmake_minimum_required(VERSION 3.22)
project(citycolumns VERSION 0.1.0 LANGUAGES C CXX)

option(CITY_WERROR "Treat compiler warnings as errors in project code" ON)
option(CITY_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CITY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CITY_BUILD_PLAYER "Build cityplay (needs OpenGL, EGL, GLFW, epoxy)" ON)
option(CITY_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; instruments everything for fuzzing)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(CITY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CITY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CITY_FUZZ needs clang: -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz.sh does this)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings apply to project targets only, never to third-party headers (included as SYSTEM).
# Under the sanitizers GCC's -Wmaybe-uninitialized reports false positives inside the standard library
# (documented with -fsanitize=address); release builds keep it.
function(city_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wpedantic -Wconversion -Wno-sign-conversion
                         $<$<BOOL:${CITY_WERROR}>:-Werror>
                         $<$<AND:$<BOOL:${CITY_SANITIZE}>,$<CXX_COMPILER_ID:GNU>>:-Wno-maybe-uninitialized>)
endfunction()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(cxxopts REQUIRED)
find_package(simdjson REQUIRED)
# libcitygml: Debian's CMake config and pkg-config file both demand GDAL's development files (libgdal.so),
# which the reader never uses; link the shared library directly (its own dependencies come with it).
find_path(CITYGML_INCLUDE_DIR citygml/citygml.h REQUIRED)
find_library(CITYGML_LIBRARY citygml REQUIRED)

add_subdirectory(formats)
add_subdirectory(tools)
if(CITY_BUILD_PLAYER)
  add_subdirectory(runtime)
endif()

if(CITY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
