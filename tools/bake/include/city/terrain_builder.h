// The ground under a city: a coarse height field derived from the buildings' bases (format v2 "terrain").
#pragma once

#include "city/baked_city.h"
#include "city/input_scene.h"
#include "city/wall_extractor.h"

#include <array>
#include <cstdint>
#include <vector>

namespace city {

struct TerrainOptions {
    // metres: the coarsest height field whose height under every building base sample is within this of
    // the sample wins. A scene whose bases all lie within it of the lowest one gets a flat 1x1 terrain.
    double tolerance = 0.5;
    double groundFacingNormalY = -0.9; // a face whose unit normal has y below this faces the ground (a floor)
    // A gap under a wall (ground below its foot) counts fully against the tolerance, a buried foot (ground
    // above it) by this factor: neighbours on a slope meet in a step the smooth ground cannot follow.
    double burialWeight = 0.25;
    double finestCell = 2.0;           // metres: node grids go down to this spacing (or the grid cell, if coarser)
    double mergeDistance = 1.0;        // metres: base samples are merged per square this size (or the grid cell)
};

// A point on a building's base, local coordinates (metres): x, z, the base height y and the top of the
// wall standing there (y itself for a corner of a ground-facing face).
struct TerrainSample {
    double x = 0, z = 0, y = 0, top = 0;
};

// One sample per endpoint of a kept wall standing on its building's base (within 0.25 m) and per corner of
// a ground-facing face; each carries its building's base height: the lowest wall bottom or ground-facing
// corner of that building (stacked walls, building parts standing on roofs and upper storeys therefore
// never lift the ground). A flat scene (all bases within the tolerance) gives one sample at the lowest base. A file without `o`/`g`
// groups is one building and gets a flat ground at its lowest base.
std::vector<TerrainSample> terrainSamples(const InputScene& scene, const std::vector<Wall>& walls,
                                          const std::array<double, 3>& origin, const TerrainOptions& options);

struct TerrainResult {
    TerrainSpec spec;
    Texture texture;       // R32UI, float bits
    double maxError = 0;   // max(maxGap, burialWeight * maxBurial): what the tolerance bounds
    double maxGap = 0;     // metres: worst ground below a base sample (a wall foot in the air)
    double maxBurial = 0;  // metres: worst ground above a base sample (a wall foot under ground)
    uint32_t levelsTried = 0;
};

// Fits the height field (errors: TerrainResult::maxError). Samples falling in the same square of mergeDistance (or grid.cellSize, if smaller)
// metres first merge into one: samples standing
// on another one's wall top (base within 0.25 m of that top, e.g. an upper storey modelled as a building of
// its own) drop out, and of the rest the highest base wins, at their mean position (neighbours on a slope:
// the ground at their shared wall is the uphill building's base; the downhill one's wall foot is buried
// rather than left floating). Then: first a flat 1x1 terrain at the lowest sample; if some sample lies more than
// `tolerance` above it, node grids aligned with `grid` (spacing grid.cellSize * 2^k, from one spanning the
// whole grid down to about finestCell (or grid.cellSize if that is smaller), each side at most maxSide samples) until the error is within the
// tolerance. On a node grid every sample is splatted onto its four nodes with bilinear weights (a node's
// height is the weighted mean of the samples around it); nodes no sample reaches are filled by pull-push
// (the mean of the known nodes one level coarser, recursively, interpolated back bilinearly), which
// extrapolates smoothly into parks, rivers and the grid's margins. Deterministic.
TerrainResult buildTerrain(const std::vector<TerrainSample>& samples, const GridSpec& grid, uint32_t maxSide,
                           const TerrainOptions& options);

} // namespace city
