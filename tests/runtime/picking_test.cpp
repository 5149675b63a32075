// Building identity on screen (issue 13): a city baked from named buildings, rendered offscreen, picked at
// pixels whose building is known from the geometry alone; the pick reports what the resolve pass shaded.
#include "city/bake.h"
#include "city/baked_io.h"
#include "city/column_renderer.h"
#include "city/error.h"
#include "city/gl_context.h"
#include "city/input_readers.h"
#include "city/picking.h"
#include "city/player.h"
#include "city/render_target.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

namespace city {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 320, kHeight = 180;
constexpr double kEye = 1.7;

struct NamedBox {
    const char* name;
    double x0, z0, x1, z1, height;
};

// Looking along +X from (0, 1.7, 0) (yaw 0: +Z is to the right): "Linkes Haus" left of the view axis,
// "Rechtes Haus" right of it, "Hinterhaus" behind the left one and taller, so it shows above it.
const NamedBox kBoxes[] = {
    {"Linkes Haus", 20, -12, 30, -2, 10},
    {"Rechtes Haus", 20, 2, 30, 12, 14},
    {"Hinterhaus", 40, -12, 50, -2, 30},
};

// The boxes as an OBJ: one `o` object each, walls wound counter-clockwise seen from outside, roof, floor.
std::string boxesObj() {
    std::ostringstream s;
    s.precision(17);
    int base = 1;
    for (const NamedBox& b : kBoxes) {
        s << "o " << b.name << "\n";
        for (double y : {0.0, b.height})
            s << "v " << b.x0 << ' ' << y << ' ' << b.z0 << "\nv " << b.x1 << ' ' << y << ' ' << b.z0
              << "\nv " << b.x1 << ' ' << y << ' ' << b.z1 << "\nv " << b.x0 << ' ' << y << ' ' << b.z1
              << "\n";
        const int faces[6][4] = {{0, 4, 5, 1}, {1, 5, 6, 2}, {2, 6, 7, 3},
                                 {3, 7, 4, 0}, {4, 7, 6, 5}, {0, 1, 2, 3}};
        for (const auto& f : faces)
            s << "f " << base + f[0] << ' ' << base + f[1] << ' ' << base + f[2] << ' ' << base + f[3]
              << "\n";
        base += 8;
    }
    return s.str();
}

// The pixel (top-left origin) where world point (x, y, z) appears, from the camera conventions alone
// (README: vertical field of view 60 degrees, aspect from the image).
std::array<int, 2> pixelOf(double x, double y, double z, double eye = kEye) {
    const double tanY = std::tan(30.0 * M_PI / 180.0), tanX = tanY * double(kWidth) / double(kHeight);
    const double sx = kWidth / 2.0 + (z / x) / tanX * (kWidth / 2.0);
    const double sy = kHeight / 2.0 - ((y - eye) / x) / tanY * (kHeight / 2.0);
    return {int(std::floor(sx)), int(std::floor(sy))};
}

CameraPose street() {
    CameraPose p;
    p.position = {0, kEye, 0};
    p.yawDegrees = 0;
    p.pitchDegrees = 0;
    return p;
}

// Bakes the boxes into a folder of the running test's own (ctest runs each test in a process of its own,
// side by side).
fs::path bakeBoxes() {
    const fs::path work = fs::path(CITY_BINARY_DIR) / "picking_test" /
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(work);
    fs::create_directories(work);
    std::ofstream(work / "named.obj") << boxesObj();
    BakeReport report;
    writeBakedCity(bakeScene(readInput(work / "named.obj"), BakeOptions{}, report), work / "baked",
                   TextureFileFormat::Binary);
    return work / "baked";
}

class Picking : public ::testing::Test {
  protected:
    void SetUp() override { baked_ = bakeBoxes(); }
    fs::path baked_;
};

// Through the player as cityplay --pick runs it: top-left pixel coordinates, JSON out.
nlohmann::json pickThroughPlayer(const fs::path& baked, std::array<int, 2> pixel,
                                 Pipeline pipeline = Pipeline::Geometry, double eye = kEye) {
    PlayerSettings settings;
    settings.baked = baked;
    settings.offscreen = true;
    settings.size = {kWidth, kHeight};
    settings.camera = glm::dvec3(street().position.x, eye, street().position.z);
    settings.yawDegrees = 0;
    settings.pitchDegrees = 0;
    settings.pick = pixel;
    settings.renderer.pipeline = pipeline;
    return nlohmann::json::parse(runOffscreen(settings).pickJson);
}

TEST_F(Picking, NamedBuildingsPickedAtPixelsKnownFromGeometry) {
    struct Case {
        std::array<int, 2> pixel;
        const char* cls;
        const char* building; // nullptr: none
    };
    const Case cases[] = {
        {pixelOf(20, 5, -7), "wall", "Linkes Haus"}, // the middle of its front wall
        {pixelOf(20, 5, 7), "wall", "Rechtes Haus"},
        {pixelOf(20, 0.5, 7), "wall",
         "Rechtes Haus"}, // low on the wall (a shop: the class is not the building)
        {pixelOf(20, 12, -4), "wall", "Hinterhaus"},  // over the left house's top: the one behind
        {pixelOf(20, 6, -4), "wall", "Linkes Haus"},  // the same column lower: the front one
        {pixelOf(20, 10, 0), "sky", nullptr},         // the gap between the houses, up
        {pixelOf(5, 0, 0), "ground", nullptr},        // and down
        {{pixelOf(20, 5, -7)[0], 2}, "sky", nullptr}, // top row over the 10 m house: y counts from the top
        {{pixelOf(20, 5, 7)[0], 2}, "wall", "Rechtes Haus"}, // the 14 m one fills its column's top
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(std::to_string(c.pixel[0]) + "," + std::to_string(c.pixel[1]));
        const nlohmann::json j = pickThroughPlayer(baked_, c.pixel);
        EXPECT_EQ(j["pixel"], nlohmann::json::array({c.pixel[0], c.pixel[1]}));
        const std::string cls = j["class"];
        if (std::string(c.cls) == "wall") {
            EXPECT_TRUE(cls == "wall" || cls == "shop") << cls; // walls near the ground get shop textures
        } else {
            EXPECT_EQ(cls, c.cls);
        }
        if (c.building == nullptr) {
            EXPECT_TRUE(j["building"].is_null()) << j.dump();
        } else {
            ASSERT_TRUE(j["building"].is_object()) << j.dump();
            EXPECT_EQ(j["building"]["id"], c.building) << j.dump();
            EXPECT_EQ(j["building"]["file"], "named.obj");
            EXPECT_EQ(kBoxes[j["building"]["index"].get<int>()].name, std::string(c.building));
        }
    }
    // The compute pipeline resolves the same way.
    EXPECT_EQ(pickThroughPlayer(baked_, pixelOf(20, 5, 7), Pipeline::Compute)["building"]["id"],
              "Rechtes Haus");
}

// Exact: along a row crossing all three houses, each pick's class is the colour the class view shows at that
// pixel, and its building is the one whose wall spans that direction.
TEST_F(Picking, EveryPickIsWhatThePixelShows) {
    OffscreenContext context;
    const BakedCity city = readBakedCity(baked_);
    ColumnRenderer renderer(city);
    RenderTarget target(kWidth, kHeight);
    target.bind();
    renderer.render(street(), {kWidth, kHeight}, Shading::Classes);
    const ImageRGBA8 image = target.readColor();
    const uint32_t colours[] = {CITY_COLOR_GROUND, CITY_COLOR_WALL, CITY_COLOR_SHOP, CITY_COLOR_CEILING,
                                CITY_COLOR_SKY};
    for (int row : {2, pixelOf(20, 11, 0)[1], pixelOf(20, 5, 0)[1], kHeight - 3}) {
        for (int x = 0; x < kWidth; x += 4) {
            SCOPED_TRACE(std::to_string(x) + "," + std::to_string(row));
            target.bind();
            const FrameStats stats = renderer.render(street(), {kWidth, kHeight}, Shading::Classes, false,
                                                     std::array<int, 2>{x, kHeight - 1 - row});
            ASSERT_TRUE(stats.picked);
            const uint32_t cls = stats.picked->spanClass();
            ASSERT_LE(cls, uint32_t(CITY_CLASS_SKY));
            EXPECT_EQ(image.rgb(x, row), colours[cls]) << spanClassName(cls);
            const std::optional<uint32_t> building = buildingOfSpan(city, stats.picked->info);
            EXPECT_EQ(building.has_value(),
                      cls == CITY_CLASS_WALL || cls == CITY_CLASS_SHOP || cls == CITY_CLASS_CEILING);
            if (building && cls != CITY_CLASS_CEILING) {
                // The pixel's direction z / x at the wall's segment: inside that building's z range there.
                const Segment s = readSegment(city.segments, stats.picked->id());
                const NamedBox& box = kBoxes[*building];
                EXPECT_GE(std::min(s.z0, s.z1) + city.manifest.origin[2], box.z0 - 1e-3);
                EXPECT_LE(std::max(s.z0, s.z1) + city.manifest.origin[2], box.z1 + 1e-3);
            }
        }
    }
}

TEST(PickingMap, SpanClassesMapToBuildings) {
    BakedCity city;
    city.manifest.segmentCount = 2;
    city.segments = {6, 1, 4, std::vector<uint32_t>(24, 0)};
    Segment s;
    s.building = 1;
    writeSegment(city.segments, 1, s);
    city.buildingFiles = {"f.obj"};
    city.buildings.resize(2);
    city.buildings[1].id = "zwei";
    city.buildings[1].height = 21.5;
    city.buildings[1].year = 1901;
    const auto info = [](uint32_t cls, uint32_t id) { return cls << 24 | id; };
    EXPECT_EQ(buildingOfSpan(city, info(CITY_CLASS_WALL, 1)), 1u);
    EXPECT_EQ(buildingOfSpan(city, info(CITY_CLASS_SHOP, 1)), 1u);
    EXPECT_EQ(buildingOfSpan(city, info(CITY_CLASS_CEILING, 1)), 1u); // a lid belongs to its walls' building
    EXPECT_EQ(buildingOfSpan(city, info(CITY_CLASS_WALL, 0)), 0u);
    EXPECT_FALSE(buildingOfSpan(city, info(CITY_CLASS_GROUND, 0)));
    EXPECT_FALSE(buildingOfSpan(city, info(CITY_CLASS_SKY, 0)));
    EXPECT_FALSE(buildingOfSpan(city, info(CITY_CLASS_WALL, 2))) << "past the segments";
    EXPECT_EQ(
        pickJson(city, 3, 4, PickedSpan{info(CITY_CLASS_SHOP, 1), true}),
        R"({"pixel":[3,4],"class":"shop","building":{"index":1,"id":"zwei","file":"f.obj","height":21.5,"year":1901}})");
    EXPECT_EQ(pickJson(city, 0, 0, PickedSpan{info(CITY_CLASS_SKY, 0), false}),
              R"({"pixel":[0,0],"class":"sky","building":null})");
    EXPECT_EQ(pickNote(city, PickedSpan{info(CITY_CLASS_WALL, 1), true}),
              "building zwei (f.obj), 21.5 m, 1901");
    EXPECT_EQ(pickNote(city, PickedSpan{info(CITY_CLASS_GROUND, 0), true}), "ground");
}

TEST(PickingErrors, PixelOutsideTheImageOrQuadsRefused) {
    OffscreenContext context;
    const BakedCity city = readBakedCity(bakeBoxes());
    ColumnRenderer renderer(city);
    RenderTarget target(32, 16);
    target.bind();
    for (const std::array<int, 2> p : {std::array<int, 2>{32, 0}, {0, 16}, {-1, 3}}) {
        try {
            renderer.render(street(), {32, 16}, Shading::Classes, false, p);
            ADD_FAILURE() << "accepted pixel " << p[0] << "," << p[1];
        } catch (const Error& e) {
            EXPECT_EQ(int(e.code()), int(ExitCode::Usage));
            EXPECT_NE(std::string(e.what()).find("outside the 32x16 image"), std::string::npos) << e.what();
        }
    }
    ColumnRendererOptions quads;
    quads.spanOutput = SpanOutput::Quads;
    ColumnRenderer thesis(city, quads);
    EXPECT_THROW(thesis.render(street(), {32, 16}, Shading::Classes, false, std::array<int, 2>{1, 1}), Error);
}

// From 20 m up (pitch 0, along +X) the two front houses show their roofs (format v3 roof triangles):
// a roof pixel names the building its triangle came from.
TEST_F(Picking, RoofPixelsNameTheirBuilding) {
    const double eye = 20;
    for (const auto& [x, z, height, name] : {std::tuple{25.0, 7.0, 14.0, "Rechtes Haus"},
                                             std::tuple{25.0, -7.0, 10.0, "Linkes Haus"}}) {
        const std::array<int, 2> pixel = pixelOf(x, height, z, eye);
        SCOPED_TRACE(std::string(name) + " at " + std::to_string(pixel[0]) + "," + std::to_string(pixel[1]));
        const nlohmann::json j = pickThroughPlayer(baked_, pixel, Pipeline::Geometry, eye);
        EXPECT_EQ(j["class"], "roof") << j.dump();
        ASSERT_TRUE(j["building"].is_object()) << j.dump();
        EXPECT_EQ(j["building"]["id"], name) << j.dump();
    }
}

} // namespace
} // namespace city
