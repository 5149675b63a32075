find_package(ZLIB REQUIRED) # the tests compute CRCs with zlib independently of the code under test
city_add_test(formats_test
  SOURCES
    test_city.cpp
    round_trip_test.cpp
    corruption_test.cpp
    validate_test.cpp
    compact_storage_test.cpp
    output_test.cpp
    buildings_test.cpp
  LIBS city_formats OpenEXR::OpenEXR ZLIB::ZLIB)
# Suites are named Formats*: run them with `ctest -R Formats`.
# The tests also reach the private file readers/writers (to write an uncompressed EXR, to fill /dev/full).
target_include_directories(formats_test PRIVATE ${PROJECT_SOURCE_DIR}/formats/src)
