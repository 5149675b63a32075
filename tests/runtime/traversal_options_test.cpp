// The thesis' future work (chapter 6) as ColumnRendererOptions flags, and the GPU work counters: every
// flag must leave the class view and the depth buffer bitwise unchanged and reduce the counter it
// targets. Empty-space skipping is tested hardest: rays along grid lines, diagonals, through corners.
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/render_target.h"
#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace city {
namespace {

using test::Box;
using test::pose;

struct Frame {
    ImageRGBA8 color;
    std::vector<float> depth;
    uint64_t fragments = 0;
    FrameStats stats;
};

class TraversalOptionsTest : public ::testing::Test {
public:
    OffscreenContext context;

    static Frame render(ColumnRenderer& renderer, const CameraPose& p, int width = 160, int height = 90)
    {
        RenderTarget target(width, height);
        target.bind();
        Frame frame;
        frame.stats = renderer.render(p, {width, height}, Shading::Classes, false);
        frame.color = target.readColor();
        frame.depth = target.readDepth();
        frame.fragments = target.countFragments();
        return frame;
    }
};

// Sparse city: a few boxes in a large grid of 1 m cells, so most cells are empty and far from walls.
BakedCity sparseCity()
{
    std::vector<Box> boxes = {
        {10, 10, 14, 13, 12}, {40, 5, 44, 9, 30, true}, {25, 40, 33, 42, 6}, {60, 60, 61, 70, 20},
        {5, 55, 6, 56, 3},    {70, 20, 72, 22, 45},     {30, 25, 31, 26, 8}, {50, 45, 58, 46, 10, true},
    };
    return test::makeCity(test::boxWalls(boxes), 1.0f, GridSpec{0, 0, 1, 80, 80});
}

// A dense block city with 2 m cells (the renderer tests' grid), some boxes tall.
BakedCity blockCity()
{
    std::vector<Box> boxes;
    for (int i = 0; i < 5; ++i) {
        for (int j = 0; j < 5; ++j) {
            const float x = float(i) * 14.0f, z = float(j) * 14.0f;
            boxes.push_back({x, z, x + 9, z + 9, 4.0f + float((i * 7 + j * 3) % 6) * 5.0f, (i + j) % 3 == 0});
        }
    }
    return test::makeCity(test::boxWalls(boxes), 2.0f);
}

std::vector<CameraPose> hardCameras()
{
    // Grid lines are at integers (sparse city). Rays exactly along grid lines (yaw 0, 90, 180, 270 from a
    // point on a line), exact diagonals through cell corners (yaw 45 from a corner), near-corner eyes,
    // an eye outside the grid, pitched views.
    return {
        pose(0.5, 1.7, 11.0, 0),   pose(20, 1.7, 20, 45),     pose(20, 1.7, 20, 90),    pose(20, 1.7, 20, 180),
        pose(20, 1.7, 20, 270),    pose(20, 1.7, 20, 225),    pose(20.0001, 1.7, 19.9999, 45),
        pose(1, 1.7, 1, 45),       pose(79, 1.7, 79, 225),    pose(-10, 1.7, 30, 0),    pose(-15, 5, -15, 45, -5),
        pose(35, 60, 35, 30, -40), pose(35, 1.7, 50, 300, 20), pose(50, 1.7, 30, 135),  pose(62, 1.7, 50, 91),
    };
}

void expectSameImage(const Frame& a, const Frame& b, const std::string& what)
{
    EXPECT_EQ(a.color.pixels, b.color.pixels) << what << ": class view differs";
    EXPECT_EQ(a.depth, b.depth) << what << ": depth differs";
    EXPECT_EQ(a.fragments, uint64_t(a.color.width) * uint64_t(a.color.height)) << what;
    EXPECT_EQ(b.fragments, uint64_t(b.color.width) * uint64_t(b.color.height)) << what;
}

TEST(EmptyCellDistance, MatchesBruteForceChebyshevDistance)
{
    std::mt19937 random(7);
    auto next = [&](uint32_t n) { return uint32_t(random() % n); };
    for (int trial = 0; trial < 20; ++trial) {
        const uint32_t w = 1 + next(40), h = 1 + next(40);
        Texture grid{w, h, 2, std::vector<uint32_t>(size_t(w) * h * 2, 0)};
        const int filled = trial == 0 ? 0 : int(next(12));
        for (int k = 0; k < filled; ++k) {
            const uint32_t i = next(w), j = next(h);
            grid.texels[(size_t(j) * w + i) * 2] = packCell(1 + next(3), 0);
        }
        const std::vector<uint16_t> d = emptyCellDistance(grid);
        ASSERT_EQ(d.size(), size_t(w) * h);
        for (uint32_t j = 0; j < h; ++j) {
            for (uint32_t i = 0; i < w; ++i) {
                uint32_t best = 65535;
                for (uint32_t v = 0; v < h; ++v) {
                    for (uint32_t u = 0; u < w; ++u) {
                        if (cellCount(grid.at(u, v, 0)) != 0) {
                            best = std::min<uint32_t>(best, std::max(uint32_t(std::abs(int(u) - int(i))), uint32_t(std::abs(int(v) - int(j)))));
                        }
                    }
                }
                ASSERT_EQ(d[size_t(j) * w + i], best) << "trial " << trial << " cell " << i << "," << j;
            }
        }
    }
}

TEST_F(TraversalOptionsTest, CountersAreOffByDefaultAndCountTheWork)
{
    const BakedCity city = test::makeCity(test::boxWalls({Box{10, -1, 12, 1, 5}}));
    ColumnRenderer plain(city);
    EXPECT_FALSE(render(plain, pose(0, 1.7, 0, 0)).stats.counters.valid);

    ColumnRendererOptions options;
    options.gpuCounters = true;
    ColumnRenderer counting(city, options);
    const Frame frame = render(counting, pose(0, 1.7, 0, 0));
    const GpuCounters& c = frame.stats.counters;
    ASSERT_TRUE(c.valid);
    EXPECT_EQ(c.rays, 160u) << "one ray per column at pitch 0";
    // Every column is ground, (wall,) sky: one span per class run of the column.
    uint64_t runs = 0;
    for (int x = 0; x < 160; ++x) {
        for (int y = 0; y < 90; ++y) {
            runs += y == 0 || frame.color.rgb(x, y) != frame.color.rgb(x, y - 1) ? 1 : 0;
        }
    }
    EXPECT_EQ(c.spansEmitted, runs);
    EXPECT_GT(c.hitsAccepted, 0u);
    EXPECT_GE(c.segmentTests, c.hitsAccepted);
    EXPECT_GE(c.cellsVisited, c.rays);
    expectSameImage(frame, render(plain, pose(0, 1.7, 0, 0)), "counters on vs off");
}

struct Flag {
    const char* name;
    bool ColumnRendererOptions::*member;
    uint64_t GpuCounters::*reduced;
};

const Flag kFlags[] = {
    {"skipLowCells", &ColumnRendererOptions::skipLowCells, &GpuCounters::segmentTests},
    {"skipLowSegments", &ColumnRendererOptions::skipLowSegments, &GpuCounters::segmentTests},
    {"earlyExit", &ColumnRendererOptions::earlyExit, &GpuCounters::cellsVisited},
    {"emptySpaceSkipping", &ColumnRendererOptions::emptySpaceSkipping, &GpuCounters::cellsVisited},
};

void checkFlags(TraversalOptionsTest& test, const BakedCity& city, const std::vector<CameraPose>& cameras, const char* scene,
                int width, int height)
{
    (void)test;
    ColumnRendererOptions all;
    all.gpuCounters = true;
    ColumnRendererOptions none = all;
    for (const Flag& flag : kFlags) {
        none.*flag.member = false;
    }
    ColumnRenderer allOn(city, all), allOff(city, none);
    for (const Flag& flag : kFlags) {
        // Each flag alone against none: the cell and segment tests overlap (a box's walls share one
        // height), so each is measured on its own.
        ColumnRendererOptions only = none;
        only.*flag.member = true;
        ColumnRenderer on(city, only);
        ColumnRenderer& off = allOff;
        uint64_t withFlag = 0, withoutFlag = 0;
        for (size_t k = 0; k < cameras.size(); ++k) {
            const std::string what = std::string(scene) + ", " + flag.name + ", camera " + std::to_string(k);
            const Frame a = TraversalOptionsTest::render(on, cameras[k], width, height);
            const Frame b = TraversalOptionsTest::render(off, cameras[k], width, height);
            expectSameImage(a, b, what);
            withFlag += a.stats.counters.*flag.reduced;
            withoutFlag += b.stats.counters.*flag.reduced;
        }
        EXPECT_LT(withFlag, withoutFlag) << scene << ": " << flag.name << " must reduce its counter";
        std::printf("[ counters ] %s: %s off -> on: %llu -> %llu\n", scene, flag.name, (unsigned long long)withoutFlag,
                    (unsigned long long)withFlag);
    }
    for (size_t k = 0; k < cameras.size(); ++k) {
        expectSameImage(TraversalOptionsTest::render(allOn, cameras[k], width, height),
                        TraversalOptionsTest::render(allOff, cameras[k], width, height),
                        std::string(scene) + ", all flags on vs off, camera " + std::to_string(k));
    }
}

TEST_F(TraversalOptionsTest, EachOptimisationLeavesTheImageUnchangedAndSavesWork_Sparse)
{
    checkFlags(*this, sparseCity(), hardCameras(), "sparse", 160, 90);
}

TEST_F(TraversalOptionsTest, EachOptimisationLeavesTheImageUnchangedAndSavesWork_Blocks)
{
    const std::vector<CameraPose> cameras = {
        pose(-5, 1.7, 11.5, 0),   pose(-10, 1.7, -10, 45),  pose(11.5, 1.7, 80, 270), pose(30, 80, 30, 20, -45),
        pose(-30, 40, -30, 45, -20), pose(11.5, 1.7, 11.5, 60, 25), pose(25, 1.7, 25, 10),
    };
    checkFlags(*this, blockCity(), cameras, "blocks", 160, 90);
}

TEST_F(TraversalOptionsTest, EmptySpaceSkippingIsExactForManyRayDirections)
{
    // Many yaws from eyes on grid lines and corners, at a width where neighbouring columns differ by a
    // fraction of a degree: every ray direction near the axes and the diagonals is tried.
    const BakedCity city = sparseCity();
    ColumnRendererOptions on, off;
    off.emptySpaceSkipping = false;
    ColumnRenderer a(city, on), b(city, off);
    const double eyes[][2] = {{20, 20}, {33, 27}, {0, 0}, {80, 80}, {47.5, 30}};
    for (const auto& eye : eyes) {
        for (int yaw = 0; yaw < 360; yaw += 15) {
            const CameraPose p = pose(eye[0], 1.7, eye[1], yaw);
            expectSameImage(render(a, p, 320, 36), render(b, p, 320, 36),
                            "eye " + std::to_string(eye[0]) + "," + std::to_string(eye[1]) + " yaw " + std::to_string(yaw));
        }
    }
}

} // namespace
} // namespace city
