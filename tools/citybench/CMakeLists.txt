# city_bench: the column renderer against original-mesh rasterization (speed, error, sweeps, report); citybench: its CLI.
if(NOT CITY_BUILD_PLAYER)
  return() # needs city_runtime (GL)
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(CITYBENCH_EPOXY REQUIRED IMPORTED_TARGET epoxy)
add_library(city_bench src/citybench.cpp src/camera_paths.cpp src/street_poses.cpp src/bench_report.cpp src/bench_csv.cpp
                       src/bench_plots.cpp src/report_table.cpp src/calibration.cpp)
target_include_directories(city_bench PUBLIC include PRIVATE src)
target_link_libraries(city_bench PUBLIC city_runtime city_bake city_formats glm::glm PRIVATE city_scenegen PkgConfig::CITYBENCH_EPOXY)
city_warnings(city_bench)

add_executable(citybench main.cpp)
target_link_libraries(citybench PRIVATE city_bench cxxopts::cxxopts)
city_warnings(citybench)
