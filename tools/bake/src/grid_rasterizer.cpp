#include "city/grid_rasterizer.h"
#include "city/error.h"
#include "city/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace city {

namespace {

struct Bounds {
    double minX = std::numeric_limits<double>::infinity(), minZ = minX;
    double maxX = -minX, maxZ = -minX;
};

Bounds segmentBounds(const std::vector<Segment>& segments) {
    Bounds b;
    for (const Segment& s : segments) {
        b.minX = std::min({b.minX, double(s.x0), double(s.x1)});
        b.maxX = std::max({b.maxX, double(s.x0), double(s.x1)});
        b.minZ = std::min({b.minZ, double(s.z0), double(s.z1)});
        b.maxZ = std::max({b.maxZ, double(s.z0), double(s.z1)});
    }
    return b;
}

// Cells [lo, hi] along one axis whose closed interval [o + k*c - d, o + (k+1)*c + d] meets [a, b],
// clipped to the grid; false when none is inside. A value exactly on a cell boundary touches both cells.
bool cellRange(double a, double b, double origin, double cell, double dilation, uint32_t cells, int64_t& lo,
               int64_t& hi) {
    const double first = std::ceil((a - dilation - origin) / cell) - 1.0;
    const double last = std::floor((b + dilation - origin) / cell);
    if (last < 0.0 || first >= double(cells))
        return false;
    lo = int64_t(std::max(first, 0.0));
    hi = int64_t(std::min(last, double(cells) - 1.0));
    return lo <= hi;
}

// Calls visit(cell index) for every cell the segment's dilated supercover touches. Row by row: the
// part of the segment inside row j's dilated z-slab has an x-extent; the cells of that row whose dilated
// x-interval overlaps it are exactly the cells whose dilated square meets the segment.
// Only rows [rowLo, rowHi) are visited (a band of a parallel rasterization).
template <class Visit>
void forEachCoveredCell(const Segment& s, const GridSpec& grid, double dilation, int64_t rowLo, int64_t rowHi,
                        Visit&& visit) {
    const double c = grid.cellSize, ox = grid.originX, oz = grid.originZ;
    const double x0 = s.x0, z0 = s.z0, x1 = s.x1, z1 = s.z1;
    int64_t j0, j1;
    if (!cellRange(std::min(z0, z1), std::max(z0, z1), oz, c, dilation, grid.cellsZ, j0, j1))
        return;
    j0 = std::max(j0, rowLo);
    j1 = std::min(j1, rowHi - 1);
    const double dz = z1 - z0;
    for (int64_t j = j0; j <= j1; ++j) {
        const double slabLo = oz + double(j) * c - dilation;
        const double slabHi = oz + double(j + 1) * c + dilation;
        double xa, xb;
        if (dz == 0.0) {
            xa = std::min(x0, x1);
            xb = std::max(x0, x1);
        } else {
            // Parameter range of the segment inside the slab, clipped to [0, 1].
            double ta = (slabLo - z0) / dz, tb = (slabHi - z0) / dz;
            if (ta > tb)
                std::swap(ta, tb);
            ta = std::max(ta, 0.0);
            tb = std::min(tb, 1.0);
            if (ta > tb)
                continue;
            const double xta = x0 + (x1 - x0) * ta, xtb = x0 + (x1 - x0) * tb;
            xa = std::min(xta, xtb);
            xb = std::max(xta, xtb);
        }
        int64_t i0, i1;
        if (!cellRange(xa, xb, ox, c, dilation, grid.cellsX, i0, i1))
            continue;
        for (int64_t i = i0; i <= i1; ++i)
            visit(uint64_t(j) * grid.cellsX + uint64_t(i));
    }
}

} // namespace

GridSpec fitGrid(const std::vector<Segment>& segments, double cellSize) {
    if (segments.empty())
        throw Error(ExitCode::Input, "no segments to rasterize");
    const Bounds b = segmentBounds(segments);
    const double width = b.maxX - b.minX, depth = b.maxZ - b.minZ;
    if (!(cellSize > 0)) {
        // Aim for a few segments per non-empty cell: the mean spacing of segments over the scene's
        // area, halved, within sensible bounds. The thesis' Barcelona grid had 3 m cells.
        const double area = std::max(width, 1.0) * std::max(depth, 1.0);
        cellSize = 0.5 * std::sqrt(area / double(segments.size()));
        cellSize = std::clamp(cellSize, 0.5, 64.0);
        cellSize = std::round(cellSize * 4.0) / 4.0; // a round number of quarter metres
    }
    GridSpec g;
    g.cellSize = float(cellSize);
    g.originX = float(b.minX);
    g.originZ = float(b.minZ);
    // floor(...) + 1 keeps a wall lying exactly on the max edge inside the last cell.
    const double nx = std::floor(width / cellSize) + 1, nz = std::floor(depth / cellSize) + 1;
    if (nx > double(UINT32_MAX) || nz > double(UINT32_MAX))
        throw Error(ExitCode::Input, "grid of " + std::to_string(nx) + " x " + std::to_string(nz) + " cells is too large");
    g.cellsX = uint32_t(nx);
    g.cellsZ = uint32_t(nz);
    return g;
}

CellLists rasterizeSegments(const std::vector<Segment>& segments, const GridSpec& grid, double dilation,
                            unsigned threads) {
    const uint64_t cells = uint64_t(grid.cellsX) * grid.cellsZ;
    CellLists out;
    out.first.assign(cells + 1, 0);
    if (threads == 0)
        threads = detail::defaultThreads();
    // Bands of rows, each visiting every segment but touching only its own cells: no sharing, and each
    // cell's ids come out in id order whatever the number of bands.
    const uint32_t bands = std::max(1u, std::min<uint32_t>(threads, grid.cellsZ));
    auto inBands = [&](auto&& work) {
        detail::runTasks(bands, bands, [&](size_t b) {
            work(int64_t(uint64_t(grid.cellsZ) * b / bands), int64_t(uint64_t(grid.cellsZ) * (b + 1) / bands));
        });
    };
    // Pass 1: count per cell (stored shifted by one so the prefix sum lands in place).
    inBands([&](int64_t lo, int64_t hi) {
        for (const Segment& s : segments)
            forEachCoveredCell(s, grid, dilation, lo, hi, [&](uint64_t cell) { ++out.first[cell + 1]; });
    });
    uint64_t total = 0;
    for (uint64_t c = 1; c <= cells; ++c) {
        total += out.first[c];
        if (total > UINT32_MAX)
            throw Error(ExitCode::Input, "more than 2^32 list entries");
        out.first[c] = uint32_t(total);
    }
    out.ids.resize(total);
    // Pass 2: fill in id order, so each cell's ids come out ascending.
    std::vector<uint32_t> cursor(out.first.begin(), out.first.end() - 1);
    inBands([&](int64_t lo, int64_t hi) {
        for (uint32_t id = 0; id < segments.size(); ++id)
            forEachCoveredCell(segments[id], grid, dilation, lo, hi,
                               [&](uint64_t cell) { out.ids[cursor[cell]++] = id; });
    });
    return out;
}

} // namespace city
