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
    // Added for triangulated input (all defaulted; see extractWalls):
    double sliverAltitude = 1e-3;      // metres: a face thinner than this (2 * area / longest edge) is a sliver
    double weldTolerance = 1e-3;       // metres: corners are matched by position rounded to this grid
    double groupTolerance = 0.02;      // metres: planar and rectangle tolerance for a wall merged from several
                                       // faces (real exports have kinks of mm to cm); single faces use the above
    bool mergeCoplanarFaces = true;    // group edge-connected coplanar non-rectangular faces into walls
    bool reversedCopyInBuildingIsDuplicate = true; // opposite-facing coincident walls of ONE building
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
    uint64_t mergedTrianglePairs = 0; // walls made of exactly two triangles
    uint64_t mergedGroups = 0;        // walls made of several faces (triangle pairs included)
    uint64_t absorbedSlivers = 0;     // sliver faces kept as part of a merged wall
    uint64_t keptFaces = 0;           // sum of Wall::sourceFaceCount; keptFaces + discardedTotal() == inputFaces
    uint64_t discardedTotal() const;
};

// Keeps vertical rectangles (quads, and edge-adjacent coplanar vertical triangle pairs forming a
// rectangle), drops and counts everything else. Deterministic: the same scene gives the same walls in
// the same order.
//
// Details:
// - A face that is itself a vertical rectangle becomes one wall on its own (stacked quads stay apart).
// - Other vertical planar faces (triangles, non-rectangular polygons) of one building are grouped when
//   they share an edge (corners matched by position within weldTolerance), face the same way and lie in
//   the same plane within groupTolerance; a group whose outline is a rectangle (within groupTolerance, or the
//   single-face tolerances for a group of one face) becomes one wall, other
//   groups count each face as not_rectangle (or non_planar when the group bends). Slivers (area below
//   degenerateArea or thinner than sliverAltitude) join a group lying in their plane and are absorbed
//   into its wall; otherwise they are degenerate.
// - Duplicates: a wall coinciding with an earlier one (same bottom edge and heights, rounded to
//   rectangleTolerance) facing the same way; or facing the opposite way within the same building when
//   reversedCopyInBuildingIsDuplicate. Opposite-facing coincident walls of different buildings (party
//   walls) are both kept.
// - Walls come in the input order of their first face. Segment ends are input corners (exact doubles).
ExtractResult extractWalls(const InputScene& scene, const ExtractOptions& options = {});

} // namespace city
