// The ground layout derived from the walls (runtime/src/ground_layout.cpp): points at known distances
// from known walls must get the distance, the street width and the ground class the rule gives.
#include "city/ground_layout.h"
#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

namespace city {
namespace {

using test::Box;

// Two blocks with a 20 m street between them (z from 30 to 50), a 4 m alley east of the north block,
// and open land south of the south block.
BakedCity streetCity()
{
    return test::makeCity(test::boxWalls({
                              {0, 0, 40, 30, 20},   // south block
                              {0, 50, 40, 80, 20},  // north block
                              {44, 50, 84, 80, 20}, // east of the north block: a 4 m alley at x 40..44
                          }),
                          4.0f);
}

TEST(GroundLayoutTest, StreetBetweenTwoFacades)
{
    const BakedCity city = streetCity();
    const GroundLayout layout = makeGroundLayout(city);
    EXPECT_FLOAT_EQ(layout.texel, 1.0f); // a small city: 1 m texels
    for (float x : {12.3f, 20.0f, 27.7f}) {
        for (float z : {31.0f, 34.0f, 38.2f, 41.9f, 47.0f, 49.2f}) {
            const GroundSample s = sampleGroundLayout(layout, x, z);
            const float wall = std::min(z - 30.0f, 50.0f - z);
            EXPECT_FALSE(s.open) << x << ", " << z;
            EXPECT_NEAR(s.width, 20.0f, 0.5f) << x << ", " << z;
            EXPECT_NEAR(s.distance, wall, 0.35f) << x << ", " << z;
            EXPECT_NEAR(std::abs(s.centre), std::abs(z - 40.0f), 0.35f) << x << ", " << z;
            // The street runs along x: angle 0 (or pi).
            EXPECT_LT(std::min(s.angle, 3.14159265f - s.angle), 0.05f) << x << ", " << z;
        }
    }
    // pavement: clamp(0.15 * 20, 1.5, 4) = 3 m, then a 0.15 m kerb, then the roadway.
    const auto kind = [&](float z, float along = 1.0f) { return classifyGround(sampleGroundLayout(layout, along, z), along); };
    EXPECT_EQ(kind(31.0f), GroundKind::Pavement);
    EXPECT_EQ(kind(32.5f), GroundKind::Pavement);
    EXPECT_EQ(kind(48.5f), GroundKind::Pavement);
    EXPECT_EQ(kind(35.0f), GroundKind::Roadway);
    EXPECT_EQ(kind(44.0f), GroundKind::Roadway);
    // The centre line is dashed: 3 m of every 6 m, along the street.
    EXPECT_EQ(kind(40.0f, 13.5f), GroundKind::Marking);
    EXPECT_EQ(kind(40.0f, 16.5f), GroundKind::Roadway);
    EXPECT_EQ(kind(40.4f, 13.5f), GroundKind::Roadway);
}

TEST(GroundLayoutTest, KerbSitsWherePavementEnds)
{
    GroundSample s;
    s.open = false;
    s.width = 20;
    for (const auto& [distance, kind] : {std::pair{3.07f, GroundKind::Kerb}, std::pair{2.95f, GroundKind::Pavement},
                                         std::pair{3.2f, GroundKind::Roadway}}) {
        s.distance = distance;
        s.centre = 10.0f - distance; // consistent with the width: far from the centre line
        EXPECT_EQ(classifyGround(s, 0), kind) << distance;
    }
}

TEST(GroundLayoutTest, NarrowAlleyIsPavedThroughout)
{
    const GroundLayout layout = makeGroundLayout(streetCity());
    for (float z : {55.0f, 65.0f, 75.0f}) {
        const GroundSample s = sampleGroundLayout(layout, 42.0f, z);
        EXPECT_FALSE(s.open);
        EXPECT_NEAR(s.width, 4.0f, 0.5f);
        EXPECT_EQ(classifyGround(s, 0), GroundKind::Pavement) << z;
    }
}

TEST(GroundLayoutTest, OpenLandAwayFromBuildings)
{
    // One block alone in a large grid: nothing opposite its walls.
    const BakedCity city = test::makeCity(test::boxWalls({{100, 100, 130, 120, 15}}), 4.0f, GridSpec{0, 0, 4.0f, 60, 60});
    const GroundLayout layout = makeGroundLayout(city);
    const auto at = [&](float x, float z) { return sampleGroundLayout(layout, x, z); };
    for (float d : {1.0f, 3.6f, 12.0f, 40.0f}) {
        const GroundSample s = at(115.0f, 100.0f - d); // south of the south facade
        EXPECT_TRUE(s.open) << d;
        EXPECT_NEAR(s.distance, std::min(d, 63.75f), 0.35f) << d;
    }
    EXPECT_EQ(classifyGround(at(115, 99), 0), GroundKind::Pavement);
    EXPECT_EQ(classifyGround(at(115, 96.3f), 0), GroundKind::Earth);
    EXPECT_EQ(classifyGround(at(115, 88), 0), GroundKind::Grass);
    EXPECT_EQ(classifyGround(at(140, 110), 0), GroundKind::Grass); // 10 m east of the east facade
    EXPECT_TRUE(at(-50, -50).open); // outside the raster: open land
    EXPECT_EQ(classifyGround(at(-50, -50), 0), GroundKind::Grass);
}

TEST(GroundLayoutTest, WholeCityStaysWithinItsBudget)
{
    // The extent of a whole city (1332 x 2133 cells of 8.5 m, 11.3 x 18.1 km) with a street in one corner.
    const BakedCity city = test::makeCity(test::boxWalls({{100, 100, 200, 130, 20}, {100, 146, 200, 180, 20}}), 8.5f,
                                          GridSpec{0, 0, 8.5f, 1332, 2133});
    const GroundLayout layout = makeGroundLayout(city);
    EXPECT_LE(size_t(layout.width) * layout.height, kGroundLayoutMaxTexels);
    EXPECT_LE(layout.rgba.size(), size_t(48) << 20); // bytes
    EXPECT_GE(float(layout.width) * layout.texel, 1332 * 8.5f);
    EXPECT_GE(float(layout.height) * layout.texel, 2133 * 8.5f);
    EXPECT_LT(layout.texel, 4.5f);
    // Coarser texels, the same classes on a 16 m street (pavement 2.4 m).
    const auto at = [&](float z) { return sampleGroundLayout(layout, 150.0f, z); };
    EXPECT_FALSE(at(138).open);
    EXPECT_NEAR(at(138).width, 16.0f, 1.0f);
    EXPECT_EQ(classifyGround(at(131), 0), GroundKind::Pavement);
    EXPECT_EQ(classifyGround(at(135.5f), 0), GroundKind::Roadway);
}

} // namespace
} // namespace city
