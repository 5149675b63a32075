# Fuzz targets (see fuzz/README.md). Each target is one LLVMFuzzerTestOneInput over a library entry point
# the programs use. Always built as a replay program (<target>_replay: runs the seed corpus and every
# kept crash input, a normal ctest test); with CITY_FUZZ (clang) also as a libFuzzer binary, with a
# short fuzz run per target in ctest (label `fuzz`). scripts/fuzz.sh TARGET SECONDS fuzzes for real.
set(CITY_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

function(city_fuzz_target name)
  cmake_parse_arguments(F "" "EXTENSION" "SOURCES;LIBS" ${ARGN})
  set(defs CITY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(F_EXTENSION)
    list(APPEND defs CITY_FUZZ_EXTENSION="${F_EXTENSION}")
  endif()
  add_executable(${name}_replay ${F_SOURCES} replay_main.cpp)
  target_link_libraries(${name}_replay PRIVATE ${F_LIBS})
  target_compile_definitions(${name}_replay PRIVATE ${defs})
  city_warnings(${name}_replay)
  if(CITY_BUILD_TESTS)
    add_test(NAME fuzz_replay.${name} COMMAND ${name}_replay ${CITY_FUZZ_CORPUS}/${name})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS unit)
  endif()
  if(CITY_FUZZ)
    add_executable(${name} ${F_SOURCES})
    target_link_libraries(${name} PRIVATE ${F_LIBS})
    target_compile_definitions(${name} PRIVATE ${defs})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    city_warnings(${name})
    if(CITY_BUILD_TESTS)
      # A short run: the seed corpus, then 2000 mutated executions; any crash fails the test.
      add_test(NAME fuzz.${name}
               COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh $<TARGET_FILE:${name}> ${CITY_FUZZ_CORPUS}/${name}
                       ${CMAKE_CURRENT_BINARY_DIR}/short-${name} 2000)
      set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
    endif()
  endif()
endfunction()

city_fuzz_target(fuzz_barcelona EXTENSION ".bcn" SOURCES fuzz_input.cpp LIBS city_bake)
city_fuzz_target(fuzz_obj EXTENSION ".obj" SOURCES fuzz_input.cpp LIBS city_bake)
city_fuzz_target(fuzz_cityjson SOURCES fuzz_cityjson.cpp LIBS city_bake)
city_fuzz_target(fuzz_baked SOURCES fuzz_baked.cpp LIBS city_bake city_formats)
