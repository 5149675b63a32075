#include "city/bake.h"
#include "city/baked_io.h"
#include "city/error.h"
#include "city/grid_rasterizer.h"
#include "city/roof_merger.h"
#include "city/roof_rasterizer.h"
#include "city/texture_assignment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <thread>

namespace city {

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The scene origin: whole metres at the walls' min corner in x and z, 0 in y (heights stay as in the
// input, and float keeps centimetres up to ~100 km). Whole metres make a scene moved by a whole offset
// bake to the same local coordinates.
std::array<double, 3> chooseOrigin(const std::vector<Wall>& walls) {
    double minX = std::numeric_limits<double>::infinity(), minZ = minX;
    for (const Wall& w : walls) {
        minX = std::min({minX, w.p0.x, w.p1.x});
        minZ = std::min({minZ, w.p0.y, w.p1.y});
    }
    return {std::floor(minX), 0.0, std::floor(minZ)};
}

// Geometry only; flags and texture layers follow once the terrain is known (assignTextures).
std::vector<Segment> makeSegments(const std::vector<Wall>& walls, const std::array<double, 3>& origin,
                                  float& groundHeight) {
    double ground = std::numeric_limits<double>::infinity();
    for (const Wall& w : walls)
        ground = std::min(ground, w.ymin);
    groundHeight = float(ground - origin[1]);
    std::vector<Segment> segments(walls.size());
    for (size_t i = 0; i < walls.size(); ++i) {
        const Wall& w = walls[i];
        Segment& s = segments[i];
        s.x0 = float(w.p0.x - origin[0]);
        s.z0 = float(w.p0.y - origin[2]);
        s.x1 = float(w.p1.x - origin[0]);
        s.z1 = float(w.p1.y - origin[2]);
        s.ymin = float(w.ymin - origin[1]);
        s.ymax = float(w.ymax - origin[1]);
        // Within the float height, so that the top stays above the bottom at both ends (the validator's rule).
        s.topDrop = std::clamp(float(w.topDrop), -(s.ymax - s.ymin), s.ymax - s.ymin);
        s.sRepeat = float(w.sRepeat);
        s.tRepeat = float(w.tRepeat);
        s.building = w.building;
    }
    return segments;
}

// buildings.json: every building of the input in index order (those without a kept wall too, so that
// indices stay the input's), from the one input file. A reader that named none gives each its index.
void fillBuildingTable(const InputScene& scene, const std::vector<Wall>& walls, BakedCity& city) {
    size_t count = std::max<size_t>(scene.buildingCount, scene.buildings.size());
    for (const Wall& w : walls)
        count = std::max<size_t>(count, size_t(w.building) + 1);
    city.buildingFiles = {std::filesystem::path(scene.sourceName).filename().string()};
    city.buildings.assign(scene.buildings.begin(), scene.buildings.begin() + std::ptrdiff_t(std::min(count, scene.buildings.size())));
    for (Building& b : city.buildings)
        b.file = 0;
    while (city.buildings.size() < count)
        city.buildings.emplace_back().id = std::to_string(city.buildings.size());
}

// A shop texture for a wall starting less than shopHeight above the ground under its midpoint.
void assignTextures(std::vector<Segment>& segments, const std::vector<Wall>& walls, const std::array<double, 3>& origin,
                    const Manifest& m, const Texture& terrain, const BakeOptions& options) {
    const bool flat = m.terrain.samplesX == 1 && m.terrain.samplesZ == 1;
    const double flatGround = double(bitsFloat(terrain.texels[0])) + origin[1];
    for (size_t i = 0; i < walls.size(); ++i) {
        const Wall& w = walls[i];
        const double ground =
            flat ? flatGround
                 : double(terrainHeightAt(m.terrain, terrain, 0.5 * (w.p0.x + w.p1.x) - origin[0],
                                          0.5 * (w.p0.y + w.p1.y) - origin[2])) + origin[1];
        const bool shop = w.ymin - ground < options.shopHeight;
        segments[i].flags = shop ? CITY_FLAG_SHOP : 0u;
        segments[i].textureLayer = pickTextureLayer(options.seed, w.building, shop);
    }
}

struct CellOverflow {
    uint32_t i = 0, j = 0, count = 0;
};

// The automatic cell size halves while a cell lists more entries than this: every ray crossing the cell
// tests them all, so past a thousand one cell costs what a thousand empty cells do. The format has no
// such limit (long lists store their count, gpu_layout.h "grid"); an explicit --cell-size is kept.
constexpr uint32_t kAutomaticCellEntries = 1024;

CellOverflow fullestCell(const CellLists& lists, const GridSpec& grid) {
    CellOverflow worst;
    for (uint32_t j = 0; j < grid.cellsZ; ++j)
        for (uint32_t i = 0; i < grid.cellsX; ++i) {
            const size_t c = size_t(j) * grid.cellsX + i;
            const uint32_t n = lists.first[c + 1] - lists.first[c];
            if (n > worst.count)
                worst = {i, j, n};
        }
    return worst;
}

std::string describeCell(const CellOverflow& cell, const GridSpec& grid, const std::array<double, 3>& origin) {
    const double x = origin[0] + grid.originX + double(cell.i) * grid.cellSize;
    const double z = origin[2] + grid.originZ + double(cell.j) * grid.cellSize;
    return "cell (" + std::to_string(cell.i) + ", " + std::to_string(cell.j) + ") at world x=" + std::to_string(x) +
           " z=" + std::to_string(z) + " holds " + std::to_string(cell.count) + " entries, more than " +
           std::to_string(kAutomaticCellEntries);
}

// List entries as stored: a long list's count comes first (gpu_layout.h "grid").
uint64_t storedListEntries(const CellLists& lists) {
    uint64_t n = 0;
    for (size_t c = 0; c + 1 < lists.first.size(); ++c)
        n += storedListLength(lists.first[c + 1] - lists.first[c]);
    return n;
}

// The list texture of `storedEntries` entries (storedListEntries), and each cell's grid word (its count
// and first stored entry) into R of `grid`.
Texture packLists(const CellLists& lists, uint64_t storedEntries, Texture& grid) {
    std::vector<uint32_t> entries;
    entries.reserve(storedEntries);
    for (size_t c = 0; c + 1 < lists.first.size(); ++c)
        grid.texels[2 * c] = appendCellList(entries, lists.ids.data() + lists.first[c], lists.first[c + 1] - lists.first[c]);
    const auto [w, h] = listTextureSize(entries.size());
    Texture t{w, h, 1, std::move(entries)};
    t.texels.resize(size_t(w) * h, 0);
    return t;
}

// The cells' heights into G of `grid`: the highest point of what each cell lists, within the cell.
void packCellHeights(const CellLists& lists, const GridSpec& grid, const std::vector<Segment>& segments,
                     const std::vector<RoofTriangle>& roofs, Texture& texture) {
    for (size_t c = 0; c + 1 < lists.first.size(); ++c) {
        float top = 0;
        for (uint32_t k = lists.first[c]; k < lists.first[c + 1]; ++k) {
            const uint32_t id = lists.ids[k];
            if (id & CITY_LIST_ROOF_BIT) {
                const RoofTriangle& first = roofs[id & ~CITY_LIST_ROOF_BIT]; // a polygon: its fan's triangles
                top = std::max(top, roofPolygonTopInCell(&first, first.fan + 1, grid, uint32_t(c % grid.cellsX),
                                                         uint32_t(c / grid.cellsX)));
            } else {
                top = std::max(top, segments[id].ymax);
            }
        }
        texture.texels[2 * c + 1] = floatBits(top);
    }
}

// Records of CITY_SEGMENT_TEXELS (= CITY_ROOF_TEXELS) RGBA texels each, in the segments' layout.
template <class Record>
Texture packRecords(const std::vector<Record>& records, void (*write)(Texture&, uint32_t, const Record&)) {
    const auto [w, h] = segmentTextureSize(records.size());
    Texture t{w, h, 4, {}};
    t.texels.assign(size_t(w) * h * 4, 0);
    for (uint32_t id = 0; id < records.size(); ++id)
        write(t, id, records[id]);
    return t;
}

Texture packSegments(const std::vector<Segment>& segments) { return packRecords(segments, &writeSegment); }
Texture packRoofs(const std::vector<RoofTriangle>& roofs) { return packRecords(roofs, &writeRoof); }

} // namespace

BakedCity bakeScene(const InputScene& scene, const BakeOptions& options, BakeReport& report) {
    auto start = std::chrono::steady_clock::now();
    report.input = scene.sourceName;
    ExtractResult extracted = extractWalls(scene, options.extract);
    report.inputFaces = extracted.inputFaces;
    report.wallsKept = extracted.walls.size();
    report.mergedTrianglePairs = extracted.mergedTrianglePairs;
    report.discarded = extracted.discarded;
    report.coverage = extracted.coverage, report.flippedBuildings = extracted.flippedBuildings;
    report.hidden = removeHiddenWalls(extracted.walls, options.hidden); // issue 5: walls nobody can see
    if (extracted.walls.empty())
        throw Error(ExitCode::Input, scene.sourceName + ": empty scene: no vertical rectangular walls among " +
                                         std::to_string(extracted.inputFaces) + " faces");
    const uint64_t maxSegments = std::min<uint64_t>(options.maxSegments, CITY_MAX_SEGMENTS);
    if (extracted.walls.size() > maxSegments)
        throw Error(ExitCode::Input, scene.sourceName + ": " + std::to_string(extracted.walls.size()) +
                                         " walls, more than the format's " + std::to_string(maxSegments) + " segments");

    BakedCity city;
    Manifest& m = city.manifest;
    m.origin = chooseOrigin(extracted.walls);
    std::vector<Segment> segments = makeSegments(extracted.walls, m.origin, m.groundHeight);
    report.secondsExtract = secondsSince(start);

    start = std::chrono::steady_clock::now();
    std::vector<RoofTriangle> roofs;
    if (options.roofs) {
        const RoofResult extractedRoofs = extractRoofs(scene, options.extract, extracted.insideOut);
        report.roofFaces = extractedRoofs.faces;
        report.roofPlanArea = extractedRoofs.planArea;
        report.roofSurfaceArea = extractedRoofs.surfaceArea;
        roofs = localRoofs(extractedRoofs.triangles, m.origin, report.roofsFlattenedByRounding);
        RoofMergeStats merge;
        roofs = mergeCoplanarRoofs(roofs, options.roofTolerance, merge);
        report.roofPolygons = merge.polygons;
        report.roofWorstSnap = merge.worstSnap;
        report.roofTolerance = options.roofTolerance;
        if (roofs.size() > CITY_MAX_ROOFS)
            throw Error(ExitCode::Input, scene.sourceName + ": " + std::to_string(roofs.size()) +
                                             " roof triangles, more than the format's " + std::to_string(CITY_MAX_ROOFS));
    }
    report.roofTriangles = roofs.size();
    report.secondsRoofs = secondsSince(start);

    start = std::chrono::steady_clock::now();
    const bool automatic = !(options.cellSize > 0);
    const uint64_t maxListEntries = std::min<uint64_t>(options.maxListEntries, CITY_MAX_LIST_ENTRIES);
    GridSpec grid = fitGrid(segments, options.cellSize);
    CellLists lists;
    uint64_t storedEntries = 0;
    std::string overflowed; // set once a cell overflowed: then a grid over the limit has no way out
    bool grownForEntries = false; // larger cells for the format's entries: a crowded cell is then kept
    for (;;) {
        if (grid.cellsX > options.maxTextureSize || grid.cellsZ > options.maxTextureSize) {
            const std::string size = std::to_string(grid.cellsX) + " x " + std::to_string(grid.cellsZ);
            // Doubling back to a grid that overflowed would alternate forever (found by fuzz/fuzz_obj).
            if (!automatic || !overflowed.empty())
                throw Error(ExitCode::Input, scene.sourceName + ": a grid of " + size + " cells of " +
                                                 std::to_string(grid.cellSize) + " m exceeds the texture limit of " +
                                                 std::to_string(options.maxTextureSize) +
                                                 (overflowed.empty() ? ": use a larger --cell-size"
                                                                     : ", and with larger cells " + overflowed));
            grid = fitGrid(segments, double(grid.cellSize) * 2.0);
            continue;
        }
        lists = rasterizeSegments(segments, grid, options.dilation, options.threads);
        if (!roofs.empty()) {
            const CellLists roofLists = rasterizeRoofs(roofs, grid, options.dilation);
            report.roofListEntries = roofLists.ids.size();
            lists = mergeCellLists(lists, roofLists);
        }
        storedEntries = storedListEntries(lists);
        // Every wall and roof a cell crosses is one entry, so larger cells store fewer: an automatic grid
        // doubles its cells until the format holds them (whole cities with their roofs reach the limit).
        if (storedEntries > maxListEntries) {
            const std::string tooMany = std::to_string(storedEntries) + " list entries, more than the format's " +
                                        std::to_string(maxListEntries);
            const bool oneCell = grid.cellsX <= 1 && grid.cellsZ <= 1;
            if (!automatic || oneCell)
                throw Error(ExitCode::Input, scene.sourceName + ": " + tooMany +
                                                 (automatic ? " even in one cell: split the city" : ": use a larger --cell-size"));
            report.notes.push_back("cell size " + std::to_string(grid.cellSize) + " m: " + tooMany + "; doubled the cell size");
            grownForEntries = true;
            grid = fitGrid(segments, double(grid.cellSize) * 2.0);
            continue;
        }
        const CellOverflow worst = fullestCell(lists, grid);
        if (!automatic || grownForEntries || worst.count <= kAutomaticCellEntries || grid.cellSize <= 0.05f)
            break;
        overflowed = describeCell(worst, grid, m.origin);
        report.notes.push_back("cell size " + std::to_string(grid.cellSize) + " m: " + overflowed + "; halved the cell size");
        grid = fitGrid(segments, double(grid.cellSize) * 0.5);
    }
    // Every texture must fit the player's GL_MAX_TEXTURE_SIZE, not only the grid.
    const auto checkTexture = [&](const char* name, std::array<uint32_t, 2> size, const std::string& advice) {
        if (size[0] > options.maxTextureSize || size[1] > options.maxTextureSize)
            throw Error(ExitCode::Input, scene.sourceName + ": the " + name + " texture would be " +
                                             std::to_string(size[0]) + " x " + std::to_string(size[1]) +
                                             " texels, more than the texture limit of " +
                                             std::to_string(options.maxTextureSize) + " (--max-texture-size): " + advice);
    };
    checkTexture("segment", segmentTextureSize(segments.size()),
                 std::to_string(segments.size()) + " segments need a limit of at least " +
                     std::to_string(segmentTextureSize(segments.size())[0]) + " (rows of " +
                     std::to_string(CITY_ROW_SEGMENTS) + " segments), or split the city");
    checkTexture("list", listTextureSize(storedEntries), "use a larger --cell-size, or split the city");
    checkTexture("roof", roofTextureSize(roofs.size()),
                 std::to_string(roofs.size()) + " roof triangles need a larger limit, or --no-roofs, or split the city");
    report.secondsRasterize = secondsSince(start);

    start = std::chrono::steady_clock::now();
    TerrainOptions terrainOptions = options.terrain;
    if (terrainOptions.maxSamples == 0) {
        // Half the segment texture's bytes (4 bytes a sample): the other half is left for roofs.
        const auto [w, h] = segmentTextureSize(segments.size());
        terrainOptions.maxSamples = std::max<uint64_t>(uint64_t(w) * h * 4 * 4 / 2 / 4, 65536);
    }
    const TerrainResult terrain = buildTerrain(terrainSamples(scene, extracted.walls, m.origin, terrainOptions), grid,
                                               options.maxTextureSize, terrainOptions);
    m.terrain = terrain.spec;
    city.terrain = terrain.texture;
    for (uint32_t h : city.terrain.texels)
        m.groundHeight = std::min(m.groundHeight, bitsFloat(h)); // groundHeight stays the lowest ground
    assignTextures(segments, extracted.walls, m.origin, m, city.terrain, options);
    report.terrainSamplesX = terrain.spec.samplesX;
    report.terrainSamplesZ = terrain.spec.samplesZ;
    report.terrainCellSize = terrain.spec.samplesX * terrain.spec.samplesZ > 1 ? double(terrain.spec.cellSize) : 0.0;
    report.terrainTolerance = terrainOptions.tolerance;
    report.terrainFinestStep = terrain.finestStep;
    report.terrainLevelError = terrain.levelError;
    report.terrainBorderSamples = terrain.borderSamples;
    report.terrainFeet = terrain.feet;
    report.terrainFeetWithin = terrain.feetWithin;
    report.terrainStepFeet = terrain.stepFeet;
    report.terrainMaxGap = terrain.maxGap;
    report.terrainMaxBurial = terrain.maxBurial;
    report.terrainMaxBurialOffStep = terrain.maxBurialOffStep;
    report.terrainStorageSnap = terrain.storageSnap;
    report.secondsTerrain = secondsSince(start);

    start = std::chrono::steady_clock::now();
    m.grid = grid;
    m.segmentCount = segments.size();
    m.listEntryCount = storedEntries;
    float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
    float hi[3] = {-lo[0], -lo[0], -lo[0]};
    for (const Segment& s : segments) {
        lo[0] = std::min({lo[0], s.x0, s.x1});
        hi[0] = std::max({hi[0], s.x0, s.x1});
        lo[1] = std::min(lo[1], s.ymin);
        hi[1] = std::max(hi[1], s.ymax);
        lo[2] = std::min({lo[2], s.z0, s.z1});
        hi[2] = std::max({hi[2], s.z0, s.z1});
    }
    std::copy(lo, lo + 3, m.sceneMin);
    std::copy(hi, hi + 3, m.sceneMax);
    for (const RoofTriangle& r : roofs)
        hi[1] = std::max({hi[1], r.ay, r.by, r.cy});
    m.tallestWall = hi[1];
    m.roofCount = roofs.size();
    m.inputName = scene.sourceName;
    fillBuildingTable(scene, extracted.walls, city);
    {
        // The textures are independent but for the grid, whose R the lists and whose G the heights fill
        // (distinct texels): pack side by side (the slowest, the heights, here).
        city.grid = Texture{grid.cellsX, grid.cellsZ, 2, std::vector<uint32_t>(size_t(grid.cellsX) * grid.cellsZ * 2, 0u)};
        const auto packOthers = [&] {
            city.segments = packSegments(segments);
            city.lists = packLists(lists, storedEntries, city.grid);
            city.roofs = packRoofs(roofs);
        };
        const unsigned threads = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
        std::exception_ptr failure;
        std::thread other;
        if (threads >= 2)
            other = std::thread([&] {
                try {
                    packOthers();
                } catch (...) {
                    failure = std::current_exception();
                }
            });
        try {
            packCellHeights(lists, grid, segments, roofs, city.grid);
        } catch (...) {
            if (other.joinable())
                other.join();
            throw;
        }
        if (other.joinable())
            other.join();
        else
            packOthers();
        if (failure)
            std::rethrow_exception(failure);
    }

    uint64_t nonEmpty = 0;
    for (size_t c = 0; c + 1 < lists.first.size(); ++c) {
        const uint32_t n = lists.first[c + 1] - lists.first[c];
        nonEmpty += n > 0;
        m.maxSegmentsPerCell = std::max(m.maxSegmentsPerCell, n);
    }
    report.cellsX = grid.cellsX;
    report.cellsZ = grid.cellsZ;
    report.cellSize = grid.cellSize;
    report.maxSegmentsPerCell = m.maxSegmentsPerCell;
    report.nonEmptyCells = nonEmpty;
    report.listEntries = storedEntries;
    report.meanSegmentsPerNonEmptyCell = nonEmpty ? double(lists.ids.size()) / double(nonEmpty) : 0.0;
    const StoredSizes stored = storedSizes(city);
    report.gridBytes = stored.grid;
    report.listBytes = stored.lists;
    report.segmentBytes = stored.segments;
    report.terrainBytes = stored.terrain;
    report.roofBytes = stored.roofs;
    report.roofVertices = stored.roofVertices;
    report.terrainStorageStep = stored.terrainStep;
    report.secondsPack = secondsSince(start);
    return city;
}

} // namespace city
