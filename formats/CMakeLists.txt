# city_formats: the baked-city contract shared by citybake and cityplay. Knows nothing of GL or meshes.
add_library(city_formats
  src/error.cpp
  src/packing.cpp
  src/baked_io.cpp
)
target_include_directories(city_formats PUBLIC include)
target_link_libraries(city_formats PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenEXR::OpenEXR)
city_warnings(city_formats)
