// citybake's work, callable from tests: bake one or many input files into baked folders.
#pragma once

#include "city/bake.h"
#include "city/baked_io.h"
#include "city/city_model_readers.h"

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <vector>

namespace city {

struct BatchOptions {
    std::vector<std::filesystem::path> inputs;
    // One input bakes into `output` itself; several bake into output/<input stem>/ (".city" of
    // ".city.json" / ".city.jsonl" dropped too).
    std::filesystem::path output;
    BakeOptions bake;
    TextureFileFormat format = TextureFileFormat::Both;
    std::optional<std::filesystem::path> reportFile; // JSON report of every input, written atomically
    unsigned jobs = 1;  // threads: inputs baked at the same time; one input uses them all (OpenMesh's
                        // cross-check beside the bake, parallel file writing)
    CityModelReadOptions cityModel; // CityJSON, CityJSONSeq, CityGML: the LOD to read
    bool openMeshCheck = true; // OBJ: also read through OpenMesh and compare (ObjReadOptions::openMeshCheck)
    bool quiet = false; // no progress lines on `err`
    bool toleranceSweep = false; // also extract at defaultToleranceSweep() and report walls and coverage
};

// Bakes every input (each one's folder complete or absent), prints a human summary per input on `out`,
// progress and errors (one line each, "citybake: error: file:line: what") on `err`. Returns the process
// exit code: 0, or the ExitCode of the first input that failed (in input order).
int runBatch(const BatchOptions& options, std::ostream& out, std::ostream& err);

// The summary and the JSON form of one report (the JSON is what --report writes, one object per input).
std::string formatSummary(const BakeReport& report, const std::filesystem::path& destination);
std::string reportJson(const BakeReport& report);

// What a city-model reader read, for the summary and the report: format, buildings, LODs used, what was
// skipped, and the share of the input's WallSurface area the walls represent (given the bake's coverage).
std::string formatCityModelSummary(const CityModelReadReport& read, const BakeReport& bake);
std::string cityModelReportJson(const CityModelReadReport& read, const BakeReport& bake);

} // namespace city
