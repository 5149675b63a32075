// citybake-bench's parsing section: the measurement behind the CityJSON reader's choice of JSON library
// (README dependency table), the CityJSONSeq reader's speed and flat working memory, and the OBJ pre-pass
// for comparison.
#include "city/bake_benchmark.h"
#include "city/city_model_readers.h"
#include "city/error.h"
#include "city/input_readers.h"

#include <nlohmann/json.hpp>
#include <simdjson.h>

#include <sys/resource.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <vector>

namespace city {

namespace fs = std::filesystem;

namespace {

std::string readFile(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// CPU seconds of this thread: the development machine's 2 cores are shared with other builds, so wall
// time mostly measures waiting; every reader here runs on one thread.
double threadSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Best MB/s (thread CPU time) over `repeats` runs of `passes` calls of f (each over `bytes`).
template <class F> double megabytesPerSecond(std::size_t bytes, unsigned repeats, unsigned passes, F&& f) {
    double best = 0;
    for (unsigned r = 0; r < repeats; ++r) {
        const double t = threadSeconds();
        for (unsigned p = 0; p < passes; ++p)
            f();
        const double s = threadSeconds() - t;
        best = std::max(best, double(bytes) * passes / 1e6 / s);
    }
    return best;
}

unsigned passesFor(std::size_t bytes) {
    return unsigned(std::max<std::size_t>(1, (40u << 20) / std::max<std::size_t>(bytes, 1)));
}

// A CityJSONSeq text of `features` box buildings (a Building with one LOD 2.2 Solid BuildingPart each),
// laid out in rows of 100 as 3DBAG's features are, with semantics.
std::string generatedSeq(unsigned features) {
    std::ostringstream s;
    s << R"({"type":"CityJSON","version":"2.0","transform":{"scale":[0.001,0.001,0.001],"translate":[85000,446000,0]},"CityObjects":{},"vertices":[]})"
      << "\n";
    for (unsigned i = 0; i < features; ++i) {
        const long x = long(i % 100) * 20000, y = long(i / 100) * 20000, h = 9000 + long(i % 13) * 1000;
        s << R"({"type":"CityJSONFeature","id":"NL.)" << i << R"(","CityObjects":{"NL.)" << i
          << R"(":{"type":"Building","attributes":{"b3_h_dak_max":12.5},"children":["NL.)" << i
          << R"(-0"]},"NL.)" << i << R"(-0":{"type":"BuildingPart","parents":["NL.)" << i
          << R"("],"geometry":[{"type":"Solid","lod":"2.2","boundaries":[[[[1,0,3,2]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]],)"
          << R"("semantics":{"surfaces":[{"type":"GroundSurface"},{"type":"RoofSurface"},{"type":"WallSurface"}],"values":[[0,1,2,2,2,2]]}}]}},"vertices":[)";
        const long xs[2] = {x, x + 12000}, ys[2] = {y, y + 9000};
        for (int k = 0; k < 8; ++k)
            s << (k ? "," : "") << "[" << xs[(k & 1) ^ ((k >> 1) & 1)] << "," << ys[(k >> 1) & 1] << ","
              << (k < 4 ? 0 : h) << "]";
        s << "]}\n";
    }
    return s.str();
}

double peakMiB() {
    struct rusage u {};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / 1024.0;
}

} // namespace

std::string parsingBenchmark(const BakeBenchmarkOptions& options, std::ostream& log) {
    std::ostringstream md;
    md << std::fixed << std::setprecision(1);
    md << "\n## Input parsing (MB/s of thread CPU time, best of " << std::max(1u, options.repeats)
       << ")\n\n| input | what | MB/s |\n|---|---|---|\n";
    const unsigned repeats = std::max(1u, options.repeats);
    if (fs::exists(options.cityjson)) {
        log << "citybake-bench: CityJSON parsing on " << options.cityjson << std::endl;
        const std::string data = readFile(options.cityjson);
        const unsigned passes = passesFor(data.size());
        const std::string name = options.cityjson.filename().string();
        const double nlohmannRate = megabytesPerSecond(data.size(), repeats, passes, [&] {
            const nlohmann::json j = nlohmann::json::parse(data);
            if (j.empty())
                throw Error(ExitCode::Input, name + ": empty");
        });
        simdjson::dom::parser parser;
        const double simdjsonRate = megabytesPerSecond(data.size(), repeats, passes, [&] {
            simdjson::dom::element root;
            if (parser.parse(data.data(), data.size(), true).get(root))
                throw Error(ExitCode::Input, name + ": malformed");
        });
        CityModelReadReport report;
        const double readerRate = megabytesPerSecond(
            data.size(), repeats, passes, [&] { (void)readCityJsonBuffer(name, data, false, {}, report); });
        md << "| " << name << " (" << double(data.size()) / 1e6 << " MB) | nlohmann-json 3.11 parse (DOM) | "
           << nlohmannRate << " |\n"
           << "| " << name << " | simdjson 3.0 parse (DOM) | " << simdjsonRate << " |\n"
           << "| " << name << " | readCityJsonBuffer (simdjson parse + scene of " << report.buildings
           << " buildings) | " << readerRate << " |\n";
    } else {
        log << "citybake-bench: " << options.cityjson << " not found, skipping CityJSON parsing" << std::endl;
    }

    // CityJSONSeq: speed on a file of many features, and the reader's working memory at two feature counts.
    fs::create_directories(options.work);
    uint64_t working[2] = {0, 0};
    double seconds[2] = {0, 0}, bytes[2] = {0, 0};
    const unsigned counts[2] = {10000, 100000};
    for (int k = 0; k < 2; ++k) {
        const fs::path file = options.work / ("features_" + std::to_string(counts[k]) + ".city.jsonl");
        { std::ofstream(file, std::ios::binary) << generatedSeq(counts[k]); }
        log << "citybake-bench: CityJSONSeq, " << counts[k] << " features" << std::endl;
        CityModelReadReport report;
        const double t = threadSeconds();
        const InputScene scene = readCityJsonSeq(file, {}, report);
        seconds[k] = threadSeconds() - t;
        bytes[k] = double(fs::file_size(file));
        working[k] = report.workingBytes;
        fs::remove(file);
    }
    md << "| generated CityJSONSeq, " << counts[1] << " features (" << bytes[1] / 1e6
       << " MB) | readCityJsonSeq, from the file | " << bytes[1] / 1e6 / seconds[1] << " |\n";
    md << "\nCityJSONSeq reader memory besides the scene (one line and its parse): " << working[0]
       << " bytes at " << counts[0] << " features, " << working[1] << " bytes at " << counts[1]
       << " features; process peak " << std::setprecision(0) << peakMiB() << " MiB.\n"
       << std::setprecision(1);

    if (fs::exists(options.linz)) {
        log << "citybake-bench: OBJ pre-pass on " << options.linz << std::endl;
        ObjReadOptions noOpenMesh;
        noOpenMesh.openMeshCheck = false;
        ObjReadReport report;
        const auto size = fs::file_size(options.linz);
        const double rate = megabytesPerSecond(size, repeats, passesFor(size),
                                               [&] { (void)readObj(options.linz, report, noOpenMesh); });
        md << "\n| input | what | MB/s |\n|---|---|---|\n| " << options.linz.filename().string() << " ("
           << double(size) / 1e3 << " kB) | OBJ strict pre-pass (no OpenMesh) | " << rate << " |\n";
    }
    return md.str();
}

} // namespace city
