# city_formats: the baked-city contract shared by citybake and cityplay. Knows nothing of GL or meshes.
find_package(ZLIB REQUIRED)

add_library(city_formats
  src/error.cpp
  src/packing.cpp
  src/texel_bytes.cpp
  src/compact_storage.cpp
  src/file_io.cpp
  src/binary_texture_file.cpp
  src/exr_texture_file.cpp
  src/manifest_json.cpp
  src/buildings_json.cpp
  src/staging_folder.cpp
  src/baked_validate.cpp
  src/baked_io.cpp
)
target_include_directories(city_formats PUBLIC include)
target_link_libraries(city_formats PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenEXR::OpenEXR ZLIB::ZLIB)
city_warnings(city_formats)
