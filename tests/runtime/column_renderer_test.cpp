// The column renderer on small in-memory scenes, offscreen through EGL (llvmpipe here). Every frame must
// have exactly one fragment per pixel; class views must hold only the five class colours.
#include "city/column_renderer.h"
#include "city/error.h"
#include "city/gl_context.h"
#include "city/render_target.h"
#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace city {
namespace {

using test::Box;
using test::pose;

constexpr uint32_t kGround = 0x00FF00, kWall = 0xFFFF00, kShop = 0xFF8000, kCeiling = 0x0000FF, kSky = 0x00FFFF;

struct Frame {
    ImageRGBA8 color;
    std::vector<float> depth;
    uint64_t fragments = 0;
    std::vector<uint32_t> perPixel;
    FrameStats stats;
};

class ColumnRendererTest : public ::testing::Test {
protected:
    OffscreenContext context; // no context is a failure, never a skip

    Frame render(ColumnRenderer& renderer, const CameraPose& pose, int width = 160, int height = 90,
                 Shading shading = Shading::Classes)
    {
        RenderTarget target(width, height);
        target.bind();
        Frame frame;
        frame.stats = renderer.render(pose, {width, height}, shading, true);
        frame.color = target.readColor();
        frame.depth = target.readDepth();
        frame.fragments = target.countFragments(&frame.perPixel);
        return frame;
    }

    static void expectOneFragmentPerPixel(const Frame& frame, const std::string& what)
    {
        const auto pixels = uint64_t(frame.color.width) * uint64_t(frame.color.height);
        EXPECT_EQ(frame.fragments, pixels) << what;
        size_t wrong = 0;
        for (uint32_t count : frame.perPixel) {
            wrong += count != 1 ? 1 : 0;
        }
        EXPECT_EQ(wrong, 0u) << what << ": pixels without exactly one fragment";
    }

    static void expectOnlyClassColours(const Frame& frame, const std::string& what)
    {
        std::set<uint32_t> seen;
        for (int y = 0; y < frame.color.height; ++y) {
            for (int x = 0; x < frame.color.width; ++x) {
                seen.insert(frame.color.rgb(x, y));
            }
        }
        for (uint32_t colour : seen) {
            EXPECT_TRUE(colour == kGround || colour == kWall || colour == kShop || colour == kCeiling || colour == kSky)
                << what << ": unexpected colour " << std::hex << colour;
        }
    }
};

// Pixel-row boundary (counted from the bottom) of height y on a wall at view depth d, pitch 0: the span
// edge nearest to the projected point, as the geometry shader computes it.
int boundaryRow(double y, double eyeY, double depth, int height)
{
    const double ndc = (y - eyeY) / (depth * std::tan(M_PI / 6.0));
    return int(std::floor((ndc + 1.0) * 0.5 * height + 0.5));
}

TEST_F(ColumnRendererTest, SingleBoxAppearsWhereExpectedWithExactDepth)
{
    // Eye at (0, 1.7, 0) looking along +X at a box whose front face is the plane x = 10, 5 m tall.
    // Pitch 0: a wall point at height y projects to NDC (y - 1.7) / (10 tan 30deg). At 160x90:
    //   y = 0: NDC -0.2944 -> boundary row floor(0.7056 * 45 + 0.5) = 32
    //   y = 5: NDC  0.5716 -> boundary row floor(1.5716 * 45 + 0.5) = 71
    // so GL rows 32..70 are wall: picture rows (top first) 90-1-70 = 19 .. 90-1-32 = 57. Rows 58..89 are
    // ground, rows 0..18 sky (the box's roof is not visible from below).
    const BakedCity city = test::makeCity(test::boxWalls({Box{10, -1, 12, 1, 5}}));
    ColumnRenderer renderer(city);
    const Frame frame = render(renderer, pose(0, 1.7, 0, 0));
    expectOneFragmentPerPixel(frame, "single box");
    expectOnlyClassColours(frame, "single box");
    ASSERT_EQ(boundaryRow(0, 1.7, 10, 90), 32);
    ASSERT_EQ(boundaryRow(5, 1.7, 10, 90), 71);
    for (int column : {79, 80}) {
        for (int row = 0; row < 90; ++row) {
            const uint32_t expected = row < 19 ? kSky : row <= 57 ? kWall : kGround;
            EXPECT_EQ(frame.color.rgb(column, row), expected) << "column " << column << " row " << row;
        }
    }
    // Depth of a wall pixel: view depth 10 through glm::perspective (n = 0.1, f = 20000), window [0, 1].
    const double n = kNearPlane, f = kFarPlane, z = 10.0;
    const double ndcZ = ((f + n) / (f - n) * z - 2.0 * f * n / (f - n)) / z;
    const double expectedDepth = 0.5 * ndcZ + 0.5;
    for (int row : {20, 38, 56}) {
        EXPECT_NEAR(frame.depth[size_t(row) * 160 + 80], expectedDepth, 2e-6) << "row " << row;
    }
    EXPECT_EQ(frame.depth[size_t(5) * 160 + 80], 1.0f) << "sky is at the far plane";
    // Left and right of the box (beyond its 2 m width at 10 m) there is only ground and sky.
    EXPECT_EQ(frame.color.rgb(5, 40), kSky);
    EXPECT_EQ(frame.color.rgb(5, 60), kGround);
    EXPECT_EQ(frame.stats.passes, 1u);
    // The pipeline-statistics query may count helper invocations (llvmpipe counts whole 4x4 blocks), so
    // it is only a lower-bounded cross-check; the counter attachment above is the exact count.
    EXPECT_GE(frame.stats.fragments, 160u * 90u) << "pipeline statistics cross-check";
}

TEST_F(ColumnRendererTest, OneFragmentPerPixelFromEveryViewpoint)
{
    // A 4x4 block of boxes of varying heights with 4 m streets, 2 m cells; grid origin at (-4, -4).
    std::vector<Box> boxes;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            const float x = float(i) * 12.0f, z = float(j) * 12.0f;
            boxes.push_back({x, z, x + 8, z + 8, 4.0f + float((i * 7 + j * 3) % 5) * 4.0f, (i + j) % 3 == 0});
        }
    }
    const BakedCity city = test::makeCity(test::boxWalls(boxes), 2.0f);
    ASSERT_EQ(city.manifest.grid.originX, -2.0f);
    ColumnRenderer renderer(city);
    struct View {
        const char* what;
        CameraPose pose;
    };
    const View views[] = {
        {"street, +X", pose(-5, 1.7, 10, 0)},
        {"street, -X", pose(60, 1.7, 10, 180)},
        {"street, +Z", pose(10, 1.7, -5, 90)},
        {"street, -Z", pose(10, 1.7, 60, 270)},
        {"diagonal", pose(-10, 1.7, -10, 45)},
        {"inside a building", pose(4, 1.7, 4, 30)},
        {"outside the grid looking away", pose(-50, 1.7, 10, 180)},
        {"outside the grid looking in, high", pose(-60, 80, -60, 45, -30)},
        {"on a grid corner", pose(10, 1.7, 10, 0)},          // x = -2 + 6 * 2, z likewise
        {"on a grid corner, diagonal", pose(10, 1.7, 10, 45)},
        {"on a grid line", pose(10, 1.7, 9.3, 90)},
        {"pitch +30", pose(-5, 1.7, 10, 10, 30)},
        {"pitch -30", pose(-5, 30, 10, 20, -30)},
        {"pitch -89 above", pose(20, 100, 20, 0, -89)},
        {"pitch +89", pose(10, 1.7, 10, 0, 89)},
        {"very near a wall", pose(-0.001, 1.7, 4, 0)},
        {"on a wall", pose(0, 1.7, 4, 0)},
        {"below ground", pose(10, -1, 10, 0)},
    };
    for (const View& view : views) {
        const Frame frame = render(renderer, view.pose);
        expectOneFragmentPerPixel(frame, view.what);
        expectOnlyClassColours(frame, view.what);
    }
}

TEST_F(ColumnRendererTest, HitsCountOnlyInsideTheCurrentCell)
{
    // Hard case 2. Grid of 16 m cells, x in [0, 80], z in [-32, 32]; eye outside at (-5, 1.7, 2) looking
    // +X. A long diagonal shop wall (10 m) runs from (60, -10) to (2, 15): it is listed in the first cell
    // on the ray (x 0..16) but crosses the ray only at x = 32.16. A 30 m wall box stands at x = 20 in the
    // second cell. Accepting the diagonal's hit in the first cell would draw it before the box (orange
    // under the box's yellow); correctly the box hides it: green up to the box's foot, yellow above.
    std::vector<Segment> segments = test::boxWalls({Box{20, 0, 22, 4, 30}});
    Segment diagonal;
    diagonal.x0 = 60;
    diagonal.z0 = -10;
    diagonal.x1 = 2;
    diagonal.z1 = 15;
    diagonal.ymax = 10;
    diagonal.flags = CITY_FLAG_SHOP;
    segments.push_back(diagonal);
    const BakedCity city = test::makeCity(segments, 16, GridSpec{0, -32, 16, 5, 4});
    ColumnRenderer renderer(city);
    const Frame frame = render(renderer, pose(-5, 1.7, 2, 0));
    expectOneFragmentPerPixel(frame, "cell order");
    const int foot = boundaryRow(0, 1.7, 25, 90), top = std::min(boundaryRow(30, 1.7, 25, 90), 90);
    for (int column : {79, 80}) {
        for (int glRow = 0; glRow < 90; ++glRow) {
            const uint32_t expected = glRow < foot ? kGround : glRow < top ? kWall : kSky;
            EXPECT_EQ(frame.color.rgb(column, 89 - glRow), expected) << "column " << column << " GL row " << glRow;
        }
    }
}

TEST_F(ColumnRendererTest, SharedPartyWallsLeaveNoCracks)
{
    // Hard cases 4 and 5: three boxes side by side share their walls (and corners) at z = -1 and 1.
    const BakedCity city = test::makeCity(test::boxWalls({Box{10, -3, 12, -1, 6}, Box{10, -1, 12, 1, 6}, Box{10, 1, 12, 3, 6}}), 1.0f);
    ColumnRenderer renderer(city);
    const Frame frame = render(renderer, pose(0, 1.7, 0, 0), 320, 180);
    expectOneFragmentPerPixel(frame, "party walls");
    // Columns whose ray meets x = 10 within |z| < 2.9 all show wall at the height of the eye.
    const double tanX = std::tan(M_PI / 6.0) * 320.0 / 180.0;
    for (int column = 0; column < 320; ++column) {
        const double ndcX = (2.0 * (column + 0.5)) / 320.0 - 1.0;
        const double z = 10.0 * ndcX * tanX;
        if (std::abs(z) < 2.9) {
            EXPECT_EQ(frame.color.rgb(column, 89), kWall) << "column " << column << " z " << z;
        }
    }
}

TEST_F(ColumnRendererTest, RaysGrazingAConvexCornerSeeTheWallNotTheRoof)
{
    // Hard case 4. From (1, 1.7, 16) at 321x181, columns 103 and 217 pass within the hit slack of the
    // corners (12, 12) and (12, 20) of two boxes: the ray meets one wall's end as a back face a hair
    // before the other wall's end as a front face. Back faces first at ties (right for party walls)
    // filled those columns with ceiling from the ground up; they must show ground, then wall.
    std::vector<Box> boxes;
    for (int c = 0; c < 6; ++c) {
        for (int r = 0; r < 6; ++r) {
            boxes.push_back({20.0f * float(c), 20.0f * float(r), 20.0f * float(c) + 12, 20.0f * float(r) + 12,
                             4.0f + float((c * 7 + r * 3) % 10) * 4});
        }
    }
    const BakedCity city = test::makeCity(test::boxWalls(boxes), 5.25f);
    ColumnRenderer renderer(city);
    const Frame frame = render(renderer, pose(1, 1.7, 16, 0), 321, 181);
    expectOneFragmentPerPixel(frame, "corner");
    for (int column = 0; column < 321; ++column) {
        EXPECT_EQ(frame.color.rgb(column, 180), kGround) << "column " << column << ": the street at the bottom row";
        EXPECT_NE(frame.color.rgb(column, 90), kCeiling) << "column " << column << ": no roof seen from below at eye height";
    }
}

TEST_F(ColumnRendererTest, BackToBackPartyWallsShowTheLowerRoof)
{
    // Hard case 5: two lots share a boundary at x = 14, each with its own wall there (back to back, ends
    // swapped). Seen from above, the ray leaves the 6 m lot through its back face and meets the 12 m
    // lot's front face at the same distance: the lower roof (ceiling) must come before the taller wall.
    const BakedCity city = test::makeCity(test::boxWalls({Box{10, -2, 14, 2, 6}, Box{14, -2, 18, 2, 12}}), 1.0f);
    ColumnRenderer renderer(city);
    const Frame frame = render(renderer, pose(0, 25, 0, 0, -45), 160, 180);
    expectOneFragmentPerPixel(frame, "party walls from above");
    std::vector<uint32_t> runs; // class runs of the centre column, bottom to top
    for (int row = 179; row >= 0; --row) {
        const uint32_t c = frame.color.rgb(80, row);
        if (runs.empty() || runs.back() != c) {
            runs.push_back(c);
        }
    }
    const std::vector<uint32_t> expected = {kGround, kWall, kCeiling, kWall, kCeiling, kGround};
    EXPECT_EQ(runs, expected);
}

// Many thin walls behind each other whose tops, seen from (0, 1, 0), rise by half a degree each (3 pixel
// rows at 360 rows for 60 degrees): the centre columns need about one span per wall, more than one
// geometry-shader invocation can emit. 8 m cells hold 16 walls, so a cell has more hits than the
// shader keeps at once and it draws them in batches.
BakedCity staircase(int walls)
{
    std::vector<Box> boxes;
    for (int i = 0; i < walls; ++i) {
        const double x = 5.0 + 0.5 * i;
        const double angle = (-10.0 + 0.5 * i) * M_PI / 180.0;
        boxes.push_back({float(x), -40, float(x + 0.2), 40, float(1.0 + x * std::tan(angle)), i % 2 == 1});
    }
    return test::makeCity(test::boxWalls(boxes), 8.0f);
}

TEST_F(ColumnRendererTest, OverflowingColumnsAreDrawnCompletelyInExtraPasses)
{
    const BakedCity city = staircase(100);
    ColumnRendererOptions quads;
    quads.spanOutput = SpanOutput::Quads; // the thesis' output: bounded per pass
    ColumnRenderer full(city, quads);
    ColumnRendererOptions small = quads;
    small.spansPerPass = 7;
    ColumnRenderer narrow(city, small);
    ASSERT_GT(full.spansPerPass(), 20);
    const CameraPose eye = pose(0, 1.0, 0, 0, 10);
    const Frame a = render(full, eye, 160, 360);
    const Frame b = render(narrow, eye, 160, 360);
    expectOneFragmentPerPixel(a, "staircase, full passes");
    expectOneFragmentPerPixel(b, "staircase, 7 spans a pass");
    expectOnlyClassColours(a, "staircase");
    EXPECT_GT(a.stats.maxColumnSpans, uint32_t(full.spansPerPass())) << "the scene must overflow one pass";
    EXPECT_GT(a.stats.passes, 1u);
    EXPECT_GT(b.stats.passes, a.stats.passes);
    EXPECT_EQ(a.color.pixels, b.color.pixels) << "the image must not depend on the span budget";
    EXPECT_EQ(a.depth, b.depth);
    // The highest walls really are there: the top of the centre column sees wall or roof, not sky.
    std::set<uint32_t> centre;
    for (int row = 0; row < 360; ++row) {
        centre.insert(a.color.rgb(80, row));
    }
    EXPECT_TRUE(centre.count(kCeiling) && centre.count(kWall) && centre.count(kShop));
}

TEST_F(ColumnRendererTest, TexturedViewCoversEveryPixel)
{
    const BakedCity city = test::makeCity(test::boxWalls({Box{10, -6, 16, 6, 12, false}, Box{10, 8, 14, 12, 4, true}}));
    ColumnRenderer renderer(city);
    const Frame frame = render(renderer, pose(0, 1.7, 0, 20, 5), 160, 90, Shading::Textured);
    expectOneFragmentPerPixel(frame, "textured");
    size_t black = 0;
    std::set<uint32_t> colours;
    for (int y = 0; y < 90; ++y) {
        for (int x = 0; x < 160; ++x) {
            black += frame.color.rgb(x, y) == 0 ? 1 : 0;
            colours.insert(frame.color.rgb(x, y));
        }
    }
    EXPECT_EQ(black, 0u);
    EXPECT_GT(colours.size(), 50u) << "textures, not flat colours";
}

TEST_F(ColumnRendererTest, RejectsTexturesLargerThanTheGpuAllows)
{
    BakedCity city = test::makeCity(test::boxWalls({Box{0, 0, 1, 1, 1}}));
    city.manifest.grid.cellsX = 20000;
    city.grid.width = 20000;
    city.grid.texels.assign(size_t(20000) * city.grid.height * 2, 0);
    try {
        ColumnRenderer renderer(city);
        FAIL() << "expected an error";
    } catch (const Error& error) {
        EXPECT_EQ(error.code(), ExitCode::Runtime);
        EXPECT_NE(std::string(error.what()).find("GL_MAX_TEXTURE_SIZE"), std::string::npos) << error.what();
    }
}

} // namespace
} // namespace city
