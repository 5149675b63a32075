// The stages of extractWalls (city/wall_extractor.h), in the order it runs them. Internal to the extractor;
// declared here so that tests/extract/extract_stages_test.cpp can test each stage on its own.
//
//   classifyFaces  every face on its own: discarded, a wall at once (a rectangle, or a triangle pair
//                  forming one), or a candidate for grouping (other near-vertical faces, slivers)
//   weldCorners    candidate corners matched by position, so that faces with separate vertices share edges
//   markCopies     candidates repeating an earlier one (same welded corners) are duplicates
//   groupFaces     edge-connected candidates of one building and texture in one vertical plane
//   coverGroups    each group covered by vertical rectangles (wall_cover.h): the grouped walls
//   mergeWalls     both wall lists in input order of their first face, duplicate walls dropped
//
// Every stage adds its discards and coverage to the ExtractResult it is given, in the same order as the
// single function did (the sums are bit-identical).
#pragma once

#include "city/wall_extractor.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace city::detail {

// The leaning limits the options imply.
struct ExtractLimits {
    double sinLean;  // |n.y| / |n| at most this: near-vertical
    double cosAngle; // horizontal normals of one wall face differ by at most angleTolerance
    double plane;    // planeTolerance (negative: wallTolerance)
    static ExtractLimits of(const ExtractOptions& options);
};

// A wall waiting for the merge, and the input face it starts with (the merge's order).
struct PendingWall {
    Wall wall;
    uint32_t firstFace;
};

// A near-vertical face (or a sliver) waiting to be grouped.
struct Candidate {
    uint32_t face;
    uint32_t firstVertex; // into ClassifiedFaces::vertices and ::corners
    uint32_t vertexCount;
    bool sliver;
    bool duplicate;    // set by markCopies
    glm::dvec3 normal; // Newell normal (length = 2 * area; zero for slivers)
};

struct ClassifiedFaces {
    std::vector<PendingWall> single;    // rectangles and triangle pairs forming one, in input order
    std::vector<Candidate> candidates;  // in input order
    std::vector<uint32_t> vertices;     // each candidate's distinct corners: input vertex ids (welded ids
                                        // once weldCorners has run)
    std::vector<uint32_t> corners;      // the corner index (into cornerVertex / cornerUV) of each
};

// Closed buildings whose signed volume is negative (inside out): 1 per such building (none without
// fixInsideOut); `flipped` counts them.
std::vector<uint8_t> insideOutBuildings(const InputScene& scene, const ExtractOptions& options, uint64_t& flipped);

// Stage 1. Counts the discards, the input wall and leaning areas, the triangle pairs and the single walls'
// area. `flip` (from insideOutBuildings) reverses the faces of inside-out buildings. Without
// mergeCoplanarFaces nothing becomes a candidate (non-rectangles are discarded).
ClassifiedFaces classifyFaces(const InputScene& scene, const ExtractOptions& options, const std::vector<uint8_t>& flip,
                              ExtractResult& result);

// Stage 2. Replaces each input vertex id in `vertices` by a welded id: ids of corners whose positions agree
// when rounded to `weldTolerance` are equal, numbered in order of first use. Returns, per welded id, the
// input vertex it stands for (its first one).
std::vector<uint32_t> weldCorners(const InputScene& scene, double weldTolerance, std::vector<uint32_t>& vertices);

// Stage 3. Marks as duplicate each non-sliver candidate with the same welded corners as an earlier one
// and the same winding, or (reversedCopyInBuildingIsDuplicate) the opposite winding in the same building;
// counts them.
void markCopies(const InputScene& scene, const ExtractOptions& options, const std::vector<uint32_t>& vertices,
                std::vector<Candidate>& candidates, ExtractResult& result);

// One group of candidates: its seed (the first in input order), its members (members[first, first + count),
// the seed first) and its vertical plane (unit horizontal normal, and a point on it).
struct FaceGroup {
    uint32_t seed;
    uint32_t firstMember, memberCount;
    glm::dvec2 normal, centre;
};
struct FaceGroups {
    std::vector<FaceGroup> groups; // in order of their seeds
    std::vector<uint32_t> members; // candidate ids
    uint64_t adjacentPairs = 0;    // face pairs the shared edges link: linear in the faces (an edge shared by
                                   // more than 8 links them in a chain), counted for the tests
};

// Stage 4. Grows groups from each candidate in input order through shared welded edges (see
// wall_extractor.h); counts a seed that does not lie in its own plane as non_planar and the slivers no
// group took.
FaceGroups groupFaces(const InputScene& scene, const ExtractOptions& options, const ClassifiedFaces& faces,
                      const std::vector<uint32_t>& weldVertex, ExtractResult& result);

// Stage 5. Covers each group with rectangles: the grouped walls, in group order. Counts the groups no
// rectangle covers as not_rectangle (their slivers as sliver), the merged groups and the coverage.
std::vector<PendingWall> coverGroups(const InputScene& scene, const ExtractOptions& options, const ClassifiedFaces& faces,
                                     const std::vector<uint32_t>& weldVertex, const FaceGroups& groups,
                                     ExtractResult& result);

// Stage 6. Appends both lists to result.walls by first face, dropping each wall
// that coincides with a kept one (bottom edge and heights rounded to rectangleTolerance) facing the same way,
// or the opposite way in the same building (reversedCopyInBuildingIsDuplicate); counts keptFaces.
void mergeWalls(const std::vector<PendingWall>& single, const std::vector<PendingWall>& grouped,
                const ExtractOptions& options, ExtractResult& result);

} // namespace city::detail
