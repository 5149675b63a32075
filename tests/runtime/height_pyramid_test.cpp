// The height hierarchy (ColumnRendererOptions::heightPyramid, runtime/height_pyramid.h): each level
// holds the brute-force maximum of its block, terrain included; the walk that skips blocks with it
// draws bitwise the image of the walk without it, and cuts the cells a fly-over visits.
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/height_pyramid.h"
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

TEST(HeightPyramid, EachLevelIsTheMaximumOfItsBlock)
{
    std::mt19937 engine(3);
    const auto random = [&] { return uint32_t(engine()); };
    for (int trial = 0; trial < 10; ++trial) {
        const uint32_t w = 1 + random() % 37, h = 1 + random() % 29;
        BakedCity city;
        city.manifest.grid = GridSpec{0, 0, 2, w, h};
        city.grid = Texture{w, h, 2, std::vector<uint32_t>(size_t(w) * h * 2, 0)};
        for (uint32_t k = 0; k < w * h / 3; ++k) {
            const uint32_t i = random() % w, j = random() % h;
            city.grid.texels[(size_t(j) * w + i) * 2] = packCell(1, 0);
            city.grid.texels[(size_t(j) * w + i) * 2 + 1] = floatBits(float(random() % 100));
        }
        const HeightPyramid p = makeHeightPyramid(city, false);
        ASSERT_GE(p.levels, 1);
        for (int l = 0; l < p.levels; ++l) {
            const uint32_t size = 1u << l;
            for (uint32_t bj = 0; bj < (p.height >> l); ++bj) {
                for (uint32_t bi = 0; bi < (p.width >> l); ++bi) {
                    float expected = kHeightPyramidEmpty;
                    for (uint32_t j = bj * size; j < std::min(h, (bj + 1) * size); ++j) {
                        for (uint32_t i = bi * size; i < std::min(w, (bi + 1) * size); ++i) {
                            if (cellCount(city.grid.at(i, j, 0)) != 0) {
                                expected = std::max(expected, bitsFloat(city.grid.at(i, j, 1)));
                            }
                        }
                    }
                    ASSERT_EQ(p.level[size_t(l)][size_t(bj) * (p.width >> l) + bi], expected)
                        << "trial " << trial << " level " << l << " block " << bi << "," << bj;
                }
            }
        }
        EXPECT_EQ(p.width >> (p.levels - 1), (w + (1u << (p.levels - 1)) - 1) >> (p.levels - 1));
    }
}

// With terrain every cell holds at least the highest terrain sample the bilinear field can use in it:
// a hill sample one terrain cell beyond the grid cell still counts, one three cells away does not.
TEST(HeightPyramid, TerrainSamplesAroundTheCellCount)
{
    BakedCity city;
    city.manifest.grid = GridSpec{0, 0, 4, 4, 1};
    city.grid = Texture{4, 1, 2, std::vector<uint32_t>(8, 0)};
    city.manifest.terrain = TerrainSpec{0, 0, 1, 17, 2};
    city.terrain = Texture{17, 2, 1, std::vector<uint32_t>(34, floatBits(1.0f))};
    city.terrain.texels[9] = floatBits(50.0f); // x = 9 m: in cell 2 ([8, 12))
    const HeightPyramid p = makeHeightPyramid(city, true);
    EXPECT_GE(p.level[0][2], 50.0f) << "the sample inside the cell";
    EXPECT_GE(p.level[0][1], 50.0f) << "one sample beyond the cell's edge at x = 8";
    EXPECT_LT(p.level[0][0], 2.0f) << "a cell whose samples stop at x = 5";
    EXPECT_LT(p.level[0][3], 2.0f) << "a cell whose samples start at x = 11";
    EXPECT_GE(p.level[0][0], 1.0f) << "the ground itself";
}

struct Frame {
    ImageRGBA8 color;
    std::vector<float> depth;
    FrameStats stats;
};

Frame render(ColumnRenderer& renderer, const CameraPose& p, int w = 160, int h = 90)
{
    RenderTarget target(w, h);
    target.bind();
    Frame f;
    f.stats = renderer.render(p, {w, h}, Shading::Classes, false);
    f.color = target.readColor();
    f.depth = target.readDepth();
    return f;
}

// Blocks of varied heights on 1 m cells: from above, most cells are hidden behind taller blocks.
BakedCity denseCity(bool hills)
{
    std::vector<Box> boxes;
    for (int i = 0; i < 12; ++i) {
        for (int j = 0; j < 12; ++j) {
            const float x = float(i) * 12.0f, z = float(j) * 12.0f;
            boxes.push_back({x, z, x + 8, z + 8, 3.0f + float((i * 7 + j * 5) % 9) * 4.0f, (i + j) % 4 == 0});
        }
    }
    BakedCity city = test::makeCity(test::boxWalls(boxes), 1.0f);
    if (hills) {
        // A field rising to a ridge across the middle, over the blocks' feet (walls stand in it).
        const uint32_t n = 16;
        city.manifest.terrain = TerrainSpec{-10, -10, 11, n, n};
        city.terrain = Texture{n, n, 1, std::vector<uint32_t>(size_t(n) * n)};
        for (uint32_t j = 0; j < n; ++j) {
            for (uint32_t i = 0; i < n; ++i) {
                city.terrain.texels[size_t(j) * n + i] = floatBits(std::max(0.0f, 6.0f - std::abs(float(i) - 7.5f)));
            }
        }
    }
    return city;
}

TEST(HeightPyramidGl, SkippingBlocksChangesNoPixel)
{
    OffscreenContext context;
    const std::vector<CameraPose> cameras = {
        pose(-5, 1.7, 50.5, 0),      pose(-10, 1.7, -10, 45),    pose(60, 1.7, 150, 270),    pose(-20, 60, -20, 45, -25),
        pose(70, 120, -30, 100, -45), pose(-30, 30, 70, 0, -10), pose(30.5, 1.7, 30.5, 37, 15), pose(70, 200, 70, 10, -60),
        pose(0, 0.5, 0, 45),          pose(143, 40, 143, 225, -30),
    };
    for (bool hills : {false, true}) {
        const BakedCity city = denseCity(hills);
        ColumnRendererOptions on, off;
        on.gpuCounters = off.gpuCounters = true;
        off.heightPyramid = false;
        for (Projection projection : {Projection::Exact, Projection::Thesis}) {
            on.projection = off.projection = projection;
            ColumnRenderer a(city, on), b(city, off);
            for (size_t k = 0; k < cameras.size(); ++k) {
                const std::string what = std::string(hills ? "hills" : "flat") + (projection == Projection::Exact ? ", exact" : ", thesis") +
                                         ", camera " + std::to_string(k);
                const Frame x = render(a, cameras[k]), y = render(b, cameras[k]);
                EXPECT_EQ(x.color.pixels, y.color.pixels) << what << ": class view differs";
                EXPECT_EQ(x.depth, y.depth) << what << ": depth differs";
                EXPECT_EQ(x.stats.counters.spansEmitted, y.stats.counters.spansEmitted) << what;
            }
        }
    }
}

// A low fly-over looking across the city: the far blocks hide most of what lies between them, and the
// walk without the pyramid opens every one of those cells.
TEST(HeightPyramidGl, FlyOverVisitsFewerCells)
{
    OffscreenContext context;
    for (bool hills : {false, true}) {
        const BakedCity city = denseCity(hills);
        ColumnRendererOptions on, off;
        on.gpuCounters = off.gpuCounters = true;
        off.heightPyramid = false;
        ColumnRenderer a(city, on), b(city, off);
        const CameraPose fly = pose(-20, 50, -20, 45, -25);
        const uint64_t with = render(a, fly).stats.counters.cellsVisited, without = render(b, fly).stats.counters.cellsVisited;
        std::printf("[ counters ] %s fly-over: cells visited %llu without the pyramid, %llu with\n", hills ? "hills" : "flat",
                    (unsigned long long)without, (unsigned long long)with);
        EXPECT_LT(double(with), 0.7 * double(without)) << (hills ? "hills" : "flat");
    }
}

} // namespace
} // namespace city
