// The exact projection (DESIGN hard case 8): one ray per screen line through the vertical vanishing
// point, drawn as wedges. At pitch 0 it is the thesis' column renderer; at any pitch within +-60 degrees
// it draws exactly one fragment per pixel and matches a depth-buffered rasterization of the same walls
// and roofs (the reference renderer) up to edge pixels, where the thesis' projection drifts by many
// pixels. The mismatch figures are printed ("[ mismatch ]" lines) for the benchmark report.
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/image.h"
#include "city/image_compare.h"
#include "city/reference_renderer.h"
#include "city/render_target.h"
#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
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

std::vector<Box> blocks()
{
    std::vector<Box> boxes;
    for (int i = 0; i < 5; ++i) {
        for (int j = 0; j < 5; ++j) {
            const float x = float(i) * 16.0f, z = float(j) * 16.0f;
            boxes.push_back({x, z, x + 10, z + 10, 6.0f + float((i * 7 + j * 3) % 6) * 5.0f, (i + j) % 3 == 0});
        }
    }
    return boxes;
}

class ExactPitchTest : public ::testing::Test {
public:
    OffscreenContext context;

    static Frame render(ColumnRenderer& renderer, const CameraPose& p, const Viewport& view)
    {
        RenderTarget target(view.width, view.height);
        target.bind();
        Frame frame;
        frame.stats = renderer.render(p, view, Shading::Classes, false);
        frame.color = target.readColor();
        frame.depth = target.readDepth();
        frame.fragments = target.countFragments(&frame.perPixel);
        return frame;
    }

    static ImageRGBA8 reference(ReferenceRenderer& renderer, const CameraPose& p, const Viewport& view)
    {
        RenderTarget target(view.width, view.height);
        target.bind();
        renderer.render(p, view);
        return target.readColor();
    }
};

ReferenceScene referenceOf(const BakedCity& city, const std::vector<Box>& boxes)
{
    ReferenceScene scene = referenceSceneFromBaked(city);
    for (const Box& b : boxes) {
        scene.roofs.push_back({{b.x0, b.height, b.z0}, {b.x1, b.height, b.z0}, {b.x1, b.height, b.z1}, {b.x0, b.height, b.z1}});
    }
    return scene;
}

void expectExactlyOneFragmentPerPixel(const Frame& frame, const std::string& what)
{
    EXPECT_EQ(frame.fragments, uint64_t(frame.color.width) * uint64_t(frame.color.height)) << what;
    size_t wrong = 0;
    std::string where;
    for (size_t i = 0; i < frame.perPixel.size(); ++i) {
        if (frame.perPixel[i] != 1) {
            if (++wrong <= 6) {
                where += " (" + std::to_string(i % size_t(frame.color.width)) + "," + std::to_string(i / size_t(frame.color.width)) +
                         ")=" + std::to_string(frame.perPixel[i]);
            }
        }
    }
    EXPECT_EQ(wrong, 0u) << what << ": pixels without exactly one fragment, first (x, y from the top):" << where;
    size_t unclassified = 0;
    for (int y = 0; y < frame.color.height; ++y) {
        for (int x = 0; x < frame.color.width; ++x) {
            unclassified += classOfColor(frame.color.rgb(x, y)) < 0 ? 1 : 0;
        }
    }
    EXPECT_EQ(unclassified, 0u) << what << ": unclassified colours";
}

void saveArtifact(const ImageRGBA8& test, const ImageRGBA8& ref, const std::string& name)
{
    if (const char* folder = std::getenv("CITY_TEST_ARTIFACTS")) {
        std::filesystem::create_directories(folder);
        writeComparisonPng(test, ref, std::filesystem::path(folder) / (name + ".png"));
    }
}

TEST_F(ExactPitchTest, AtPitchZeroItIsTheColumnRenderer)
{
    const std::vector<Box> boxes = blocks();
    const BakedCity city = test::makeCity(test::boxWalls(boxes), 2.0f);
    ColumnRendererOptions thesis;
    thesis.projection = Projection::Thesis;
    ColumnRenderer exact(city), columns(city, thesis);
    for (const CameraPose& p : {pose(-6, 1.7, 13, 0, 0), pose(-20, 30, -20, 45, 0), pose(40, 1.7, 13, 200, 0),
                                pose(-6, 1.7, 13, 10, 5e-5)}) {
        const Frame a = render(exact, p, {160, 90}), b = render(columns, p, {160, 90});
        EXPECT_EQ(a.color.pixels, b.color.pixels);
        EXPECT_EQ(a.depth, b.depth);
        expectExactlyOneFragmentPerPixel(a, "pitch 0");
    }
}

TEST_F(ExactPitchTest, OneFragmentPerPixelAtAnyPitch)
{
    const std::vector<Box> boxes = blocks();
    const BakedCity city = test::makeCity(test::boxWalls(boxes), 2.0f);
    ColumnRenderer exact(city);
    const double pitches[] = {-60, -59.9, -45, -30, -20, -5, -0.5, -0.001, 0.001, 0.5, 5, 20, 30, 45, 59.9, 60};
    for (const Viewport view : {Viewport{160, 90}, Viewport{97, 131}}) {
        for (double pitch : pitches) {
            for (double yaw : {0.0, 33.0, 90.0}) {
                const double y = pitch < 0 ? 50.0 : 1.7;
                const Frame frame = render(exact, pose(-8, y, 13, yaw, pitch), view);
                expectExactlyOneFragmentPerPixel(frame, "pitch " + std::to_string(pitch) + " yaw " + std::to_string(yaw) +
                                                            " " + std::to_string(view.width) + "x" + std::to_string(view.height));
            }
        }
    }
}

TEST_F(ExactPitchTest, OneFragmentPerPixelAt1280x720)
{
    // The benchmark's size: about 1500-3000 wedges, fixed rows down to 16 near +-60 degrees.
    const std::vector<Box> boxes = blocks();
    const BakedCity city = test::makeCity(test::boxWalls(boxes), 2.0f);
    ColumnRenderer exact(city);
    for (double pitch : {-45.0, 20.0, 60.0}) {
        const Frame frame = render(exact, pose(-8, pitch < 0 ? 50.0 : 1.7, 13, 30, pitch), {1280, 720});
        expectExactlyOneFragmentPerPixel(frame, "1280x720, pitch " + std::to_string(pitch));
    }
}

TEST_F(ExactPitchTest, MatchesTheReferenceWhereTheThesisProjectionDrifts)
{
    const std::vector<Box> boxes = blocks();
    const BakedCity city = test::makeCity(test::boxWalls(boxes), 2.0f);
    ReferenceRenderer referenceRenderer(referenceOf(city, boxes));
    ColumnRendererOptions thesisOptions;
    thesisOptions.projection = Projection::Thesis;
    ColumnRenderer exact(city), thesis(city, thesisOptions);
    const Viewport view{320, 180};
    struct View {
        double x, y, z, yaw;
    };
    // Looking up from the street, and down from above the blocks.
    const View up{-6, 1.7, 13, 20}, down{-30, 70, -30, 45};
    for (double pitch : {-60.0, -45.0, -30.0, -20.0, 20.0, 30.0, 45.0, 60.0}) {
        const View& v = pitch > 0 ? up : down;
        const CameraPose p = pose(v.x, v.y, v.z, v.yaw, pitch);
        const ImageRGBA8 ref = reference(referenceRenderer, p, view);
        const Frame e = render(exact, p, view), t = render(thesis, p, view);
        expectExactlyOneFragmentPerPixel(e, "exact, pitch " + std::to_string(pitch));
        const ImageComparison ce = compareClassImages(e.color, ref), ct = compareClassImages(t.color, ref);
        std::printf("[ mismatch ] pitch %+5.1f: exact %.3f%% interior (%.3f%% all), thesis %.3f%% interior (%.3f%% all)\n", pitch,
                    100 * ce.interiorFraction(), 100 * ce.differingFraction(), 100 * ct.interiorFraction(),
                    100 * ct.differingFraction());
        // 0.076 % at pitch -30 before lone back faces beyond a corner were skipped (lines of ceiling
        // through the ground towards the vanishing point); 0.002 % at most since.
        EXPECT_LE(ce.interiorFraction(), 0.0002) << "pitch " << pitch << ": " << describe(ce);
        // A wedge is up to a pixel wide and drawn with its middle ray: a gap narrower than that between two
        // silhouettes can show through on a pixel that is not next to a reference boundary. Rare.
        EXPECT_LE(ce.seeThrough, ce.pixels / 2000) << "pitch " << pitch << ": " << describe(ce);
        if (std::abs(pitch) >= 30) {
            EXPECT_GT(ct.interiorFraction(), 5 * ce.interiorFraction() + 0.002) << "pitch " << pitch;
        }
        saveArtifact(e.color, ref, "exact_pitch_" + std::to_string(int(pitch)));
        saveArtifact(t.color, ref, "thesis_pitch_" + std::to_string(int(pitch)));
    }
}

TEST_F(ExactPitchTest, WedgeWidthTradesRaysForError)
{
    const std::vector<Box> boxes = blocks();
    const BakedCity city = test::makeCity(test::boxWalls(boxes), 2.0f);
    ReferenceRenderer referenceRenderer(referenceOf(city, boxes));
    const Viewport view{320, 180};
    const CameraPose up = pose(-6, 1.7, 13, 20, 30), down = pose(-30, 70, -30, 45, -30);
    const ImageRGBA8 refUp = reference(referenceRenderer, up, view), refDown = reference(referenceRenderer, down, view);
    for (float width : {0.25f, 0.5f, 1.0f, 2.0f}) {
        ColumnRendererOptions options;
        options.wedgeWidth = width;
        options.gpuCounters = true;
        ColumnRenderer renderer(city, options);
        const Frame a = render(renderer, up, view), b = render(renderer, down, view);
        expectExactlyOneFragmentPerPixel(a, "wedge width " + std::to_string(width));
        expectExactlyOneFragmentPerPixel(b, "wedge width " + std::to_string(width));
        const ImageComparison ca = compareClassImages(a.color, refUp), cb = compareClassImages(b.color, refDown);
        std::printf("[ mismatch ] wedge width %.2f px: %llu rays, pitch +30 %.3f%% interior, pitch -30 %.3f%% interior\n", width,
                    (unsigned long long)a.stats.counters.rays, 100 * ca.interiorFraction(), 100 * cb.interiorFraction());
        if (width <= 1.0f) {
            EXPECT_LE(ca.interiorFraction(), 0.005);
            EXPECT_LE(cb.interiorFraction(), 0.005);
        }
    }
}

} // namespace
} // namespace city
