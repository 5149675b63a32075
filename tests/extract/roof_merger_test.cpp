// Coplanar roof triangles joined into convex polygons (format v6 fans): which join, which stay apart, and
// what the fans look like.
#include "city/roof_merger.h"
#include "city/roof_rasterizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

using city::RoofTriangle;

// A triangle of building `b` with corners (x, y, z), turned counter-clockwise seen from above if needed.
RoofTriangle tri(float ax, float ay, float az, float bx, float by, float bz, float cx, float cy, float cz, uint32_t b = 0) {
    RoofTriangle t{ax, ay, az, bx, by, bz, cx, cy, cz, b, 0};
    if (city::roofWinding(t) < 0) {
        std::swap(t.bx, t.cx);
        std::swap(t.by, t.cy);
        std::swap(t.bz, t.cz);
    }
    return t;
}

// The plane y = 5 + 0.5 x: a shed roof.
float shed(float x) { return 5.0f + 0.5f * x; }

// A w x d rectangle of the shed plane, split along one diagonal into two triangles.
std::vector<RoofTriangle> shedRectangle(float x0, float z0, float w, float d, uint32_t building = 0) {
    const float x1 = x0 + w, z1 = z0 + d;
    return {tri(x0, shed(x0), z0, x1, shed(x1), z0, x1, shed(x1), z1, building),
            tri(x0, shed(x0), z0, x1, shed(x1), z1, x0, shed(x0), z1, building)};
}

double areaInPlan(const std::vector<RoofTriangle>& roofs) {
    double sum = 0;
    for (const RoofTriangle& t : roofs)
        sum += 0.5 * city::roofWinding(t);
    return sum;
}

TEST(RoofMerger, TwoCoplanarTrianglesBecomeOneQuadrilateral) {
    city::RoofMergeStats stats;
    const std::vector<RoofTriangle> out = city::mergeCoplanarRoofs(shedRectangle(0, 0, 4, 3), 0.01, stats);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(stats.polygons, 1u);
    EXPECT_EQ(out[0].fan, 1u);
    EXPECT_EQ(out[1].fan, 0u);
    // A fan around the first triangle's corner a: the second shares a and takes b from the first's c.
    EXPECT_EQ(out[1].ax, out[0].ax);
    EXPECT_EQ(out[1].az, out[0].az);
    EXPECT_EQ(out[1].bx, out[0].cx);
    EXPECT_EQ(out[1].bz, out[0].cz);
    EXPECT_DOUBLE_EQ(areaInPlan(out), 12.0);
    EXPECT_EQ(out[0].top, shed(4));
    EXPECT_EQ(out[1].top, shed(4));
    EXPECT_EQ(stats.worstSnap, 0.0);
}

TEST(RoofMerger, AGableStaysTwoPolygonsAndTwoBuildingsNeverJoin) {
    // Two slopes meeting at a ridge (not coplanar), and the same rectangle twice side by side in two buildings.
    std::vector<RoofTriangle> in = {tri(0, 5, 0, 4, 7, 0, 0, 5, 3), tri(4, 7, 0, 8, 5, 0, 8, 5, 3)};
    city::RoofMergeStats stats;
    EXPECT_EQ(city::mergeCoplanarRoofs(in, 0.01, stats).size(), 2u);
    EXPECT_EQ(stats.polygons, 2u);
    in = shedRectangle(0, 0, 4, 3, 1);
    for (const RoofTriangle& t : shedRectangle(4, 0, 4, 3, 2))
        in.push_back(t);
    const std::vector<RoofTriangle> out = city::mergeCoplanarRoofs(in, 0.01, stats);
    EXPECT_EQ(stats.polygons, 2u); // one per building, though the four triangles are one plane
    ASSERT_EQ(out.size(), 4u);
    EXPECT_EQ(out[0].building, 1u);
    EXPECT_EQ(out[1].building, 1u);
    EXPECT_EQ(out[2].building, 2u);
    EXPECT_EQ(out[3].building, 2u);
}

TEST(RoofMerger, CornersWithinTheToleranceMoveOntoThePlaneAndBeyondItStayApart) {
    std::vector<RoofTriangle> in = shedRectangle(0, 0, 4, 3);
    in[1].cy += 0.004f; // the corner (0, 3) only the second triangle has, 4 mm high
    city::RoofMergeStats stats;
    std::vector<RoofTriangle> out = city::mergeCoplanarRoofs(in, 0.01, stats);
    EXPECT_EQ(stats.polygons, 1u);
    EXPECT_NEAR(stats.worstSnap, 0.004, 1e-5);
    for (const RoofTriangle& t : out)
        for (const auto& [x, y] : {std::pair{t.ax, t.ay}, {t.bx, t.by}, {t.cx, t.cy}})
            EXPECT_NEAR(y, shed(x), 1e-5) << x;
    out = city::mergeCoplanarRoofs(in, 0.001, stats);
    EXPECT_EQ(stats.polygons, 2u);
    EXPECT_EQ(out[1].cy, in[1].cy); // kept exactly as it was
    out = city::mergeCoplanarRoofs(shedRectangle(0, 0, 4, 3), -1, stats); // negative: nothing joins
    EXPECT_EQ(stats.polygons, 2u);
}

TEST(RoofMerger, AConcaveUnionStaysApartAndStraightCornersAreDropped) {
    // An L of three unit squares (six triangles) on the flat plane y = 9: the whole L is not convex, so at
    // least two polygons; the area is kept.
    std::vector<RoofTriangle> in;
    for (const auto& [x, z] : {std::pair{0.f, 0.f}, {1.f, 0.f}, {0.f, 1.f}}) {
        in.push_back(tri(x, 9, z, x + 1, 9, z, x + 1, 9, z + 1));
        in.push_back(tri(x, 9, z, x + 1, 9, z + 1, x, 9, z + 1));
    }
    city::RoofMergeStats stats;
    std::vector<RoofTriangle> out = city::mergeCoplanarRoofs(in, 0.01, stats);
    EXPECT_EQ(stats.polygons, 2u);
    EXPECT_DOUBLE_EQ(areaInPlan(out), 3.0);
    for (const RoofTriangle& t : out)
        EXPECT_GT(city::roofWinding(t), 0);
    // Two squares side by side: a 2 x 1 rectangle whose corners at x = 1 lie on straight edges: 4 corners.
    in.resize(4);
    out = city::mergeCoplanarRoofs(in, 0.01, stats);
    EXPECT_EQ(stats.polygons, 1u);
    EXPECT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].fan, 1u);
    EXPECT_DOUBLE_EQ(areaInPlan(out), 2.0);
}

TEST(RoofMerger, APolygonHasAtMostEightCorners) {
    // A fan of 12 thin triangles around (0, 0) on a flat plane: a 13-corner convex fan of one plane is cut
    // into polygons of at most CITY_MAX_ROOF_FAN + 3 corners.
    std::vector<RoofTriangle> in;
    const double pi = std::acos(-1.0);
    for (int k = 0; k < 12; ++k) {
        const double a0 = pi * k / 12, a1 = pi * (k + 1) / 12;
        in.push_back(tri(0, 4, 0, float(10 * std::cos(a0)), 4, float(10 * std::sin(a0)), float(10 * std::cos(a1)), 4,
                         float(10 * std::sin(a1))));
    }
    city::RoofMergeStats stats;
    const std::vector<RoofTriangle> out = city::mergeCoplanarRoofs(in, 0.01, stats);
    EXPECT_GE(stats.polygons, 2u);
    EXPECT_LT(stats.polygons, 12u);
    for (const RoofTriangle& t : out)
        EXPECT_LE(t.fan, CITY_MAX_ROOF_FAN);
    EXPECT_NEAR(areaInPlan(out), areaInPlan(in), 1e-3);
}

TEST(RoofRasterizer, ACellListsAPolygonByItsFirstTriangleOnce) {
    // The 4 x 3 rectangle as one polygon over a grid of 2 m cells: its first triangle (below the diagonal
    // from (0, 0) to (4, 3)) misses cell (0, 1) (x 0..2, z 2..4), which only the second touches; every cell
    // the rectangle covers lists id 0 once, and no list names triangle 1.
    city::RoofMergeStats stats;
    const std::vector<RoofTriangle> roofs = city::mergeCoplanarRoofs(shedRectangle(0, 0, 4, 3), 0.01, stats);
    ASSERT_EQ(roofs[0].fan, 1u);
    const city::GridSpec grid{0, 0, 2, 3, 3};
    const city::CellLists lists = city::rasterizeRoofs(roofs, grid, 1e-3);
    const auto listed = [&](uint32_t i, uint32_t j) {
        const uint32_t c = j * grid.cellsX + i;
        return std::vector<uint32_t>(lists.ids.begin() + lists.first[c], lists.ids.begin() + lists.first[c + 1]);
    };
    for (uint32_t j = 0; j < 2; ++j)
        for (uint32_t i = 0; i < 2; ++i)
            EXPECT_EQ(listed(i, j), std::vector<uint32_t>{0u}) << i << "," << j;
    EXPECT_EQ(listed(2, 0), std::vector<uint32_t>{0u}); // touched at x = 4 (within the dilation)
    EXPECT_TRUE(listed(0, 2).empty());
    EXPECT_EQ(lists.ids.size(), 6u); // cells (0..2, 0..1): row j = 1 reaches z = 3 < 4
}

} // namespace
