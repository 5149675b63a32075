// The baked city in memory: what citybake produces and cityplay consumes. See formats/FORMAT.md.
#pragma once

#include "city/gpu_layout.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace city {

// One wall as the renderer sees it: a segment in local coordinates (metres, relative to the scene
// origin) extruded from ymin to ymax. Orientation: see gpu_layout.h (outward normal (-dz, dx)).
struct Segment {
    float x0 = 0, z0 = 0, x1 = 0, z1 = 0;
    float ymin = 0, ymax = 0;
    float sRepeat = 1, tRepeat = 1;
    uint32_t textureLayer = 0;
    uint32_t flags = 0; // CITY_FLAG_*
    uint32_t building = 0; // index into BakedCity::buildings (v3: segment texel 2, channel B)
    // v5: a sloped top (a gable's half, a wall under a pitched verge): metres the top falls from ymax toward
    // (x1, z1) if > 0, toward (x0, z0) if < 0, linearly along the wall; 0 for a rectangle. ymax stays the
    // highest point. |topDrop| <= ymax - ymin. Segment texel 2, channel A.
    float topDrop = 0;
};

// A sloped top's height at fraction u of the way from a wall's first end to its second: ymax where it is
// highest, down by |drop| at the other end (gpu_layout.h "segments", texel 2 A). The bake's walls, the
// segments and the CPU mirror of the walk share it; column.trace.glsl writes it once more in GLSL.
template <typename Real> Real slopedTopAt(Real ymax, Real drop, Real u) {
    return ymax - (drop > 0 ? drop * u : -drop * (Real(1) - u));
}

// The top of `segment` at fraction u (0 at (x0, z0), 1 at (x1, z1)) of its length.
inline float segmentTopAt(const Segment& s, float u) { return slopedTopAt(s.ymax, s.topDrop, u); }

// One building of the input, as buildings.json records it (format v3; FORMAT.md "Buildings"). Every
// wall (and roof) keeps the index of its building; this says which one that is.
struct Building {
    std::string id;               // as the input spells it: CityJSON key, gml:id, OBJ `o`/`g` name, Barcelona
                                  // record number
    uint32_t file = 0;            // index into BakedCity::buildingFiles
    std::optional<double> height; // metres, where the input gives one (measuredHeight)
    std::string roofType;         // as the input spells it, where given (empty: not given)
    std::optional<int64_t> year;  // year of construction, where given
};

// One piece of the input's roof as the renderer sees it (v3): a non-vertical triangle in local
// coordinates, corners counter-clockwise seen from above (gpu_layout.h "roofs"), and (v6) its place in a
// convex roof polygon: a fan of consecutive triangles around the first one's corner a.
struct RoofTriangle {
    float ax = 0, ay = 0, az = 0;
    float bx = 0, by = 0, bz = 0;
    float cx = 0, cy = 0, cz = 0;
    uint32_t building = 0;
    uint32_t fan = 0; // on a polygon's first triangle: how many of the following triangles belong to it
    float top = 0;    // the polygon's highest corner (setRoofPolygonTops)
};

// A 2D texture of 32-bit unsigned texels with 1, 2 or 4 channels, row-major, row 0 first.
struct Texture {
    uint32_t width = 0;
    uint32_t height = 0;
    uint32_t channels = 0;
    std::vector<uint32_t> texels; // width * height * channels

    uint32_t at(uint32_t x, uint32_t y, uint32_t c) const { return texels[(size_t(y) * width + x) * channels + c]; }
    size_t bytes() const { return texels.size() * sizeof(uint32_t); }
};

struct GridSpec {
    float originX = 0, originZ = 0; // local coordinates of the grid's min corner
    float cellSize = 1;             // metres, square cells
    uint32_t cellsX = 0, cellsZ = 0;
};

// Where the terrain texture's samples lie (gpu_layout.h "terrain"): sample (i, j) is the ground height
// at local (originX + i * cellSize, originZ + j * cellSize); bilinear between samples, clamped outside.
struct TerrainSpec {
    float originX = 0, originZ = 0;
    float cellSize = 1; // metres between samples, > 0
    uint32_t samplesX = 1, samplesZ = 1;
};

// Everything the manifest records besides the texture files themselves.
struct Manifest {
    uint32_t formatVersion = CITY_FORMAT_VERSION;
    std::array<double, 3> origin{0, 0, 0}; // world coordinates of local (0,0,0), double precision
    GridSpec grid;
    float groundHeight = 0; // local y of the lowest ground: the lowest wall bottom or terrain sample
    TerrainSpec terrain;    // v2: the height field's sample placement (flat 1x1 by default)
    float tallestWall = 0;  // local y of the highest wall top or roof corner
    float sceneMin[3]{0, 0, 0}, sceneMax[3]{0, 0, 0}; // local bounds of the kept walls
    uint64_t segmentCount = 0;
    uint64_t roofCount = 0; // v3: roof triangles
    uint64_t listEntryCount = 0;
    uint32_t maxSegmentsPerCell = 0;
    // Bake provenance, recorded for reproducibility; not needed to render.
    std::string inputName;
    std::string inputHash; // hex SHA-256 or similar of the input file bytes
    std::string bakeOptions; // JSON text of the options used
    std::string bakerVersion;
    // Set by readBakedCity (see computeBakeId in baked_io.h); ignored by writeBakedCity, which computes it.
    std::string bakeId;
};

struct BakedCity {
    Manifest manifest;
    Texture grid;     // RG32UI, cellsX x cellsZ
    Texture lists;    // R32UI
    Texture segments; // RGBA32UI, CITY_SEGMENT_TEXELS per segment
    Texture terrain{1, 1, 1, {0u}}; // R32UI, terrain.samplesX x samplesZ, float bits (default: flat at y = 0)
    Texture roofs{3, 1, 4, std::vector<uint32_t>(12, 0u)}; // RGBA32UI, CITY_ROOF_TEXELS per roof triangle (v3)
    // v3: buildings.json. The input files the buildings come from (by name, no folders) and the buildings,
    // indexed by Segment::building.
    std::vector<std::string> buildingFiles;
    std::vector<Building> buildings;
};

// The ground height the terrain texture defines at local (x, z): bilinear, clamped (gpu_layout.h).
float terrainHeightAt(const TerrainSpec& spec, const Texture& terrain, double x, double z);

// Rounds every height to the 16-bit lattice the files store the terrain in (v5, FORMAT.md "Compact
// storage": 65536 power-of-two steps from the lowest sample), so that the terrain is stored in half the
// bytes and reads back exactly as it is now. Returns the largest change in metres (half a step at most).
// Heights that are not all finite are left alone (validateBakedCity refuses them).
double snapTerrainToStorageSteps(Texture& terrain);

// --- Exact packing (DESIGN hard case 10): integers stay integers, floats keep their bits. ---

// A cell's grid word (gpu_layout.h "grid"). `offset` is the cell's first stored list entry: for a list of
// CITY_CELL_COUNT_IN_LIST entries or more, the entry that holds its count. Throws if offset >= 2^24.
uint32_t packCell(uint32_t count, uint32_t offset);
// The grid word's count field: 0 for an empty cell, CITY_CELL_COUNT_IN_LIST when the count is in the list.
inline uint32_t cellCount(uint32_t packed) { return packed >> CITY_CELL_OFFSET_BITS; }
inline uint32_t cellOffset(uint32_t packed) { return packed & CITY_CELL_OFFSET_MASK; }
// List entries a cell of `count` entries takes: a long list stores its count first.
inline uint32_t storedListLength(uint32_t count) { return count + (count >= CITY_CELL_COUNT_IN_LIST ? 1u : 0u); }
// Appends one cell's list to `entries` as stored and returns its grid word (empty cells point at 0).
uint32_t appendCellList(std::vector<uint32_t>& entries, const uint32_t* ids, uint32_t count);

// Where a cell's entries are: `first` is the first id's index in the list texture.
struct CellList {
    uint64_t first = 0;
    uint32_t count = 0;
};
// Reads the count of a long list from `lists`; the caller has checked that cellOffset(packed) is an entry.
CellList cellList(uint32_t packed, const Texture& lists);

uint32_t floatBits(float value);
float bitsFloat(uint32_t bits);

// Texture dimensions for n list entries / n segments, following gpu_layout.h.
std::array<uint32_t, 2> listTextureSize(uint64_t entries);
std::array<uint32_t, 2> segmentTextureSize(uint64_t segments);
std::array<uint32_t, 2> roofTextureSize(uint64_t roofs);

void writeSegment(Texture& segments, uint32_t id, const Segment& segment);
Segment readSegment(const Texture& segments, uint32_t id);
uint32_t listEntry(const Texture& lists, uint64_t index);

void writeRoof(Texture& roofs, uint32_t id, const RoofTriangle& roof);
RoofTriangle readRoof(const Texture& roofs, uint32_t id);
// Twice the signed area of the roof's XZ projection: > 0 for the counter-clockwise order the format needs.
double roofWinding(const RoofTriangle& roof);
// The highest point of the roof triangle over the rectangle [x0, x1] x [z0, z1] (the triangle clipped to
// it, in double, rounded up to float), or -infinity where they do not meet. The bake stores it as the
// cell height; the validator checks it.
float roofTopInRectangle(const RoofTriangle& roof, float x0, float z0, float x1, float z1);
// The same over grid cell (i, j): what the cell's height (grid G) must cover.
float roofTopInCell(const RoofTriangle& roof, const GridSpec& grid, uint32_t i, uint32_t j);
// The height at plan point (x, z) of the plane of roof triangle `plane` (counter-clockwise, so not
// vertical), in double; and the vertical metres from (x, y, z) to it.
double roofPlaneHeight(const RoofTriangle& plane, double x, double z);
double roofOffPlane(const RoofTriangle& plane, float x, float y, float z);
// The highest point over grid cell (i, j) of the roof polygon made of `triangles` consecutive triangles
// from `polygon` on (v6): what the cell's height must cover where it lists the polygon.
float roofPolygonTopInCell(const RoofTriangle* polygon, size_t triangles, const GridSpec& grid, uint32_t i, uint32_t j);
// Metres a roof polygon's corner may lie off its first triangle's plane (v6): the renderer draws that
// plane; the bake puts the corners on it, and float corners far from the origin (1 mm apart at 8 km)
// tilt a small first triangle's plane by a few millimetres over a long polygon.
constexpr double kRoofPlaneSlack = 0.02;
// Sets every triangle's `top` to the highest corner of its polygon (the fans as their `fan` counts say;
// a count past the end is cut there).
void setRoofPolygonTops(std::vector<RoofTriangle>& roofs);

} // namespace city
