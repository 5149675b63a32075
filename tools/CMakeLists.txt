add_subdirectory(bake)
add_subdirectory(citybake)
add_subdirectory(scenegen)
add_subdirectory(bakebench)
