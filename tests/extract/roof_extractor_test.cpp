// The roof extractor's choice of faces: which upward faces become roof triangles and which are counted away.
#include "city/roof_extractor.h"

#include "../common/box_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <utility>

namespace {

using city::RoofFaceFate;

// The box's floor (its last face) wound the other way: facing up, as 59,483 floors of whole Linz do.
void turnFloorOver(city::InputScene& s) {
    const city::InputFace& floor = s.faces.back();
    std::reverse(s.cornerVertex.begin() + floor.firstCorner, s.cornerVertex.begin() + floor.firstCorner + floor.cornerCount);
}

uint64_t fate(const city::RoofResult& r, RoofFaceFate f) { return r.faces[size_t(f)]; }

TEST(RoofExtractor, AnUpwardFaceAtItsBuildingsFootIsAFloorTurnedOverNotARoof) {
    city::InputScene s;
    city::test::addBox(s, 0, 0, 10, 10, 0, 12);
    turnFloorOver(s);
    city::test::addBox(s, 20, 0, 30, 10, 5, 9); // on a hill: its foot is 5 m up
    turnFloorOver(s);
    const city::RoofResult r = city::extractRoofs(s, {}, {});
    EXPECT_EQ(fate(r, RoofFaceFate::Floor), 2u);
    EXPECT_EQ(fate(r, RoofFaceFate::Roof), 2u);
    EXPECT_EQ(fate(r, RoofFaceFate::Downward), 0u);
    ASSERT_EQ(r.triangles.size(), 4u); // the two lids, two triangles each
    for (const city::WorldRoofTriangle& t : r.triangles) {
        const double expected = t.a.x < 15 ? 12.0 : 9.0;
        EXPECT_EQ(t.a.y, expected);
        EXPECT_EQ(t.b.y, expected);
        EXPECT_EQ(t.c.y, expected);
    }
    EXPECT_DOUBLE_EQ(r.planArea, 200.0);
}

TEST(RoofExtractor, AFloorTheRightWayUpIsDownwardAndALowRoofStaysARoof) {
    city::InputScene s;
    city::test::addBox(s, 0, 0, 10, 10, 0, 12);                // floor facing down
    city::test::addBox(s, 20, 0, 30, 10, 0, city::kFloorBand + 0.1); // a roof just above the floor band
    const city::RoofResult r = city::extractRoofs(s, {}, {});
    EXPECT_EQ(fate(r, RoofFaceFate::Downward), 2u);
    EXPECT_EQ(fate(r, RoofFaceFate::Floor), 0u);
    EXPECT_EQ(fate(r, RoofFaceFate::Roof), 2u);
    EXPECT_EQ(r.triangles.size(), 4u);
}

TEST(RoofExtractor, ALowTerraceOfATallerBuildingIsARoofNotAFloor) {
    // A 0.4 m terrace beside a 12 m part of the same building (whole Linz, walk pose 449956, 5344705:
    // such a slab drawn as ground showed 5 % of the frame wrong): its top lies within the floor band of the
    // building's lowest corner, but it stands on walls (corners directly below its own), so it is a roof.
    // The tall part's floor, turned over, has nothing below its corners: still a floor.
    city::InputScene s;
    city::test::addBox(s, 0, 0, 10, 10, 0, 12);
    turnFloorOver(s);
    city::test::addBox(s, 10, 0, 20, 10, 0, 0.4, 0);
    const city::RoofResult r = city::extractRoofs(s, {}, {});
    EXPECT_EQ(fate(r, RoofFaceFate::Floor), 1u);
    EXPECT_EQ(fate(r, RoofFaceFate::Roof), 2u); // the tall lid and the terrace
    EXPECT_EQ(fate(r, RoofFaceFate::Downward), 1u); // the terrace's floor, the right way up
    EXPECT_DOUBLE_EQ(r.planArea, 200.0);
}

TEST(RoofExtractor, ALonePlateIsARoofNotAFloor) {
    // A canopy without posts: one upward face is the whole building, its lowest and its highest corner.
    city::InputScene s;
    city::InputFace plate;
    for (const glm::dvec3& p : {glm::dvec3(0, 2.5, 0), glm::dvec3(0, 2.5, 4), glm::dvec3(4, 2.5, 4), glm::dvec3(4, 2.5, 0)}) {
        s.cornerVertex.push_back(uint32_t(s.vertices.size()));
        s.vertices.push_back(p);
        ++plate.cornerCount;
    }
    s.faces.push_back(plate);
    s.buildingCount = 1;
    const city::RoofResult r = city::extractRoofs(s, {}, {});
    EXPECT_EQ(fate(r, RoofFaceFate::Floor), 0u);
    EXPECT_EQ(fate(r, RoofFaceFate::Roof), 1u);
    EXPECT_DOUBLE_EQ(r.planArea, 16.0);
}

TEST(RoofExtractor, TheInputsRoofSurfaceIsKeptWhereverItLies) {
    city::InputScene s;
    city::test::addBox(s, 0, 0, 10, 10, 0, 12);
    turnFloorOver(s);
    s.faces.back().surface = city::SurfaceKind::Roof; // the input says roof: semantics win over the rule
    const city::RoofResult r = city::extractRoofs(s, {}, {});
    EXPECT_EQ(fate(r, RoofFaceFate::Floor), 0u);
    EXPECT_EQ(fate(r, RoofFaceFate::Roof), 2u);
}

} // namespace
