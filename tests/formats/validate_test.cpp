// validateBakedCity on cities in memory: each rule has a case that breaks only that rule.
#include "test_city.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace city;
using namespace city::test;

namespace {

void expectInvalid(const BakedCity& city, const std::string& substring) {
    expectError([&] { validateBakedCity(city, "city-under-test"); }, ExitCode::Input, substring);
    try {
        validateBakedCity(city, "city-under-test");
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("city-under-test: ", 0), 0u) << e.what(); // names the source
    }
}

void setSegment(BakedCity& city, uint32_t id, const std::function<void(Segment&)>& change) {
    Segment s = readSegment(city.segments, id);
    change(s);
    writeSegment(city.segments, id, s);
}

} // namespace

TEST(FormatsValidate, SmallCityIsValid) { EXPECT_NO_THROW(validateBakedCity(smallCity(), "small")); }

TEST(FormatsValidate, EmptyCellsAndEmptySceneAreValid) {
    // A cell with count 0 may point at the end of the list texture.
    BakedCity city = smallCity();
    city.grid.texels[4 * 2] = packCell(0, uint32_t(city.manifest.listEntryCount));
    EXPECT_NO_THROW(validateBakedCity(city, "x"));
    const BakedCity empty = buildCity(2, 2, {}, {{}, {}, {}, {}});
    EXPECT_NO_THROW(validateBakedCity(empty, "empty"));
    EXPECT_EQ(empty.segments.width, 3u); // textures for zero entries still hold one (zero) element
}

TEST(FormatsValidate, CellRangeOutsideLists) {
    BakedCity city = smallCity(); // 9 list entries
    city.grid.texels[4 * 2] = packCell(1, 9);
    expectInvalid(city, "cell (1,1): list range 9+1 outside the 9 list entries");
    city.grid.texels[4 * 2] = packCell(0, 10);
    expectInvalid(city, "cell (1,1): list range 10+0");
    city.grid.texels[4 * 2] = packCell(255, 0xFFFFFF); // a long list whose count entry is past the end
    expectInvalid(city, "cell (1,1): its count entry 16777215 is outside the 9 list entries");
}

// A long list (gpu_layout.h "grid"): 255 in the grid, the count as the list's first entry.
TEST(FormatsValidate, LongListRules) {
    std::vector<Segment> segments(300);
    for (uint32_t s = 0; s < 300; ++s)
        segments[s] = {float(s) * 0.01f, 0, float(s) * 0.01f + 0.005f, 1, 0, 4, 1, 1, 0, 0};
    std::vector<uint32_t> all(300);
    for (uint32_t s = 0; s < 300; ++s)
        all[s] = s;
    const BakedCity valid = buildCity(2, 1, segments, {all, {7}}); // entries: 300, 0..299, 7
    ASSERT_EQ(valid.manifest.listEntryCount, 302u);
    EXPECT_NO_THROW(validateBakedCity(valid, "long"));

    BakedCity city = valid;
    city.lists.texels[0] = 254; // a count a short list could have held
    expectInvalid(city, "cell (0,0): count entry 0 holds 254, below 255");
    city = valid;
    city.lists.texels[0] = 302; // past the last entry
    expectInvalid(city, "cell (0,0): list range 1+302 outside the 302 list entries");
    city = valid;
    city.grid.texels[1 * 2] = packCell(2, 0); // the second cell's list starts at the first one's count
    expectInvalid(city, "cell (1,0): its list includes entry 0, another cell's count");
    city = valid;
    city.manifest.maxSegmentsPerCell = 255; // the fullest cell's true count, not the grid's 255
    expectInvalid(city, "maxSegmentsPerCell is 255 but the fullest cell holds 300");
}

TEST(FormatsValidate, ListEntryNamesMissingSegment) {
    BakedCity city = smallCity(); // 4 segments
    city.lists.texels[3] = 4;
    expectInvalid(city, "list entry 3 names segment 4, but there are 4");
    city.lists.texels[3] = 1u << 24 | 1u; // high 8 bits set
    expectInvalid(city, "high 8 bits set");
}

TEST(FormatsValidate, ListPaddingMustBeZero) {
    BakedCity city = buildCity(1, 1, {{0, 0, 1, 0, 0, 1, 1, 1, 0, 0}}, {{0}});
    ASSERT_EQ(city.lists.texels.size(), 1u);
    city.manifest.listEntryCount = 0;
    city.grid.texels[0] = packCell(0, 0);
    city.grid.texels[1] = 0;
    city.manifest.maxSegmentsPerCell = 0;
    city.lists.texels[0] = 7;
    expectInvalid(city, "list entry 0 is padding");
    city.lists.texels[0] = 0;
    EXPECT_NO_THROW(validateBakedCity(city, "x"));
}

TEST(FormatsValidate, SegmentValues) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    struct Case {
        std::function<void(Segment&)> change;
        std::string message;
    };
    const std::vector<Case> cases = {
        {[&](Segment& s) { s.x0 = nan; }, "segment 1 x0 is not finite"},
        {[&](Segment& s) { s.z1 = -inf; }, "segment 1 z1 is not finite"},
        {[&](Segment& s) { s.tRepeat = inf; }, "segment 1 tRepeat is not finite"},
        {[&](Segment& s) { s.ymin = 12.5f; }, "segment 1: ymin > ymax"},
        {[&](Segment& s) { s.ymax = 13; }, "above tallestWall"},
        {[&](Segment& s) { s.textureLayer = CITY_FACADE_TEXTURES; }, "texture layer 20 out of range (facade"},
        {[&](Segment& s) {
             s.flags = CITY_FLAG_SHOP;
             s.textureLayer = CITY_SHOP_TEXTURES;
         },
         "texture layer 20 out of range (shop"},
        {[&](Segment& s) { s.flags = 2; }, "unknown flags (2)"},
    };
    for (const Case& c : cases) {
        BakedCity city = smallCity();
        setSegment(city, 1, c.change);
        expectInvalid(city, c.message);
    }
    BakedCity city = smallCity();
    // v5: texel 2 A is the sloped top's drop: at most the wall's height (segment 1: 0 to 12.25 m), finite.
    city.segments.texels[1 * 12 + 11] = floatBits(12.5f);
    expectInvalid(city, "segment 1: top drop 12.500000 is not finite or exceeds its height 12.250000");
    city.segments.texels[1 * 12 + 11] = floatBits(-12.5f);
    expectInvalid(city, "segment 1: top drop -12.500000");
    city.segments.texels[1 * 12 + 11] = floatBits(std::numeric_limits<float>::infinity());
    expectInvalid(city, "segment 1: top drop inf");
    city.segments.texels[1 * 12 + 11] = floatBits(-12.25f); // a pointed end: valid
    validateBakedCity(city, "city-under-test");
    city = smallCity();
    city.segments.texels[1 * 12 + 10] = 3; // texel 2, channel B of segment 1: its building (v3)
    expectInvalid(city, "segment 1: building 3 past the building table (3 buildings)");
}

TEST(FormatsValidate, CellHeights) {
    BakedCity city = smallCity();
    city.grid.texels[1 * 2 + 1] = floatBits(std::numeric_limits<float>::quiet_NaN());
    expectInvalid(city, "cell (1,0) height is not finite");
    city.grid.texels[1 * 2 + 1] = floatBits(12.0f); // segment 1 in it reaches 12.25
    expectInvalid(city, "cell (1,0): height 12.000000 below its segment's top 12.250000");
}

TEST(FormatsValidate, MaxSegmentsPerCellMustMatch) {
    BakedCity city = smallCity();
    city.manifest.maxSegmentsPerCell = 3;
    expectInvalid(city, "maxSegmentsPerCell is 3 but the fullest cell holds 2");
    city.manifest.maxSegmentsPerCell = CITY_MAX_LIST_ENTRIES + 1;
    expectInvalid(city, "maxSegmentsPerCell 16777217 exceeds 16777216");
}

TEST(FormatsValidate, TextureSizesFollowTheManifest) {
    BakedCity city = smallCity();
    city.grid.channels = 4;
    expectInvalid(city, "grid texture is 3x2x4, the manifest's counts need 3x2x2");
    city = smallCity();
    city.lists.texels.pop_back();
    expectInvalid(city, "lists texture holds 8 values");
    city = smallCity();
    city.manifest.segmentCount = 5;
    expectInvalid(city, "segments texture is 12x1x4, the manifest's counts need 15x1x4");
}

TEST(FormatsValidate, ManifestValues) {
    BakedCity city = smallCity();
    city.manifest.formatVersion = 7;
    expectInvalid(city, "file v7, this program supports v6: re-bake");
    city.manifest.formatVersion = 3; // v3 stored counts of 255 in the grid
    expectInvalid(city, "file v3, this program supports v6: re-bake");
    city = smallCity();
    city.manifest.origin[2] = std::numeric_limits<double>::infinity();
    expectInvalid(city, "origin[2] is not finite");
    city = smallCity();
    city.manifest.grid.cellSize = 0;
    expectInvalid(city, "grid.cellSize must be positive");
    city = smallCity();
    city.manifest.sceneMin[1] = 100;
    expectInvalid(city, "scene bounds min > max on axis 1");
}

TEST(FormatsValidate, WriterRefusesInvalidCity) {
    BakedCity city = smallCity();
    city.lists.texels[0] = 99;
    const auto folder = freshFolder() / "baked";
    expectError([&] { writeBakedCity(city, folder, TextureFileFormat::Binary); }, ExitCode::Runtime,
                "list entry 0 names segment 99");
    EXPECT_FALSE(std::filesystem::exists(folder));
    EXPECT_TRUE(std::filesystem::is_empty(folder.parent_path()));
}

TEST(FormatsValidate, TerrainValues) {
    BakedCity city = smallCity();
    city.terrain.texels[5] = floatBits(std::numeric_limits<float>::quiet_NaN());
    expectInvalid(city, "terrain sample (2,1) height nan is not finite");
    city = smallCity();
    city.terrain.texels[3] = floatBits(-0.25f); // groundHeight is 0: it must stay the lowest ground
    expectInvalid(city, "terrain sample (0,1) height -0.250000 below groundHeight 0.000000");
    city.manifest.groundHeight = -0.25f;
    EXPECT_NO_THROW(validateBakedCity(city, "x"));
    city = smallCity();
    city.manifest.terrain.cellSize = 0;
    expectInvalid(city, "terrain.cellSize must be positive");
    city = smallCity();
    city.manifest.terrain.originX = std::numeric_limits<float>::infinity();
    expectInvalid(city, "terrain.originX is not finite");
    city = smallCity();
    city.manifest.terrain.samplesX = 2; // the texture is 3x2
    expectInvalid(city, "terrain texture is 3x2x1, the manifest's counts need 2x2x1");
    city = smallCity();
    city.terrain.texels.pop_back();
    expectInvalid(city, "terrain texture holds 5 values");
}

TEST(FormatsTerrain, HeightIsBilinearBetweenSamplesAndClampedOutside) {
    const BakedCity city = smallCity(); // samples at x = -1.5, 3, 7.5 and z = -2.25, 2.25
    const TerrainSpec& t = city.manifest.terrain;
    const auto at = [&](double x, double z) { return terrainHeightAt(t, city.terrain, x, z); };
    EXPECT_FLOAT_EQ(at(-1.5, -2.25), 0.0f);
    EXPECT_FLOAT_EQ(at(3, -2.25), 0.5f);
    EXPECT_FLOAT_EQ(at(7.5, 2.25), 6.125f);
    EXPECT_FLOAT_EQ(at(0.75, -2.25), 0.25f);           // halfway along x
    EXPECT_FLOAT_EQ(at(-1.5, 0.0), 1.0f);              // halfway along z: (0 + 2) / 2
    EXPECT_FLOAT_EQ(at(0.75, 0.0), (0 + 0.5f + 2 + 3.5f) / 4); // the middle of a cell
    EXPECT_FLOAT_EQ(at(-100, -100), 0.0f);             // clamped to the nearest edge
    EXPECT_FLOAT_EQ(at(100, 100), 6.125f);
    EXPECT_FLOAT_EQ(at(100, -2.25), 1.25f);
    const Texture flat{1, 1, 1, {floatBits(7.5f)}};
    EXPECT_FLOAT_EQ(terrainHeightAt({0, 0, 1, 1, 1}, flat, 1e6, -1e6), 7.5f);
}

// Format v3 roofs: each rule broken alone.
TEST(FormatsValidate, RoofedCityIsValid) { EXPECT_NO_THROW(validateBakedCity(roofedCity(), "roofed")); }

TEST(FormatsValidate, RoofRules) {
    const auto changed = [](const std::function<void(RoofTriangle&)>& change) {
        BakedCity city = roofedCity();
        RoofTriangle r = readRoof(city.roofs, 0);
        change(r);
        r.top = std::max({r.ay, r.by, r.cy}); // a lone triangle: its polygon's top is its own
        writeRoof(city.roofs, 0, r);
        return city;
    };
    expectInvalid(changed([](RoofTriangle& r) { std::swap(r.bx, r.cx), std::swap(r.bz, r.cz); }),
                  "roof triangle 0 is not counter-clockwise seen from above");
    expectInvalid(changed([](RoofTriangle& r) { r.cx = r.ax, r.cz = r.az; }), "roof triangle 0 is not counter-clockwise");
    expectInvalid(changed([](RoofTriangle& r) { r.ay = std::numeric_limits<float>::quiet_NaN(); }),
                  "roof triangle 0 has a corner that is not finite");
    expectInvalid(changed([](RoofTriangle& r) { r.ay = 13; }), "corner height 13.000000 above tallestWall 12.250000");
    // Raising a corner the cell heights did not account for (within tallestWall) breaks cell (0,1).
    expectInvalid(changed([](RoofTriangle& r) {
                      r.ay = r.ay == 7 ? 12.2f : r.ay;
                      r.by = r.by == 7 ? 12.2f : r.by;
                      r.cy = r.cy == 7 ? 12.2f : r.cy;
                  }),
                  "below its roof's top");
    BakedCity city = roofedCity();
    city.lists.texels[2] = CITY_LIST_ROOF_BIT | 2u;
    expectInvalid(city, "list entry 2 names roof triangle 2, but there are 2");
    city = roofedCity();
    std::swap(city.lists.texels[1], city.lists.texels[2]); // cell (0,0): segment 0, roof 0, segment 3
    expectInvalid(city, "cell (0,0): list entry 2 names a segment after a roof triangle");
    city = roofedCity();
    city.manifest.roofCount = 1;
    expectInvalid(city, "roofs texture is 6x1x4, the manifest's counts need 3x1x4");
}

// Format v6 roof polygons (gpu_layout.h "roofs"): each rule broken alone.
TEST(FormatsValidate, RoofPolygonRules) {
    EXPECT_NO_THROW(validateBakedCity(polygonRoofCity(), "polygon"));
    const auto changed = [](uint32_t id, const std::function<void(RoofTriangle&)>& change) {
        BakedCity city = polygonRoofCity();
        RoofTriangle r = readRoof(city.roofs, id);
        change(r);
        writeRoof(city.roofs, id, r);
        return city;
    };
    expectInvalid(changed(0, [](RoofTriangle& r) { r.fan = 2; }),
                  "roof polygon at triangle 0: fan of 2 more triangles (at most 5, and 1 follow)");
    expectInvalid(changed(1, [](RoofTriangle& r) { r.fan = 1; }),
                  "roof polygon at triangle 0, triangle 1: fan 1 inside another polygon's fan");
    expectInvalid(changed(1, [](RoofTriangle& r) { r.building = 2; }),
                  "roof polygon at triangle 0, triangle 1: building 2, the polygon's is 1");
    expectInvalid(changed(1, [](RoofTriangle& r) { r.ax = 0.5f, r.ay = 7.0f; }),
                  "triangle 1 is not the fan's next triangle");
    expectInvalid(changed(1, [](RoofTriangle& r) { r.cy += 0.5f; }),
                  "triangle 1: corner c 0.500000 m off the plane of the polygon's first triangle");
    expectInvalid(changed(1, [](RoofTriangle& r) { r.top = 1; }),
                  "roof triangle 1: top 1.000000, its polygon's highest corner is 9.250000 (texel 2 A)");
    // A reflex corner between two counter-clockwise triangles: A(0,0) B(3,0) C(1,1) D(0,3).
    BakedCity city = polygonRoofCity();
    RoofTriangle head = readRoof(city.roofs, 0), next = readRoof(city.roofs, 1);
    head.cx = next.bx = 1, head.cz = next.bz = 1, head.cy = next.by = 7.5f;
    next.cx = 0, next.cz = 3, next.cy = 8.5f;
    head.top = next.top = 8.5f;
    writeRoof(city.roofs, 0, head);
    writeRoof(city.roofs, 1, next);
    expectInvalid(city, "roof polygon at triangle 0, triangle 1: the polygon is not convex at corner b");
    // The lists name a polygon by its first triangle only.
    city = polygonRoofCity();
    city.lists.texels[10] = CITY_LIST_ROOF_BIT | 1u; // cell (1,1)'s one entry
    expectInvalid(city, "cell (1,1): list entry 10 names roof triangle 1, which continues the polygon of triangle 0");
    // A cell's height covers the whole polygon, not only its first triangle: in cell (0,1) the first
    // triangle reaches 8.125 m, the second 8.875 m.
    city = polygonRoofCity();
    city.grid.texels[2 * 3 + 1] = floatBits(8.5f);
    expectInvalid(city, "cell (0,1): height 8.500000 below its roof's top 8.875000");
}
