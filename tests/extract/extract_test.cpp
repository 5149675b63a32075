// Wall extraction on hand-built scenes. Every expected value is worked out from the geometry by hand.
#include "city/wall_extractor.h"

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

struct SceneBuilder {
    city::InputScene scene;

    uint32_t vertex(dvec3 p) {
        scene.vertices.push_back(p);
        return uint32_t(scene.vertices.size() - 1);
    }
    // A face on existing vertex ids.
    uint32_t face(std::initializer_list<uint32_t> ids, uint32_t building = 0, std::initializer_list<dvec2> uvs = {}) {
        city::InputFace f;
        f.firstCorner = uint32_t(scene.cornerVertex.size());
        f.cornerCount = uint32_t(ids.size());
        f.building = building;
        for (uint32_t id : ids) scene.cornerVertex.push_back(id);
        for (dvec2 uv : uvs) scene.cornerUV.push_back(uv);
        scene.faces.push_back(f);
        scene.buildingCount = std::max(scene.buildingCount, building + 1);
        return uint32_t(scene.faces.size() - 1);
    }
    // A face with its own vertices (OBJ exports often repeat shared positions).
    uint32_t face(std::initializer_list<dvec3> ps, uint32_t building = 0, std::initializer_list<dvec2> uvs = {}) {
        city::InputFace f;
        f.firstCorner = uint32_t(scene.cornerVertex.size());
        f.cornerCount = uint32_t(ps.size());
        f.building = building;
        for (dvec3 p : ps) scene.cornerVertex.push_back(vertex(p));
        for (dvec2 uv : uvs) scene.cornerUV.push_back(uv);
        scene.faces.push_back(f);
        scene.buildingCount = std::max(scene.buildingCount, building + 1);
        return uint32_t(scene.faces.size() - 1);
    }
    city::ExtractResult extract(const city::ExtractOptions& o = {}) const { return city::extractWalls(scene, o); }
};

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
    // The top edge leans 0.3 m back over 3 m: n ~ (0, 0.3, 3), |n.y| = 0.0995 > 0.02.
    SceneBuilder s;
    s.face({A, B, dvec3(10, 3, -0.3), dvec3(0, 3, -0.3)});
    // The top leans 0.03 m over 3 m: |n.y| = 0.0100 <= 0.02, kept.
    s.face({dvec3(0, 0, 5), dvec3(10, 0, 5), dvec3(10, 3, 4.97), dvec3(0, 3, 4.97)});
    const city::ExtractResult r = s.extract();
    EXPECT_EQ(count(r, DiscardReason::NotVertical), 1u);
    ASSERT_EQ(r.walls.size(), 1u);
    expectSegment(r.walls[0], {0, 5}, {10, 5});
    expectAccounted(r);
}

TEST(ExtractReject, NonPlanarQuad) {
    // One corner 5 cm out of the plane of the other three: the best plane misses corners by ~1.25 cm.
    SceneBuilder s;
    s.face({A, B, dvec3(10, 3, 0.05), D});
    const city::ExtractResult r = s.extract();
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
    s.face({a, b, c});                                                              // valid triangle, not a wall
    const city::ExtractResult r = s.extract();
    EXPECT_TRUE(r.walls.empty());
    EXPECT_EQ(count(r, DiscardReason::Degenerate), 6u);
    EXPECT_EQ(count(r, DiscardReason::NotRectangle), 1u);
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

TEST(ExtractReject, LShapeIsNotRectangle) {
    // L: 10 m wide up to 3 m, 5 m wide from 3 m to 6 m.
    const dvec3 p[6] = {{0, 0, 0}, {10, 0, 0}, {10, 3, 0}, {5, 3, 0}, {5, 6, 0}, {0, 6, 0}};
    SceneBuilder poly;
    poly.face({p[0], p[1], p[2], p[3], p[4], p[5]});
    const city::ExtractResult r1 = poly.extract();
    EXPECT_TRUE(r1.walls.empty());
    EXPECT_EQ(count(r1, DiscardReason::NotRectangle), 1u);

    // The same L as four triangles sharing vertices.
    SceneBuilder tris;
    uint32_t v[6];
    for (int i = 0; i < 6; ++i) v[i] = tris.vertex(p[i]);
    tris.face({v[0], v[1], v[2]});
    tris.face({v[0], v[2], v[3]});
    tris.face({v[0], v[3], v[5]});
    tris.face({v[3], v[4], v[5]});
    const city::ExtractResult r2 = tris.extract();
    EXPECT_TRUE(r2.walls.empty());
    EXPECT_EQ(count(r2, DiscardReason::NotRectangle), 4u);
    expectAccounted(r2);
}

TEST(ExtractReject, GableIsNotRectangle) {
    // Pentagon: a 10 x 3 rectangle with a ridge at (5, 5).
    SceneBuilder poly;
    poly.face({A, B, C, dvec3(5, 5, 0), D});
    poly.face({D, C, dvec3(5, 5, 0)} , 1); // the triangle top alone
    const city::ExtractResult r1 = poly.extract();
    EXPECT_TRUE(r1.walls.empty());
    EXPECT_EQ(count(r1, DiscardReason::NotRectangle), 2u);

    // Triangulated gable: the rectangle's two triangles plus the top, all one coplanar group.
    SceneBuilder tris;
    tris.face({A, B, C});
    tris.face({A, C, D});
    tris.face({D, C, dvec3(5, 5, 0)});
    const city::ExtractResult r2 = tris.extract();
    EXPECT_TRUE(r2.walls.empty());
    EXPECT_EQ(count(r2, DiscardReason::NotRectangle), 3u);
    expectAccounted(r2);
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
    s.face({A, E, B});
    s.face({A, B, C});
    s.face({A, C, D});
    s.face({dvec3(20, 0, 0), dvec3(24, 0, 0), dvec3(30, 0, 0)}); // a sliver on its own
    const city::ExtractResult r = s.extract();
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_EQ(r.walls[0].sourceFaceCount, 3u);
    EXPECT_EQ(r.absorbedSlivers, 1u);
    EXPECT_EQ(count(r, DiscardReason::Degenerate), 1u);
    expectAccounted(r);
}

TEST(ExtractMerge, DifferentBuildingsDoNotMerge) {
    SceneBuilder s;
    s.face({A, B, C}, 0);
    s.face({A, C, D}, 1);
    const city::ExtractResult r = s.extract();
    EXPECT_TRUE(r.walls.empty());
    EXPECT_EQ(count(r, DiscardReason::NotRectangle), 2u);
}

TEST(ExtractMerge, KinkedWallWithinGroupTolerance) {
    // The top right corner is 1 cm out of the plane: a pair of triangles with a kink along A-C.
    SceneBuilder s;
    s.face({A, B, dvec3(10, 3, 0.01)});
    s.face({A, dvec3(10, 3, 0.01), D});
    city::ExtractOptions o;
    EXPECT_EQ(s.extract(o).walls.size(), 1u); // default groupTolerance 2 cm
    o.groupTolerance = 0.001;
    const city::ExtractResult strict = s.extract(o);
    EXPECT_TRUE(strict.walls.empty());
    EXPECT_EQ(count(strict, DiscardReason::NotRectangle), 2u); // two groups of one triangle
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
    s.face({A, B, dvec3(10, 3, 0.05), D});                                             // non planar
    s.face({A, B, C, dvec3(5, 5, 0), D});                                              // not rectangle
    s.face({A, dvec3(5, 0, 0), B});                                                    // degenerate
    s.face({A, B, dvec3(10, std::numeric_limits<double>::quiet_NaN(), 0), D});         // invalid
    const city::ExtractResult r = s.extract();
    EXPECT_EQ(r.inputFaces, 9u);
    EXPECT_EQ(r.walls.size(), 2u);
    EXPECT_EQ(r.keptFaces, 3u);
    EXPECT_EQ(count(r, DiscardReason::Duplicate), 1u);
    EXPECT_EQ(count(r, DiscardReason::NotVertical), 1u);
    EXPECT_EQ(count(r, DiscardReason::NonPlanar), 1u);
    EXPECT_EQ(count(r, DiscardReason::NotRectangle), 1u);
    EXPECT_EQ(count(r, DiscardReason::Degenerate), 1u);
    EXPECT_EQ(count(r, DiscardReason::InvalidNumbers), 1u);
    EXPECT_EQ(r.discardedTotal(), 6u);
    expectAccounted(r);
}

TEST(ExtractNames, DiscardReasonNames) {
    EXPECT_STREQ(city::discardReasonName(DiscardReason::NotVertical), "not_vertical");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::NotRectangle), "not_rectangle");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::Degenerate), "degenerate");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::NonPlanar), "non_planar");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::Duplicate), "duplicate");
    EXPECT_STREQ(city::discardReasonName(DiscardReason::InvalidNumbers), "invalid_numbers");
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
