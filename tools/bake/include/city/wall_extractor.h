// Turns input faces into walls: vertical rectangles, each one segment with a min and max height.
#pragma once

#include "city/baked_city.h"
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
    double groupTolerance = 0.02;      // unused since wall covering (see wallTolerance, planeTolerance); kept
                                       // so that existing callers still compile
    bool mergeCoplanarFaces = true;    // group edge-connected near-coplanar non-rectangular faces into walls
    bool reversedCopyInBuildingIsDuplicate = true; // opposite-facing coincident walls of ONE building
    // Wall reconstruction with a tolerance (issue 5):
    double wallTolerance = 0.25;   // metres: how far the segments covering a non-rectangular face (gable,
                                   // sloped top, step, kinked footprint) may deviate from its true outline
    double angleTolerance = 6.0;   // degrees: faces leaning at most this from vertical can be walls, and
                                   // edge-connected faces whose normals differ by at most this form one face
    double planeTolerance = -1;    // metres: the faces of one wall face lie within a vertical slab this thick
                                   // (kinks, lean); negative = wallTolerance
    double uncoveredTolerance = -1; // metres a cover rectangle may stay below the face's top (above its
                                    // bottom); negative = 4 * wallTolerance. Larger: fewer rectangles, less
                                    // area; = wallTolerance: the outline is matched within it both ways
    bool slopedTops = true;        // v5: a cover strip's top follows the face's top as a chord (a gable's half is
                                   // one segment with a sloped top, within wallTolerance both ways); false: the
                                   // flat rectangles of format v4 (citybake --flat-wall-tops)
    double minCoverHeight = 1e-3;  // metres: cover rectangles lower than this are dropped
    uint32_t maxCoverRectangles = 256; // per face, for the height band (0: no limit): a taller face (900 km in
                                       // a fuzzed file) is covered more coarsely, never further outside
    bool fixInsideOut = true;      // flip every face of a closed building whose signed volume is negative
    double closedTolerance = 0.05; // closed: |sum of face vector areas| <= this * total area, and it faces up,
                                   // down and sideways (a lone wall or a tube has no volume to judge by)
};

// Why a face did not become a wall. Every input face ends up in exactly one bucket (or kept).
// Degenerate: fewer than 3 distinct corners. Sliver: 3 or more corners but (almost) no area: thinner than
// sliverAltitude or smaller than degenerateArea (ear-clipping leftovers), and not absorbed into a wall.
// NotRectangle: a near-vertical face that no rectangle covers (all its cover strips were too low).
// RoofSurface, GroundSurface: the input says the face is a roof or the ground (InputFace::surface), never a wall.
enum class DiscardReason : uint8_t {
    NotVertical,
    NotRectangle,
    Degenerate,
    NonPlanar,
    Duplicate,
    InvalidNumbers,
    Sliver,
    RoofSurface,
    GroundSurface,
    Count
};
const char* discardReasonName(DiscardReason reason); // "not_vertical", "not_rectangle", ...

// A kept wall in world coordinates (double): its bottom edge from p0 to p1 on the ground plane
// (x, z), oriented so that the outward normal is (-(p1.z - p0.z), p1.x - p0.x).
struct Wall {
    glm::dvec2 p0, p1;
    double ymin = 0, ymax = 0;
    double topDrop = 0; // a sloped top: how far it falls from ymax toward p1 (> 0) or toward p0 (< 0)
    double sRepeat = 1, tRepeat = 1; // texture repeats across width and height
    int32_t sourceTexture = -1;
    uint32_t building = 0;
    uint32_t sourceFaceCount = 1; // input faces merged into it (2 for a triangle pair); a face covered by
                                  // several rectangles counts its faces on the first one, 0 on the others
};

// The top of wall `w` at fraction u of the way from p0 to p1 (a sloped top falls from ymax toward one end).
inline double wallTopAt(const Wall& w, double u) { return slopedTopAt(w.ymax, w.topDrop, u); }

// How much of the input's wall area the walls represent (all areas in square metres).
struct WallCoverage {
    double inputWallArea = 0;    // faces with |normal.y| <= verticalTolerance (the README's "vertical")
    double inputLeaningArea = 0; // faces leaning more than that but within angleTolerance
    double segmentArea = 0;      // sum of the walls' rectangles (length x height)
    double coveredArea = 0;      // the part of the walls that lies on the input faces
    double outsideArea = 0;      // the part of cover rectangles that lies outside their face's outline
    double maxOutside = 0;       // metres: the farthest any rectangle reaches outside its face's outline
    uint64_t coveredFaces = 0;   // non-rectangular wall faces (groups) covered by rectangles
    uint64_t coverRectangles = 0; // walls made for those faces
    uint64_t coarsenedFaces = 0;  // faces too tall for maxCoverRectangles at the tolerances, covered coarser
    double share() const { return inputWallArea > 0 ? coveredArea / inputWallArea : 0.0; }
};

struct ExtractResult {
    std::vector<Wall> walls;
    std::array<uint64_t, size_t(DiscardReason::Count)> discarded{}; // counted in input faces
    uint64_t inputFaces = 0;
    uint64_t mergedTrianglePairs = 0; // walls made of exactly two triangles
    uint64_t mergedGroups = 0;        // walls made of several faces (triangle pairs included)
    uint64_t absorbedSlivers = 0;     // sliver faces kept as part of a merged wall
    uint64_t keptFaces = 0;           // sum of Wall::sourceFaceCount; keptFaces + discardedTotal() == inputFaces
    uint64_t flippedBuildings = 0;    // closed buildings with a negative signed volume, turned right side out
    std::vector<uint8_t> insideOut;   // per building: 1 if it was one of them (its faces taken reversed)
    WallCoverage coverage;
    uint64_t discardedTotal() const;
};

// Keeps vertical rectangles (quads, and edge-adjacent coplanar vertical triangle pairs forming a
// rectangle), drops and counts everything else. Deterministic: the same scene gives the same walls in
// the same order. Runs in stages (classify, weld, copies, group, cover, merge), each a function of
// tools/bake/src/wall_extractor_stages.h.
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
// - The input's own surface kind (InputFace::surface) comes first: Roof and Ground faces are never walls
//   (counted as roof_surface and ground_surface); a Wall face leaning at most angleTolerance is judged as
//   if it were vertical (a rectangle on its own, a triangle pair's half); Unknown faces follow the normal.
ExtractResult extractWalls(const InputScene& scene, const ExtractOptions& options = {});
//
// With wall covering (the defaults since issue 5), everything above holds except the rectangle test for
// groups: faces that lean at most angleTolerance are grouped (edge-connected, same building and texture
// (a shop storey stays apart from the facade above it), normals within
// angleTolerance, all corners within planeTolerance / 2 of the group's running vertical plane), and each
// group is covered by vertical rectangles (see tools/bake/src/wall_cover.h): a rectangle within the
// tolerance gives one wall, a gable or a stepped outline several, none sticking out of the outline by more
// than wallTolerance. Consecutive triangle pairs forming an exact rectangle become a wall directly.
// Inside-out buildings are flipped first (fixInsideOut); same-winding copies of a face, and opposite-winding
// copies in one building, are duplicates before grouping.

// Segments and covered area for a sweep of wallTolerance (the speed-against-error knob).
struct ToleranceSweepRow {
    double tolerance = 0;
    uint64_t walls = 0;
    WallCoverage coverage;
    double seconds = 0; // extraction time
};
std::vector<double> defaultToleranceSweep(); // 0.05, 0.1, 0.25, 0.5, 1, 2 m
std::vector<ToleranceSweepRow> sweepWallTolerance(const InputScene& scene, const ExtractOptions& base,
                                                  const std::vector<double>& tolerances = defaultToleranceSweep());

} // namespace city
