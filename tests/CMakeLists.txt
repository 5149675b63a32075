include(GoogleTest)

# city_add_test(NAME SOURCES... LIBS... [LABEL]): one GoogleTest executable, each test registered
# with ctest. Tests run from the build folder; CITY_SOURCE_DIR and CITY_SHARED_DIR point at the sources
# and at the shared/ folder beside the checkout (for the Linz tile).
function(city_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CITY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CITY_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    CITY_BINARY_DIR="${PROJECT_BINARY_DIR}")
  city_warnings(${name})
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  # Tests are named <executable>.<Suite>.<Test>, so `ctest -R formats_test` selects one executable.
  string(REPLACE ";" "\\;" labels "${T_LABELS}")
  gtest_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB CITY_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
set(CITY_GL_TEST_DIRS render runtime bench bake_gl) # need city_runtime, i.e. CITY_BUILD_PLAYER
foreach(dir ${CITY_TEST_DIRS})
  get_filename_component(dirname ${dir} NAME)
  if(NOT CITY_BUILD_PLAYER AND dirname IN_LIST CITY_GL_TEST_DIRS)
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
