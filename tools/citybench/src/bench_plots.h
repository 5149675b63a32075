// citybench's gnuplot scripts and their data files (walk_ms, error_vs_ms, cells_vs_cellsize, ms_vs_pitch,
// mismatch_vs_pitch, ms_vs_cells, ms_vs_resolution), written where their data exists.
#pragma once

#include "bench_report.h"

#include <filesystem>
#include <string>
#include <vector>

namespace city {

// Writes the .gp and .dat files into `out`; returns the scripts' names.
std::vector<std::string> writePlotScripts(const BenchData& data, const std::filesystem::path& out);

// Runs gnuplot on one script in `out`; returns "" or what went wrong.
std::string runGnuplot(const std::filesystem::path& out, const std::string& script);

} // namespace city
