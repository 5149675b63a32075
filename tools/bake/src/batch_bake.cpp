#include "city/batch_bake.h"
#include "city/error.h"
#include "city/input_readers.h"
#include "city/parallel.h"

#include <nlohmann/json.hpp>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>

#ifndef CITY_VERSION
#define CITY_VERSION "unknown"
#endif

namespace city {

namespace fs = std::filesystem;

namespace {

std::string inputHash(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    uLong crc = crc32(0L, Z_NULL, 0);
    uint64_t size = 0;
    std::vector<char> buffer(1 << 20);
    while (in) {
        in.read(buffer.data(), std::streamsize(buffer.size()));
        const auto n = in.gcount();
        crc = crc32(crc, reinterpret_cast<const Bytef*>(buffer.data()), uInt(n));
        size += uint64_t(n);
    }
    std::ostringstream s;
    s << "crc32:" << std::hex << std::setw(8) << std::setfill('0') << crc << std::dec << ",bytes:" << size;
    return s.str();
}

nlohmann::json optionsJson(const BakeOptions& o, TextureFileFormat format) {
    const char* formats[] = {"exr", "bin", "both"};
    return {{"cell_size", o.cellSize},
            {"shop_height", o.shopHeight},
            {"seed", o.seed},
            {"max_texture_size", o.maxTextureSize},
            {"dilation", o.dilation},
            {"vertical_tolerance", o.extract.verticalTolerance},
            {"planar_tolerance", o.extract.planarTolerance},
            {"rectangle_tolerance", o.extract.rectangleTolerance},
            {"texture_metres", o.extract.textureMetres},
            {"wall_tolerance", o.extract.wallTolerance},
            {"angle_tolerance", o.extract.angleTolerance},
            {"plane_tolerance", o.extract.planeTolerance},
            {"uncovered_tolerance", o.extract.uncoveredTolerance},
            {"fix_inside_out", o.extract.fixInsideOut},
            {"remove_hidden_walls", o.hidden.enabled},
            {"terrain_tolerance", o.terrain.tolerance},
            {"format", formats[int(format)]}};
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string humanBytes(uint64_t bytes) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(1);
    if (bytes >= (1u << 20))
        s << double(bytes) / double(1u << 20) << " MiB";
    else
        s << double(bytes) / 1024.0 << " KiB";
    return s.str();
}

struct Outcome {
    BakeReport report;
    ObjReadReport objReport;         // OBJ inputs: the pre-pass counts and OpenMesh's cross-check
    bool cityModelRead = false;      // CityJSON, CityJSONSeq or CityGML input
    CityModelReadReport cityModel;
    double secondsOpenMeshWait = 0;  // time the bake waited for OpenMesh after it was done
    bool openMeshParallel = false;
    fs::path destination;
    std::string error; // empty on success
    ExitCode code = ExitCode::Ok;
};

// Threads each input may use: all the jobs when there is one input, else one each (the inputs run in parallel).
unsigned threadsPerInput(const BatchOptions& options) {
    const size_t inputs = std::max<size_t>(options.inputs.size(), 1);
    return std::max(1u, unsigned(std::max<size_t>(options.jobs, 1) / std::min<size_t>(inputs, std::max<size_t>(options.jobs, 1))));
}

Outcome bakeOne(const fs::path& input, const fs::path& destination, const BatchOptions& options, std::ostream& err,
                std::mutex& errMutex) {
    Outcome o;
    o.destination = destination;
    o.report.input = input.string();
    auto progress = [&](const std::string& what) {
        if (options.quiet)
            return;
        std::lock_guard lock(errMutex);
        err << "citybake: " << input.filename().string() << ": " << what << std::endl;
    };
    try {
        auto start = std::chrono::steady_clock::now();
        progress("reading");
        // OBJ: OpenMesh's cross-check reads the file on a thread of its own while the pre-pass and the bake
        // run (it is ~8x slower than the pre-pass); finished before writing. One thread: in line, as before.
        const bool obj = inputFormatOf(input) == InputFormat::Obj;
        std::optional<ObjOpenMeshCheck> openMesh;
        if (obj && options.openMeshCheck && threadsPerInput(options) >= 2)
            openMesh.emplace(input);
        InputReadOptions readOptions;
        readOptions.obj.openMeshCheck = options.openMeshCheck && !openMesh;
        readOptions.cityModel = options.cityModel;
        InputReadReport readReport;
        const InputScene scene = readInput(input, readOptions, readReport);
        o.objReport = std::move(readReport.obj);
        o.cityModelRead = readReport.format == InputFormat::CityJson || readReport.format == InputFormat::CityJsonSeq ||
                          readReport.format == InputFormat::CityGml;
        o.cityModel = std::move(readReport.cityModel);
        const double readSeconds = secondsSince(start);
        progress("read " + std::to_string(scene.faces.size()) + " faces; extracting walls and rasterizing");
        BakeOptions bake = options.bake;
        bake.threads = threadsPerInput(options);
        BakedCity city = bakeScene(scene, bake, o.report);
        if (options.toleranceSweep)
            o.report.toleranceSweep = sweepWallTolerance(scene, options.bake.extract);
        o.report.input = input.string();
        o.report.secondsRead = readSeconds;
        city.manifest.inputName = input.filename().string();
        city.manifest.inputHash = inputHash(input);
        city.manifest.bakeOptions = optionsJson(options.bake, options.format).dump();
        city.manifest.bakerVersion = CITY_VERSION;
        if (openMesh) {
            const auto waited = std::chrono::steady_clock::now();
            openMesh->finish(scene, o.objReport);
            o.secondsOpenMeshWait = secondsSince(waited);
            o.openMeshParallel = true;
            openMesh.reset();
        }
        progress(std::to_string(o.report.wallsKept) + " walls in " + std::to_string(o.report.cellsX) + " x " +
                 std::to_string(o.report.cellsZ) + " cells; writing " + destination.string());
        start = std::chrono::steady_clock::now();
        // writeBakedCity validates the city, writes and verifies the files on the threads this input may use.
        writeBakedCity(city, destination, options.format, threadsPerInput(options));
        o.report.secondsWrite = secondsSince(start);
    } catch (const Error& e) {
        o.error = e.what();
        o.code = e.code();
    } catch (const std::bad_alloc&) {
        o.error = input.string() + ": out of memory";
        o.code = ExitCode::Runtime;
    } catch (const std::exception& e) {
        o.error = input.string() + ": " + e.what();
        o.code = ExitCode::Runtime;
    }
    return o;
}

void writeReportFile(const fs::path& file, const std::vector<Outcome>& outcomes) {
    nlohmann::json all = nlohmann::json::array();
    for (const Outcome& o : outcomes) {
        nlohmann::json j = nlohmann::json::parse(reportJson(o.report));
        j["output"] = o.destination.string();
        if (o.objReport.openMeshChecked)
            j["openmesh_check"] = {{"vertices", o.objReport.openMeshVertices},
                                   {"faces", o.objReport.openMeshFaces},
                                   {"dropped_faces", o.objReport.openMeshDroppedFaces},
                                   {"altered_faces", o.objReport.openMeshAlteredFaces},
                                   {"non_manifold_faces", o.objReport.openMeshNonManifoldFaces},
                                   {"duplicated_vertices", o.objReport.openMeshDuplicatedVertices},
                                   {"seconds_waited", o.secondsOpenMeshWait}};
        if (o.cityModelRead && o.error.empty())
            j["city_model"] = nlohmann::json::parse(cityModelReportJson(o.cityModel, o.report));
        j["ok"] = o.error.empty();
        if (!o.error.empty())
            j["error"] = o.error;
        all.push_back(j);
    }
    const fs::path temp = file.string() + ".tmp";
    {
        std::ofstream f(temp);
        f << all.dump(2) << '\n';
        f.close();
        if (!f) {
            std::error_code ignored;
            fs::remove(temp, ignored);
            throw Error(ExitCode::Output, file.string() + ": cannot write the report");
        }
    }
    std::error_code ec;
    fs::rename(temp, file, ec);
    if (ec) {
        fs::remove(temp, ec);
        throw Error(ExitCode::Output, file.string() + ": cannot write the report");
    }
}

} // namespace

std::string formatSummary(const BakeReport& r, const fs::path& destination) {
    uint64_t discarded = 0;
    for (uint64_t n : r.discarded)
        discarded += n;
    std::ostringstream t;
    t << std::fixed << std::setprecision(2);
    t << r.input << " -> " << destination.string() << "\n";
    t << "  faces " << r.inputFaces << ": walls kept " << r.wallsKept << " (" << r.mergedTrianglePairs
      << " merged from triangles), faces discarded " << discarded;
    const char* sep = ": ";
    for (size_t k = 0; k < r.discarded.size(); ++k)
        if (r.discarded[k]) {
            t << sep << discardReasonName(DiscardReason(k)) << " " << r.discarded[k];
            sep = ", ";
        }
    const WallCoverage& c = r.coverage;
    t << "\n  wall area " << c.coveredArea << " of " << c.inputWallArea << " m2 represented ("
      << 100.0 * c.share() << "%); " << c.coverRectangles << " rectangles cover " << c.coveredFaces
      << " non-rectangular faces, outside the true outline at most " << c.maxOutside << " m (" << c.outsideArea
      << " m2)";
    if (c.coarsenedFaces)
        t << "; " << c.coarsenedFaces << " faces too tall for " << ExtractOptions{}.maxCoverRectangles
          << " rectangles covered coarser";
    if (r.flippedBuildings)
        t << "; " << r.flippedBuildings << " inside-out buildings flipped";
    const HiddenWallStats& h = r.hidden;
    t << "\n  hidden walls: " << h.wallsBefore - h.wallsAfter << " segments saved (" << h.wallsRemoved << " removed, "
      << h.wallsSplit << " cut to their exposed part), " << h.areaRemoved << " m2, " << humanBytes(h.segmentBytesSaved)
      << " of segment texture";
    if (!r.toleranceSweep.empty()) {
        t << "\n  tolerance sweep (m: walls, represented %, outside m2):";
        for (const ToleranceSweepRow& row : r.toleranceSweep)
            t << " " << row.tolerance << ": " << row.walls << ", " << 100.0 * row.coverage.share() << "%, "
              << row.coverage.outsideArea << ";";
    }
    t << "\n  roofs: " << r.roofTriangles << " triangles in " << r.roofPolygons << " convex polygons (corners moved "
      << r.roofWorstSnap * 1000 << " mm at most, --roof-tolerance " << r.roofTolerance << " m) from "
      << r.roofFaces[size_t(RoofFaceFate::Roof)] << " faces, " << r.roofPlanArea << " m2 in plan (" << r.roofSurfaceArea << " m2 sloped); not roofs: "
      << r.roofFaces[size_t(RoofFaceFate::Downward)] << " downward, " << r.roofFaces[size_t(RoofFaceFate::Floor)]
      << " floors facing up, " << r.roofFaces[size_t(RoofFaceFate::Degenerate)]
      << " degenerate, " << r.roofFaces[size_t(RoofFaceFate::Untriangulated)] << " untriangulated faces";
    if (r.roofsFlattenedByRounding)
        t << ", " << r.roofsFlattenedByRounding << " triangles flattened by float rounding";
    t << "\n  grid " << r.cellsX << " x " << r.cellsZ << " cells of " << r.cellSize << " m; " << r.nonEmptyCells
      << " non-empty; segments per cell max " << r.maxSegmentsPerCell << ", mean " << r.meanSegmentsPerNonEmptyCell
      << " (non-empty cells); " << r.listEntries << " list entries (" << r.roofListEntries << " roof)\n";
    t << "  bytes: grid " << humanBytes(r.gridBytes) << ", lists " << humanBytes(r.listBytes) << ", segments "
      << humanBytes(r.segmentBytes) << ", terrain " << humanBytes(r.terrainBytes) << ", roofs "
      << humanBytes(r.roofBytes) << " (" << r.roofVertices << " distinct corners)";
    if (r.terrainStorageStep > 0)
        t << "; terrain stored in 16-bit steps of " << r.terrainStorageStep * 1000 << " mm (samples moved "
          << r.terrainStorageSnap * 1000 << " mm at most)";
    else
        t << "; terrain stored as floats";
    t << "\n";
    t << "  terrain " << r.terrainSamplesX << " x " << r.terrainSamplesZ << " samples";
    if (r.terrainCellSize > 0)
        t << " every " << r.terrainCellSize << " m";
    if (r.terrainBorderSamples)
        t << " (" << r.terrainBorderSamples << " a side relax to a plain)";
    if (r.terrainFinestStep > 0)
        t << ", within " << r.terrainLevelError << " m of the " << r.terrainFinestStep << " m estimate (tolerance "
          << r.terrainTolerance << " m)";
    t << "; at " << r.terrainFeet << " wall feet: " << r.terrainFeetWithin << " within "
      << TerrainOptions{}.footTolerance << " m, worst gap under a wall " << r.terrainMaxGap << " m, worst buried foot "
      << r.terrainMaxBurial << " m (" << r.terrainMaxBurialOffStep << " m leaving out the " << r.terrainStepFeet
      << " with a foot over " << TerrainOptions{}.footTolerance << " m higher within a terrain cell)\n";
    t << std::setprecision(3) << "  seconds: read " << r.secondsRead << ", extract " << r.secondsExtract
      << ", roofs " << r.secondsRoofs << ", rasterize " << r.secondsRasterize << ", terrain " << r.secondsTerrain << ", pack " << r.secondsPack << ", write " << r.secondsWrite << "\n";
    for (const std::string& note : r.notes)
        t << "  note: " << note << "\n";
    return t.str();
}

std::string reportJson(const BakeReport& r) {
    nlohmann::json discarded = nlohmann::json::object();
    for (size_t k = 0; k < r.discarded.size(); ++k)
        discarded[discardReasonName(DiscardReason(k))] = r.discarded[k];
    nlohmann::json roofFaces = nlohmann::json::object();
    for (size_t k = 0; k < r.roofFaces.size(); ++k)
        roofFaces[roofFaceFateName(RoofFaceFate(k))] = r.roofFaces[k];
    const nlohmann::json roofs = {{"triangles", r.roofTriangles},
                                  {"list_entries", r.roofListEntries},
                                  {"polygons", r.roofPolygons},
                                  {"tolerance", r.roofTolerance},
                                  {"worst_snap", r.roofWorstSnap},
                                  {"faces", roofFaces},
                                  {"flattened_by_rounding", r.roofsFlattenedByRounding},
                                  {"plan_area", r.roofPlanArea},
                                  {"surface_area", r.roofSurfaceArea}};
    nlohmann::json j = {
        {"input", r.input},
        {"input_faces", r.inputFaces},
        {"walls_kept", r.wallsKept},
        {"merged_triangle_pairs", r.mergedTrianglePairs},
        {"discarded", discarded},
        {"grid", {{"cells_x", r.cellsX}, {"cells_z", r.cellsZ}, {"cell_size", r.cellSize}}},
        {"non_empty_cells", r.nonEmptyCells},
        {"max_segments_per_cell", r.maxSegmentsPerCell},
        {"mean_segments_per_non_empty_cell", r.meanSegmentsPerNonEmptyCell},
        {"list_entries", r.listEntries},
        {"bytes", {{"grid", r.gridBytes}, {"lists", r.listBytes}, {"segments", r.segmentBytes}, {"terrain", r.terrainBytes}, {"roofs", r.roofBytes}}},
        {"storage", {{"roof_vertices", r.roofVertices}, {"terrain_step", r.terrainStorageStep}, {"terrain_snap", r.terrainStorageSnap}}},
        {"roofs", roofs},
        {"terrain",
         {{"samples_x", r.terrainSamplesX},
          {"samples_z", r.terrainSamplesZ},
          {"cell_size", r.terrainCellSize},
          {"tolerance", r.terrainTolerance},
          {"finest_step", r.terrainFinestStep},
          {"level_error", r.terrainLevelError},
          {"border_samples", r.terrainBorderSamples},
          {"feet", r.terrainFeet},
          {"feet_within", r.terrainFeetWithin},
          {"step_feet", r.terrainStepFeet},
          {"max_gap", r.terrainMaxGap},
          {"max_burial", r.terrainMaxBurial},
          {"max_burial_off_step", r.terrainMaxBurialOffStep}}},
        {"seconds",
         {{"read", r.secondsRead},
          {"extract", r.secondsExtract},
          {"roofs", r.secondsRoofs},
          {"rasterize", r.secondsRasterize},
          {"terrain", r.secondsTerrain},
          {"pack", r.secondsPack},
          {"write", r.secondsWrite}}},
        {"notes", r.notes},
    };
    auto coverageJson = [](const WallCoverage& c) {
        return nlohmann::json{{"input_wall_area", c.inputWallArea},
                              {"input_leaning_area", c.inputLeaningArea},
                              {"segment_area", c.segmentArea},
                              {"covered_area", c.coveredArea},
                              {"share", c.share()},
                              {"outside_area", c.outsideArea},
                              {"max_outside", c.maxOutside},
                              {"covered_faces", c.coveredFaces},
                              {"cover_rectangles", c.coverRectangles},
                              {"coarsened_faces", c.coarsenedFaces}};
    };
    j["walls"] = coverageJson(r.coverage);
    j["flipped_buildings"] = r.flippedBuildings;
    j["hidden_walls"] = {{"segments_before", r.hidden.wallsBefore},
                         {"segments_after", r.hidden.wallsAfter},
                         {"segments_saved", r.hidden.wallsBefore - r.hidden.wallsAfter},
                         {"walls_removed", r.hidden.wallsRemoved},
                         {"walls_split", r.hidden.wallsSplit},
                         {"area_removed", r.hidden.areaRemoved},
                         {"segment_bytes_saved", r.hidden.segmentBytesSaved}};
    if (!r.toleranceSweep.empty()) {
        nlohmann::json rows = nlohmann::json::array();
        for (const ToleranceSweepRow& row : r.toleranceSweep) {
            nlohmann::json x = coverageJson(row.coverage);
            x["tolerance"] = row.tolerance;
            x["walls"] = row.walls;
            x["seconds"] = row.seconds;
            rows.push_back(x);
        }
        j["tolerance_sweep"] = rows;
    }
    return j.dump();
}

namespace {

// "2.2: 40, 2: 3" and "Bridge 2, TINRelief 1"
std::string countsText(const std::map<std::string, uint64_t>& counts) {
    std::string t;
    for (const auto& [name, n] : counts)
        t += (t.empty() ? "" : ", ") + name + " " + std::to_string(n);
    return t.empty() ? "none" : t;
}

// Walls represented against the WallSurface area of the input (0 when the input has no WallSurface).
double wallSurfaceShare(const CityModelReadReport& read, const BakeReport& bake) {
    return read.wallSurfaceArea > 0 ? bake.coverage.coveredArea / read.wallSurfaceArea : 0.0;
}

} // namespace

std::string formatCityModelSummary(const CityModelReadReport& r, const BakeReport& bake) {
    std::ostringstream t;
    t << std::fixed << std::setprecision(2);
    t << "  " << r.format << ": " << r.buildings << " buildings (" << r.buildingParts << " parts";
    if (r.features)
        t << ", " << r.features << " features, longest " << humanBytes(r.largestRecordBytes);
    t << "), LODs used:";
    for (const auto& [lod, n] : r.lodsUsed)
        t << " " << lod << " (" << n << " buildings)";
    if (r.lodsUsed.empty())
        t << " none";
    if (r.buildingsWithoutGeometry)
        t << "; " << r.buildingsWithoutGeometry << " buildings without geometry at that LOD";
    t << "\n  surfaces: wall " << r.surfaces[int(SurfaceKind::Wall)] << ", roof " << r.surfaces[int(SurfaceKind::Roof)]
      << ", ground " << r.surfaces[int(SurfaceKind::Ground)] << ", unclassified " << r.surfaces[int(SurfaceKind::Unknown)]
      << "; holes " << r.holes << " (outer rings kept)";
    t << "\n  skipped: objects " << countsText(r.skippedTypes) << "; geometries " << countsText(r.skippedGeometries)
      << " (" << r.templatesSkipped << " templates)";
    if (r.wallSurfaceArea > 0)
        t << "\n  WallSurface area " << r.wallSurfaceArea << " m2 in the input; the walls represent "
          << bake.coverage.coveredArea << " m2 (" << 100.0 * wallSurfaceShare(r, bake) << "% of it)";
    t << "\n";
    return t.str();
}

std::string cityModelReportJson(const CityModelReadReport& r, const BakeReport& bake) {
    nlohmann::json j = {{"format", r.format},
                        {"buildings", r.buildings},
                        {"building_parts", r.buildingParts},
                        {"features", r.features},
                        {"largest_record_bytes", r.largestRecordBytes},
                        {"buildings_without_geometry", r.buildingsWithoutGeometry},
                        {"lods_used", r.lodsUsed},
                        {"skipped_object_types", r.skippedTypes},
                        {"skipped_geometries", r.skippedGeometries},
                        {"templates_skipped", r.templatesSkipped},
                        {"holes", r.holes},
                        {"surfaces",
                         {{"unknown", r.surfaces[0]}, {"wall", r.surfaces[1]}, {"roof", r.surfaces[2]}, {"ground", r.surfaces[3]}}},
                        {"wall_surface_area", r.wallSurfaceArea},
                        {"wall_surface_share", wallSurfaceShare(r, bake)}};
    return j.dump();
}

int runBatch(const BatchOptions& options, std::ostream& out, std::ostream& err) {
    if (options.inputs.empty()) {
        err << "citybake: error: no input files (see --help)" << std::endl;
        return int(ExitCode::Usage);
    }
    std::vector<fs::path> destinations;
    if (options.inputs.size() == 1) {
        destinations.push_back(options.output);
    } else {
        std::set<std::string> stems;
        for (const fs::path& input : options.inputs) {
            // "x.city.json" and "x.city.jsonl" bake into "x", as "x.obj" does
            std::string stem = input.stem().string();
            if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".city") == 0)
                stem.resize(stem.size() - 5);
            if (!stems.insert(stem).second) {
                err << "citybake: error: two inputs are named '" << stem << "': their outputs would collide in "
                    << options.output.string() << std::endl;
                return int(ExitCode::Usage);
            }
            destinations.push_back(options.output / stem);
        }
        std::error_code ec;
        fs::create_directory(options.output, ec);
        if (ec || !fs::is_directory(options.output)) {
            err << "citybake: error: " << options.output.string() << ": cannot create the output folder"
                << (ec ? ": " + ec.message() : std::string()) << std::endl;
            return int(ExitCode::Output);
        }
    }

    // A bake killed mid-write leaves its hidden staging folder behind; clear those of dead processes.
    std::set<fs::path> parents;
    for (const fs::path& d : destinations) {
        const fs::path parent = fs::absolute(d).lexically_normal().parent_path();
        parents.insert(d.has_filename() ? parent : parent.parent_path());
    }
    for (const fs::path& parent : parents)
        for (const fs::path& stale : removeStaleStagingFolders(parent))
            err << "citybake: removed " << stale.string() << ", left by a bake that was killed mid-write" << std::endl;

    std::vector<Outcome> outcomes(options.inputs.size());
    std::mutex errMutex;
    // bakeOne catches every failure into its outcome: nothing for runTasks to rethrow.
    detail::runTasks(options.inputs.size(), std::clamp<unsigned>(options.jobs, 1, unsigned(options.inputs.size())),
                     [&](size_t k) { outcomes[k] = bakeOne(options.inputs[k], destinations[k], options, err, errMutex); });

    int exitCode = 0;
    for (const Outcome& o : outcomes) {
        if (o.error.empty()) {
            out << formatSummary(o.report, o.destination);
            if (o.cityModelRead)
                out << formatCityModelSummary(o.cityModel, o.report);
            if (o.objReport.openMeshChecked)
                out << "  OpenMesh cross-check: " << o.objReport.openMeshVertices << " vertices, "
                    << o.objReport.openMeshFaces << " faces; dropped " << o.objReport.openMeshDroppedFaces
                    << ", altered " << o.objReport.openMeshAlteredFaces << ", non-manifold "
                    << o.objReport.openMeshNonManifoldFaces << ", duplicated vertices "
                    << o.objReport.openMeshDuplicatedVertices;
            if (o.openMeshParallel)
                out << " (beside the bake, which then waited " << std::fixed << std::setprecision(3)
                    << o.secondsOpenMeshWait << std::defaultfloat << " s for it)";
            if (o.objReport.openMeshChecked)
                out << "\n";
        } else {
            err << "citybake: error: " << o.error << std::endl;
            if (exitCode == 0)
                exitCode = int(o.code);
        }
    }
    if (options.reportFile) {
        try {
            writeReportFile(*options.reportFile, outcomes);
        } catch (const Error& e) {
            err << "citybake: error: " << e.what() << std::endl;
            if (exitCode == 0)
                exitCode = int(e.code());
        }
    }
    return exitCode;
}

} // namespace city
