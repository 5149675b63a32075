// Street-level poses chosen from a baked grid (citybench's walk): places in streets, the eye at the terrain
// plus eye height, looking along the longest free direction. Works on real data, where the longest empty
// run of cells (findStreet) is often a field or a hillside at the city's edge.
#pragma once

#include "city/baked_city.h"
#include "city/camera.h"

#include <vector>

namespace city {

struct StreetPose {
    CameraPose pose;
    double freeMetres = 0; // ahead of the eye before a non-empty cell, ground above the eye or the cap
    double wallDistanceMetres = 0; // to the nearest non-empty cell's centre (chamfer distance)
};

struct StreetPoseOptions {
    double eyeHeight = 1.7;      // metres above the terrain under the eye
    double neighbourhood = 40;   // metres: the window (either side) in which buildings must be dense
    double minBuiltShare = 0.15; // of that window's cells holding walls: a street, not a field or a park
    double maxWallDistance = 30; // metres: farther from every wall is a square or open land, not a street
    double minFreeMetres = 50;   // a view along a street at least this long (or 8 cells, if less)
    double maxFreeMetres = 300;  // free length counts up to this in the score
    int directions = 16;         // directions tried per place
};

// `frames` poses in streets of the baked grid, best first (places with walls on both sides of the view,
// within maxWallDistance, before others; then the longest free views, a little credit for being far from
// the nearer side), spread over the city (at least 0.5 * sqrt(grid area / frames) apart where there are
// enough, closer otherwise). An empty cell is a street when it lies within maxWallDistance of walls and the
// cells around it hold walls densely; its look direction is the free direction that runs longest: no
// non-empty cell and no ground rising to within 0.3 m of the eye (a hillside). Returns fewer poses when the
// grid has fewer such places (none without empty cells among buildings); pitch is 0.
std::vector<StreetPose> chooseStreetPoses(const BakedCity& city, int frames,
                                          const StreetPoseOptions& options = {});

} // namespace city
