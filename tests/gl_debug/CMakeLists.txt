# The player's GL error reporting (runtime/src/gl_debug.*) on a provoked GL error; needs the player.
if(TARGET city_runtime)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CITY_TEST_EPOXY REQUIRED IMPORTED_TARGET epoxy)
  city_add_test(gl_debug_test
    SOURCES gl_debug_test.cpp
    LIBS city_runtime PkgConfig::CITY_TEST_EPOXY
    LABELS gl)
  target_include_directories(gl_debug_test PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
endif()
