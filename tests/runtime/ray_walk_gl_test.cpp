// The CPU mirror of the column renderer's rays (city/ray_walk.h) against the renderer itself: the
// mirror's spans drawn as class colours equal the renderer's class view pixel for pixel (screen columns
// at pitch 0, and the exact projection's wedges at pitch), on the data/ scenes and a scene with terrain,
// and its counters equal the shader's with every optimisation off.
#include "city/bake.h"
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/image_compare.h"
#include "city/input_readers.h"
#include "city/ray_walk.h"
#include "city/render_target.h"
#include "city/scene_generator.h"
#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace city {
namespace {

CameraPose worldPose(const BakedCity& city, double x, double y, double z, double yaw, double pitch) {
    CameraPose p;
    p.position = {x + city.manifest.origin[0], y + city.manifest.origin[1], z + city.manifest.origin[2]};
    p.yawDegrees = yaw;
    p.pitchDegrees = pitch;
    return p;
}

// Poses in the grid's local frame: street level from outside and inside the grid, and from above.
std::vector<CameraPose> posesOver(const BakedCity& city, double pitchDown) {
    const GridSpec& g = city.manifest.grid;
    const double sx = g.cellsX * double(g.cellSize), sz = g.cellsZ * double(g.cellSize);
    const double x0 = g.originX, z0 = g.originZ;
    const double ground = city.manifest.groundHeight, top = city.manifest.tallestWall;
    // Eyes 1.7 m above the ground under them (the terrain's, where there is one).
    const auto eye = [&](double x, double z) {
        return 1.7 + double(terrainHeightAt(city.manifest.terrain, city.terrain, x, z));
    };
    return {
        worldPose(city, x0 - 0.2 * sx, eye(x0 - 0.2 * sx, z0 + 0.37 * sz), z0 + 0.37 * sz, 10,
                  0), // outside, looking in
        worldPose(city, x0 + 0.51 * sx, eye(x0 + 0.51 * sx, z0 + 0.43 * sz), z0 + 0.43 * sz, 200,
                  0), // inside, street level
        worldPose(city, x0 + 0.5 * sx, eye(x0 + 0.5 * sx, z0 + 0.5 * sz), z0 + 0.5 * sz, 90,
                  0), // on a grid line, along an axis
        worldPose(city, x0 - 0.3 * sx, ground + 2 * (top - ground), z0 - 0.3 * sz, 45, pitchDown), // above
        worldPose(city, x0 + 1.1 * sx, ground + 1.5 * (top - ground), z0 + 0.6 * sz, 170, pitchDown * 0.5),
    };
}

BakedCity bakeFile(const std::string& name) {
    const std::filesystem::path file = std::filesystem::path(CITY_SOURCE_DIR) / "data" / name;
    BakeReport report;
    return bakeScene(readInput(file), BakeOptions{}, report);
}

// A few city blocks on a slope with hills: the baked terrain path (Voxel Space steps, terrain outside the
// grid).
BakedCity bakeTerrainCity() {
    SceneSpec spec;
    spec.kind = SceneKind::City;
    spec.blocks = 4;
    spec.terrainSlope = 0.04;
    BakeReport report;
    return bakeScene(generateScene(spec), BakeOptions{}, report);
}

struct Rendered {
    ImageRGBA8 image;
    FrameStats stats;
};

Rendered renderClasses(const BakedCity& city, const CameraPose& pose, const Viewport& view,
                       ColumnRendererOptions options) {
    options.roofs = false; // the mirror walks walls only (ray_walk.h)
    ColumnRenderer renderer(city, std::move(options));
    RenderTarget target(view.width, view.height);
    target.bind();
    Rendered r;
    r.stats = renderer.render(pose, view, Shading::Classes, false);
    r.image = target.readColor();
    return r;
}

// Differing pixels, and where the first few are (x, y from the top).
std::string differences(const ImageRGBA8& mirror, const ImageRGBA8& gpu, size_t& count) {
    count = 0;
    std::string where;
    for (int y = 0; y < gpu.height; ++y) {
        for (int x = 0; x < gpu.width; ++x) {
            if (mirror.rgb(x, y) != gpu.rgb(x, y) && ++count <= 6) {
                char text[64];
                std::snprintf(text, sizeof text, " (%d,%d) mirror %06X gpu %06X", x, y, mirror.rgb(x, y),
                              gpu.rgb(x, y));
                where += text;
            }
        }
    }
    return where;
}

void saveArtifact(const ImageRGBA8& mirror, const ImageRGBA8& gpu, const std::string& name) {
    if (const char* folder = std::getenv("CITY_TEST_ARTIFACTS")) {
        std::filesystem::create_directories(folder);
        writeComparisonPng(mirror, gpu, std::filesystem::path(folder) / (name + ".png"));
    }
}

// The renderer with the optimisations the mirror leaves out (each leaves a flat scene's image unchanged;
// with terrain, empty-space jumps sample the ground at the jumps' ends instead of every cell's end).
ColumnRendererOptions unoptimised() {
    ColumnRendererOptions options;
    options.skipLowCells = options.skipLowSegments = options.earlyExit = options.emptySpaceSkipping = false;
    options.heightPyramid = false;
    return options;
}

void expectMirrorEqualsRenderer(const BakedCity& city, const std::string& name, bool exact, double pitchDown,
                                ColumnRendererOptions options = {}) {
    const Viewport view{160, 90};
    options.projection = exact ? Projection::Exact : Projection::Thesis;
    int k = 0;
    for (const CameraPose& pose : posesOver(city, pitchDown)) {
        const ImageRGBA8 gpu = renderClasses(city, pose, view, options).image;
        const ImageRGBA8 mirror = rayWalkClassImage(city, pose, view, exact);
        size_t count = 0;
        const std::string where = differences(mirror, gpu, count);
        EXPECT_EQ(count, 0u) << name << " pose " << k << " (pitch " << pose.pitchDegrees << "):" << where;
        saveArtifact(mirror, gpu,
                     "ray_walk_" + name + "_" + std::to_string(k) + (exact ? "_exact" : "_columns"));
        ++k;
    }
}

class RayWalkGlTest : public ::testing::Test {
  public:
    OffscreenContext context;
};

TEST_F(RayWalkGlTest, ColumnsEqualTheRendererOnTheDataScenes) {
    for (const char* name : {"cube.obj", "boxes.obj", "eixample.obj", "sample_city.bcn"}) {
        expectMirrorEqualsRenderer(bakeFile(name), name, false, 0.0);
    }
}

TEST_F(RayWalkGlTest, ColumnsEqualTheRendererOnTerrain) {
    const BakedCity city = bakeTerrainCity();
    ASSERT_TRUE(RayWalker<float>(city, rayWalkView(posesOver(city, 0)[0], city.manifest.origin, {16, 9}))
                    .hasTerrain());
    expectMirrorEqualsRenderer(city, "terrain_city", false, 0.0, unoptimised());
}

TEST_F(RayWalkGlTest, WedgesEqualTheRendererAtPitch) {
    for (const char* name : {"boxes.obj", "eixample.obj"}) {
        expectMirrorEqualsRenderer(bakeFile(name), name, true, -30.0);
    }
    expectMirrorEqualsRenderer(bakeTerrainCity(), "terrain_city", true, -25.0, unoptimised());
}

TEST_F(RayWalkGlTest, CountersEqualTheShadersWithoutOptimisations) {
    const BakedCity city = bakeFile("eixample.obj");
    ColumnRendererOptions options;
    options.projection = Projection::Thesis;
    options.pipeline = Pipeline::Compute; // no output window: no cell is walked twice across passes
    options.gpuCounters = true;
    options.skipLowCells = options.skipLowSegments = options.earlyExit = options.emptySpaceSkipping = false;
    options.heightPyramid = false;
    const Viewport view{160, 90};
    for (const CameraPose& pose : posesOver(city, 0.0)) {
        const Rendered gpu = renderClasses(city, pose, view, options);
        RayWalkCounters counters;
        const ImageRGBA8 mirror = rayWalkClassImage(city, pose, view, false, &counters);
        ASSERT_TRUE(gpu.stats.counters.valid);
        EXPECT_EQ(counters.cellsVisited, gpu.stats.counters.cellsVisited);
        EXPECT_EQ(counters.segmentTests, gpu.stats.counters.segmentTests);
        EXPECT_EQ(counters.hitsAccepted, gpu.stats.counters.hitsAccepted);
        EXPECT_EQ(mirror.pixels, gpu.image.pixels);
    }
}

TEST_F(RayWalkGlTest, WedgesEqualTheRendererFarFromTheOrigin) {
    // Local coordinates of 12 km, where the renderer's float camera matrix is rounded most: the mirror
    // uses the very same matrix, so it still draws the renderer's pixels.
    std::vector<test::Box> boxes;
    for (int i = 0; i < 8; ++i) {
        for (int j = 0; j < 8; ++j) {
            const float x = 12000.0f + float(i) * 30.0f, z = 6000.0f + float(j) * 30.0f;
            boxes.push_back({x, z, x + 20, z + 20, 8.0f + float((i * 5 + j * 3) % 7) * 6.0f});
        }
    }
    const BakedCity city = test::makeCity(test::boxWalls(boxes), 4.0f);
    ColumnRendererOptions options;
    const Viewport view{160, 90};
    for (const CameraPose& pose :
         {worldPose(city, 12400, 120, 6120, 180, -30), worldPose(city, 11979.9, 90, 6100, 10, -20)}) {
        const ImageRGBA8 gpu = renderClasses(city, pose, view, options).image;
        size_t count = 0;
        const std::string where = differences(rayWalkClassImage(city, pose, view, true), gpu, count);
        EXPECT_EQ(count, 0u) << where;
    }
}

} // namespace
} // namespace city
