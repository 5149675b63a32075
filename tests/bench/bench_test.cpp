// citybench: the generated camera paths stay inside the grid and above the ground; a tiny run writes a
// report with the expected columns, the column renderer draws exactly one fragment per pixel and the
// original-mesh rasterizer overdraws a box city.
#include "city/bake.h"
#include "city/camera_paths.h"
#include "city/citybench.h"
#include "city/error.h"
#include "city/scene_generator.h"
#include "city/street_poses.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace city {
namespace {

namespace fs = std::filesystem;

BakedCity bakeBoxes(double offsetX = 0, double offsetZ = 0) {
    SceneSpec spec;
    spec.kind = SceneKind::Boxes;
    spec.boxesX = 4;
    spec.boxesZ = 3;
    spec.offsetX = offsetX;
    spec.offsetZ = offsetZ;
    BakeReport report;
    return bakeScene(generateScene(spec), BakeOptions{}, report);
}

std::string readText(const fs::path& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(BenchPaths, WalkAndFlyStayInsideTheGridAboveTheGround) {
    for (double offset : {0.0, 447000.0}) { // also at UTM-sized coordinates
        const BakedCity city = bakeBoxes(offset, 10 * offset);
        const StreetLine street = findStreet(city);
        EXPECT_TRUE(street.found);
        EXPECT_GT(street.to - street.from, 50.0);
        const std::vector<CameraPose> walk = streetWalk(city, 12);
        ASSERT_EQ(walk.size(), 12u);
        const double ground = city.manifest.origin[1] + double(city.manifest.groundHeight);
        for (const CameraPose& p : walk) {
            EXPECT_TRUE(insideGridAboveGround(city, p)) << p.position.x << " " << p.position.z;
            EXPECT_NEAR(p.position.y - ground, 1.7, 1e-6);
            EXPECT_EQ(p.pitchDegrees, 0.0);
        }
        const std::vector<CameraPose> fly = flyOver(city, 8);
        ASSERT_EQ(fly.size(), 8u);
        for (const CameraPose& p : fly) {
            EXPECT_TRUE(insideGridAboveGround(city, p));
            EXPECT_GT(p.position.y, city.manifest.origin[1] + double(city.manifest.tallestWall));
            EXPECT_LE(p.pitchDegrees, -20.0);
            EXPECT_GE(p.pitchDegrees, -30.0);
        }
        EXPECT_EQ(subsample(walk, 3).size(), 3u);
        EXPECT_EQ(subsample(walk, 3).back().position, walk.back().position);
    }
}

// A hand-made grid of 5 m cells: 4 x 4-cell blocks of walls between 2-cell streets, on a plain that rises
// steeply (0.6 m per m) east of x = 150 m, a hillside the old walk along the longest empty run looked into.
BakedCity streetsBelowAHill() {
    BakedCity city;
    const uint32_t w = 48, h = 36;
    GridSpec& g = city.manifest.grid;
    g.cellSize = 5;
    g.cellsX = w;
    g.cellsZ = h;
    city.grid = Texture{w, h, 2, std::vector<uint32_t>(size_t(w) * h * 2, 0u)};
    const auto ground = [](float x) { return x < 150.0f ? 0.0f : 0.6f * (x - 150.0f); };
    for (uint32_t j = 0; j < h; ++j)
        for (uint32_t i = 0; i < w; ++i)
            if (i % 6 < 4 && j % 6 < 4) { // walls 20 m tall over the ground (the grid's G: their top)
                city.grid.texels[(size_t(j) * w + i) * 2] = packCell(1, 0);
                city.grid.texels[(size_t(j) * w + i) * 2 + 1] =
                    floatBits(ground(float(i) * 5.0f + 2.5f) + 20.0f);
            }
    // One cell of a low wall (a fence, 1 m) in the middle of a street: no street wall, no obstacle.
    city.grid.texels[(size_t(4) * w + 10) * 2] = packCell(1, 0);
    city.grid.texels[(size_t(4) * w + 10) * 2 + 1] = floatBits(1.0f);
    city.manifest.terrain = TerrainSpec{0, 0, 5, w + 1, h + 1};
    city.terrain = Texture{w + 1, h + 1, 1, {}};
    for (uint32_t j = 0; j <= h; ++j)
        for (uint32_t i = 0; i <= w; ++i)
            city.terrain.texels.push_back(floatBits(ground(float(i) * 5.0f)));
    city.manifest.tallestWall = 60;
    return city;
}

TEST(BenchPaths, StreetPosesStandInStreetsAndLookAlongThemNotIntoTheHill) {
    const BakedCity city = streetsBelowAHill();
    const std::vector<StreetPose> places = chooseStreetPoses(city, 6);
    ASSERT_EQ(places.size(), 6u);
    const GridSpec& g = city.manifest.grid;
    auto built = [&](double x, double z) {
        const int i = int(std::floor(x / g.cellSize)), j = int(std::floor(z / g.cellSize));
        return i >= 0 && j >= 0 && i < int(g.cellsX) && j < int(g.cellsZ) &&
               cellCount(city.grid.at(uint32_t(i), uint32_t(j), 0)) > 0 &&
               bitsFloat(city.grid.at(uint32_t(i), uint32_t(j), 1)) > 2.0f; // not the fence
    };
    for (size_t k = 0; k < places.size(); ++k) {
        const CameraPose& p = places[k].pose;
        EXPECT_EQ(p.pitchDegrees, 0.0);
        EXPECT_FALSE(built(p.position.x, p.position.z)) << k;
        const double ground =
            terrainHeightAt(city.manifest.terrain, city.terrain, p.position.x, p.position.z);
        EXPECT_NEAR(p.position.y - ground, 1.7, 1e-5) << k;
        // 40 m ahead (the DESIGN convention: yaw 0 looks along +X, 90 along +Z): no wall, no ground near the
        // eye.
        const double yaw = p.yawDegrees * std::numbers::pi / 180.0;
        for (double t = 1; t <= 40; t += 1) {
            const double x = p.position.x + t * std::cos(yaw), z = p.position.z + t * std::sin(yaw);
            EXPECT_FALSE(built(x, z)) << "place " << k << " at " << t << " m";
            EXPECT_LT(terrainHeightAt(city.manifest.terrain, city.terrain, x, z), p.position.y - 0.3)
                << "place " << k << " at " << t << " m";
        }
        EXPECT_GE(places[k].freeMetres, 40.0);
        for (size_t m = 0; m < k; ++m)
            EXPECT_NE(p.position, places[m].pose.position) << k << " " << m;
    }
    // Open land (no walls) has no streets; the walk then falls back to the longest empty run.
    BakedCity empty = city;
    std::fill(empty.grid.texels.begin(), empty.grid.texels.end(), 0u);
    EXPECT_TRUE(chooseStreetPoses(empty, 4).empty());
    EXPECT_EQ(streetPoses(empty, 4).size(), 4u);
}

TEST(BenchPaths, HighFlyOverLooksDownFortyFiveDegreesFromFifteenHundredMetres) {
    const BakedCity city = bakeBoxes(447000.0, 4470000.0);
    const std::vector<CameraPose> high = highFlyOver(city, 3);
    ASSERT_EQ(high.size(), 3u);
    const double ground = city.manifest.origin[1] + double(city.manifest.groundHeight);
    for (const CameraPose& p : high) {
        EXPECT_EQ(p.pitchDegrees, -45.0);
        EXPECT_NEAR(p.position.y - ground, 1500.0, 1e-6);
        // The view's centre meets the ground 1,500 m ahead, inside the grid.
        const double yaw = p.yawDegrees * std::numbers::pi / 180.0;
        CameraPose target = p;
        target.position += glm::dvec3(1500.0 * std::cos(yaw), -1499.0, 1500.0 * std::sin(yaw));
        EXPECT_TRUE(insideGridAboveGround(city, target)) << target.position.x << " " << target.position.z;
    }
}

TEST(BenchRun, TinyRunWritesTheReport) {
    const fs::path out = fs::path(CITY_BINARY_DIR) / "bench_test_out";
    fs::remove_all(out);
    BenchOptions o;
    o.scenes.push_back(parseBenchScene("gen:boxes:12"));
    o.out = out;
    o.viewport = {160, 90};
    o.walkFrames = 2;
    o.flyFrames = 2;
    o.highFrames = 1;
    o.sweeps = {"pitch", "resolution"};
    o.pitches = {0, 30};
    o.resolutions = {{64, 36}, {160, 90}};
    o.sweepFrames = 1;
    o.plots = false;
    o.images = false;
    std::ostringstream log;
    const BenchResult result = runCityBench(o, log);
    ASSERT_EQ(result.scenes.size(), 1u);
    const BenchSceneSummary& s = result.scenes[0];
    EXPECT_EQ(s.frames, 2);
    EXPECT_EQ(s.columnFragmentsPerPixelMin, 1.0);
    EXPECT_EQ(s.columnFragmentsPerPixelMax, 1.0);
    EXPECT_GT(s.referenceFragmentsPerPixelMedian, 1.0); // ground under the boxes, walls behind walls
    EXPECT_GT(s.columnWallMsMedian, 0.0);
    EXPECT_GT(s.referenceWallMsMedian, 0.0);

    const std::string report = readText(out / "report.md");
    for (const char* heading :
         {"## Scenes and bake", "## Street-level walk", "## Fly-over", "## Pitch sweep",
          "## Resolution sweep", "column ms", "reference ms", "column / reference", "fragments/pixel column",
          "mismatch vs modelled %", "vs original %", "## High fly-over", "textured ms", "textured / floor",
          "## Every frame against the floor", "one mipmapped texture (the floor)", "## Targets"})
        EXPECT_NE(report.find(heading), std::string::npos) << heading;
    const std::string frames = readText(out / "frames.csv");
    const std::string header = frames.substr(0, frames.find('\n'));
    for (const char* column :
         {"column_gpu_ms", "column_wall_ms", "reference_gpu_ms", "reference_wall_ms", "ratio_wall",
          "column_fragments_per_pixel", "reference_fragments_per_pixel", "mismatch_modelled",
          "mismatch_original", "cells_visited_per_column", "segment_tests_per_column", "textured_wall_ms",
          "floor_wall_ms", "textured_over_floor"})
        EXPECT_NE(header.find(column), std::string::npos) << column;
    size_t lines = 0;
    for (char c : frames)
        lines += c == '\n';
    EXPECT_EQ(lines, 1u + 2u + 2u + 1u); // header, walk, fly-over, high fly-over
    // Every frame timed textured and beside the floor.
    const std::string csv = readText(out / "frames.csv");
    EXPECT_EQ(csv.find(",0,0,0\n"), std::string::npos) << "a frame without textured/floor times";
    EXPECT_TRUE(fs::exists(out / "sweeps.csv"));
    EXPECT_TRUE(fs::exists(out / "scenes.csv"));
    EXPECT_TRUE(fs::exists(out / "ms_vs_pitch.gp"));
}

TEST(BenchRun, RejectsMissingInputAndBadSceneNames) {
    EXPECT_THROW(parseBenchScene("gen:castle"), Error);
    EXPECT_THROW(parseBenchScene("gen:city:0"), Error);
    EXPECT_EQ(parseBenchScene("gen:city:250").blocks, 250u);
    EXPECT_EQ(parseBenchScene("gen:city:250").name(), "city-250");
    EXPECT_EQ(parseBenchScene("data/boxes.obj").name(), "boxes");
}

} // namespace
} // namespace city
