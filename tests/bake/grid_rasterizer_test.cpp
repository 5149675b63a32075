// The supercover rasterizer against an independent brute-force coverage computation (DESIGN hard case 1).
#include "city/grid_rasterizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

using namespace city;

namespace {

// Independent oracle: Liang–Barsky clipping of the segment against each dilated cell square.
bool segmentTouchesBox(double x0, double z0, double x1, double z1, double bx0, double bz0, double bx1, double bz1) {
    double t0 = 0, t1 = 1;
    const double dx = x1 - x0, dz = z1 - z0;
    const double p[4] = {-dx, dx, -dz, dz};
    const double q[4] = {x0 - bx0, bx1 - x0, z0 - bz0, bz1 - z0};
    for (int k = 0; k < 4; ++k) {
        if (p[k] == 0) {
            if (q[k] < 0)
                return false;
        } else {
            const double r = q[k] / p[k];
            if (p[k] < 0)
                t0 = std::max(t0, r);
            else
                t1 = std::min(t1, r);
        }
    }
    return t0 <= t1;
}

std::set<uint64_t> bruteForceCells(const Segment& s, const GridSpec& g, double dilation) {
    std::set<uint64_t> cells;
    for (uint32_t j = 0; j < g.cellsZ; ++j)
        for (uint32_t i = 0; i < g.cellsX; ++i) {
            const double bx0 = g.originX + double(i) * g.cellSize - dilation;
            const double bz0 = g.originZ + double(j) * g.cellSize - dilation;
            if (segmentTouchesBox(s.x0, s.z0, s.x1, s.z1, bx0, bz0, bx0 + g.cellSize + 2 * dilation,
                                  bz0 + g.cellSize + 2 * dilation))
                cells.insert(uint64_t(j) * g.cellsX + i);
        }
    return cells;
}

std::set<uint64_t> rasterizedCells(const CellLists& lists, uint32_t id) {
    std::set<uint64_t> cells;
    for (size_t c = 0; c + 1 < lists.first.size(); ++c)
        for (uint32_t k = lists.first[c]; k < lists.first[c + 1]; ++k)
            if (lists.ids[k] == id)
                cells.insert(c);
    return cells;
}

Segment seg(float x0, float z0, float x1, float z1) {
    Segment s;
    s.x0 = x0, s.z0 = z0, s.x1 = x1, s.z1 = z1, s.ymax = 10;
    return s;
}

GridSpec grid10() { // 10 x 10 cells of 1 m from (0, 0)
    GridSpec g;
    g.originX = 0, g.originZ = 0, g.cellSize = 1, g.cellsX = 10, g.cellsZ = 10;
    return g;
}

void expectMatchesBruteForce(const std::vector<Segment>& segments, const GridSpec& g, double dilation) {
    const CellLists lists = rasterizeSegments(segments, g, dilation);
    for (uint32_t id = 0; id < segments.size(); ++id)
        EXPECT_EQ(rasterizedCells(lists, id), bruteForceCells(segments[id], g, dilation)) << "segment " << id;
}

} // namespace

TEST(GridRasterizer, DiagonalThroughCellInteriorsMarksEveryCrossedCell) {
    // Bresenham would mark one cell per x step and skip cells the line only clips.
    const std::vector<Segment> s = {seg(0.5f, 0.2f, 7.5f, 3.1f)};
    const CellLists lists = rasterizeSegments(s, grid10(), 0.0);
    const std::set<uint64_t> cells = rasterizedCells(lists, 0);
    // Walk the exact line finely and require every cell it passes through.
    for (int k = 0; k <= 10000; ++k) {
        const double t = k / 10000.0;
        const double x = 0.5 + 7.0 * t, z = 0.2 + 2.9 * t;
        EXPECT_TRUE(cells.count(uint64_t(std::floor(z)) * 10 + uint64_t(std::floor(x)))) << x << "," << z;
    }
    expectMatchesBruteForce(s, grid10(), 0.0);
}

TEST(GridRasterizer, SegmentThroughACellCornerMarksAllFourCells) {
    const std::vector<Segment> s = {seg(1.5f, 1.5f, 2.5f, 2.5f)}; // passes exactly through corner (2, 2)
    const std::set<uint64_t> cells = rasterizedCells(rasterizeSegments(s, grid10(), 0.0), 0);
    EXPECT_EQ(cells, (std::set<uint64_t>{11, 12, 21, 22})); // closed squares: the corner touches (1,2),(2,1) too
}

TEST(GridRasterizer, SegmentAlongAGridLineMarksBothSides) {
    const std::vector<Segment> s = {seg(2.25f, 3.0f, 4.75f, 3.0f)}; // on the line z = 3
    const std::set<uint64_t> cells = rasterizedCells(rasterizeSegments(s, grid10(), 0.0), 0);
    EXPECT_EQ(cells, (std::set<uint64_t>{22, 23, 24, 32, 33, 34}));
}

TEST(GridRasterizer, AxisAlignedShortAndSpanningSegments) {
    const std::vector<Segment> s = {
        seg(3.2f, 0.5f, 3.2f, 6.5f), // vertical in z
        seg(4.1f, 4.1f, 4.3f, 4.2f), // shorter than a cell
        seg(0.0f, 0.0f, 10.0f, 10.0f), // spans the whole grid, corner to corner
        seg(10.0f, 0.0f, 0.0f, 10.0f), // the other diagonal, reversed direction
    };
    expectMatchesBruteForce(s, grid10(), 0.0);
    const CellLists lists = rasterizeSegments(s, grid10(), 0.0);
    EXPECT_EQ(rasterizedCells(lists, 1), (std::set<uint64_t>{44}));
    EXPECT_EQ(rasterizedCells(lists, 0).size(), 7u); // rows 0..6 of column 3
}

TEST(GridRasterizer, DilationCatchesNearMisses) {
    // A segment 0.5 mm short of the line x = 5 must still be listed in column 5 with a 1 mm dilation, so a
    // GPU ray whose float rounding puts it there cannot miss the wall.
    const std::vector<Segment> s = {seg(4.2f, 2.5f, 4.9995f, 2.5f)};
    EXPECT_EQ(rasterizedCells(rasterizeSegments(s, grid10(), 1e-3), 0), (std::set<uint64_t>{24, 25}));
    EXPECT_EQ(rasterizedCells(rasterizeSegments(s, grid10(), 0.0), 0), (std::set<uint64_t>{24}));
}

TEST(GridRasterizer, RandomSegmentsMatchBruteForce) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> coord(-0.5f, 10.5f); // some endpoints outside the grid
    std::uniform_int_distribution<int> snap(0, 3);
    std::vector<Segment> segments;
    for (int k = 0; k < 400; ++k) {
        float v[4];
        for (float& x : v)
            x = snap(rng) == 0 ? std::round(coord(rng)) : coord(rng); // many on grid lines and corners
        segments.push_back(seg(v[0], v[1], v[2], v[3]));
    }
    expectMatchesBruteForce(segments, grid10(), 0.0);
    expectMatchesBruteForce(segments, grid10(), 1e-3);
}

TEST(GridRasterizer, IdsInEachCellAreAscendingAndCsrIsConsistent) {
    std::vector<Segment> segments;
    for (int k = 0; k < 50; ++k)
        segments.push_back(seg(0.5f, float(k) * 0.1f + 0.05f, 9.5f, 9.5f - float(k) * 0.1f));
    const CellLists lists = rasterizeSegments(segments, grid10(), 1e-3);
    ASSERT_EQ(lists.first.size(), 101u);
    EXPECT_EQ(lists.first.front(), 0u);
    EXPECT_EQ(lists.first.back(), lists.ids.size());
    for (size_t c = 0; c + 1 < lists.first.size(); ++c)
        EXPECT_TRUE(std::is_sorted(lists.ids.begin() + lists.first[c], lists.ids.begin() + lists.first[c + 1]));
}

TEST(GridRasterizer, ParallelBandsGiveTheSameListsAsOneThread) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> coord(-0.5f, 10.5f);
    std::vector<Segment> segments;
    for (int k = 0; k < 2000; ++k)
        segments.push_back(seg(coord(rng), coord(rng), coord(rng), coord(rng)));
    const CellLists one = rasterizeSegments(segments, grid10(), 1e-3, 1);
    expectMatchesBruteForce(segments, grid10(), 1e-3);
    for (unsigned threads : {2u, 3u, 7u, 64u, 0u}) { // more bands than rows, and one per core
        const CellLists many = rasterizeSegments(segments, grid10(), 1e-3, threads);
        EXPECT_EQ(many.first, one.first) << threads;
        EXPECT_EQ(many.ids, one.ids) << threads;
    }
}

TEST(GridRasterizer, FitGridIsTightAndKeepsMaxEdgeInside) {
    const std::vector<Segment> s = {seg(2.0f, 3.0f, 12.0f, 3.0f), seg(2.0f, 3.0f, 2.0f, 8.0f)};
    const GridSpec g = fitGrid(s, 2.5);
    EXPECT_EQ(g.originX, 2.0f);
    EXPECT_EQ(g.originZ, 3.0f);
    EXPECT_EQ(g.cellSize, 2.5f);
    EXPECT_EQ(g.cellsX, 5u); // width 10 m: 4 whole cells, plus the cell holding x = 12
    EXPECT_EQ(g.cellsZ, 3u); // depth 5 m: 2 whole cells, plus the cell holding z = 8
    EXPECT_THROW(fitGrid({}, 1.0), std::exception);
}

TEST(GridRasterizer, AutomaticCellSizeFollowsDensity) {
    std::vector<Segment> sparse, dense;
    for (int k = 0; k < 10; ++k)
        sparse.push_back(seg(float(k) * 100.0f, 0.0f, float(k) * 100.0f + 10.0f, 1000.0f));
    for (int k = 0; k < 10000; ++k)
        dense.push_back(seg(float(k % 100) * 10.0f, float(k / 100) * 10.0f, float(k % 100) * 10.0f + 5.0f,
                            float(k / 100) * 10.0f));
    EXPECT_GT(fitGrid(sparse, 0).cellSize, fitGrid(dense, 0).cellSize);
    EXPECT_GE(fitGrid(dense, 0).cellSize, 0.5f);
}
