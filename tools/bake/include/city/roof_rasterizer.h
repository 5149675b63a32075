// Which grid cells each roof triangle touches, and the cell lists that hold walls and roofs together.
#pragma once

#include "city/baked_city.h"
#include "city/grid_rasterizer.h"

#include <vector>

namespace city {

// Marks every cell whose closed square, grown by `dilation` metres on each side, the plan (XZ) of a roof
// polygon's triangles touches (v6: the fans `fan` says), by the polygon's first triangle: exact overlap
// (separating axes of the square and each triangle), in double. Ids within a cell are ascending.
CellLists rasterizeRoofs(const std::vector<RoofTriangle>& roofs, const GridSpec& grid, double dilation = 1e-3);

// Per cell, the segments' ids, then the roofs' ids with CITY_LIST_ROOF_BIT (gpu_layout.h "lists").
CellLists mergeCellLists(const CellLists& segments, const CellLists& roofs);

// The local roof triangles of world ones: relative to `origin`, rounded to float, still counter-clockwise
// seen from above (a triangle that rounding turns over or flattens is dropped and counted in `dropped`).
std::vector<RoofTriangle> localRoofs(const std::vector<struct WorldRoofTriangle>& roofs,
                                     const std::array<double, 3>& origin, uint64_t& dropped);

} // namespace city
