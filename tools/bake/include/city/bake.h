// The bake pipeline: input scene -> walls -> segments -> grid -> packed textures, with a report.
#pragma once

#include "city/baked_city.h"
#include "city/input_scene.h"
#include "city/terrain_builder.h"
#include "city/hidden_walls.h"
#include "city/roof_extractor.h"
#include "city/wall_extractor.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace city {

struct BakeOptions {
    double cellSize = 0;     // metres; 0 = automatic from wall density
    double shopHeight = 4.0; // metres above the ground: walls starting below this get a shop texture
    uint64_t seed = 1;       // texture choice; same seed, same city
    uint32_t maxTextureSize = 16384; // limit on every texture's sides, the grid's in cells (GL 4.5 guarantees 16384)
    double dilation = 1e-3;  // metres each cell grows by when deciding coverage (hard case 1)
    ExtractOptions extract;
    TerrainOptions terrain;
    bool roofs = true;       // the input's upward faces become roof triangles (format v3); false: walls only,
                             // the renderer's flat lids stand in for every roof (the thesis' model)
    double roofTolerance = 0.01; // metres a roof corner may move onto its polygon's plane when coplanar
                                 // triangles join into one convex polygon (v6); negative: none join
    unsigned threads = 0;    // for rasterization (by rows); 0 = one per core. The result does not depend on it
    HiddenWallOptions hidden; // back-to-back walls removed after extraction
    // The format's limits (gpu_layout.h); a value above them is clamped. Tests lower them, because a scene
    // of 2^24 + 1 walls cannot be built in a test's time and memory.
    uint64_t maxSegments = CITY_MAX_SEGMENTS;
    uint64_t maxListEntries = CITY_MAX_LIST_ENTRIES;
};

struct BakeReport {
    std::string input;
    uint64_t inputFaces = 0;
    uint64_t wallsKept = 0;
    uint64_t mergedTrianglePairs = 0;
    std::array<uint64_t, size_t(DiscardReason::Count)> discarded{};
    uint32_t cellsX = 0, cellsZ = 0;
    double cellSize = 0;
    uint32_t maxSegmentsPerCell = 0;
    double meanSegmentsPerNonEmptyCell = 0;
    uint64_t nonEmptyCells = 0;
    uint64_t listEntries = 0;
    // Bytes of texels the files hold (storedSizes: v5 stores terrain and roofs compactly).
    uint64_t gridBytes = 0, listBytes = 0, segmentBytes = 0, terrainBytes = 0, roofBytes = 0;
    uint64_t roofVertices = 0;      // distinct roof corners in the stored vertex table
    double terrainStorageStep = 0;  // metres: the stored terrain's 16-bit step (0: stored as floats)
    double terrainStorageSnap = 0;  // metres: the largest move of a sample onto those steps
    uint64_t roofTriangles = 0;     // kept (format v3 roofs texture)
    uint64_t roofListEntries = 0;   // of listEntries, those naming roof polygons
    uint64_t roofPolygons = 0;      // convex polygons the triangles form (v6)
    double roofTolerance = 0;       // the option used
    double roofWorstSnap = 0;       // metres: the most a corner moved onto its polygon's plane
    std::array<uint64_t, size_t(RoofFaceFate::Count)> roofFaces{}; // non-wall faces by what became of them
    uint64_t roofsFlattenedByRounding = 0; // triangles that float rounding turned over or flattened (dropped)
    double roofPlanArea = 0, roofSurfaceArea = 0; // square metres of the kept triangles
    uint32_t terrainSamplesX = 1, terrainSamplesZ = 1;
    double terrainCellSize = 0;  // metres between terrain samples (0 for a flat 1x1 terrain)
    double terrainTolerance = 0; // the options' tolerance the step was chosen by
    double terrainFinestStep = 0, terrainLevelError = 0; // the ground estimate's step; the field against it
    uint32_t terrainBorderSamples = 0; // per side, relaxing to the plain level
    uint64_t terrainFeet = 0, terrainFeetWithin = 0, terrainStepFeet = 0; // TerrainResult's foot counts
    double terrainMaxGap = 0;    // metres: worst terrain below a wall foot (TerrainResult::maxGap)
    double terrainMaxBurial = 0; // metres: worst terrain above a wall foot
    double terrainMaxBurialOffStep = 0; // the same, feet below a higher neighbour's left out
    WallCoverage coverage;          // share of the input's wall area the segments represent, outside bound
    uint64_t flippedBuildings = 0;  // inside-out buildings turned right side out
    HiddenWallStats hidden;         // back-to-back walls removed (segments and bytes saved)
    std::vector<ToleranceSweepRow> toleranceSweep; // filled by citybake --tolerance-sweep (empty otherwise)
    std::vector<std::string> notes; // decisions the baker took, e.g. a finer grid after a cell overflowed
    double secondsRead = 0, secondsExtract = 0, secondsRoofs = 0, secondsRasterize = 0, secondsTerrain = 0, secondsPack = 0, secondsWrite = 0;
};

// Runs extraction, rasterization, the terrain fit (buildTerrain over terrainSamples; shop textures go to
// walls starting less than shopHeight above the terrain under their midpoint), texture assignment and packing. Throws city::Error on an empty
// scene or a count overflow (naming the cell). With an automatic cell size, a cell holding more than
// 255 segments halves the cell size (noted in report.notes) and a grid wider than maxTextureSize
// doubles it; with a given cell size both are errors.
BakedCity bakeScene(const InputScene& scene, const BakeOptions& options, BakeReport& report);

} // namespace city
