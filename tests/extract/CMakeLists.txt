# The Linz test through city::readObj is compiled only once a reader defining readObj exists
# (the readers are written in parallel); the rest of the suite does not depend on any reader.
file(GLOB CITY_READER_SOURCES ${PROJECT_SOURCE_DIR}/tools/bake/src/*.cpp)
set(CITY_HAVE_READ_OBJ 0)
foreach(src ${CITY_READER_SOURCES})
  file(STRINGS ${src} hit REGEX "InputScene[ \t]+readObj[ \t]*\\(")
  if(hit)
    set(CITY_HAVE_READ_OBJ 1)
  endif()
endforeach()

city_add_test(extract_test SOURCES extract_test.cpp extract_stages_test.cpp extract_linz_test.cpp hidden_walls_test.cpp bake_report_walls_test.cpp surface_kind_test.cpp roof_extractor_test.cpp roof_merger_test.cpp LIBS city_bake city_scenegen)
target_compile_definitions(extract_test PRIVATE CITY_HAVE_READ_OBJ=${CITY_HAVE_READ_OBJ})
