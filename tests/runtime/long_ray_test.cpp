// Rays that walk thousands of non-empty cells (a fly-over of a whole city). Mesa llvmpipe stops every
// loop of a shader invocation for good once the invocation has run 65535 loop iterations in all
// (LP_MAX_TGSI_LOOP_ITERATIONS, shared by all loops), silently: the rest of the ray was lost (the compute
// pipeline left the sky unwritten, the geometry shader drew ground where far buildings stand). The
// renderer splits a long walk into passes that resume where the previous one stopped; the far wall at
// the end of a 16 km corridor of low boxes must be drawn by both pipelines, one fragment per pixel.
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/image_compare.h"
#include "city/render_target.h"
#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace city {
namespace {

using test::Box;

constexpr float kLength = 16000.0f; // metres of corridor: one 1 m cell per metre, each holding a box
constexpr float kFarHeight = 2000.0f;

BakedCity corridor()
{
    std::vector<Box> boxes;
    for (float x = 2.0f; x < kLength; x += 1.0f) {
        boxes.push_back({x + 0.3f, 0.3f, x + 0.7f, 0.7f, 0.3f}); // below the eye: every ray in the corridor hits it
    }
    boxes.push_back({kLength + 0.2f, -3.0f, kLength + 0.8f, 4.0f, kFarHeight});
    return test::makeCity(test::boxWalls(boxes), 1.0f);
}

struct Case {
    Pipeline pipeline;
    bool optimisations;
    const char* name;
};

class LongRayTest : public ::testing::TestWithParam<Case> {
public:
    OffscreenContext context;
};

TEST_P(LongRayTest, FarWallAtTheEndOfTheWalkIsDrawn)
{
    const Case c = GetParam();
    const BakedCity city = corridor();
    ColumnRendererOptions options;
    options.pipeline = c.pipeline;
    options.projection = Projection::Thesis;
    // All optimisations off: every cell is opened and every segment tested (the most loop iterations).
    options.skipLowCells = options.skipLowSegments = options.earlyExit = options.emptySpaceSkipping = c.optimisations;
    options.heightPyramid = false; // it skips most of the corridor: this test is about a walk that pauses
    ColumnRenderer renderer(city, options);

    const int w = 65, h = 90; // odd: column w / 2 looks exactly along the corridor
    CameraPose pose;
    pose.position = {0.0, 1.7, 0.5};
    pose.yawDegrees = 0;
    pose.pitchDegrees = 0;
    RenderTarget target(w, h);
    target.bind();
    const FrameStats stats = renderer.render(pose, {w, h}, Shading::Classes, false);
    const ImageRGBA8 image = target.readColor();
    EXPECT_EQ(target.countFragments(), uint64_t(w) * uint64_t(h)) << "every pixel written exactly once";

    // The far wall's top is atan((2000 - 1.7) / 16000) = 7.1 degrees above the horizon (row h / 2 from
    // the bottom): 5.6 rows at 90 rows and 60 degrees. Rows 1..4 above the horizon show it in the middle
    // column (x = w / 2 looks along the corridor), sky above its top.
    const double focal = 0.5 * h / std::tan(30.0 * M_PI / 180.0);
    const double topRows = focal * (kFarHeight - 1.7) / (kLength + 0.2);
    ASSERT_GT(topRows, 5.0);
    const int horizonFromTop = h / 2;
    for (int above = 1; above <= 4; ++above) {
        EXPECT_EQ(classOfColor(image.rgb(w / 2, horizonFromTop - above)), CITY_CLASS_WALL)
            << c.name << ": row " << above << " above the horizon, " << stats.passes << " pass(es)";
    }
    EXPECT_EQ(classOfColor(image.rgb(w / 2, horizonFromTop - int(topRows) - 2)), CITY_CLASS_SKY) << c.name;
    if (renderer.glRenderer().find("llvmpipe") != std::string::npos) {
        EXPECT_GT(stats.passes, 1u) << c.name << ": a walk this long needs more than one pass on llvmpipe";
    }
}

// Pausing and resuming must not change a pixel: tiny loop budgets (a pause every few cells) and tiny
// GS windows (a full window inside a cell, resumed at its start; or in the terrain before the grid,
// resumed from the ray's start) against one uninterrupted pass.
TEST(ResumedWalkTest, PausesChangeNoPixel)
{
    OffscreenContext context;
    std::vector<Box> boxes;
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            const float x = float(i) * 14.0f, z = float(j) * 14.0f;
            boxes.push_back({x, z, x + 9, z + 9, 5.0f + float((i * 5 + j * 3) % 7) * 4.0f, (i + j) % 4 == 0});
        }
    }
    BakedCity city = test::makeCity(test::boxWalls(boxes), 2.0f);
    // Rolling terrain reaching 60 m beyond the grid on every side: the ground outside the grid is marched
    // too (before the grid for an eye outside it, and beyond it), so windows fill there as well.
    TerrainSpec& t = city.manifest.terrain;
    t.originX = -60;
    t.originZ = -60;
    t.cellSize = 10;
    t.samplesX = t.samplesZ = 22;
    city.terrain = {t.samplesX, t.samplesZ, 1, {}};
    for (uint32_t j = 0; j < t.samplesZ; ++j)
        for (uint32_t i = 0; i < t.samplesX; ++i)
            city.terrain.texels.push_back(floatBits(float(3.0 * std::sin(0.7 * i) * std::cos(0.5 * j) + 0.15 * i)));
    const int w = 160, h = 90;
    struct View {
        double x, y, z, yaw, pitch;
    };
    const View views[] = {{-50, 6.0, -45, 40, 0}, {-30, 60, -30, 45, -30}, {40, 5.0, 40, 200, 20}};
    for (const Pipeline pipeline : {Pipeline::Geometry, Pipeline::Compute}) {
        for (const Projection projection : {Projection::Thesis, Projection::Exact}) {
            ColumnRendererOptions whole;
            whole.pipeline = pipeline;
            whole.projection = projection;
            whole.iterationBudget = -1;
            ColumnRendererOptions paused = whole;
            paused.iterationBudget = 24;
            paused.spansPerPass = pipeline == Pipeline::Geometry ? 3 : 0;
            ColumnRenderer a(city, whole), b(city, paused);
            for (const View& v : views) {
                CameraPose pose;
                pose.position = {v.x, v.y, v.z};
                pose.yawDegrees = v.yaw;
                pose.pitchDegrees = v.pitch;
                RenderTarget ta(w, h), tb(w, h);
                ta.bind();
                const FrameStats sa = a.render(pose, {w, h}, Shading::Classes, false);
                const ImageRGBA8 ia = ta.readColor();
                tb.bind();
                const FrameStats sb = b.render(pose, {w, h}, Shading::Classes, false);
                const ImageRGBA8 ib = tb.readColor();
                const std::string what = std::string(pipeline == Pipeline::Geometry ? "geometry" : "compute") +
                                         (projection == Projection::Exact ? " exact" : " thesis") + " view yaw " +
                                         std::to_string(v.yaw);
                EXPECT_GT(sb.passes, sa.passes) << what << ": the small budget must pause walks";
                EXPECT_EQ(tb.countFragments(), uint64_t(w) * uint64_t(h)) << what;
                EXPECT_EQ(compareClassImages(ib, ia).differing, 0u) << what;
                EXPECT_EQ(tb.readDepth(), ta.readDepth()) << what;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Pipelines, LongRayTest,
                         ::testing::Values(Case{Pipeline::Geometry, false, "geometry"},
                                           Case{Pipeline::Compute, false, "compute"},
                                           Case{Pipeline::Geometry, true, "geometry_optimised"},
                                           Case{Pipeline::Compute, true, "compute_optimised"}),
                         [](const auto& param) { return std::string(param.param.name); });

} // namespace
} // namespace city
