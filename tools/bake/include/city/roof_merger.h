// Joins a building's coplanar roof triangles into convex polygons (format v6: fans of consecutive
// triangles), so that a ray meets one polygon where it met several triangles of one roof plane.
#pragma once

#include "city/baked_city.h"

#include <cstdint>
#include <vector>

namespace city {

struct RoofMergeStats {
    uint64_t polygons = 0;       // convex polygons written (lone triangles included)
    double worstSnap = 0;        // metres: the most a corner moved (vertically) onto its polygon's plane
};

// Triangles (local, counter-clockwise seen from above, any order) become fans: per building, two
// polygons that share an edge join where the result stays strictly convex, has at most
// CITY_MAX_ROOF_FAN + 3 corners and every corner of both lies within `tolerance` metres (vertically) of
// the larger one's plane; corners in a straight line with their neighbours are dropped (the edge stays the
// same line). A joined polygon's corners are moved onto its plane; a triangle that joins nothing is kept
// as it was. A negative tolerance joins nothing (every triangle its own polygon). Buildings keep the order
// of their first triangle; `fan` and `top` are set.
std::vector<RoofTriangle> mergeCoplanarRoofs(const std::vector<RoofTriangle>& triangles, double tolerance,
                                             RoofMergeStats& stats);

} // namespace city
