// The input's own surface kinds (InputFace::surface, from CityJSON / CityGML semantics) in wall extraction,
// on hand-built scenes: Roof and Ground faces are never walls, a Wall face may lean up to the angle
// tolerance, Unknown faces keep the normal's rules.
#include "city/batch_bake.h"
#include "city/terrain_builder.h"
#include "city/wall_extractor.h"

#include "../common/box_scene.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace {

using city::DiscardReason;
using city::SurfaceKind;
using glm::dvec3;

// One quad of its own four corners, in building 0.
void addQuad(city::InputScene& s, const dvec3 (&p)[4], SurfaceKind kind) {
    city::InputFace f;
    f.firstCorner = uint32_t(s.cornerVertex.size());
    f.cornerCount = 4;
    f.surface = kind;
    for (const dvec3& v : p) {
        s.cornerVertex.push_back(uint32_t(s.vertices.size()));
        s.vertices.push_back(v);
    }
    s.faces.push_back(f);
    s.buildingCount = std::max(s.buildingCount, 1u);
}

// A 10 m wide, 6 m high quad facing -Z whose top leans `lean` metres towards -Z (3 degrees for 0.314).
void addLeaningWall(city::InputScene& s, double lean, SurfaceKind kind) {
    addQuad(s, {{0, 0, 0}, {0, 6, -lean}, {10, 6, -lean}, {10, 0, 0}}, kind);
}

uint64_t count(const city::ExtractResult& r, DiscardReason why) {
    return r.discarded[size_t(why)];
}

TEST(SurfaceKind, RoofAndGroundFacesAreNeverWallsAndCountedByReason) {
    city::InputScene s;
    city::test::addBox(s, 0, 0, 10, 10, 0, 20); // faces 0-3 walls, 4 roof, 5 floor
    s.faces[4].surface = SurfaceKind::Roof;
    s.faces[5].surface = SurfaceKind::Ground;
    // Vertical quads the input calls a roof and the ground: not walls, whatever their normal says.
    addQuad(s, {{20, 0, 0}, {20, 5, 0}, {30, 5, 0}, {30, 0, 0}}, SurfaceKind::Roof);
    addQuad(s, {{40, 0, 0}, {40, 5, 0}, {50, 5, 0}, {50, 0, 0}}, SurfaceKind::Ground);
    const city::ExtractResult r = city::extractWalls(s);
    EXPECT_EQ(r.walls.size(), 4u);
    EXPECT_EQ(count(r, DiscardReason::RoofSurface), 2u);
    EXPECT_EQ(count(r, DiscardReason::GroundSurface), 2u);
    EXPECT_EQ(count(r, DiscardReason::NotVertical), 0u);
    EXPECT_EQ(r.keptFaces + r.discardedTotal(), r.inputFaces);
    EXPECT_DOUBLE_EQ(r.coverage.inputWallArea,
                     4 * 10.0 * 20.0); // the roof-kind vertical quad is no wall area

    // The bake report names the reasons.
    city::BakeReport report;
    report.discarded = r.discarded;
    const nlohmann::json j = nlohmann::json::parse(city::reportJson(report));
    EXPECT_EQ(j["discarded"]["roof_surface"], 2);
    EXPECT_EQ(j["discarded"]["ground_surface"], 2);
}

TEST(SurfaceKind, AWallFaceLeaningWithinTheAngleToleranceIsAWallOnItsOwn) {
    city::ExtractOptions o;
    o.mergeCoplanarFaces = false; // no group covering: only faces that are walls on their own
    for (SurfaceKind kind : {SurfaceKind::Unknown, SurfaceKind::Wall}) {
        city::InputScene s;
        addLeaningWall(s, 0.314, kind); // 3 degrees: beyond the vertical tolerance, within 6 degrees
        const city::ExtractResult r = city::extractWalls(s, o);
        if (kind == SurfaceKind::Unknown) {
            EXPECT_TRUE(r.walls.empty()); // today's rule: leaning faces become walls only as groups
            EXPECT_EQ(count(r, DiscardReason::NotRectangle), 1u);
            continue;
        }
        ASSERT_EQ(r.walls.size(), 1u);
        const city::Wall& w = r.walls[0];
        EXPECT_EQ(w.p0, glm::dvec2(10, 0)); // the bottom edge, outward normal (-(p1-p0).z, (p1-p0).x) = -Z
        EXPECT_EQ(w.p1, glm::dvec2(0, 0));
        EXPECT_EQ(w.ymin, 0.0);
        EXPECT_EQ(w.ymax, 6.0);
        EXPECT_EQ(r.coverage.coveredFaces, 0u); // a rectangle, not a covered group
    }
}

TEST(SurfaceKind, AWallFaceLeaningBeyondTheAngleToleranceIsNoWall) {
    city::InputScene s;
    addLeaningWall(s, 6 * std::tan(30.0 * M_PI / 180.0), SurfaceKind::Wall);
    const city::ExtractResult r = city::extractWalls(s);
    EXPECT_TRUE(r.walls.empty());
    EXPECT_EQ(count(r, DiscardReason::NotVertical), 1u);
}

TEST(SurfaceKind, ALeaningWallTrianglePairMergesIntoOneWall) {
    city::ExtractOptions o;
    o.mergeCoplanarFaces = false;
    city::InputScene s;
    const dvec3 a{0, 0, 0}, b{0, 6, -0.314}, c{10, 6, -0.314}, d{10, 0, 0};
    const dvec3 corners[2][3] = {{a, b, c}, {a, c, d}};
    for (const auto& t : corners) {
        city::InputFace f;
        f.firstCorner = uint32_t(s.cornerVertex.size());
        f.cornerCount = 3;
        f.surface = SurfaceKind::Wall;
        for (const dvec3& v : t) {
            s.cornerVertex.push_back(uint32_t(s.vertices.size()));
            s.vertices.push_back(v);
        }
        s.faces.push_back(f);
    }
    s.buildingCount = 1;
    const city::ExtractResult r = city::extractWalls(s, o);
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_EQ(r.mergedTrianglePairs, 1u);
    EXPECT_EQ(r.walls[0].sourceFaceCount, 2u);
}

TEST(SurfaceKind, GroundFacesGiveTheBaseAndRoofFacesNever) {
    // A floor wound upwards (its normal says roof) that the input calls Ground sets the building's base;
    // a downward face the input calls Roof (an overhang's underside) does not.
    city::InputScene s;
    city::test::addBox(s, 0, 0, 10, 10, 5, 20);
    addQuad(s, {{0, 2, 0}, {0, 2, 10}, {10, 2, 10}, {10, 2, 0}}, SurfaceKind::Ground); // 3 m below the walls
    city::test::addBox(s, 30, 0, 40, 10, 5, 20);
    addQuad(s, {{30, 1, 0}, {40, 1, 0}, {40, 1, 10}, {30, 1, 10}},
            SurfaceKind::Roof); // faces down, 4 m below
    s.faces.back().building = 1;
    const city::ExtractResult r = city::extractWalls(s);
    city::TerrainOptions o;
    const std::vector<city::TerrainSample> samples = city::terrainSamples(s, r.walls, {0, 0, 0}, o);
    double lowestNearFirst = 1e9, lowestNearSecond = 1e9;
    for (const city::TerrainSample& t : samples)
        (t.x < 20 ? lowestNearFirst : lowestNearSecond) =
            std::min(t.x < 20 ? lowestNearFirst : lowestNearSecond, t.y);
    EXPECT_EQ(lowestNearFirst, 2.0);
    EXPECT_EQ(lowestNearSecond, 5.0);
}

} // namespace
