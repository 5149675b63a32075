// The three ways a frame is drawn must give the same pixels: the thesis' geometry shader emitting quads
// (the rasterizer decides which ray owns a pixel), and the geometry shader or a compute shader recording
// spans that the resolve pass looks up per pixel (SpanOutput::Resolve, the default: the resolve pass
// decides). Class view bitwise equal, depth within 1e-6, every pixel's span found exactly once, the
// same traversal work, on columns and on wedges.
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/render_target.h"
#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace city {
namespace {

using test::Box;
using test::pose;

struct Frame {
    ImageRGBA8 color;
    std::vector<float> depth;
    uint64_t fragments = 0;
    std::vector<uint32_t> perPixel;
    FrameStats stats;
};

Frame render(ColumnRenderer& renderer, const CameraPose& p, int w, int h)
{
    RenderTarget target(w, h);
    target.bind();
    Frame frame;
    frame.stats = renderer.render(p, {w, h}, Shading::Classes, false);
    frame.color = target.readColor();
    frame.depth = target.readDepth();
    frame.fragments = target.countFragments(&frame.perPixel);
    return frame;
}

BakedCity blocks()
{
    std::vector<Box> boxes;
    for (int i = 0; i < 5; ++i) {
        for (int j = 0; j < 5; ++j) {
            const float x = float(i) * 16.0f, z = float(j) * 16.0f;
            boxes.push_back({x, z, x + 10, z + 10, 6.0f + float((i * 7 + j * 3) % 6) * 5.0f, (i + j) % 3 == 0});
        }
    }
    return test::makeCity(test::boxWalls(boxes), 2.0f);
}

// Walls behind each other whose tops rise by half a degree each: columns overflow the geometry shader.
BakedCity staircase()
{
    std::vector<Box> boxes;
    for (int i = 0; i < 100; ++i) {
        const double x = 5.0 + 0.5 * i;
        const double angle = (-10.0 + 0.5 * i) * M_PI / 180.0;
        boxes.push_back({float(x), -40, float(x + 0.2), 40, float(1.0 + x * std::tan(angle)), i % 2 == 1});
    }
    return test::makeCity(test::boxWalls(boxes), 8.0f);
}

void expectSamePixels(const Frame& a, const Frame& b, int w, int h, const std::string& name)
{
    EXPECT_EQ(b.fragments, uint64_t(w) * h) << name;
    size_t wrong = 0;
    for (uint32_t count : b.perPixel) {
        wrong += count != 1 ? 1 : 0;
    }
    EXPECT_EQ(wrong, 0u) << name << ": pixels that did not find exactly one span";
    size_t differing = 0, firstX = 0, firstY = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            if (a.color.rgb(x, y) != b.color.rgb(x, y) && differing++ == 0) {
                firstX = size_t(x);
                firstY = size_t(y);
            }
        }
    }
    EXPECT_EQ(differing, 0u) << name << ": class view differs, first at " << firstX << "," << firstY;
    double worst = 0;
    for (size_t i = 0; i < a.depth.size(); ++i) {
        worst = std::max(worst, double(std::abs(a.depth[i] - b.depth[i])));
    }
    EXPECT_LE(worst, 1e-6) << name << ": depth";
}

void compare(const BakedCity& city, Projection projection, const std::vector<CameraPose>& cameras, int w, int h, const char* what)
{
    ColumnRendererOptions quadOptions, gsOptions, csOptions;
    quadOptions.projection = gsOptions.projection = csOptions.projection = projection;
    quadOptions.gpuCounters = gsOptions.gpuCounters = csOptions.gpuCounters = true;
    quadOptions.spanOutput = SpanOutput::Quads;
    csOptions.pipeline = Pipeline::Compute;
    ColumnRenderer quads(city, quadOptions), gs(city, gsOptions), cs(city, csOptions);
    for (size_t k = 0; k < cameras.size(); ++k) {
        const std::string name = std::string(what) + ", camera " + std::to_string(k);
        const Frame q = render(quads, cameras[k], w, h), a = render(gs, cameras[k], w, h), b = render(cs, cameras[k], w, h);
        expectSamePixels(q, a, w, h, name + " (quads vs geometry resolve)");
        expectSamePixels(q, b, w, h, name + " (quads vs compute resolve)");
        EXPECT_EQ(a.stats.counters.cellsVisited, b.stats.counters.cellsVisited) << name << ": same traversal";
        EXPECT_EQ(a.stats.counters.segmentTests, b.stats.counters.segmentTests) << name << ": same traversal";
        EXPECT_EQ(a.stats.maxColumnSpans, b.stats.maxColumnSpans) << name;
        // A GS window that fills resumes at the start of its cell, which is walked again; walks paused for
        // the loop budget resume where they stopped, so the counts agree without overflow.
        if (q.stats.maxColumnSpans <= uint32_t(quads.spansPerPass())) {
            EXPECT_EQ(q.stats.counters.cellsVisited, a.stats.counters.cellsVisited) << name << ": same traversal";
        }
    }
}

TEST(ComputePipelineTest, ColumnsMatchTheGeometryShader)
{
    OffscreenContext context;
    const std::vector<CameraPose> cameras = {pose(-6, 1.7, 13, 0, 0), pose(-20, 40, -20, 45, -30), pose(40, 1.7, 13, 200, 10),
                                             pose(13, 1.7, 13, 45, 0)};
    compare(blocks(), Projection::Thesis, cameras, 160, 90, "blocks, thesis projection");
    compare(staircase(), Projection::Thesis, {pose(0, 1.0, 0, 0, 10), pose(0, 1.0, 0, 0, 0)}, 160, 360, "staircase (GS passes)");
}

// A ray with more spans than the span texture holds per ray: the renderer grows the capacity and traces
// the frame again, and nothing of the column is lost.
TEST(ComputePipelineTest, SpanCapacityGrowsForDeepColumns)
{
    OffscreenContext context;
    const BakedCity city = staircase();
    for (Pipeline pipeline : {Pipeline::Geometry, Pipeline::Compute}) {
        ColumnRendererOptions options;
        options.pipeline = pipeline;
        ColumnRenderer renderer(city, options);
        const Frame first = render(renderer, pose(0, 1.0, 0, 0, 10), 160, 360);
        EXPECT_GT(first.stats.maxColumnSpans, 64u) << "the scene must need more than the initial capacity";
        EXPECT_GE(first.stats.traces, 2u);
        const Frame second = render(renderer, pose(0, 1.0, 0, 0, 10), 160, 360);
        EXPECT_EQ(second.stats.traces, 1u) << "the grown capacity is kept";
        EXPECT_EQ(first.color.pixels, second.color.pixels);
        EXPECT_EQ(second.fragments, 160u * 360u);
    }
}

TEST(ComputePipelineTest, WedgesMatchTheGeometryShader)
{
    OffscreenContext context;
    const std::vector<CameraPose> cameras = {pose(-6, 1.7, 13, 20, 30),   pose(-30, 70, -30, 45, -45), pose(-6, 1.7, 13, 20, 60),
                                             pose(-30, 70, -30, 45, -60), pose(40, 1.7, 13, 200, 5),   pose(-6, 20, 13, 33, -20)};
    compare(blocks(), Projection::Exact, cameras, 160, 90, "blocks, exact projection");
    compare(blocks(), Projection::Exact, {pose(-6, 1.7, 13, 20, 45), pose(-30, 70, -30, 45, -59.9)}, 97, 131, "blocks, odd size");
}

TEST(ComputePipelineTest, TexturedViewCoversEveryPixel)
{
    OffscreenContext context;
    const BakedCity city = blocks();
    ColumnRendererOptions options;
    options.pipeline = Pipeline::Compute;
    ColumnRenderer cs(city, options);
    for (const CameraPose& p : {pose(-6, 1.7, 13, 20, 0), pose(-30, 70, -30, 45, -40)}) {
        RenderTarget target(160, 90);
        target.bind();
        cs.render(p, {160, 90}, Shading::Textured, false);
        EXPECT_EQ(target.countFragments(), 160u * 90u);
        const ImageRGBA8 image = target.readColor();
        size_t black = 0;
        for (int y = 0; y < 90; ++y) {
            for (int x = 0; x < 160; ++x) {
                black += image.rgb(x, y) == 0 ? 1 : 0;
            }
        }
        EXPECT_EQ(black, 0u);
    }
}

} // namespace
} // namespace city
