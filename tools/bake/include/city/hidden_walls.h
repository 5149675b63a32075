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
    uint64_t pairsTested = 0;  // opposite-facing wall pairs the sweep compared: its work, linear in the walls
                               // (at most 64 per wall), counted so that tests can check it without a clock
};

// Removes the parts of walls that nobody outside the buildings can see and whose absence the column
// renderer (front face: ground, or for a raised wall its own facade, up to ymin, then wall up to ymax; back
// face: ceiling up to ymax; back faces first at equal distance) does not show. A wall W qualifies over a
// stretch where an opposite-facing wall O on the same line (within tolerance) has the same top:
// - if more of W's building is stacked above W on the same footprint edge (a shop storey under the upper
//   part), W goes on its own: the part above draws the roof edge and covers the neighbour's side;
// - if W and O are both the tops of their facades, both go, but only when that top is no higher than
//   either building's lowest facade (the highest top stacked on a footprint edge, lowest over the
//   building's edges): then no ray from below the top reaches them over a lower facade, and from above
//   each roof simply continues into the other at the same height. A gable end's strips over the eaves,
//   or a wall facing a taller neighbour's upper part, stay: their back faces draw what is seen there.
// Bottoms may differ: the lower base's extra part faces the ground under the neighbour's base (the terrain
// follows the bases). A partly hidden wall is cut into its exposed pieces (ends exact; texture repeats
// scaled to each piece's length). Walls keep their order; pieces take their wall's place. Deterministic.
HiddenWallStats removeHiddenWalls(std::vector<Wall>& walls, const HiddenWallOptions& options = {});

} // namespace city
