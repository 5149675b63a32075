// Conservative (supercover) rasterization of segments into a regular grid (DESIGN hard case 1).
#pragma once

#include "city/baked_city.h"

#include <cstdint>
#include <vector>

namespace city {

// Per cell, the ids of the segments touching it, in CSR form: cell c lists ids[first[c] .. first[c+1]).
// Cell c = j * cellsX + i for column i (x) and row j (z).
struct CellLists {
    std::vector<uint32_t> first; // cellsX * cellsZ + 1 entries
    std::vector<uint32_t> ids;
};

// A grid tight around the segments' endpoints with square cells of `cellSize` metres; a wall on the max
// edge lies inside the last cell. cellSize <= 0 picks a size from wall density.
GridSpec fitGrid(const std::vector<Segment>& segments, double cellSize);

// Marks every cell whose closed square, grown by `dilation` metres on each side, the segment touches.
// Computed in double. Ids within a cell are ascending. Parallel by bands of grid rows on up to `threads`
// threads (0: one per core); the lists are the same for any thread count.
CellLists rasterizeSegments(const std::vector<Segment>& segments, const GridSpec& grid, double dilation = 1e-3,
                            unsigned threads = 1);

} // namespace city
