// citybench: the generated camera paths stay inside the grid and above the ground; a tiny run writes a
// report with the expected columns, the column renderer draws exactly one fragment per pixel and the
// original-mesh rasterizer overdraws a box city.
#include "city/bake.h"
#include "city/camera_paths.h"
#include "city/citybench.h"
#include "city/error.h"
#include "city/scene_generator.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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

TEST(BenchRun, TinyRunWritesTheReport) {
    const fs::path out = fs::path(CITY_BINARY_DIR) / "bench_test_out";
    fs::remove_all(out);
    BenchOptions o;
    o.scenes.push_back(parseBenchScene("gen:boxes:12"));
    o.out = out;
    o.viewport = {160, 90};
    o.walkFrames = 2;
    o.flyFrames = 2;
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
    for (const char* heading : {"## Scenes and bake", "## Street-level walk", "## Fly-over", "## Pitch sweep", "## Resolution sweep",
                                "column ms", "reference ms", "column / reference", "fragments/pixel column",
                                "mismatch vs modelled %", "vs original %"})
        EXPECT_NE(report.find(heading), std::string::npos) << heading;
    const std::string frames = readText(out / "frames.csv");
    const std::string header = frames.substr(0, frames.find('\n'));
    for (const char* column : {"column_gpu_ms", "column_wall_ms", "reference_gpu_ms", "reference_wall_ms", "ratio_wall",
                               "column_fragments_per_pixel", "reference_fragments_per_pixel", "mismatch_modelled",
                               "mismatch_original", "cells_visited_per_column", "segment_tests_per_column"})
        EXPECT_NE(header.find(column), std::string::npos) << column;
    size_t lines = 0;
    for (char c : frames)
        lines += c == '\n';
    EXPECT_EQ(lines, 1u + 2u + 2u); // header, walk, fly-over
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
