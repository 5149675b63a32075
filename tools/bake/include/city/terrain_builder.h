// The ground under a city: a regular height field fitted to the feet of the buildings' walls (format v2
// "terrain": one bilinear grid, clamped beyond its samples).
#pragma once

#include "city/baked_city.h"
#include "city/input_scene.h"
#include "city/wall_extractor.h"

#include <array>
#include <cstdint>
#include <vector>

namespace city {

struct TerrainOptions {
    // metres (--terrain-tolerance): the terrain's step is the largest whose field stays within this of the
    // finest ground estimate the byte budget allows, at every node of that estimate. A scene whose bases
    // all lie within it of the lowest one gets a flat 1x1 terrain.
    double tolerance = 0.1;
    double footTolerance = 0.1; // metres: a wall foot this close to the terrain fits (counted in the report)
    double groundFacingNormalY = -0.9; // a face whose unit normal has y below this faces the ground (a floor)
    int descentPasses = 4;             // passes lowering the nodes towards the lower feet (see buildTerrain)
    double finestCell = 2.0;           // metres: the finest step tried (or the grid cell, if finer)
    double mergeDistance = 1.0;        // metres: squares (or the grid cell) in which stacked feet are found
    // Samples the fitted field may hold (0: no limit). The bake gives half the segment texture's bytes (but
    // at least 2^16 samples), so that terrain and roofs together stay within the segment texture's bytes.
    uint64_t maxSamples = 0;
    // Beyond the buildings the field descends (smoothstep), over a border of mean slope at most this (rise
    // over run), to one plain level (the lowest height on the fitted field's edge): clamped beyond the
    // samples, the ground is a plain instead of the edge's heights continued for ever (a plateau ending in
    // a cliff where the edge dips).
    double borderSlope = 0.25;
};

// A wall's foot from (x, z) to (x1, z1) (a floor corner: a point, x1 = x, z1 = z), local coordinates
// (metres), at height y, with the top of the wall standing there (y itself for a floor corner).
struct TerrainSample {
    double x = 0, z = 0, y = 0, top = 0;
    double x1 = 0, z1 = 0;
};

// The bottom edge of every kept wall standing on its building's base (within 0.25 m), at the wall's own
// foot height, and each corner of a ground-facing face (one facing down, or one the input calls Ground; never
// a Roof or Wall face) at its building's base. A building's base is its lowest wall bottom or ground-facing
// corner (stacked walls, building parts standing on roofs and upper storeys therefore never lift the ground).
// A flat scene (all bases within the tolerance) gives one sample at the lowest base. A file without `o`/`g`
// groups is one building and gets a flat ground at its lowest base.
std::vector<TerrainSample> terrainSamples(const InputScene& scene, const std::vector<Wall>& walls,
                                          const std::array<double, 3>& origin, const TerrainOptions& options);

struct TerrainResult {
    TerrainSpec spec;
    Texture texture;            // R32UI, float bits, on the stored 16-bit steps (snapTerrainToStorageSteps)
    double step = 0;            // metres between samples (0 for a flat 1x1 terrain)
    double finestStep = 0;      // the finest step tried: the ground estimate the step was chosen against
    double levelError = 0;      // metres: the chosen field against that estimate, worst node
    double storageSnap = 0;     // metres: the largest move of a sample onto the stored 16-bit steps
    uint32_t borderSamples = 0; // samples on each side relaxing to the plain level
    double plainLevel = 0;      // local y of the plain beyond the border
    // At points every half step along the feet (those standing on another's wall top left out), against
    // the stored field:
    uint64_t feet = 0;
    uint64_t feetWithin = 0;     // within footTolerance of the terrain
    uint64_t stepFeet = 0;       // feet with a foot higher by over footTolerance in the 3 x 3 cells of the
                                 // field around theirs (neighbours whose bases differ: no field of that step
                                 // meets both, the higher one wins); every other foot lies within
                                 // footTolerance under the terrain (float rounding aside)
    double maxGap = 0;           // metres: worst ground below a foot (a wall foot in the air)
    double maxBurial = 0;        // metres: worst ground above a foot (a wall foot under ground)
    double maxBurialOffStep = 0; // the same, feet at such a step left out
    uint32_t levelsTried = 0;
};

// Fits the height field. Feet whose midpoints fall in the same square of mergeDistance (or grid.cellSize,
// if smaller) metres as a wall top they stand on (within 0.25 m, e.g. an upper storey modelled as a
// building of its own) drop out. Then a flat 1x1 terrain at the lowest sample if every sample lies within the
// tolerance of it; otherwise node grids starting at the grid's origin: the finest (min(grid.cellSize,
// finestCell), or coarser as maxSide and maxSamples demand) is the ground estimate, and of the steps
// finest * 2^k the coarsest within the tolerance of it at all its nodes wins (binary search). On a node grid the feet
// (points every half step along each) are constraints: each node under a foot starts at the highest foot in
// its four cells, so that no foot lies above the field (no wall floats), and descentPasses lower the nodes as
// far as that allows (a foot next to a higher neighbour's is buried, by less); nodes no foot reaches are
// filled by pull-push (the mean of the known nodes one level coarser, recursively, interpolated back
// bilinearly), which extrapolates smoothly into parks, rivers and the grid's margins. Last, the border
// (TerrainOptions::borderSlope). Deterministic.
TerrainResult buildTerrain(const std::vector<TerrainSample>& samples, const GridSpec& grid, uint32_t maxSide,
                           const TerrainOptions& options);

} // namespace city
