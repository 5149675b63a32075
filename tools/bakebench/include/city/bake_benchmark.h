// The bake benchmark behind citybake-bench.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>

namespace city {

struct BakeBenchmarkOptions {
    std::filesystem::path linz = "../shared/data/linz/linz_a_00_10.obj";
    uint64_t segments = 1000000;
    uint32_t scaleBlocks = 2300; // the whole-city stand-in (>= 60,000 buildings, ~2.5M triangles); 0 skips it
    unsigned repeats = 3;
    std::filesystem::path work = "/tmp/citybake-bench";
    std::filesystem::path out; // empty: report on stdout only
    std::filesystem::path cityjson = "../shared/data/cityjson/zurich_subset_lod2.json"; // parsing section (skipped when missing)
    bool parsingOnly = false;  // only the input-parsing section (CityJSON against nlohmann-json, CityJSONSeq, OBJ)
};

// The input-parsing section: MB/s of nlohmann-json's and simdjson's parsers on `cityjson` (the choice of
// library for the CityJSON reader), of the whole CityJSON reader, of the CityJSONSeq reader on generated
// features (and its working memory at two feature counts), and of the OBJ pre-pass on the Linz tile.
std::string parsingBenchmark(const BakeBenchmarkOptions& options, std::ostream& log);

// Runs the benchmark, logs progress on `log`, returns the Markdown report.
std::string runBakeBenchmark(const BakeBenchmarkOptions& options, std::ostream& log);

} // namespace city
