// Turns input faces into walls: vertical rectangles, each one segment with a min and max height.
#pragma once

#include "city/input_scene.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace city {

struct ExtractOptions {
    double verticalTolerance = 0.02;   // |normal.y| at most this for a face to count as vertical
    double planarTolerance = 1e-3;     // metres: max distance of a corner from the face's plane
    double rectangleTolerance = 1e-3;  // metres: bottom/top edges horizontal and corners square within this
    double degenerateArea = 1e-6;      // square metres: smaller faces are degenerate
    double textureMetres = 3.0;        // one texture repeat per this many metres when the file has no UVs
};

// Why a face did not become a wall. Every input face ends up in exactly one bucket (or kept).
enum class DiscardReason : uint8_t { NotVertical, NotRectangle, Degenerate, NonPlanar, Duplicate, InvalidNumbers, Count };
const char* discardReasonName(DiscardReason reason); // "not_vertical", "not_rectangle", ...

// A kept wall in world coordinates (double): its bottom edge from p0 to p1 on the ground plane
// (x, z), oriented so that the outward normal is (-(p1.z - p0.z), p1.x - p0.x).
struct Wall {
    glm::dvec2 p0, p1;
    double ymin = 0, ymax = 0;
    double sRepeat = 1, tRepeat = 1; // texture repeats across width and height
    int32_t sourceTexture = -1;
    uint32_t building = 0;
    uint32_t sourceFaceCount = 1; // input faces merged into it (2 for a triangle pair)
};

struct ExtractResult {
    std::vector<Wall> walls;
    std::array<uint64_t, size_t(DiscardReason::Count)> discarded{}; // counted in input faces
    uint64_t inputFaces = 0;
    uint64_t mergedTrianglePairs = 0;
    uint64_t discardedTotal() const;
};

// Keeps vertical rectangles (quads, and edge-adjacent coplanar vertical triangle pairs forming a
// rectangle), drops and counts everything else. Deterministic: the same scene gives the same walls in
// the same order.
ExtractResult extractWalls(const InputScene& scene, const ExtractOptions& options = {});

} // namespace city
