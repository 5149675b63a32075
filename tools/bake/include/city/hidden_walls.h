// Hidden walls: back-to-back coincident walls (party walls between neighbours, walls where building
// parts meet) that no viewer outside the buildings can ever see.
#pragma once

#include "city/wall_extractor.h"

#include <cstdint>
#include <vector>

namespace city {

struct HiddenWallOptions {
    bool enabled = true;
    double tolerance = 0.02; // metres: the two walls' lines, and their tops, agree within this
    double minPiece = 1e-3;  // metres: exposed pieces shorter than this are dropped with the hidden part
};

struct HiddenWallStats {
    uint64_t wallsBefore = 0, wallsAfter = 0;
    uint64_t wallsRemoved = 0; // walls hidden over their whole length
    uint64_t wallsSplit = 0;   // walls hidden over part of their length, cut into their exposed pieces
    uint64_t piecesKept = 0;   // exposed pieces those walls became
    double areaRemoved = 0;    // square metres of wall removed
    uint64_t segmentBytesSaved = 0; // segment texture bytes (formats' segmentTextureSize), before minus after
};

// Removes the parts of walls that have an opposite-facing wall on the same line (within tolerance) with the
// same top over the same stretch: there each face looks into the other building, and from either side the
// near building's roof simply continues into the neighbour's at the same height. Bottoms may differ: the
// lower base's extra part faces the ground under the neighbour's base (the terrain follows the bases).
// Walls with different tops stay whole: in the column renderer (front face: ground, or for a raised wall
// its own facade, up to ymin, then wall up to ymax; back face: ceiling up to ymax) the lower one's back
// face draws its roof's edge seen from across it, so it must stay, and cutting the taller one down to its
// exposed part saves no segment (and would change its shop flag, which follows its bottom). A partly
// hidden wall is cut into its exposed pieces (ends exact; texture repeats scaled to each piece's length).
// Walls keep their order; pieces take their wall's place. Deterministic.
HiddenWallStats removeHiddenWalls(std::vector<Wall>& walls, const HiddenWallOptions& options = {});

} // namespace city
