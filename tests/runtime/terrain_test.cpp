// Terrain (issue 5): the ground is the baked height field. On a sloping street the ground rises to the
// buildings' feet (no facade continued down to a ground plane below, no sky), every pixel gets exactly
// one fragment, and a flat height field draws exactly what the ground plane drew.
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/player.h"
#include "city/render_target.h"
#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace city {
namespace {

using test::Box;
using test::pose;

constexpr uint32_t kGround = 0x00FF00, kWall = 0xFFFF00, kSky = 0x00FFFF;

float slope(float x) { return 0.1f * x; } // 10% uphill along +X

// Boxes on both sides of a street along +X (z in [-4, 4]); each stands on the lowest ground under it.
BakedCity slopingStreet()
{
    std::vector<Box> boxes;
    for (int i = 0; i < 4; ++i) {
        const float x = 20.0f + 16.0f * float(i);
        boxes.push_back({x, 4, x + 8, 12, 10});
        boxes.push_back({x, -12, x + 8, -4, 14});
    }
    std::vector<Segment> walls = test::boxWalls(boxes);
    for (size_t k = 0; k < walls.size(); ++k) {
        const Box& b = boxes[k / 4];
        walls[k].ymin = slope(b.x0);
        walls[k].ymax = slope(b.x0) + b.height;
    }
    BakedCity city = test::makeCity(walls, 2.0f);
    city.manifest.terrain = TerrainSpec{-20, -40, 160, 2, 2};
    city.terrain = Texture{2, 2, 1, {floatBits(slope(-20)), floatBits(slope(140)), floatBits(slope(-20)), floatBits(slope(140))}};
    city.manifest.groundHeight = slope(-20);
    return city;
}

struct Frame {
    ImageRGBA8 color;
    uint64_t fragments = 0;
};

Frame render(ColumnRenderer& renderer, const CameraPose& p, int w, int h, Shading shading = Shading::Classes)
{
    RenderTarget target(w, h);
    target.bind();
    renderer.render(p, {w, h}, shading, false);
    return {target.readColor(), target.countFragments()};
}

TEST(TerrainTest, SlopingStreetShowsGroundUnderTheBuildings)
{
    OffscreenContext context;
    const BakedCity city = slopingStreet();
    ColumnRenderer renderer(city);
    const int w = 160, h = 90;
    // Eye 1.7 m above the street at x = 0, looking uphill so the centre column meets the first box's
    // downhill face (x = 20) at z = 8; its foot is at y = 2, above the eye.
    const double yaw = std::atan2(8.0, 20.0) * 180.0 / M_PI;
    const Frame frame = render(renderer, pose(0, slope(0) + 1.7, 0, yaw, 0), w, h);
    EXPECT_EQ(frame.fragments, uint64_t(w) * h);
    const double depth = std::hypot(20.0, 8.0);
    const double ndc = (2.0 - 1.7) / (depth * std::tan(M_PI / 6.0));
    const int foot = int(std::floor((ndc + 1.0) * 0.5 * h + 0.5)); // GL row of the wall's foot
    const int centre = w / 2;
    EXPECT_EQ(frame.color.rgb(centre, h - 1 - (foot + 1)), kWall) << "the wall above its foot";
    for (int row = 0; row < foot - 1; ++row) {
        EXPECT_EQ(frame.color.rgb(centre, h - 1 - row), kGround) << "GL row " << row << ": ground up to the wall's foot";
    }
    // Every column: ground at the bottom, and no sky below a wall or ground pixel.
    for (int x = 0; x < w; ++x) {
        EXPECT_EQ(frame.color.rgb(x, h - 1), kGround) << "column " << x;
        bool sky = false;
        for (int y = h - 1; y >= 0; --y) {
            const uint32_t c = frame.color.rgb(x, y);
            if (c == kSky) {
                sky = true;
            } else if (sky) {
                ADD_FAILURE() << "column " << x << " row " << y << ": something above the sky";
                break;
            }
        }
    }
    // Pitched (exact projection) and downhill, textured: still one fragment per pixel, no black.
    for (const CameraPose& p : {pose(0, 1.7, 0, yaw, 20), pose(90, slope(90) + 1.7, 0, 180, -15), pose(-10, 30, 0, 10, -40)}) {
        for (Shading shading : {Shading::Classes, Shading::Textured}) {
            const Frame f = render(renderer, p, w, h, shading);
            EXPECT_EQ(f.fragments, uint64_t(w) * h);
            size_t black = 0;
            for (int y = 0; y < h; ++y) {
                for (int x = 0; x < w; ++x) {
                    black += f.color.rgb(x, y) == 0 ? 1 : 0;
                }
            }
            EXPECT_EQ(black, 0u);
            if (const char* folder = std::getenv("CITY_TEST_ARTIFACTS")) {
                std::filesystem::create_directories(folder);
                static int serial = 0;
                writePng(f.color, std::filesystem::path(folder) / ("terrain_" + std::to_string(serial++) + ".png"));
            }
        }
    }
}

TEST(TerrainTest, ComputePipelineDrawsTheSameTerrain)
{
    OffscreenContext context;
    const BakedCity city = slopingStreet();
    ColumnRendererOptions compute;
    compute.pipeline = Pipeline::Compute;
    ColumnRenderer gs(city), cs(city, compute);
    for (const CameraPose& p : {pose(0, 1.7, 0, 21.8, 0), pose(90, slope(90) + 1.7, 0, 180, -15), pose(-10, 30, 0, 10, -40)}) {
        const Frame a = render(gs, p, 160, 90), b = render(cs, p, 160, 90);
        EXPECT_EQ(a.color.pixels, b.color.pixels);
        EXPECT_EQ(b.fragments, 160u * 90u);
    }
}

TEST(TerrainTest, FlatHeightFieldDrawsTheGroundPlane)
{
    OffscreenContext context;
    BakedCity city = test::makeCity(test::boxWalls({Box{10, -4, 16, 4, 8}}), 2.0f);
    ColumnRenderer plane(city);
    city.manifest.terrain = TerrainSpec{-10, -10, 50, 2, 2};
    city.terrain = Texture{2, 2, 1, std::vector<uint32_t>(4, floatBits(0.0f))};
    ColumnRenderer flat(city);
    for (const CameraPose& p : {pose(0, 1.7, 0, 10, 0), pose(-5, 20, -5, 30, -30)}) {
        RenderTarget a(160, 90), b(160, 90);
        a.bind();
        plane.render(p, {160, 90}, Shading::Classes, false);
        b.bind();
        flat.render(p, {160, 90}, Shading::Classes, false);
        EXPECT_EQ(a.readColor().pixels, b.readColor().pixels);
        EXPECT_EQ(a.readDepth(), b.readDepth());
    }
}

// The default camera stands 1.7 m above the ground under it, and above the highest terrain: beyond the
// samples the terrain goes on at its edge heights, and a corner on a hillside would stand behind a
// plateau hiding the city.
TEST(DefaultPose, StandsAboveTheHighestTerrain)
{
    BakedCity city = test::makeCity(test::boxWalls({{0, 0, 10, 10, 8}, {20, 0, 30, 10, 12}}), 2.0f);
    const CameraPose flat = defaultPose(city);
    EXPECT_NEAR(flat.position.y, 1.7, 1e-9) << "flat ground at 0";
    EXPECT_LT(flat.position.x, 0.0);
    EXPECT_LT(flat.position.z, 0.0);
    TerrainSpec& t = city.manifest.terrain;
    t.originX = 0;
    t.originZ = 0;
    t.cellSize = 10;
    t.samplesX = 4;
    t.samplesZ = 2;
    city.terrain = {4, 2, 1, {floatBits(2), floatBits(3), floatBits(25), floatBits(4), floatBits(2), floatBits(3), floatBits(5), floatBits(4)}};
    EXPECT_NEAR(defaultPose(city).position.y, 25 + 1.7, 1e-6);
}

} // namespace
} // namespace city
