#include "city/bake_benchmark.h"
#include "city/bake.h"
#include "city/baked_io.h"
#include "city/batch_bake.h"
#include "city/error.h"
#include "city/input_readers.h"
#include "city/scene_generator.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <vector>

namespace city {

namespace fs = std::filesystem;

namespace {

struct Run {
    double read = 0, extract = 0, rasterize = 0, terrain = 0, pack = 0, writeBin = 0, writeBoth = 0;
    uint64_t faces = 0, walls = 0, segments = 0, listEntries = 0, bytes = 0; // walls extracted, segments baked
    uint32_t cellsX = 0, cellsZ = 0, maxPerCell = 0;
    double cellSize = 0;
    double bakeSeconds() const { return extract + rasterize + terrain + pack + writeBin; }
};

double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

Run bakeAndWrite(const InputScene& scene, double readSeconds, const fs::path& work) {
    Run r;
    r.read = readSeconds;
    fs::create_directories(work);
    BakeReport report;
    BakedCity city = bakeScene(scene, BakeOptions{}, report);
    r.extract = report.secondsExtract;
    r.rasterize = report.secondsRasterize;
    r.terrain = report.secondsTerrain;
    r.pack = report.secondsPack;
    auto t = std::chrono::steady_clock::now();
    writeBakedCity(city, work / "bin", TextureFileFormat::Binary);
    r.writeBin = since(t);
    t = std::chrono::steady_clock::now();
    writeBakedCity(city, work / "both", TextureFileFormat::Both);
    r.writeBoth = since(t);
    r.faces = report.inputFaces;
    r.walls = report.wallsKept;
    r.segments = city.manifest.segmentCount; // after hidden-wall removal
    r.listEntries = report.listEntries;
    r.bytes = report.gridBytes + report.listBytes + report.segmentBytes;
    r.cellsX = report.cellsX;
    r.cellsZ = report.cellsZ;
    r.cellSize = report.cellSize;
    r.maxPerCell = report.maxSegmentsPerCell;
    return r;
}

// Runs `work` in a child process so its peak memory (ru_maxrss) is its own; results come back as text.
template <class Work>
std::vector<Run> isolated(Work&& work, double& peakMiB) {
    int fds[2];
    if (pipe(fds) != 0)
        throw Error(ExitCode::Runtime, "pipe failed");
    const pid_t pid = fork();
    if (pid < 0)
        throw Error(ExitCode::Runtime, "fork failed");
    if (pid == 0) {
        close(fds[0]);
        std::ostringstream s;
        s << std::setprecision(17);
        int code = 0;
        try {
            for (const Run& r : work())
                s << r.read << ' ' << r.extract << ' ' << r.rasterize << ' ' << r.terrain << ' ' << r.pack << ' ' << r.writeBin << ' '
                  << r.writeBoth << ' ' << r.faces << ' ' << r.walls << ' ' << r.segments << ' ' << r.listEntries << ' ' << r.bytes << ' '
                  << r.cellsX << ' ' << r.cellsZ << ' ' << r.maxPerCell << ' ' << r.cellSize << '\n';
        } catch (const std::exception& e) {
            s.str("");
            s << "error " << e.what();
            code = 1;
        }
        const std::string text = s.str();
        const ssize_t ignored = write(fds[1], text.data(), text.size());
        (void)ignored;
        _exit(code);
    }
    close(fds[1]);
    std::string text;
    char buffer[4096];
    for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;)
        text.append(buffer, size_t(n));
    close(fds[0]);
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    peakMiB = double(usage.ru_maxrss) / 1024.0;
    if (text.rfind("error ", 0) == 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw Error(ExitCode::Runtime, "benchmark child failed: " + text);
    std::vector<Run> runs;
    std::istringstream in(text);
    Run r;
    while (in >> r.read >> r.extract >> r.rasterize >> r.terrain >> r.pack >> r.writeBin >> r.writeBoth >> r.faces >> r.walls >> r.segments >>
           r.listEntries >> r.bytes >> r.cellsX >> r.cellsZ >> r.maxPerCell >> r.cellSize)
        runs.push_back(r);
    return runs;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Row {
    std::string scene;
    std::vector<Run> runs;
    double peakMiB = 0;
};

double pick(const std::vector<Run>& runs, double Run::*field, bool fastest) {
    std::vector<double> v;
    for (const Run& r : runs)
        v.push_back(r.*field);
    return fastest ? *std::min_element(v.begin(), v.end()) : median(v);
}

std::string report(const std::vector<Row>& rows, std::string& csv) {
    std::ostringstream md, c;
    md << std::fixed;
    md << "# citybake benchmark\n\n"
       << "Median of the runs (fastest in brackets), seconds. `bake` = extract + rasterize + terrain + pack + write (binary): "
          "the issue's target excludes parsing. Peak memory is the whole child process (scene generation or parsing "
          "included). Machine: " << sysconf(_SC_NPROCESSORS_ONLN) << " cores.\n\n";
    md << "| scene | faces | walls | segments | grid | max/cell | read | extract | rasterize | terrain | pack | write bin | write exr+bin | "
          "bake | segments/s | peak MiB |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    c << "scene,faces,walls,segments,cells_x,cells_z,cell_size,read_s,extract_s,rasterize_s,terrain_s,pack_s,write_bin_s,write_both_s,"
         "bake_s,segments_per_s,peak_mib\n";
    for (const Row& row : rows) {
        const Run& f = row.runs.front();
        auto cell = [&](double Run::*field) {
            std::ostringstream s;
            s << std::fixed << std::setprecision(3) << pick(row.runs, field, false) << " (" << pick(row.runs, field, true)
              << ")";
            return s.str();
        };
        std::vector<double> bake;
        for (const Run& r : row.runs)
            bake.push_back(r.bakeSeconds());
        const double bakeMedian = median(bake);
        const double rate = double(f.segments) / bakeMedian;
        md << "| " << row.scene << " | " << f.faces << " | " << f.walls << " | " << f.segments << " | " << f.cellsX << "x" << f.cellsZ << " @ "
           << std::setprecision(2) << f.cellSize << " m | " << f.maxPerCell << " | " << cell(&Run::read) << " | "
           << cell(&Run::extract) << " | " << cell(&Run::rasterize) << " | " << cell(&Run::terrain) << " | " << cell(&Run::pack) << " | "
           << cell(&Run::writeBin) << " | " << cell(&Run::writeBoth) << " | " << std::setprecision(3) << bakeMedian
           << " | " << std::setprecision(0) << rate << " | " << std::setprecision(0) << row.peakMiB << " |\n";
        c << row.scene << ',' << f.faces << ',' << f.walls << ',' << f.segments << ',' << f.cellsX << ',' << f.cellsZ << ',' << f.cellSize
          << ',' << pick(row.runs, &Run::read, false) << ',' << pick(row.runs, &Run::extract, false) << ','
          << pick(row.runs, &Run::rasterize, false) << ',' << pick(row.runs, &Run::terrain, false) << ','
          << pick(row.runs, &Run::pack, false) << ','
          << pick(row.runs, &Run::writeBin, false) << ',' << pick(row.runs, &Run::writeBoth, false) << ',' << bakeMedian
          << ',' << rate << ',' << row.peakMiB << '\n';
    }
    csv = c.str();
    return md.str();
}

// The whole-city stand-in (issue 5): citygen city --blocks N --gables 0.7 --kinks 0.7 --floors
// --terrain-slope 0.02 --triangulate --no-uv at UTM-like coordinates, baked end to end as citybake does it
// (OBJ pre-pass, OpenMesh's cross-check beside the bake, both file formats, every core).
std::string scaleCity(const BakeBenchmarkOptions& options, unsigned repeats, std::ostream& log) {
    SceneSpec spec;
    spec.kind = SceneKind::City;
    spec.blocks = options.scaleBlocks;
    spec.gableShare = 0.7;
    spec.kinkShare = 0.7;
    spec.floors = true;
    spec.terrainSlope = 0.02;
    spec.offsetX = 447000;
    spec.offsetZ = 5350000;
    const fs::path obj = options.work / "scale_city.obj";
    SceneWriteOptions write;
    write.obj = obj;
    write.triangulate = true;
    write.uvs = false;
    log << "citybake-bench: generating the whole-city stand-in (" << spec.blocks << " blocks) as " << obj << std::endl;
    generateAndWrite(spec, write);
    const uint32_t buildings = countBuildings(spec);
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<double> totals, peaks;
    std::vector<nlohmann::json> reports;
    for (unsigned k = 0; k < repeats; ++k) {
        log << "citybake-bench: whole-city stand-in, run " << k + 1 << " of " << repeats << std::endl;
        double peak = 0, total = 0;
        const fs::path reportFile = options.work / "scale_report.json";
        const std::vector<Run> child = isolated(
            [&] {
                BatchOptions batch;
                batch.inputs = {obj};
                batch.output = options.work / "scale_baked";
                batch.reportFile = reportFile;
                batch.jobs = threads;
                batch.quiet = true;
                std::ostringstream out, err;
                const auto t = std::chrono::steady_clock::now();
                if (runBatch(batch, out, err) != 0)
                    throw Error(ExitCode::Runtime, "citybake failed: " + err.str());
                Run r;
                r.read = since(t); // the end-to-end time travels in this field
                return std::vector<Run>{r};
            },
            peak);
        std::ifstream in(reportFile);
        nlohmann::json all = nlohmann::json::parse(in);
        reports.push_back(all.at(0));
        peaks.push_back(peak);
        total = child.at(0).read; // the child's end-to-end time came back in its only Run's read field
        totals.push_back(total);
    }
    std::ostringstream md;
    md << std::fixed << std::setprecision(2);
    const nlohmann::json& r = reports.front();
    const nlohmann::json& sec = r["seconds"];
    md << "\n## Whole-city stand-in, OBJ to baked folder (both formats, " << threads << " threads)\n\n"
       << "`citygen city --blocks " << spec.blocks
       << " --gables 0.7 --kinks 0.7 --floors --terrain-slope 0.02 --triangulate --no-uv --offset 447000,5350000`: "
       << buildings << " buildings, " << r["input_faces"].get<uint64_t>() << " triangles, "
       << fs::file_size(obj) / 1000000 << " MB of OBJ. Stage seconds of the first run; total and peak memory: "
       << "median (fastest) of " << repeats << ".\n\n"
       << "| segments | grid | read | extract | rasterize | terrain | pack | write | OpenMesh wait | total s | peak MiB |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|\n"
       << "| " << r["walls_kept"].get<uint64_t>() << " | " << r["grid"]["cells_x"].get<uint64_t>() << "x"
       << r["grid"]["cells_z"].get<uint64_t>() << " | " << sec["read"].get<double>() << " | " << sec["extract"].get<double>()
       << " | " << sec["rasterize"].get<double>() << " | " << sec.value("terrain", 0.0) << " | " << sec["pack"].get<double>()
       << " | " << sec["write"].get<double>() << " | "
       << (r.contains("openmesh_check") ? r["openmesh_check"]["seconds_waited"].get<double>() : 0.0) << " | "
       << median(totals) << " (" << *std::min_element(totals.begin(), totals.end()) << ") | " << std::setprecision(0)
       << median(peaks) << " (" << *std::min_element(peaks.begin(), peaks.end()) << ") |\n";
    return md.str();
}

} // namespace

std::string runBakeBenchmark(const BakeBenchmarkOptions& options, std::ostream& log) {
    fs::create_directories(options.work);
    std::vector<Row> rows;
    const unsigned repeats = std::max(1u, options.repeats);

    if (fs::exists(options.linz)) {
        log << "citybake-bench: Linz tile, " << repeats << " runs" << std::endl;
        Row row{"linz_a_00_10", {}, 0};
        row.runs = isolated(
            [&] {
                std::vector<Run> runs;
                for (unsigned k = 0; k < repeats; ++k) {
                    const auto t = std::chrono::steady_clock::now();
                    const InputScene scene = readInput(options.linz);
                    runs.push_back(bakeAndWrite(scene, since(t), options.work / "linz"));
                }
                return runs;
            },
            row.peakMiB);
        rows.push_back(row);
    } else {
        log << "citybake-bench: " << options.linz << " not found, skipping the Linz tile" << std::endl;
    }

    // Size the generated city from a small sample of the same kind.
    SceneSpec spec;
    spec.kind = SceneKind::City;
    spec.blocks = 16;
    // Sized by baked segments (after hidden-wall removal), so the city really bakes >= --segments of them.
    BakeReport sampleReport;
    const uint64_t sampleSegments = bakeScene(generateScene(spec), BakeOptions{}, sampleReport).manifest.segmentCount;
    spec.blocks = uint32_t(double(options.segments) / double(sampleSegments) * 16.0 * 1.02) + 1;
    const fs::path obj = options.work / "city.obj";
    log << "citybake-bench: generating a city of " << spec.blocks << " blocks (~" << options.segments
        << " wall segments) as " << obj << std::endl;
    SceneWriteOptions write;
    write.obj = obj;
    generateAndWrite(spec, write);

    Row row{"generated city (OBJ quads)", {}, 0};
    row.runs = isolated(
        [&] {
            std::vector<Run> runs;
            for (unsigned k = 0; k < repeats; ++k) {
                log << "citybake-bench: generated city, run " << k + 1 << " of " << repeats << std::endl;
                auto t = std::chrono::steady_clock::now();
                const InputScene parsed = readInput(obj);
                const double readSeconds = since(t);
                runs.push_back(bakeAndWrite(parsed, readSeconds, options.work / "city"));
            }
            return runs;
        },
        row.peakMiB);
    rows.push_back(row);

    std::string csv;
    std::string md = report(rows, csv);
    if (options.scaleBlocks > 0)
        md += scaleCity(options, repeats, log);
    md += parsingBenchmark(options, log);
    if (!options.out.empty()) {
        fs::create_directories(options.out);
        std::ofstream(options.out / "report.md") << md;
        std::ofstream(options.out / "bake.csv") << csv;
    }
    return md;
}

} // namespace city
