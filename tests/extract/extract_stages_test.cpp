// The stages of extractWalls one at a time (tools/bake/src/wall_extractor_stages.h), on hand-built scenes,
// and the stages run by hand against extractWalls itself.
#include "../../tools/bake/src/wall_extractor_stages.h"

#include "scene_builder.h"

#include "city/scene_generator.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

namespace {

using city::DiscardReason;
using city::test::SceneBuilder;
using glm::dvec2;
using glm::dvec3;
namespace detail = city::detail;

uint64_t count(const city::ExtractResult& r, DiscardReason why) { return r.discarded[size_t(why)]; }

// A trapezoid (sloped top) in the plane z = 0 as two triangles (a non-rectangular wall face), a triangle
// of another building sharing its right edge, a triangle at right angles sharing its left edge, and a
// sliver on its own. Every face has its own vertices: only welding connects them.
SceneBuilder gableScene() {
    SceneBuilder s;
    s.face({dvec3(0, 0, 0), dvec3(10, 0, 0), dvec3(10, 5, 0)});              // 0: trapezoid, lower half
    s.face({dvec3(0, 0, 0), dvec3(10, 5, 0), dvec3(0, 8, 0)});               // 1: trapezoid, upper half
    s.face({dvec3(10, 0, 0), dvec3(20, 0, 0), dvec3(10, 5, 0)}, 1);          // 2: the neighbour's
    s.face({dvec3(0, 0, 0), dvec3(0, 8, 0), dvec3(0, 0, -5)});               // 3: the side wall, facing -x
    s.face({dvec3(50, 0, 0), dvec3(60, 0, 0), dvec3(55, 1e-4, 0)});          // 4: a sliver
    return s;
}

TEST(ExtractStages, ClassifySortsFacesIntoWallsCandidatesAndDiscards) {
    SceneBuilder s;
    s.face({dvec3(0, 0, 0), dvec3(4, 0, 0), dvec3(4, 3, 0), dvec3(0, 3, 0)});  // 0: a rectangle
    s.face({dvec3(5, 0, 0), dvec3(9, 0, 0), dvec3(9, 3, 0)});                  // 1, 2: a triangulated rectangle
    s.face({dvec3(5, 0, 0), dvec3(9, 3, 0), dvec3(5, 3, 0)});
    s.face({dvec3(0, 3, 0), dvec3(4, 3, 0), dvec3(4, 3, -4), dvec3(0, 3, -4)}); // 3: flat: not vertical
    s.face({dvec3(0, 3, 0), dvec3(4, 3, 0), dvec3(2, 5, 0)});                  // 4: a gable: a candidate
    s.face({dvec3(0, 0, 5), dvec3(1, 0, 5), dvec3(1, 0, 5)});                  // 5: two distinct corners
    const uint32_t roof = s.face({dvec3(0, 0, 9), dvec3(4, 0, 9), dvec3(4, 3, 9), dvec3(0, 3, 9)}); // 6
    s.scene.faces[roof].surface = city::SurfaceKind::Roof;

    city::ExtractResult r;
    const detail::ClassifiedFaces c = detail::classifyFaces(s.scene, {}, {}, r);
    ASSERT_EQ(c.single.size(), 2u);
    EXPECT_EQ(c.single[0].firstFace, 0u);
    EXPECT_EQ(c.single[0].wall.sourceFaceCount, 1u);
    EXPECT_EQ(c.single[1].firstFace, 1u);
    EXPECT_EQ(c.single[1].wall.sourceFaceCount, 2u);
    EXPECT_EQ(c.single[1].wall.ymax - c.single[1].wall.ymin, 3.0);
    EXPECT_EQ(r.mergedTrianglePairs, 1u);
    ASSERT_EQ(c.candidates.size(), 1u);
    EXPECT_EQ(c.candidates[0].face, 4u);
    EXPECT_FALSE(c.candidates[0].sliver);
    EXPECT_EQ(c.vertices.size(), 3u);
    EXPECT_EQ(c.corners.size(), 3u);
    EXPECT_EQ(count(r, DiscardReason::NotVertical), 1u);
    EXPECT_EQ(count(r, DiscardReason::Degenerate), 1u);
    EXPECT_EQ(count(r, DiscardReason::RoofSurface), 1u);
    EXPECT_EQ(r.discardedTotal(), 3u);
    EXPECT_DOUBLE_EQ(r.coverage.segmentArea, 24.0); // the two rectangles
    EXPECT_DOUBLE_EQ(r.coverage.inputWallArea, 12.0 + 12.0 + 4.0);

    // Without merging, the gable is discarded instead of waiting for a group.
    city::ExtractOptions noMerge;
    noMerge.mergeCoplanarFaces = false;
    city::ExtractResult r2;
    EXPECT_TRUE(detail::classifyFaces(s.scene, noMerge, {}, r2).candidates.empty());
    EXPECT_EQ(count(r2, DiscardReason::NotRectangle), 1u);
}

TEST(ExtractStages, WeldMatchesCornersByRoundedPosition) {
    SceneBuilder s;
    s.vertex(dvec3(10, 0, 0));
    s.vertex(dvec3(10.0002, 0, 0)); // within the 1 mm weld grid of vertex 0
    s.vertex(dvec3(10.002, 0, 0));  // two grid steps away
    std::vector<uint32_t> ids{2, 0, 1, 2, 1};
    const std::vector<uint32_t> weldVertex = detail::weldCorners(s.scene, 1e-3, ids);
    EXPECT_EQ(ids, (std::vector<uint32_t>{0, 1, 1, 0, 1})); // numbered in order of first use
    EXPECT_EQ(weldVertex, (std::vector<uint32_t>{2, 0}));
}

TEST(ExtractStages, CopiesSameWindingAnywhereOrReversedInOneBuilding) {
    SceneBuilder s;
    const uint32_t a = s.vertex(dvec3(0, 0, 0)), b = s.vertex(dvec3(4, 0, 0)), c = s.vertex(dvec3(4, 3, 0));
    s.face({a, b, c}, 0); // 0: the original
    s.face({c, b, a}, 0); // 1: reversed, same building: a copy
    s.face({b, c, a}, 1); // 2: same winding, another building: a copy
    s.face({a, c, b}, 2); // 3: reversed, another building: a party wall, kept
    city::ExtractResult r;
    detail::ClassifiedFaces f;
    const dvec3 n = glm::cross(dvec3(4, 0, 0), dvec3(4, 3, 0));
    for (uint32_t face = 0; face < 4; ++face) {
        f.candidates.push_back({face, uint32_t(f.vertices.size()), 3, false, false, face == 1 || face == 3 ? -n : n});
        for (uint32_t k = 0; k < 3; ++k) f.vertices.push_back(s.scene.cornerVertex[3 * face + k]);
    }
    detail::markCopies(s.scene, {}, f.vertices, f.candidates, r);
    EXPECT_FALSE(f.candidates[0].duplicate);
    EXPECT_TRUE(f.candidates[1].duplicate);
    EXPECT_TRUE(f.candidates[2].duplicate);
    EXPECT_FALSE(f.candidates[3].duplicate);
    EXPECT_EQ(count(r, DiscardReason::Duplicate), 2u);

    city::ExtractOptions keepReversed;
    keepReversed.reversedCopyInBuildingIsDuplicate = false;
    for (detail::Candidate& cd : f.candidates) cd.duplicate = false;
    city::ExtractResult r2;
    detail::markCopies(s.scene, keepReversed, f.vertices, f.candidates, r2);
    EXPECT_FALSE(f.candidates[1].duplicate);
    EXPECT_TRUE(f.candidates[2].duplicate);
    EXPECT_TRUE(f.candidates[3].duplicate); // now a same-winding copy of face 1
    EXPECT_EQ(count(r2, DiscardReason::Duplicate), 2u);
}

TEST(ExtractStages, GroupJoinsEdgeConnectedFacesOfOneBuildingAndPlane) {
    const SceneBuilder s = gableScene();
    city::ExtractResult r;
    detail::ClassifiedFaces f = detail::classifyFaces(s.scene, {}, {}, r);
    ASSERT_EQ(f.candidates.size(), 5u);
    EXPECT_TRUE(f.candidates[4].sliver);
    const std::vector<uint32_t> weldVertex = detail::weldCorners(s.scene, 1e-3, f.vertices);
    EXPECT_EQ(weldVertex.size(), 9u); // 15 corners at 9 places
    detail::markCopies(s.scene, {}, f.vertices, f.candidates, r);
    const detail::FaceGroups g = detail::groupFaces(s.scene, {}, f, weldVertex, r);
    ASSERT_EQ(g.groups.size(), 3u); // the trapezoid; the neighbour's triangle; the side wall
    EXPECT_EQ(g.groups[0].seed, 0u);
    ASSERT_EQ(g.groups[0].memberCount, 2u);
    EXPECT_EQ(g.members[g.groups[0].firstMember + 1], 1u);
    EXPECT_NEAR(g.groups[0].normal.x, 0.0, 1e-12);
    EXPECT_NEAR(g.groups[0].normal.y, 1.0, 1e-12); // (x, z): facing +z
    EXPECT_NEAR(g.groups[0].centre.y, 0.0, 1e-12);
    EXPECT_EQ(g.groups[1].seed, 2u);
    EXPECT_EQ(g.groups[1].memberCount, 1u);
    EXPECT_EQ(g.groups[2].seed, 3u);
    EXPECT_NEAR(g.groups[2].normal.x, -1.0, 1e-12);
    EXPECT_EQ(count(r, DiscardReason::Sliver), 1u); // no group took the sliver
    EXPECT_EQ(r.discardedTotal(), 1u);
}

TEST(ExtractStages, AnEdgeSharedByManyFacesLinksThemInAChain) {
    // n triangles on one edge (a fuzzed or broken file) would be n^2 / 2 adjacent pairs (2 10^8 at 20000);
    // linked in a chain they are n - 1, and all still form one group.
    const auto pairsFor = [](int n) {
        SceneBuilder s;
        const uint32_t a = s.vertex(dvec3(0, 0, 0)), b = s.vertex(dvec3(10, 0, 0));
        for (int k = 0; k < n; ++k) s.face({a, b, s.vertex(dvec3(5, 1 + k * 2e-3, 0))}); // apart by more than the weld
        city::ExtractResult r;
        detail::ClassifiedFaces f = detail::classifyFaces(s.scene, {}, {}, r);
        const std::vector<uint32_t> weldVertex = detail::weldCorners(s.scene, 1e-3, f.vertices);
        detail::markCopies(s.scene, {}, f.vertices, f.candidates, r);
        const detail::FaceGroups g = detail::groupFaces(s.scene, {}, f, weldVertex, r);
        EXPECT_EQ(g.groups.size(), 1u);
        return g.adjacentPairs;
    };
    EXPECT_EQ(pairsFor(8), 8u * 7u / 2u); // up to 8 on an edge: every pair
    EXPECT_EQ(pairsFor(20000), 19999u);
}

TEST(ExtractStages, CoverMakesSegmentsWithinTheToleranceOfTheOutline) {
    const SceneBuilder s = gableScene();
    for (const bool sloped : {true, false}) {
        city::ExtractOptions opt;
        opt.slopedTops = sloped;
        city::ExtractResult r;
        detail::ClassifiedFaces f = detail::classifyFaces(s.scene, opt, {}, r);
        const std::vector<uint32_t> weldVertex = detail::weldCorners(s.scene, opt.weldTolerance, f.vertices);
        detail::markCopies(s.scene, opt, f.vertices, f.candidates, r);
        const detail::FaceGroups g = detail::groupFaces(s.scene, opt, f, weldVertex, r);
        const std::vector<detail::PendingWall> walls = detail::coverGroups(s.scene, opt, f, weldVertex, g, r);
        ASSERT_GE(walls.size(), 3u);
        uint32_t trapezoid = 0, faces = 0;
        for (const detail::PendingWall& p : walls) {
            faces += p.wall.sourceFaceCount;
            if (p.firstFace != 0) continue;
            ++trapezoid;
            const city::Wall& w = p.wall;
            EXPECT_EQ(w.p0.y, 0.0);
            EXPECT_EQ(w.p1.y, 0.0);
            EXPECT_EQ(w.ymin, 0.0);
            // The top slopes from 8 (x = 0) to 5 (x = 10).
            if (sloped) { // one segment whose top is that line
                EXPECT_NEAR(city::wallTopAt(w, 0.0), 8.0 - 0.3 * w.p0.x, 1e-9);
                EXPECT_NEAR(city::wallTopAt(w, 1.0), 8.0 - 0.3 * w.p1.x, 1e-9);
                continue;
            }
            // Flat tops: each rectangle's top within the tolerance of it.
            const double lo = std::min(w.p0.x, w.p1.x), hi = std::max(w.p0.x, w.p1.x);
            EXPECT_EQ(w.topDrop, 0.0);
            EXPECT_LE(w.ymax, 8.0 - 0.3 * lo + opt.wallTolerance + 1e-9);
            EXPECT_GE(w.ymax, 8.0 - 0.3 * hi - 4.0 * opt.wallTolerance - 1e-9);
        }
        if (sloped)
            EXPECT_EQ(trapezoid, 1u);
        else
            EXPECT_GT(trapezoid, 1u);             // a sloped top takes several rectangles
        EXPECT_EQ(walls[0].wall.sourceFaceCount, 2u); // the group's faces count on its first segment
        EXPECT_EQ(faces, 4u);                 // the trapezoid's two, the neighbour's, the side wall
        EXPECT_EQ(r.mergedGroups, 1u);
        EXPECT_EQ(r.coverage.coveredFaces, 3u);
        EXPECT_EQ(r.coverage.coverRectangles, walls.size());
        EXPECT_LE(r.coverage.maxOutside, opt.wallTolerance + 1e-9);
    }

    const city::ExtractOptions opt;
    city::ExtractResult r;
    detail::ClassifiedFaces f = detail::classifyFaces(s.scene, opt, {}, r);
    const std::vector<uint32_t> weldVertex = detail::weldCorners(s.scene, opt.weldTolerance, f.vertices);
    detail::markCopies(s.scene, opt, f.vertices, f.candidates, r);
    const detail::FaceGroups g = detail::groupFaces(s.scene, opt, f, weldVertex, r);
    // Rectangles lower than minCoverHeight are dropped: then nothing covers the faces.
    city::ExtractOptions tall = opt;
    tall.minCoverHeight = 100;
    city::ExtractResult r2;
    EXPECT_TRUE(detail::coverGroups(s.scene, tall, f, weldVertex, g, r2).empty());
    EXPECT_EQ(count(r2, DiscardReason::NotRectangle), 4u);
}

TEST(ExtractStages, MergeKeepsInputOrderAndDropsDuplicateWalls) {
    auto wall = [](dvec2 p0, dvec2 p1, uint32_t building, uint32_t faces = 1) {
        city::Wall w;
        w.p0 = p0, w.p1 = p1, w.ymin = 0, w.ymax = 3, w.building = building, w.sourceFaceCount = faces;
        return w;
    };
    const dvec2 a(0, 0), b(4, 0), c(8, 0);
    const std::vector<detail::PendingWall> single{{wall(a, b, 0), 0}, {wall(b, c, 0), 3}, {wall(b, a, 1), 5}};
    const std::vector<detail::PendingWall> grouped{
        {wall(a, b + dvec2(1e-4, 0), 2, 2), 1}, // the same wall as face 0's (within 1 mm), facing the same way
        {wall(c, b, 0, 3), 4},                  // face 3's wall reversed, same building
        {wall(c, c + dvec2(0, 4), 0), 6}};
    city::ExtractResult r;
    detail::mergeWalls(single, grouped, {}, r);
    // By first face: 0, 1 (dropped), 3, 4 (dropped), 5 (a party wall: another building), 6.
    ASSERT_EQ(r.walls.size(), 4u);
    EXPECT_EQ(r.walls[0].p1, b);
    EXPECT_EQ(r.walls[1].p1, c);
    EXPECT_EQ(r.walls[2].building, 1u);
    EXPECT_EQ(r.walls[3].p1, c + dvec2(0, 4));
    EXPECT_EQ(count(r, DiscardReason::Duplicate), 5u); // counted in the dropped walls' faces
    EXPECT_EQ(r.keptFaces, 4u);
    EXPECT_NEAR(r.coverage.segmentArea, -24.0, 1e-3); // the earlier stages added the dropped walls' area
    EXPECT_NEAR(r.coverage.coveredArea, -24.0, 1e-3);

    city::ExtractOptions keepReversed;
    keepReversed.reversedCopyInBuildingIsDuplicate = false;
    city::ExtractResult r2;
    detail::mergeWalls(single, grouped, keepReversed, r2);
    EXPECT_EQ(r2.walls.size(), 5u);
    EXPECT_EQ(count(r2, DiscardReason::Duplicate), 2u);
}

// The stages run by hand give exactly what extractWalls gives: the same walls, bit for bit, the same
// discards and coverage.
TEST(ExtractStages, StagesInOrderAreExtractWalls) {
    city::SceneSpec spec;
    spec.kind = city::SceneKind::City;
    spec.blocks = 2;
    spec.seed = 5;
    spec.gableShare = 0.5;
    spec.kinkShare = 0.3;
    const city::InputScene scene = city::generateScene(spec);
    const city::ExtractOptions opt;
    const city::ExtractResult whole = city::extractWalls(scene, opt);

    city::ExtractResult r;
    r.inputFaces = scene.faces.size();
    const std::vector<uint8_t> flip = detail::insideOutBuildings(scene, opt, r.flippedBuildings);
    detail::ClassifiedFaces f = detail::classifyFaces(scene, opt, flip, r);
    ASSERT_FALSE(f.candidates.empty());
    const std::vector<uint32_t> weldVertex = detail::weldCorners(scene, opt.weldTolerance, f.vertices);
    detail::markCopies(scene, opt, f.vertices, f.candidates, r);
    const detail::FaceGroups g = detail::groupFaces(scene, opt, f, weldVertex, r);
    const std::vector<detail::PendingWall> grouped = detail::coverGroups(scene, opt, f, weldVertex, g, r);
    detail::mergeWalls(f.single, grouped, opt, r);

    ASSERT_EQ(r.walls.size(), whole.walls.size());
    for (size_t k = 0; k < whole.walls.size(); ++k) {
        const city::Wall &a = r.walls[k], &b = whole.walls[k];
        ASSERT_TRUE(a.p0 == b.p0 && a.p1 == b.p1 && a.ymin == b.ymin && a.ymax == b.ymax && a.sRepeat == b.sRepeat &&
                    a.tRepeat == b.tRepeat && a.sourceTexture == b.sourceTexture && a.building == b.building &&
                    a.sourceFaceCount == b.sourceFaceCount)
            << "wall " << k;
    }
    EXPECT_EQ(r.discarded, whole.discarded);
    EXPECT_EQ(r.keptFaces, whole.keptFaces);
    EXPECT_EQ(r.mergedGroups, whole.mergedGroups);
    EXPECT_EQ(r.mergedTrianglePairs, whole.mergedTrianglePairs);
    EXPECT_EQ(r.coverage.segmentArea, whole.coverage.segmentArea);
    EXPECT_EQ(r.coverage.coveredArea, whole.coverage.coveredArea);
    EXPECT_EQ(r.keptFaces + r.discardedTotal(), r.inputFaces);
    EXPECT_GT(whole.coverage.coveredFaces, 0u); // the gables went through grouping and covering
}

} // namespace
