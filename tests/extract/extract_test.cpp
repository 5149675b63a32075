// Wall extraction on hand-built scenes. Every expected value is worked out from the geometry by hand.
#include "city/wall_extractor.h"

#include "scene_builder.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>

namespace {

using city::DiscardReason;
using glm::dvec2;
using glm::dvec3;

using city::test::SceneBuilder;

uint64_t count(const city::ExtractResult& r, DiscardReason why) { return r.discarded[size_t(why)]; }

void expectAccounted(const city::ExtractResult& r) {
    uint64_t kept = 0;
    for (const city::Wall& w : r.walls) kept += w.sourceFaceCount;
    EXPECT_EQ(kept, r.keptFaces);
    EXPECT_EQ(kept + r.discardedTotal(), r.inputFaces);
}

void expectSegment(const city::Wall& w, dvec2 p0, dvec2 p1, double tol = 1e-12) {
    EXPECT_NEAR(w.p0.x, p0.x, tol);
    EXPECT_NEAR(w.p0.y, p0.y, tol);
    EXPECT_NEAR(w.p1.x, p1.x, tol);
    EXPECT_NEAR(w.p1.y, p1.y, tol);
}

// The layout's outward normal of a wall, (-(z1 - z0), x1 - x0), normalised.
dvec2 segmentNormal(const city::Wall& w) { return glm::normalize(dvec2(-(w.p1.y - w.p0.y), w.p1.x - w.p0.x)); }

// Rectangle 10 m wide, 3 m high, in the plane z = 0 facing +z (counter-clockwise seen from +z).
const dvec3 A(0, 0, 0), B(10, 0, 0), C(10, 3, 0), D(0, 3, 0);

} // namespace

// ---- single quads -------------------------------------------------------------------------------

TEST(ExtractQuad, FourOrientations) {
    struct Case {
        dvec3 a, b, c, d; // counter-clockwise seen from outside, a-b the bottom edge
        dvec2 p0, p1, outward;
    };
    const Case cases[] = {
        {{0, 0, 0}, {10, 0, 0}, {10, 3, 0}, {0, 3, 0}, {0, 0}, {10, 0}, {0, 1}},       // faces +z
        {{10, 0, 0}, {0, 0, 0}, {0, 3, 0}, {10, 3, 0}, {10, 0}, {0, 0}, {0, -1}},      // faces -z
        {{0, 0, 0}, {0, 0, -10}, {0, 3, -10}, {0, 3, 0}, {0, 0}, {0, -10}, {1, 0}},    // faces +x
        {{0, 0, 0}, {0, 0, 10}, {0, 3, 10}, {0, 3, 0}, {0, 0}, {0, 10}, {-1, 0}},      // faces -x
    };
    for (const Case& c : cases) {
        SceneBuilder s;
        s.face({c.a, c.b, c.c, c.d});
        const city::ExtractResult r = s.extract();
        ASSERT_EQ(r.walls.size(), 1u);
        expectSegment(r.walls[0], c.p0, c.p1);
        EXPECT_NEAR(glm::dot(segmentNormal(r.walls[0]), c.outward), 1.0, 1e-12);
        // The face normal (v1 - v0) x (v2 - v0) points the same way.
        const dvec3 n = glm::cross(c.b - c.a, c.c - c.a);
        EXPECT_GT(glm::dot(dvec2(n.x, n.z), c.outward), 0.0);
        EXPECT_EQ(r.walls[0].ymin, 0.0);
        EXPECT_EQ(r.walls[0].ymax, 3.0);
        expectAccounted(r);
    }
}

TEST(ExtractQuad, StartingCornerDoesNotMatter) {
    SceneBuilder s;
    s.face({C, D, A, B}); // same face as A B C D, listed from the top right corner
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    expectSegment(r.walls[0], {0, 0}, {10, 0});
}

TEST(ExtractQuad, ReversedWindingFlipsSegment) {
    SceneBuilder s;
    s.face({A, D, C, B}); // clockwise seen from +z: faces -z
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    expectSegment(r.walls[0], {10, 0}, {0, 0});
    EXPECT_NEAR(segmentNormal(r.walls[0]).y, -1.0, 1e-12);
}

TEST(ExtractQuad, RepeatsFromUVs) {
    SceneBuilder s;
    s.face({A, B, C, D}, 0, {{0.5, 0.25}, {3.0, 0.25}, {3.0, 1.75}, {0.5, 1.75}});
    s.scene.faces[0].texture = 7;
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_DOUBLE_EQ(r.walls[0].sRepeat, 2.5); // u from 0.5 to 3.0 across the width
    EXPECT_DOUBLE_EQ(r.walls[0].tRepeat, 1.5); // v from 0.25 to 1.75 across the height
    EXPECT_EQ(r.walls[0].sourceTexture, 7);
}

TEST(ExtractQuad, MetricRepeatsWithoutUVs) {
    SceneBuilder s;
    s.face({A, B, C, D});
    city::ExtractOptions o;
    o.textureMetres = 4.0;
    const city::ExtractResult r = s.extract(o);
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_DOUBLE_EQ(r.walls[0].sRepeat, 2.5);  // 10 m / 4 m
    EXPECT_DOUBLE_EQ(r.walls[0].tRepeat, 0.75); // 3 m / 4 m
    EXPECT_EQ(r.walls[0].sourceTexture, -1);
}

TEST(ExtractQuad, StackedQuadsStaySeparate) {
    // A shop storey and an upper storey sharing an edge: two walls, not one merged wall.
    SceneBuilder s;
    s.face({A, B, C, D});
    s.face({D, C, dvec3(10, 8, 0), dvec3(0, 8, 0)});
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 2u);
    EXPECT_EQ(r.walls[0].ymax, 3.0);
    EXPECT_EQ(r.walls[1].ymin, 3.0);
    EXPECT_EQ(r.walls[1].ymax, 8.0);
}

// ---- rejections ---------------------------------------------------------------------------------

TEST(ExtractReject, RoofAndFloorAreNotVertical) {
    SceneBuilder s;
    s.face({dvec3(0, 3, 0), dvec3(0, 3, -10), dvec3(10, 3, -10), dvec3(10, 3, 0)}); // normal +y (roof)
    s.face({dvec3(0, 0, 0), dvec3(10, 0, 0), dvec3(10, 0, -10), dvec3(0, 0, -10)}); // normal -y (floor)
    // A sloped roof: rises 2 m over 5 m, |n.y| = 5 / sqrt(29) = 0.93.
    s.face({dvec3(0, 3, 0), dvec3(10, 3, 0), dvec3(10, 5, -5), dvec3(0, 5, -5)});
    const city::ExtractResult r = s.extract();
    EXPECT_TRUE(r.walls.empty());
    EXPECT_EQ(count(r, DiscardReason::NotVertical), 3u);
    expectAccounted(r);
}

TEST(ExtractReject, TiltBeyondTolerance) {
    // The top edge leans 0.3 m back over 3 m: n ~ (0, 0.3, 3), |n.y| = 0.0995: within the 6 degree angle
    // (sin 6 = 0.1045) but its corners span 0.3 m across its vertical plane, more than the 0.25 m slab.
    SceneBuilder s;
    s.face({A, B, dvec3(10, 3, -0.3), dvec3(0, 3, -0.3)});
    // The top leans 0.03 m over 3 m: |n.y| = 0.0100 <= 0.02, kept.
    s.face({dvec3(0, 0, 5), dvec3(10, 0, 5), dvec3(10, 3, 4.97), dvec3(0, 3, 4.97)});
    // Leaning 0.5 m over 3 m: |n.y| = 0.164 > sin 6 degrees: not vertical at all.
    s.face({dvec3(0, 0, 10), dvec3(10, 0, 10), dvec3(10, 3, 9.5), dvec3(0, 3, 9.5)});
    const city::ExtractResult r = s.extract();
    EXPECT_EQ(count(r, DiscardReason::NonPlanar), 1u);
    EXPECT_EQ(count(r, DiscardReason::NotVertical), 1u);
    ASSERT_EQ(r.walls.size(), 1u);
    expectSegment(r.walls[0], {0, 5}, {10, 5});
    expectAccounted(r);
    // A 0.5 m tolerance takes the first one (0.3 m <= 0.5 m): a wall on its bottom edge.
    city::ExtractOptions o;
    o.wallTolerance = 0.5;
    const city::ExtractResult loose = s.extract(o);
    ASSERT_EQ(loose.walls.size(), 2u);
    expectSegment(loose.walls[0], {0, 0}, {10, 0});
    EXPECT_NEAR(loose.coverage.inputLeaningArea, 10 * std::sqrt(9 + 0.09), 1e-9); // the first face only
    expectAccounted(loose);
}

TEST(ExtractReject, NonPlanarQuad) {
    // One corner 5 cm out of the plane of the other three: the best plane misses corners by ~1.25 cm.
    SceneBuilder s;
    s.face({A, B, dvec3(10, 3, 0.05), D});
    // Within the default 0.25 m tolerance the face is one wall on its bottom edge A-B, 0 to 3 m.
    const city::ExtractResult loose = s.extract();
    ASSERT_EQ(loose.walls.size(), 1u);
    expectSegment(loose.walls[0], {0, 0}, {10, 0});
    EXPECT_EQ(loose.walls[0].ymin, 0.0);
    EXPECT_EQ(loose.walls[0].ymax, 3.0);
    expectAccounted(loose);
    // With 1 cm the corners do not fit a vertical slab of 1 cm.
    city::ExtractOptions o;
    o.wallTolerance = 0.01;
    const city::ExtractResult r = s.extract(o);
    EXPECT_TRUE(r.walls.empty());
    EXPECT_EQ(count(r, DiscardReason::NonPlanar), 1u);
    expectAccounted(r);
}

TEST(ExtractReject, DegenerateFaces) {
    SceneBuilder s;
    const uint32_t a = s.vertex(A), b = s.vertex(B), c = s.vertex(C);
    s.face({a, b, b, a});                                                           // repeated indices: collapses
    s.face({A, B, B, A});                                                           // repeated positions
    s.face({A, dvec3(5, 0, 0), B, dvec3(5, 0, 0)});                                 // all on one line: zero area
    s.face({A, dvec3(5e-4, 0, 0), dvec3(5e-4, 5e-4, 0), dvec3(0, 5e-4, 0)});        // 0.5 mm square: 2.5e-7 m2
    s.face({A, dvec3(5, 0.0005, 0), B});                                            // sliver: 0.5 mm altitude
    s.face({a, b});                                                                 // two corners
    s.face({a, b, c});                                                              // valid triangle A B C
    const city::ExtractResult r = s.extract();
    // Degenerate: fewer than 3 distinct corners (faces 0, 1, 5). Slivers: the zero-area run, the 0.5 mm
    // square; the 0.5 mm-high sliver on edge A-B is absorbed by the triangle it shares that edge with.
    EXPECT_EQ(count(r, DiscardReason::Degenerate), 3u);
    EXPECT_EQ(count(r, DiscardReason::Sliver), 2u);
    EXPECT_EQ(r.absorbedSlivers, 1u);
    EXPECT_EQ(count(r, DiscardReason::NotRectangle), 0u);
    // The triangle (top rising 0.3 m per metre) is one wall with a sloped top (format v5): 0 m at A up to
    // 3 m at B, a drop of its whole height toward A.
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_EQ(r.walls[0].ymin, 0.0);
    EXPECT_NEAR(r.walls[0].ymax, 3.0, 1e-12);
    EXPECT_NEAR(std::abs(r.walls[0].topDrop), 3.0, 1e-12);
    expectAccounted(r);
}

TEST(ExtractReject, InvalidNumbers) {
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    SceneBuilder s;
    s.face({A, B, dvec3(10, nan, 0), D}, 0, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    s.face({A, B, dvec3(inf, 3, 0), D}, 0, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    s.face({A, B, C, D}, 0, {{0, 0}, {nan, 0}, {1, 1}, {0, 1}});
    s.face({A, B, C, D}, 0, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}); // fine
    const uint32_t first = uint32_t(s.scene.cornerVertex.size());
    s.face({0u, 1u, 2u, 9999u}, 0, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}); // index out of range
    (void)first;
    const city::ExtractResult r = s.extract();
    EXPECT_EQ(count(r, DiscardReason::InvalidNumbers), 4u);
    ASSERT_EQ(r.walls.size(), 1u);
    expectAccounted(r);
}

TEST(ExtractCover, LShapeIsTwoRectangles) {
    // L: 10 m wide up to 3 m, 5 m wide from 3 m to 6 m. The step at x = 5 ends the first strip.
    const dvec3 p[6] = {{0, 0, 0}, {10, 0, 0}, {10, 3, 0}, {5, 3, 0}, {5, 6, 0}, {0, 6, 0}};
    auto check = [](const city::ExtractResult& r) {
        ASSERT_EQ(r.walls.size(), 2u);
        expectSegment(r.walls[0], {0, 0}, {5, 0}, 1e-9);
        EXPECT_EQ(r.walls[0].ymin, 0.0);
        EXPECT_EQ(r.walls[0].ymax, 6.0);
        expectSegment(r.walls[1], {5, 0}, {10, 0}, 1e-9);
        EXPECT_EQ(r.walls[1].ymax, 3.0);
        EXPECT_NEAR(r.coverage.coveredArea, 45.0, 1e-9); // 30 + 15: all of it
        EXPECT_NEAR(r.coverage.outsideArea, 0.0, 1e-9);
        EXPECT_EQ(r.coverage.coverRectangles, 2u);
        expectAccounted(r);
    };
    SceneBuilder poly;
    poly.face({p[0], p[1], p[2], p[3], p[4], p[5]});
    check(poly.extract());

    // The same L as four triangles sharing vertices.
    SceneBuilder tris;
    uint32_t v[6];
    for (int i = 0; i < 6; ++i) v[i] = tris.vertex(p[i]);
    tris.face({v[0], v[1], v[2]});
    tris.face({v[0], v[2], v[3]});
    tris.face({v[0], v[3], v[5]});
    tris.face({v[3], v[4], v[5]});
    const city::ExtractResult r = tris.extract();
    check(r);
    EXPECT_EQ(r.walls[0].sourceFaceCount + r.walls[1].sourceFaceCount, 4u);
}

namespace {

// The gable: 10 x 3 rectangle with a ridge at (5, 5): the top rises 0.4 m per metre to x = 5, then falls.
// At 0.25 m, strips hold at most 0.5 m of top variation: 1.25 m on a slope, 2.5 m across the ridge, so
// 7 strips: [0, 1.25] [1.25, 2.5] [2.5, 3.75] [3.75, 6.25] [6.25, 7.5] [7.5, 8.75] [8.75, 10], each top at the
// lowest top + 0.25 m: 3.25 3.75 4.25 4.75 4.25 3.75 3.25. On each 1.25 m slope piece the rectangle
// misses 1.25 / 16 m2 above it and reaches 1.25 / 16 m2 outside: 8 pieces, 0.625 m2 each way.
const dvec3 kRidge(5, 5, 0);
const double kGableX[8] = {0, 1.25, 2.5, 3.75, 6.25, 7.5, 8.75, 10};
const double kGableTop[7] = {3.25, 3.75, 4.25, 4.75, 4.25, 3.75, 3.25};

void expectGableStrips(const city::ExtractResult& r, size_t first, double bottom) {
    ASSERT_GE(r.walls.size(), first + 7);
    for (size_t k = 0; k < 7; ++k) {
        const city::Wall& w = r.walls[first + k];
        expectSegment(w, {kGableX[k], 0}, {kGableX[k + 1], 0}, 1e-9);
        EXPECT_NEAR(w.ymin, bottom, 1e-12) << k;
        EXPECT_NEAR(w.ymax, kGableTop[k], 1e-9) << k;
    }
}

} // namespace

city::ExtractOptions flatTops() {
    city::ExtractOptions o;
    o.slopedTops = false;
    return o;
}

TEST(ExtractCover, GableIsTwoSlopedSegments) {
    // Format v5: each half of the gable is one segment whose top follows the slope (0.4 m/m from the 3 m
    // eaves to the 5 m ridge at x = 5): the outline exactly, nothing outside, nothing uncovered.
    SceneBuilder poly;
    poly.face({A, B, C, kRidge, D});
    const city::ExtractResult r = poly.extract();
    ASSERT_EQ(r.walls.size(), 2u);
    const double x[3] = {0, 5, 10};
    for (size_t k = 0; k < 2; ++k) {
        expectSegment(r.walls[k], {x[k], 0}, {x[k + 1], 0}, 1e-9);
        EXPECT_EQ(r.walls[k].ymin, 0.0);
        EXPECT_NEAR(r.walls[k].ymax, 5.0, 1e-9);
        // The top at p0 is ymax - max(0, -drop), at p1 ymax - max(0, drop): 3 -> 5, then 5 -> 3.
        EXPECT_NEAR(r.walls[k].topDrop, k == 0 ? -2.0 : 2.0, 1e-9);
        EXPECT_NEAR(city::wallTopAt(r.walls[k], 0.0), k == 0 ? 3.0 : 5.0, 1e-9);
        EXPECT_NEAR(city::wallTopAt(r.walls[k], 0.5), 4.0, 1e-9);
    }
    EXPECT_NEAR(r.coverage.coveredArea, 40.0, 1e-9);
    EXPECT_NEAR(r.coverage.outsideArea, 0.0, 1e-9);
    EXPECT_NEAR(r.coverage.segmentArea, 40.0, 1e-9); // 2 x 5 m x (5 - 2 / 2) m
    EXPECT_NEAR(r.coverage.maxOutside, 0.0, 1e-9);
    expectAccounted(r);

    // Facing -z (its u axis runs the other way): the same two segments, reversed, drops swapped in sign.
    SceneBuilder back;
    back.face({D, kRidge, C, B, A});
    const city::ExtractResult rb = back.extract();
    ASSERT_EQ(rb.walls.size(), 2u);
    for (const city::Wall& w : rb.walls) {
        const bool left = std::max(w.p0.x, w.p1.x) < 5.0 + 1e-9; // [0, 5], from x = 5 to x = 0
        EXPECT_NEAR(city::wallTopAt(w, 0.0), left ? 5.0 : 3.0, 1e-9);
        EXPECT_NEAR(city::wallTopAt(w, 1.0), left ? 3.0 : 5.0, 1e-9);
    }

    // A roof's verge that only nearly follows a line: a chord within the tolerance (0.25 m) both ways
    // keeps one segment a half; a bump of 0.3 m above the chord at x = 2.5 splits the half there.
    SceneBuilder bumped;
    bumped.face({A, B, C, kRidge, dvec3(2.5, 4.3, 0), D});
    const city::ExtractResult r2 = bumped.extract();
    EXPECT_EQ(r2.walls.size(), 3u);
    EXPECT_LE(r2.coverage.maxOutside, 0.25 + 1e-9);
    SceneBuilder nearly;
    nearly.face({A, B, C, kRidge, dvec3(2.5, 4.2, 0), D});
    EXPECT_EQ(nearly.extract().walls.size(), 2u);
}

TEST(ExtractCover, GableFlatTopsDefault) {
    // --flat-wall-tops (format v4's rectangles).
    // At 0.25 m with the default 1 m left uncovered, a strip holds 1.25 m of the top (3.125 m of a slope):
    // [0, 3.125] top 3..4.25 -> 3.25; then from 4.25 over the ridge (5) down to 3.75 at 8.125 -> 4.0; then
    // [8.125, 10] top 3.75..3 -> 3.25. Covered: 10.078125 + 19.921875 + 6.015625 = 36.015625 m2 of 40;
    // outside: three 0.625 m pieces reaching 0.25 m over the slope, 3 * 0.078125 m2.
    SceneBuilder poly;
    poly.face({A, B, C, kRidge, D});
    const city::ExtractResult r = poly.extract(flatTops());
    ASSERT_EQ(r.walls.size(), 3u);
    const double x[4] = {0, 3.125, 8.125, 10}, top[3] = {3.25, 4.0, 3.25};
    for (size_t k = 0; k < 3; ++k) {
        expectSegment(r.walls[k], {x[k], 0}, {x[k + 1], 0}, 1e-9);
        EXPECT_NEAR(r.walls[k].ymax, top[k], 1e-9);
        EXPECT_EQ(r.walls[k].ymin, 0.0);
    }
    EXPECT_NEAR(r.coverage.coveredArea, 36.015625, 1e-9);
    EXPECT_NEAR(r.coverage.outsideArea, 0.234375, 1e-9);
    EXPECT_NEAR(r.coverage.segmentArea, 36.25, 1e-9);
    EXPECT_NEAR(r.coverage.maxOutside, 0.25, 1e-9);
    expectAccounted(r);
}

TEST(ExtractCover, GableFlatTopsWithinToleranceBothWays) {
    SceneBuilder poly;
    poly.face({A, B, C, kRidge, D}); // one pentagon
    city::ExtractOptions both = flatTops();
    both.uncoveredTolerance = both.wallTolerance; // nothing more than 0.25 m below the outline either
    const city::ExtractResult r1 = poly.extract(both);
    ASSERT_EQ(r1.walls.size(), 7u);
    expectGableStrips(r1, 0, 0.0);
    EXPECT_NEAR(r1.coverage.inputWallArea, 40.0, 1e-9); // 30 + 10
    EXPECT_NEAR(r1.coverage.coveredArea, 40.0 - 0.625, 1e-9);
    EXPECT_NEAR(r1.coverage.outsideArea, 0.625, 1e-9);
    EXPECT_NEAR(r1.coverage.segmentArea, 40.0, 1e-9); // 1.25 * (3.25 + 3.75 + 4.25) * 2 + 2.5 * 4.75
    EXPECT_NEAR(r1.coverage.maxOutside, 0.25, 1e-9);
    EXPECT_EQ(r1.walls[0].sourceFaceCount, 1u);
    expectAccounted(r1);

    // Triangulated: the rectangle's pair is one wall on its own, the top triangle 7 strips from 3 m.
    SceneBuilder tris;
    tris.face({A, B, C});
    tris.face({A, C, D});
    tris.face({D, C, kRidge});
    const city::ExtractResult r2 = tris.extract(both);
    ASSERT_EQ(r2.walls.size(), 8u);
    expectSegment(r2.walls[0], {0, 0}, {10, 0});
    EXPECT_EQ(r2.walls[0].ymax, 3.0);
    expectGableStrips(r2, 1, 3.0);
    EXPECT_NEAR(r2.coverage.coveredArea, 40.0 - 0.625, 1e-9);
    expectAccounted(r2);

    // The same gable facing -z (its u axis runs the other way) gets the same strips, reversed: the two
    // faces of a back-to-back gable stay identical for hidden-wall removal.
    SceneBuilder back;
    back.face({D, kRidge, C, B, A});
    const city::ExtractResult r3 = back.extract(both);
    ASSERT_EQ(r3.walls.size(), 7u);
    for (size_t k = 0; k < 7; ++k) {
        bool found = false;
        for (const city::Wall& w : r3.walls)
            found |= std::abs(w.p1.x - kGableX[k]) < 1e-9 && std::abs(w.p0.x - kGableX[k + 1]) < 1e-9 &&
                     std::abs(w.ymax - kGableTop[k]) < 1e-9;
        EXPECT_TRUE(found) << "strip " << k;
    }

    // A tighter tolerance: more, narrower strips, less error. 0.05 m: slope strips of 0.25 m.
    city::ExtractOptions o = flatTops();
    o.wallTolerance = o.uncoveredTolerance = 0.05;
    const city::ExtractResult r4 = poly.extract(o);
    EXPECT_EQ(r4.walls.size(), 39u); // 20 pieces of 0.25 m per slope, the two at the ridge share a strip
    EXPECT_NEAR(r4.coverage.outsideArea, 40 * 0.25 / 16 * 0.2, 1e-9);
    EXPECT_LE(r4.coverage.maxOutside, 0.05 + 1e-12);
}

TEST(ExtractCover, AbsurdlyTallFaceIsBounded) {
    // A triangle 10 m wide rising to 900 km (a fuzzed file): at 0.25 m it would need 720,000 strips.
    SceneBuilder s;
    s.face({A, B, dvec3(10, 900000, 0)});
    const auto t0 = std::chrono::steady_clock::now();
    const city::ExtractResult r = s.extract(flatTops());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LE(r.walls.size(), 257u);
    EXPECT_GE(r.walls.size(), 200u);
    EXPECT_EQ(r.coverage.coarsenedFaces, 1u);
    EXPECT_LE(r.coverage.maxOutside, 0.25 + 1e-9); // never further outside
    EXPECT_LT(seconds, 0.5);
    expectAccounted(r);
    // With sloped tops (the default) it is one wall whose top follows the slanted edge exactly.
    const city::ExtractResult sloped = s.extract();
    ASSERT_EQ(sloped.walls.size(), 1u);
    EXPECT_NEAR(sloped.coverage.maxOutside, 0.0, 1e-6);
    expectAccounted(sloped);
}

TEST(ExtractCover, ManyFacesOnOneEdgeStayLinear) {
    // 20000 coplanar triangles on the edge A-B (a fuzzed or broken file): one face, their union, without
    // 20000^2 / 2 adjacency pairs (counted, not timed: ExtractStages.AnEdgeSharedByManyFacesLinksThemInAChain).
    SceneBuilder s;
    const uint32_t a = s.vertex(A), b = s.vertex(B);
    for (int k = 0; k < 20000; ++k) s.face({a, b, s.vertex(dvec3(5, 1 + k * 2e-3, 0))}); // apart by more than the weld
    const city::ExtractResult r = s.extract();
    ASSERT_FALSE(r.walls.empty());
    EXPECT_EQ(r.walls[0].sourceFaceCount, 20000u); // all in one face
    double top = 0;
    for (const city::Wall& w : r.walls) top = std::max(top, w.ymax);
    EXPECT_LE(top, 1 + 19999 * 2e-3 + 1e-9);
    expectAccounted(r);
}

TEST(ExtractCover, KinkedFootprintPolygon) {
    // One wall polygon over a footprint bending 5 cm at x = 20 (as in real exports).
    const dvec3 b0(0, 0, 0), b1(10, 0, 0), b2(20, 0, 0.05), b3(30, 0, 0);
    const dvec3 up(0, 3, 0);
    SceneBuilder s;
    s.face({b0, b1, b2, b3, b3 + up, b2 + up, b1 + up, b0 + up});
    // Bending less than the tolerance: one segment from the first to the last point.
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    expectSegment(r.walls[0], {0, 0}, {30, 0});
    EXPECT_EQ(r.walls[0].ymax, 3.0);
    // At 2 cm (but a 25 cm slab for grouping) it bends more: a segment per footprint piece. From (0, 0),
    // the chord to (20, 0.05) passes (10, 0) at 2.5 cm, so the first ends at x = 10; then the chord to
    // (30, 0) passes (20, 0.05) at 5 cm, so (10, 0)-(20, 0.05) and (20, 0.05)-(30, 0).
    city::ExtractOptions o;
    o.wallTolerance = 0.02;
    o.planeTolerance = 0.25;
    const city::ExtractResult bent = s.extract(o);
    ASSERT_EQ(bent.walls.size(), 3u);
    expectSegment(bent.walls[0], {0, 0}, {10, 0}, 1e-9);
    expectSegment(bent.walls[1], {10, 0}, {20, 0.05}, 1e-9);
    expectSegment(bent.walls[2], {20, 0.05}, {30, 0}, 1e-9);
    expectAccounted(bent);
}

// ---- triangulated rectangles --------------------------------------------------------------------

TEST(ExtractMerge, TrianglePairBothDiagonalsBothWindings) {
    struct Case {
        dvec3 t0[3], t1[3];
        dvec2 p0, p1;
    };
    const Case cases[] = {
        {{A, B, C}, {A, C, D}, {0, 0}, {10, 0}},  // diagonal A-C, facing +z
        {{A, B, D}, {B, C, D}, {0, 0}, {10, 0}},  // diagonal B-D, facing +z
        {{A, C, B}, {A, D, C}, {10, 0}, {0, 0}},  // diagonal A-C, facing -z
        {{A, D, B}, {B, D, C}, {10, 0}, {0, 0}},  // diagonal B-D, facing -z
    };
    for (const Case& c : cases) {
        for (bool sharedVertices : {false, true}) {
            SceneBuilder s;
            if (sharedVertices) {
                // Shared vertex ids: map each corner position to one id.
                const uint32_t a = s.vertex(A), b = s.vertex(B), cc = s.vertex(C), d = s.vertex(D);
                auto id = [&](dvec3 p) { return p == A ? a : p == B ? b : p == C ? cc : d; };
                s.face({id(c.t0[0]), id(c.t0[1]), id(c.t0[2])});
                s.face({id(c.t1[0]), id(c.t1[1]), id(c.t1[2])});
            } else {
                s.face({c.t0[0], c.t0[1], c.t0[2]});
                s.face({c.t1[0], c.t1[1], c.t1[2]});
            }
            const city::ExtractResult r = s.extract();
            ASSERT_EQ(r.walls.size(), 1u);
            expectSegment(r.walls[0], c.p0, c.p1);
            EXPECT_EQ(r.walls[0].ymin, 0.0);
            EXPECT_EQ(r.walls[0].ymax, 3.0);
            EXPECT_EQ(r.walls[0].sourceFaceCount, 2u);
            EXPECT_EQ(r.mergedTrianglePairs, 1u);
            expectAccounted(r);
        }
    }
}

TEST(ExtractMerge, PairWithUVs) {
    SceneBuilder s;
    s.face({A, B, C}, 0, {{0, 0}, {4, 0}, {4, 2}});
    s.face({A, C, D}, 0, {{0, 0}, {4, 2}, {0, 2}});
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_DOUBLE_EQ(r.walls[0].sRepeat, 4.0);
    EXPECT_DOUBLE_EQ(r.walls[0].tRepeat, 2.0);
}

TEST(ExtractMerge, RectangleOfThreeAndFourTriangles) {
    // Three: a fan from E = (4, 0) on the bottom edge.
    const dvec3 E(4, 0, 0), M(5, 1.5, 0);
    SceneBuilder three;
    three.face({A, E, D});
    three.face({E, B, C});
    three.face({E, C, D});
    const city::ExtractResult r3 = three.extract();
    ASSERT_EQ(r3.walls.size(), 1u);
    expectSegment(r3.walls[0], {0, 0}, {10, 0});
    EXPECT_EQ(r3.walls[0].sourceFaceCount, 3u);
    EXPECT_EQ(r3.mergedTrianglePairs, 0u);
    EXPECT_EQ(r3.mergedGroups, 1u);

    // Four around an inner vertex M.
    SceneBuilder four;
    four.face({A, B, M});
    four.face({B, C, M});
    four.face({C, D, M});
    four.face({D, A, M});
    const city::ExtractResult r4 = four.extract();
    ASSERT_EQ(r4.walls.size(), 1u);
    expectSegment(r4.walls[0], {0, 0}, {10, 0});
    EXPECT_EQ(r4.walls[0].ymax, 3.0);
    EXPECT_EQ(r4.walls[0].sourceFaceCount, 4u);
    expectAccounted(r4);
}

TEST(ExtractMerge, SliverAbsorbed) {
    // Ear clipping of A, E, B, C, D with E on the bottom edge leaves the zero-area triangle A E B.
    const dvec3 E(4, 0, 0);
    SceneBuilder s;
    s.face({A, B, C});
    s.face({A, E, B});
    s.face({A, C, D});
    s.face({dvec3(20, 0, 0), dvec3(24, 0, 0), dvec3(30, 0, 0)}); // a sliver on its own
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    expectSegment(r.walls[0], {0, 0}, {10, 0});
    EXPECT_EQ(r.walls[0].sourceFaceCount, 3u);
    EXPECT_EQ(r.absorbedSlivers, 1u);
    EXPECT_EQ(count(r, DiscardReason::Sliver), 1u);
    expectAccounted(r);
    // Sliver first: the two triangles that follow it are a pair (one wall at once), the sliver stays alone.
    SceneBuilder first;
    first.face({A, E, B});
    first.face({A, B, C});
    first.face({A, C, D});
    const city::ExtractResult r2 = first.extract();
    ASSERT_EQ(r2.walls.size(), 1u);
    EXPECT_EQ(r2.walls[0].sourceFaceCount, 2u);
    EXPECT_EQ(count(r2, DiscardReason::Sliver), 1u);
    expectAccounted(r2);
}

TEST(ExtractMerge, TJunctionAndOverlapStillOneRectangle) {
    // A C D whole, and A B C both whole and split at M, the midpoint of A-C, into A B M and M B C: the
    // split halves meet the first triangle only at a T-junction along A-C (A-M and M-C are not A-C), and
    // overlap the whole A B C, which shares A-C, A-B and B-C with them. The face is the union of all: the
    // 10 x 3 rectangle, one wall (an outline made of edges used once would be wrong here).
    const dvec3 M(5, 1.5, 0);
    SceneBuilder s;
    s.face({A, C, D});
    s.face({A, B, M});
    s.face({M, B, C});
    s.face({A, B, C}); // overlaps both halves; shares A-C with the first and A-B, B-C with the others
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    expectSegment(r.walls[0], {0, 0}, {10, 0});
    EXPECT_EQ(r.walls[0].ymin, 0.0);
    EXPECT_EQ(r.walls[0].ymax, 3.0);
    EXPECT_EQ(r.walls[0].sourceFaceCount, 4u);
    expectAccounted(r);
}

TEST(ExtractMerge, TextureBoundaryIsAWallBoundary) {
    // A shop storey (texture 0, 0..3 m) under a facade (texture 1, 3..8 m), triangulated, triangles not
    // in pairs (so they go through grouping): two walls, as for the quads in StackedQuadsStaySeparate.
    const dvec3 E(10, 8, 0), F(0, 8, 0);
    SceneBuilder s;
    s.face({A, B, C});
    s.face({D, C, E});
    s.face({A, C, D});
    s.face({D, E, F});
    for (uint32_t f : {0u, 2u}) s.scene.faces[f].texture = 0;
    for (uint32_t f : {1u, 3u}) s.scene.faces[f].texture = 1;
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 2u);
    EXPECT_EQ(r.walls[0].ymax, 3.0);
    EXPECT_EQ(r.walls[0].sourceTexture, 0);
    EXPECT_EQ(r.walls[1].ymin, 3.0);
    EXPECT_EQ(r.walls[1].ymax, 8.0);
    // Without textures it is one 8 m wall.
    for (city::InputFace& f : s.scene.faces) f.texture = -1;
    const city::ExtractResult one = s.extract();
    ASSERT_EQ(one.walls.size(), 1u);
    EXPECT_EQ(one.walls[0].ymax, 8.0);
}

TEST(ExtractMerge, DifferentBuildingsDoNotMerge) {
    SceneBuilder s;
    s.face({A, B, C}, 0);
    s.face({A, C, D}, 1);
    const city::ExtractResult r = s.extract();
    // Each triangle is its own face; no wall spans both. A B C's slanted edge is its top: one wall with a
    // sloped top. A C D's is its bottom (rising 0.3 m per metre; a strip's bottom holds 1.25 m of it): 3
    // strips of 25/6 m.
    ASSERT_EQ(r.walls.size(), 4u);
    for (const city::Wall& w : r.walls) EXPECT_LE(w.sourceFaceCount, 1u);
    EXPECT_EQ(r.mergedGroups, 0u);
    EXPECT_EQ(r.walls[0].building, 0u);
    EXPECT_EQ(r.walls[3].building, 1u);
    expectAccounted(r);
}

TEST(ExtractMerge, KinkedWallWithinGroupTolerance) {
    // The top right corner is 1 cm out of the plane: a pair of triangles with a kink along A-C.
    SceneBuilder s;
    s.face({A, B, dvec3(10, 3, 0.01)});
    s.face({A, dvec3(10, 3, 0.01), D});
    city::ExtractOptions o;
    const city::ExtractResult loose = s.extract(o);
    ASSERT_EQ(loose.walls.size(), 1u); // default tolerance 0.25 m
    expectSegment(loose.walls[0], {0, 0}, {10, 0});
    EXPECT_EQ(loose.walls[0].sourceFaceCount, 2u);
    o.wallTolerance = 0.001;
    const city::ExtractResult strict = s.extract(o);
    // The first triangle's corners span 1 cm across its vertical plane: more than the 1 mm slab. The second
    // (A, C', D) is exactly vertical; alone, its bottom edge rises 0.3 m per metre, so strips holding
    // 1 mm + 4 mm of it would be 1/60 m wide: 600 walls (give or take rounding at the end), more than the
    // 256 a face may have: its band widens to 3 m / 256, giving 256 walls (255 and rounding).
    EXPECT_EQ(count(strict, DiscardReason::NonPlanar), 1u);
    EXPECT_NEAR(double(strict.walls.size()), 256.0, 1.0);
    EXPECT_EQ(strict.coverage.coarsenedFaces, 1u);
    EXPECT_LE(strict.coverage.maxOutside, 0.001 + 1e-12);
    expectAccounted(strict);
    o.maxCoverRectangles = 0; // no limit
    EXPECT_NEAR(double(s.extract(o).walls.size()), 600.0, 1.0);
}

// ---- duplicates ---------------------------------------------------------------------------------

TEST(ExtractDuplicate, SameWindingAndReversedInOneBuilding) {
    SceneBuilder s;
    s.face({A, B, C, D});
    s.face({C, D, A, B}); // the same face again, other starting corner
    s.face({A, D, C, B}); // reversed copy in the same building
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    expectSegment(r.walls[0], {0, 0}, {10, 0}); // the first one is kept
    EXPECT_EQ(count(r, DiscardReason::Duplicate), 2u);
    expectAccounted(r);
}

TEST(ExtractDuplicate, PartyWallsAreKept) {
    SceneBuilder s;
    s.face({A, B, C, D}, 0);
    s.face({A, D, C, B}, 1); // the neighbour's wall, back to back
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 2u);
    expectSegment(r.walls[0], {0, 0}, {10, 0});
    expectSegment(r.walls[1], {10, 0}, {0, 0});
    EXPECT_EQ(count(r, DiscardReason::Duplicate), 0u);
}

TEST(ExtractDuplicate, SameFacingCopyInAnotherBuilding) {
    SceneBuilder s;
    s.face({A, B, C, D}, 0);
    s.face({B, C, D, A}, 1); // the same wall, same facing, exported again with the neighbour
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_EQ(r.walls[0].building, 0u);
    EXPECT_EQ(count(r, DiscardReason::Duplicate), 1u);
}

TEST(ExtractDuplicate, ReversedCopyKeptWhenOptionOff) {
    SceneBuilder s;
    s.face({A, B, C, D});
    s.face({A, D, C, B});
    city::ExtractOptions o;
    o.reversedCopyInBuildingIsDuplicate = false;
    EXPECT_EQ(s.extract(o).walls.size(), 2u);
}

TEST(ExtractDuplicate, DoubledTrianglePairsAndQuadVersusPair) {
    SceneBuilder s;
    s.face({A, B, C});
    s.face({A, C, D});
    s.face({A, B, C}); // the same pair again, same winding
    s.face({A, C, D});
    s.face({A, D, B}); // reversed pair (other diagonal), same building
    s.face({B, D, C});
    s.face({A, B, C, D}); // the same wall as a quad
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_EQ(r.walls[0].sourceFaceCount, 2u);
    EXPECT_EQ(count(r, DiscardReason::Duplicate), 5u);
    expectAccounted(r);
}

// ---- random faces: no hang, finite walls, accounting, the outside bound -----------------------------

TEST(ExtractCover, RandomVerticalPolygonsStayWithinBounds) {
    // Fans of random vertical polygons (random outline heights over random footprint points on one plane,
    // some with steps, spikes, near-vertical edges and repeated points), each its own building, at
    // several tolerances. Deterministic (fixed LCG).
    uint64_t state = 12345;
    auto rnd = [&]() {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return double(state >> 11) / double(1ull << 53);
    };
    SceneBuilder s;
    for (uint32_t b = 0; b < 300; ++b) {
        const double angle = rnd() * 6.283, ox = rnd() * 1000, oz = rnd() * 1000;
        const dvec2 d(std::cos(angle), std::sin(angle));
        const int n = 2 + int(rnd() * 8);
        std::vector<double> us(size_t(n) + 1), tops(size_t(n) + 1);
        double u = 0;
        for (int k = 0; k <= n; ++k) {
            us[size_t(k)] = u;
            tops[size_t(k)] = 1 + rnd() * 10;
            u += rnd() < 0.1 ? 1e-4 : rnd() * 5; // sometimes a near-vertical step
        }
        const double base = rnd() < 0.3 ? rnd() : 0.0; // a sloped bottom sometimes
        auto at = [&](double uu, double y) { return dvec3(ox + d.x * uu, y, oz + d.y * uu); };
        const uint32_t b0 = s.vertex(at(0, 0)), b1 = s.vertex(at(us.back(), base));
        std::vector<uint32_t> top;
        for (int k = 0; k <= n; ++k) top.push_back(s.vertex(at(us[size_t(k)], tops[size_t(k)] + base * us[size_t(k)] / us.back())));
        // Triangulate as a fan from the bottom corners (a valid triangulation of this y-monotone polygon).
        s.face({b0, b1, top.back()}, b);
        for (int k = n; k > 0; --k) s.face({b0, top[size_t(k)], top[size_t(k - 1)]}, b);
    }
    for (double tol : {0.05, 0.25, 1.0}) {
        city::ExtractOptions o;
        o.wallTolerance = tol;
        const city::ExtractResult r = s.extract(o);
        expectAccounted(r);
        EXPECT_LE(r.coverage.maxOutside, tol + 1e-9) << tol;
        EXPECT_LE(r.coverage.coveredArea, r.coverage.inputWallArea * (1 + 1e-9)) << tol;
        EXPECT_GT(r.coverage.share(), 0.5) << tol;
        for (const city::Wall& w : r.walls) {
            EXPECT_TRUE(std::isfinite(w.p0.x) && std::isfinite(w.p1.y) && std::isfinite(w.ymin) && std::isfinite(w.ymax));
            EXPECT_GT(w.ymax, w.ymin);
        }
    }
}

// ---- inside-out buildings, slivers, duplicates in both windings ------------------------------------

namespace {

// A closed 10 x 10 x 3 box at x, z in [0, 10] as quads, wound inwards when insideOut.
void addBox(SceneBuilder& s, uint32_t building, bool insideOut) {
    const dvec3 v[8] = {{0, 0, 0}, {10, 0, 0}, {10, 0, 10}, {0, 0, 10}, {0, 3, 0}, {10, 3, 0}, {10, 3, 10}, {0, 3, 10}};
    uint32_t id[8];
    for (int k = 0; k < 8; ++k) id[k] = s.vertex(v[k]);
    // Outward: -Z, +X, +Z, -X walls, roof, floor.
    const int faces[6][4] = {{0, 4, 5, 1}, {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 4, 0}, {4, 7, 6, 5}, {0, 1, 2, 3}};
    for (const auto& f : faces) {
        if (insideOut) s.face({id[f[3]], id[f[2]], id[f[1]], id[f[0]]}, building);
        else s.face({id[f[0]], id[f[1]], id[f[2]], id[f[3]]}, building);
    }
}

// Every wall's outward normal (-(z1 - z0), x1 - x0) points away from the box centre (5, 5).
size_t outwardWalls(const city::ExtractResult& r) {
    size_t n = 0;
    for (const city::Wall& w : r.walls) {
        const dvec2 mid = 0.5 * (w.p0 + w.p1), normal(-(w.p1.y - w.p0.y), w.p1.x - w.p0.x);
        n += glm::dot(normal, mid - dvec2(5, 5)) > 0;
    }
    return n;
}

} // namespace

TEST(ExtractOrientation, InsideOutBoxIsFlipped) {
    SceneBuilder s;
    addBox(s, 0, true);
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 4u);
    EXPECT_EQ(r.flippedBuildings, 1u);
    EXPECT_EQ(outwardWalls(r), 4u);
    EXPECT_EQ(count(r, DiscardReason::NotVertical), 2u);
    expectAccounted(r);
    city::ExtractOptions o;
    o.fixInsideOut = false;
    const city::ExtractResult raw = s.extract(o);
    EXPECT_EQ(raw.flippedBuildings, 0u);
    EXPECT_EQ(outwardWalls(raw), 0u);
    // A right-side-out box is left alone.
    SceneBuilder good;
    addBox(good, 0, false);
    EXPECT_EQ(good.extract().flippedBuildings, 0u);
    EXPECT_EQ(outwardWalls(good.extract()), 4u);
}

TEST(ExtractOrientation, OpenShapesAreNotFlipped) {
    // A single inward-looking wall and an open box without roof and floor: no volume to judge by.
    SceneBuilder s;
    s.face({A, D, C, B}, 0);
    const dvec3 v[8] = {{20, 0, 0}, {30, 0, 0}, {30, 0, 10}, {20, 0, 10}, {20, 3, 0}, {30, 3, 0}, {30, 3, 10}, {20, 3, 10}};
    s.face({v[1], v[5], v[4], v[0]}, 1);
    s.face({v[2], v[6], v[5], v[1]}, 1);
    s.face({v[3], v[7], v[6], v[2]}, 1);
    s.face({v[0], v[4], v[7], v[3]}, 1);
    const city::ExtractResult r = s.extract();
    EXPECT_EQ(r.flippedBuildings, 0u);
    ASSERT_EQ(r.walls.size(), 5u);
    expectSegment(r.walls[0], {10, 0}, {0, 0}); // as given: facing -z
}

TEST(ExtractOrientation, InsideOutBuildingWithSliverAndDuplicatesInBothWindings) {
    // An inside-out box with a gable triangle on its -Z wall (z = 0, from (0, 3) to (10, 3) up to (5, 5)),
    // the gable again in the same winding and in the opposite winding, and a sliver along the floor edge.
    SceneBuilder s;
    addBox(s, 0, true);
    const uint32_t d = s.vertex({0, 3, 0}), c = s.vertex({10, 3, 0}), ridge = s.vertex({5, 5, 0});
    // Outward for the -Z wall is clockwise seen from +z: D, R, C; inside out: D, C, R.
    s.face({d, c, ridge}, 0);
    s.face({c, ridge, d}, 0); // same winding, other first corner: duplicate
    s.face({d, ridge, c}, 0); // opposite winding, same building: duplicate
    s.face({dvec3(0, 0, 10), dvec3(4, 0, 10), dvec3(10, 0, 10)}, 0); // zero-area sliver on the +Z wall's bottom
    const city::ExtractResult r = s.extract();
    EXPECT_EQ(r.flippedBuildings, 1u);
    EXPECT_EQ(count(r, DiscardReason::Duplicate), 2u);
    EXPECT_EQ(count(r, DiscardReason::Sliver), 1u); // the +Z wall is a quad (no group to absorb it)
    // 4 box walls + the gable in 2 sloped segments (see ExtractCover.GableIsTwoSlopedSegments), all facing out.
    ASSERT_EQ(r.walls.size(), 6u);
    EXPECT_EQ(outwardWalls(r), 6u);
    size_t gable = 0;
    for (const city::Wall& w : r.walls) gable += w.ymin == 3.0;
    EXPECT_EQ(gable, 2u);
    expectAccounted(r);
}

// ---- precision, order, accounting ---------------------------------------------------------------

TEST(ExtractPrecision, UtmCoordinatesAreExact) {
    // A wall in Linz-like UTM coordinates, along (3, 4) / 5, 10 m long, from 261.25 m to 268.5 m.
    const double x0 = 444123.456, z0 = 5350712.789, y0 = 261.25, y1 = 268.5;
    const dvec3 a(x0, y0, z0), b(x0 + 6.0, y0, z0 + 8.0), c(x0 + 6.0, y1, z0 + 8.0), d(x0, y1, z0);
    SceneBuilder s;
    s.face({a, b, c, d});                                         // quad
    s.face({a + dvec3(0, 0, 30), b + dvec3(0, 0, 30), c + dvec3(0, 0, 30)}); // the same wall 30 m north, as a pair
    s.face({a + dvec3(0, 0, 30), c + dvec3(0, 0, 30), d + dvec3(0, 0, 30)});
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 2u);
    // Segment ends are the input corners, bit for bit.
    EXPECT_EQ(r.walls[0].p0, dvec2(a.x, a.z));
    EXPECT_EQ(r.walls[0].p1, dvec2(b.x, b.z));
    EXPECT_EQ(r.walls[0].ymin, y0);
    EXPECT_EQ(r.walls[0].ymax, y1);
    EXPECT_EQ(r.walls[1].p0, dvec2(a.x, a.z + 30));
    EXPECT_EQ(r.walls[1].p1, dvec2(b.x, b.z + 30));
    EXPECT_NEAR(r.walls[0].sRepeat, 10.0 / 3.0, 1e-9);
    EXPECT_NEAR(r.walls[0].tRepeat, 7.25 / 3.0, 1e-9);
    // Outward normal (-(dz), dx) = (-8, 6) / 10 agrees with (b - a) x (c - a).
    const dvec3 n = glm::cross(b - a, c - a);
    EXPECT_NEAR(glm::dot(segmentNormal(r.walls[0]), glm::normalize(dvec2(n.x, n.z))), 1.0, 1e-12);
    EXPECT_NEAR(segmentNormal(r.walls[0]).x, -0.8, 1e-9);
    EXPECT_NEAR(segmentNormal(r.walls[0]).y, 0.6, 1e-9);
}

TEST(ExtractOrder, WallsFollowTheirFirstFace) {
    SceneBuilder s;
    const dvec3 off(0, 0, 20);
    s.face({A, B, C});                       // 0: first half of a pair
    s.face({A + off, B + off, C + off, D + off}); // 1: a quad
    s.face({A, C, D});                       // 2: second half of the pair
    s.face({dvec3(0, 0, 40), dvec3(10, 0, 40), dvec3(10, 3, 40), dvec3(0, 3, 40)}); // 3: a quad
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 3u);
    EXPECT_EQ(r.walls[0].p0.y, 0.0);  // the pair (first face 0)
    EXPECT_EQ(r.walls[1].p0.y, 20.0); // face 1
    EXPECT_EQ(r.walls[2].p0.y, 40.0); // face 3
    // Deterministic: a second run gives the same walls.
    const city::ExtractResult again = s.extract();
    ASSERT_EQ(again.walls.size(), r.walls.size());
    for (size_t i = 0; i < r.walls.size(); ++i) {
        EXPECT_EQ(again.walls[i].p0, r.walls[i].p0);
        EXPECT_EQ(again.walls[i].p1, r.walls[i].p1);
    }
}

TEST(ExtractAccounting, MixedSceneSumsUp) {
    SceneBuilder s;
    const dvec3 off(0, 0, 50);
    s.face({A, B, C, D});                                                              // kept (1)
    s.face({A, B, C, D});                                                              // duplicate
    s.face({A + off, B + off, C + off});                                               // kept pair (2)
    s.face({A + off, C + off, D + off});
    s.face({dvec3(0, 3, 0), dvec3(0, 3, -10), dvec3(10, 3, -10), dvec3(10, 3, 0)});    // not vertical
    s.face({A + 2.0 * off, B + 2.0 * off, dvec3(10, 3, 0.05) + 2.0 * off, D + 2.0 * off}); // 1 cm off plane: 1 wall
    s.face({A, B, C, dvec3(5, 5, 0), D});                                              // gable: 2 walls
    s.face({A, dvec3(5, 0, 0), B});                                                    // sliver, absorbed by the gable
    s.face({A, B, dvec3(10, std::numeric_limits<double>::quiet_NaN(), 0), D});         // invalid
    s.face({A, B, B});                                                                 // degenerate
    s.face({A + off, B + off, dvec3(5, 0.0001, 50)});                                  // a sliver alone
    const city::ExtractResult r = s.extract();
    EXPECT_EQ(r.inputFaces, 11u);
    EXPECT_EQ(r.walls.size(), 5u);
    EXPECT_EQ(r.keptFaces, 6u);
    EXPECT_EQ(count(r, DiscardReason::Duplicate), 1u);
    EXPECT_EQ(count(r, DiscardReason::NotVertical), 1u);
    EXPECT_EQ(count(r, DiscardReason::NonPlanar), 0u);
    EXPECT_EQ(count(r, DiscardReason::NotRectangle), 0u);
    EXPECT_EQ(count(r, DiscardReason::Degenerate), 1u);
    EXPECT_EQ(count(r, DiscardReason::Sliver), 1u);
    EXPECT_EQ(count(r, DiscardReason::InvalidNumbers), 1u);
    EXPECT_EQ(r.discardedTotal(), 5u);
    EXPECT_EQ(r.absorbedSlivers, 1u);
    expectAccounted(r);
}

TEST(ExtractNames, DiscardReasonNames) {
    EXPECT_STREQ(city::discardReasonName(DiscardReason::NotVertical), "not_vertical");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::NotRectangle), "not_rectangle");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::Degenerate), "degenerate");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::NonPlanar), "non_planar");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::Duplicate), "duplicate");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::InvalidNumbers), "invalid_numbers");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::Sliver), "sliver");
}

// ---- throughput (prints walls per second; size from CITY_EXTRACT_BENCH_WALLS, default 200000) ----

namespace {

// A grid of square blocks in UTM coordinates, 4 walls each, as quads or as triangle pairs.
city::InputScene benchCity(size_t walls, bool triangles) {
    SceneBuilder s;
    const size_t blocks = (walls + 3) / 4, side = size_t(std::ceil(std::sqrt(double(blocks))));
    s.scene.vertices.reserve(blocks * 8);
    for (size_t b = 0; b < blocks; ++b) {
        const double x = 440000.0 + double(b % side) * 30.0, z = 5350000.0 + double(b / side) * 30.0, h = 10.0 + double(b % 7);
        const dvec3 g[4] = {{x, 250, z}, {x, 250, z + 20}, {x + 20, 250, z + 20}, {x + 20, 250, z}};
        uint32_t lo[4], hi[4];
        for (int k = 0; k < 4; ++k) lo[k] = s.vertex(g[k]), hi[k] = s.vertex(g[k] + dvec3(0, h, 0));
        for (int k = 0; k < 4; ++k) {
            const int n = (k + 1) % 4;
            if (triangles) {
                s.face({lo[k], lo[n], hi[n]}, uint32_t(b));
                s.face({lo[k], hi[n], hi[k]}, uint32_t(b));
            } else {
                s.face({lo[k], lo[n], hi[n], hi[k]}, uint32_t(b));
            }
        }
    }
    return std::move(s.scene);
}

void benchmark(bool triangles) {
    const char* env = std::getenv("CITY_EXTRACT_BENCH_WALLS");
    const size_t walls = env ? size_t(std::strtoull(env, nullptr, 10)) : 200000;
    const city::InputScene scene = benchCity(walls, triangles);
    const auto t0 = std::chrono::steady_clock::now();
    const city::ExtractResult r = city::extractWalls(scene);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[bench] %zu %s -> %zu walls in %.3f s = %.2f M walls/s\n", scene.faces.size(),
                triangles ? "triangles" : "quads", r.walls.size(), s, double(r.walls.size()) / s * 1e-6);
    EXPECT_EQ(r.walls.size(), (walls + 3) / 4 * 4);
    expectAccounted(r);
}

} // namespace

TEST(ExtractThroughput, Quads) { benchmark(false); }
TEST(ExtractThroughput, TrianglePairs) { benchmark(true); }
