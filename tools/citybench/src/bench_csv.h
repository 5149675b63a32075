// citybench's CSV files: frames.csv (every frame of every path), sweeps.csv (every sweep frame) and
// scenes.csv (bake and triangle counts), each described by its columns.
#pragma once

#include "bench_report.h"

#include <filesystem>

namespace city {

void writeBenchCsv(const BenchData& data, const std::filesystem::path& out);

} // namespace city
