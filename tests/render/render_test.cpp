// End-to-end render tests (issue "cityplay", Tests): input scene -> bakeScene -> ColumnRenderer, compared
// pixel by pixel in the class view with ReferenceRenderer drawing the same walls and roofs as plain
// depth-buffered triangles, at pitch 0 where the column renderer is exact. The cameras are the DESIGN
// hard cases. Assertions per image: interior (non-edge) mismatches at most 0.5% of the pixels, no
// see-through pixels away from edges, no colour outside the five classes, exactly one fragment a pixel.
//
// Set CITY_TEST_ARTIFACTS=folder to save every compared pair as <test>.png: column render, reference,
// differences (grey: edge, red: interior, magenta: see-through, white: unclassified).
//
// These tests were checked to catch real faults (once, by hand, on a copy of the tree): see the notes at
// the end of this file.
#include "city/bake.h"
#include "city/column_renderer.h"
#include "city/image_compare.h"
#include "city/input_readers.h"
#include "city/reference_renderer.h"
#include "city/render_target.h"
#include "city/wall_extractor.h"

#include "gl_fixture.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <ostream>
#include <string>

namespace city::test {
namespace {

// Odd sizes put the centre column's ray exactly along the view direction (NDC x = 0), so cameras with
// yaw 0 / 90 / 180 / 270 have one ray exactly parallel to a grid axis (hard case 3).
constexpr Viewport kView{321, 181};
constexpr double kMaxInteriorFraction = 0.005;

// A baked scene and, independently derived from the same input, what the reference draws.
struct Scenario {
    InputScene input;
    BakeOptions options;
    BakeReport report;
    BakedCity baked;
    ReferenceScene reference;
};

// How the reference treats a wall whose bottom is above the ground plane (terrain, hillside buildings).
enum class RaisedWalls {
    AsModelled,   // floating where the input puts them
    DownToGround, // extended down to the ground plane: the baked model (flat ground, the column
                  // renderer continues a raised facade down to the ground)
};

// The reference input: the walls extractWalls keeps (as the bake does, shop when the wall starts less
// than shopHeight above the lowest wall bottom, as BakeOptions documents), the up-facing polygons as
// roofs, and the ground at the lowest wall bottom; all in the baked city's local frame.
ReferenceScene referenceFromInput(const InputScene& input, const std::array<double, 3>& origin, const BakeOptions& options,
                                  RaisedWalls raised = RaisedWalls::AsModelled) {
    const ExtractResult extracted = extractWalls(input, options.extract);
    double ground = std::numeric_limits<double>::infinity();
    for (const Wall& w : extracted.walls)
        ground = std::min(ground, w.ymin);
    ReferenceScene scene;
    scene.origin = origin;
    scene.groundHeight = float(ground - origin[1]);
    for (const Wall& w : extracted.walls) {
        Segment s;
        s.x0 = float(w.p0.x - origin[0]);
        s.z0 = float(w.p0.y - origin[2]);
        s.x1 = float(w.p1.x - origin[0]);
        s.z1 = float(w.p1.y - origin[2]);
        s.ymin = float(w.ymin - origin[1]);
        s.ymax = float(w.ymax - origin[1]);
        s.topDrop = float(w.topDrop); // a sloped top (v5)
        s.flags = w.ymin - ground < options.shopHeight ? CITY_FLAG_SHOP : 0u;
        if (raised == RaisedWalls::DownToGround)
            s.ymin = scene.groundHeight;
        scene.walls.push_back(s);
    }
    scene.roofs = upFacingPolygons(input, origin);
    return scene;
}

Scenario makeScenario(InputScene input, BakeOptions options = {}, RaisedWalls raised = RaisedWalls::AsModelled) {
    Scenario s;
    s.input = std::move(input);
    s.options = options;
    s.baked = bakeScene(s.input, s.options, s.report);
    s.reference = referenceFromInput(s.input, s.baked.manifest.origin, s.options, raised);
    return s;
}

// Bake options whose terrain is one flat plane at the lowest wall bottom, so these tests look at walls and
// roofs alone. (The fitted terrain against the reference, which draws it too, is terrain_render_test.)
BakeOptions flatGround() {
    BakeOptions options;
    options.terrain.tolerance = std::numeric_limits<double>::infinity();
    return options;
}

struct RenderPair {
    ImageRGBA8 column, reference;
    uint64_t fragments = 0;
    FrameStats stats;
    ImageComparison comparison;
};

std::string currentTestName() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : name)
        if (c == '/')
            c = '_';
    return name;
}

// Renders `pose` with both renderers and compares. Artifacts are named after the test, plus a
// running number when a test renders several views.
RenderPair renderBoth(const Scenario& s, const CameraPose& pose, const Viewport& view = kView,
                      ColumnRendererOptions options = {}) {
    static std::string lastTest;
    static int serial = 0;
    const std::string test = currentTestName();
    serial = test == lastTest ? serial + 1 : 0;
    lastTest = test;
    const std::string name = serial ? test + "_" + std::to_string(serial) : test;
    RenderPair out;
    RenderTarget target(view.width, view.height);
    {
        ColumnRenderer column(s.baked, std::move(options));
        target.bind();
        out.stats = column.render(pose, view, Shading::Classes, true);
        out.column = target.readColor();
        out.fragments = target.countFragments();
    }
    {
        ReferenceRenderer reference(s.reference);
        target.bind();
        reference.render(pose, view);
        out.reference = target.readColor();
    }
    out.comparison = compareClassImages(out.column, out.reference);
    if (const auto dir = artifactDir())
        writeComparisonPng(out.column, out.reference, *dir / (name + ".png"));
    std::printf("[ render   ] %s: %s, passes %u\n", name.c_str(), describe(out.comparison).c_str(), out.stats.passes);
    return out;
}

void expectMatches(const RenderPair& p, double maxInterior = kMaxInteriorFraction) {
    const ImageComparison& c = p.comparison;
    EXPECT_LE(c.interiorFraction(), maxInterior) << describe(c);
    EXPECT_EQ(c.seeThrough, 0u) << describe(c);
    EXPECT_EQ(c.unclassifiedTest, 0u) << describe(c);
    EXPECT_EQ(c.unclassifiedReference, 0u) << describe(c);
    EXPECT_EQ(p.fragments, uint64_t(p.column.width) * uint64_t(p.column.height)) << "fragments per pixel is not 1";
}

// World position of grid line (i, j) of a baked city (grid origin + i, j cells), in double.
glm::dvec2 gridPoint(const BakedCity& city, int i, int j) {
    const Manifest& m = city.manifest;
    return {m.origin[0] + double(m.grid.originX) + double(i) * double(m.grid.cellSize),
            m.origin[2] + double(m.grid.originZ) + double(j) * double(m.grid.cellSize)};
}

// The grid line index nearest to world coordinate `w` along x (axis 0) or z (axis 1).
int nearestLine(const BakedCity& city, int axis, double w) {
    const Manifest& m = city.manifest;
    const double o = m.origin[axis == 0 ? 0 : 2] + double(axis == 0 ? m.grid.originX : m.grid.originZ);
    return int(std::lround((w - o) / double(m.grid.cellSize)));
}

// ---------------------------------------------------------------------------------------------------
// A 6 x 6 grid of 12 m boxes, 8 m streets, heights 4..40 m, fixed seed. Box column c spans
// x in [20c, 20c + 12], streets x in [20c + 12, 20c + 20]; the same along z.

const std::vector<Box>& cityBoxes() {
    static const std::vector<Box> boxes = boxGrid(6, 6, 0, 0, 12, 8, 4, 40, 42);
    return boxes;
}

const Scenario& boxCity() {
    static const Scenario s = makeScenario(boxScene(cityBoxes()));
    return s;
}

bool insideBox(double x, double z) {
    for (const Box& b : cityBoxes())
        if (x >= b.x0 && x <= b.x1 && z >= b.z0 && z <= b.z1)
            return true;
    return false;
}

struct NamedCamera {
    const char* name;
    CameraPose (*pose)(const BakedCity&);
};

void PrintTo(const NamedCamera& camera, std::ostream* os) { *os << camera.name; }

constexpr double kEyeHeight = 1.7;

// Street centre lines: x (or z) = 16, 36, 56, ...
const NamedCamera kBoxCameras[] = {
    {"StreetAlongPlusX", [](const BakedCity&) { return CameraPose{{1, kEyeHeight, 16}, 0, 0}; }},
    {"StreetAlongMinusX", [](const BakedCity&) { return CameraPose{{111, kEyeHeight, 36}, 180, 0}; }},
    {"StreetAlongPlusZ", [](const BakedCity&) { return CameraPose{{16, kEyeHeight, 1}, 90, 0}; }},
    {"StreetAlongMinusZ", [](const BakedCity&) { return CameraPose{{56, kEyeHeight, 111}, 270, 0}; }},
    {"StreetBetweenBoxesOblique", [](const BakedCity&) { return CameraPose{{16, kEyeHeight, 26}, 60, 0}; }},
    // Eye exactly on a grid line (x), in a street, looking obliquely.
    {"EyeOnGridLine",
     [](const BakedCity& c) {
         const double x = gridPoint(c, nearestLine(c, 0, 36.0), 0).x;
         return CameraPose{{x, kEyeHeight, 57}, 30, 0};
     }},
    // Eye exactly on a cell corner at a street crossing, looking along the cell diagonal: the central
    // rays pass through grid corners.
    {"EyeOnCellCornerDiagonal",
     [](const BakedCity& c) {
         const glm::dvec2 p = gridPoint(c, nearestLine(c, 0, 36.0), nearestLine(c, 1, 36.0));
         return CameraPose{{p.x, kEyeHeight, p.y}, 45, 0};
     }},
    // Same corner, looking exactly along +X: the centre column's ray runs along a grid line.
    {"EyeOnCellCornerAlongGridLine",
     [](const BakedCity& c) {
         const glm::dvec2 p = gridPoint(c, nearestLine(c, 0, 36.0), nearestLine(c, 1, 36.0));
         return CameraPose{{p.x, kEyeHeight, p.y}, 0, 0};
     }},
    {"OutsideLookingIn", [](const BakedCity&) { return CameraPose{{-30, 8, 50}, 10, 0}; }},
    {"OutsideBeyondTheFarCorner", [](const BakedCity&) { return CameraPose{{150, 5, 140}, 225, 0}; }},
    {"OutsideAlongTheGridEdge", [](const BakedCity&) { return CameraPose{{-20, kEyeHeight, 0}, 0, 0}; }},
    // At a street crossing looking exactly at the corner (12, 12) of the first box: the centre ray
    // passes through the corner shared by two walls (hard case 4).
    {"AtBuildingCorner", [](const BakedCity&) { return CameraPose{{16, kEyeHeight, 16}, 225, 0}; }},
    {"CloseToBuildingCorner", [](const BakedCity&) { return CameraPose{{12.5, kEyeHeight, 12.5}, 225, 0}; }},
    // 1 cm from the south walls (z = 20) of the second box row, looking along them (+X): the walls
    // fill the right half of the view, seen at a grazing angle.
    {"GrazingWallOnTheRight", [](const BakedCity&) { return CameraPose{{1, kEyeHeight, 19.99}, 0, 0}; }},
    {"GrazingWallOnTheLeft", [](const BakedCity&) { return CameraPose{{1, kEyeHeight, 12.01}, 0, 0}; }},
    // High above the roofs, looking at the horizon: roofs (ceiling spans) and walls seen from above.
    {"HighAboveTheRoofs", [](const BakedCity&) { return CameraPose{{-15, 60, -15}, 45, 0}; }},
    {"AboveTheRoofsInside", [](const BakedCity&) { return CameraPose{{56, 45, 56}, 20, 0}; }},
};

class BoxCity : public GlTest, public ::testing::WithParamInterface<NamedCamera> {};

TEST_P(BoxCity, MatchesReference) {
    const Scenario& s = boxCity();
    const CameraPose pose = GetParam().pose(s.baked);
    ASSERT_FALSE(insideBox(pose.position.x, pose.position.z)) << "the camera stands inside a building";
    expectMatches(renderBoth(s, pose));
}

INSTANTIATE_TEST_SUITE_P(Cameras, BoxCity, ::testing::ValuesIn(kBoxCameras),
                         [](const ::testing::TestParamInfo<NamedCamera>& p) { return std::string(p.param.name); });

// Geometry-shader output is bounded (hard case 6): with 2 spans per pass every column needs several
// passes, and must still come out complete and identical in class to one pass.
TEST_F(GlTest, SpansOverflowIntoExtraPassesCompletely) {
    const Scenario& s = boxCity();
    ColumnRendererOptions options;
    options.spanOutput = SpanOutput::Quads; // the thesis' output: bounded per pass
    options.spansPerPass = 2;
    const RenderPair p = renderBoth(s, {{1, kEyeHeight, 16}, 0, 0}, kView, options);
    EXPECT_GT(p.stats.passes, 1u);
    expectMatches(p);
}

// The same city moved to UTM-sized coordinates (world offset added to the input in double, camera
// moved by the same offset) must render the identical image: the bake's origin absorbs the offset.
TEST_F(GlTest, UtmOffsetRendersIdentically) {
    const std::array<double, 3> offset{447000, 0, 5350000};
    const Scenario& home = boxCity();
    const Scenario away = makeScenario(boxScene(cityBoxes(), offset));
    for (const CameraPose& pose : {CameraPose{{1, kEyeHeight, 16}, 0, 0}, CameraPose{{-40, 120, -40}, 45, 0}}) {
        CameraPose moved = pose;
        moved.position += glm::dvec3(offset[0], offset[1], offset[2]);
        const RenderPair a = renderBoth(home, pose), b = renderBoth(away, moved);
        EXPECT_EQ(a.column.pixels, b.column.pixels) << "column render changed with the world offset";
        EXPECT_EQ(a.reference.pixels, b.reference.pixels) << "reference render changed with the world offset";
        expectMatches(b);
    }
}

// Hit order (hard case 2): a long wall seen at a grazing angle is listed in the cell next to the eye
// but hit 60..270 m away, behind a box 20 m away whose cells come later along the rays. Drawn when
// first listed rather than in distance order, the far wall fills the column first and leaves ground
// showing through the lower part of the box (about 10 rows over 12 columns).
TEST_F(GlTest, FarWallListedInNearCellsIsDrawnInDistanceOrder) {
    InputScene scene = boxScene({{20, 1.5, 26, 4.5, 0, 20}});
    addWall(scene, {300, 40}, {1, 5}, 0, 10); // faces the eye (normal towards -z)
    BakeOptions options;
    options.cellSize = 16; // the wall's first cell holds the eye's rays before the box's cell does
    const Scenario s = makeScenario(std::move(scene), options);
    for (double yaw : {9.0, 9.5, 10.0})
        expectMatches(renderBoth(s, {{0, kEyeHeight, 0}, yaw, 0}));
}

// A cell listing more than 254 entries keeps its count in the list (format v4, "Long cell lists"): 100
// boxes (400 walls, 100 roofs) in one 64 m cell are drawn whole, from the street and from above. With
// the count read from the grid (255) or the list's count entry read as a segment, boxes go missing.
TEST_F(GlTest, ALongCellListIsDrawnWhole) {
    BakeOptions options = flatGround();
    options.cellSize = 64;
    const Scenario s = makeScenario(boxScene(boxGrid(10, 10, 2, 2, 3, 2.5, 4, 20, 7)), options);
    ASSERT_EQ(cellCount(s.baked.grid.at(0, 0, 0)), CITY_CELL_COUNT_IN_LIST);
    ASSERT_GE(s.baked.manifest.maxSegmentsPerCell, 400u);
    expectMatches(renderBoth(s, {{-10, kEyeHeight, -10}, 45, 0}));
    expectMatches(renderBoth(s, {{-20, 60, -20}, 45, -35}));
}

// A building standing higher than the ground plane (a hillside: the ground is the lowest wall bottom
// of the scene, here a low box in front). The column renderer continues a raised facade downwards;
// it must stop at the ground plane, with the ground in front of the building below it, as if the
// building stood on a plinth. Seen from the street, from above and from the side.
TEST_F(GlTest, RaisedBuildingStandsOnThePlane) {
    const Scenario s = makeScenario(boxScene({{0, 0, 10, 10, 0, 3}, {40, -10, 60, 10, 6, 20}}), flatGround(),
                                    RaisedWalls::DownToGround);
    expectMatches(renderBoth(s, {{-20, kEyeHeight, 0}, 0, 0}));
    expectMatches(renderBoth(s, {{-20, 30, 30}, -30, 0}));
}

// ---------------------------------------------------------------------------------------------------
// A single cube (data/cube.* when present, else 10 m built here), seen from all four sides and above.

const Scenario& cube() {
    static const Scenario s = [] {
        for (const char* name : {"data/cube.obj", "data/cube.bcn"}) {
            const std::filesystem::path file = std::filesystem::path(CITY_SOURCE_DIR) / name;
            if (std::filesystem::exists(file))
                return makeScenario(readInput(file));
        }
        return makeScenario(boxScene({{0, 0, 10, 10, 0, 10}}));
    }();
    return s;
}

TEST_F(GlTest, CubeFromAllSidesAndAbove) {
    const Scenario& s = cube();
    const Manifest& m = s.baked.manifest;
    const glm::dvec3 lo(m.origin[0] + m.sceneMin[0], m.origin[1] + m.sceneMin[1], m.origin[2] + m.sceneMin[2]);
    const glm::dvec3 hi(m.origin[0] + m.sceneMax[0], m.origin[1] + m.sceneMax[1], m.origin[2] + m.sceneMax[2]);
    const glm::dvec3 c = 0.5 * (lo + hi);
    const double r = 1.5 * std::max(hi.x - lo.x, hi.z - lo.z) + 5.0;
    for (double yaw : {0.0, 90.0, 180.0, 270.0, 30.0}) {
        const double a = yaw * 3.14159265358979323846 / 180.0;
        const glm::dvec3 eye(c.x - r * std::cos(a), lo.y + kEyeHeight, c.z - r * std::sin(a));
        expectMatches(renderBoth(s, {eye, yaw, 0}));
        const glm::dvec3 high(eye.x, hi.y + 0.5 * r, eye.z);
        expectMatches(renderBoth(s, {high, yaw, 0}));
    }
}

// ---------------------------------------------------------------------------------------------------
// The scenes checked in under data/: generic cameras from the scene bounds.

TEST_F(GlTest, DataScenesMatchReference) {
    int found = 0;
    for (const char* name : {"data/boxes.obj", "data/boxes.bcn", "data/eixample.bcn", "data/eixample.obj", "data/sample_city.bcn"}) {
        const std::filesystem::path file = std::filesystem::path(CITY_SOURCE_DIR) / name;
        if (!std::filesystem::exists(file))
            continue;
        ++found;
        SCOPED_TRACE(name);
        const Scenario s = makeScenario(readInput(file));
        // The reference draws every extracted wall; the bake drops back-to-back walls nobody sees.
        EXPECT_EQ(s.reference.walls.size(), s.report.hidden.wallsBefore);
        EXPECT_LE(s.baked.manifest.segmentCount, s.report.hidden.wallsBefore + s.report.hidden.piecesKept);
        const Manifest& m = s.baked.manifest;
        const glm::dvec3 lo(m.origin[0] + m.sceneMin[0], m.origin[1] + m.sceneMin[1], m.origin[2] + m.sceneMin[2]);
        const glm::dvec3 hi(m.origin[0] + m.sceneMax[0], m.origin[1] + m.sceneMax[1], m.origin[2] + m.sceneMax[2]);
        const double size = std::max(hi.x - lo.x, hi.z - lo.z);
        const CameraPose cameras[] = {
            {{lo.x - 0.3 * size, lo.y + 10, lo.z - 0.3 * size}, 45, 0},
            {{hi.x + 0.1 * size, hi.y + 0.3 * size, 0.5 * (lo.z + hi.z)}, 180, 0},
            {{0.5 * (lo.x + hi.x), lo.y + 60, lo.z - 0.2 * size}, 90, 0},
        };
        for (const CameraPose& pose : cameras)
            expectMatches(renderBoth(s, pose));
    }
    EXPECT_GE(found, 3) << "data/boxes.*, data/eixample.* and data/sample_city.bcn are checked in: where did they go?";
}

// ---------------------------------------------------------------------------------------------------
// The Linz tile at its UTM coordinates. What differs from the reference, honestly:
// - Only what extraction keeps is baked: vertical rectangles. Gable ends and other non-rectangular
//   walls are dropped, so both renderers miss them (the reference is built from the same kept walls).
// - Roofs: the reference draws the faces whose normal has y > 0.98 (flat roofs, flat parts of roofs);
//   sloped roof faces are drawn by neither. The column renderer draws a "ceiling" span up to the top
//   of every back-facing wall it meets after entering a building, which is a flat lid at each back
//   wall's top: it agrees with the reference only over flat-roofed closed buildings.
// - Ground: baked here with a flat terrain at the lowest wall bottom of the tile (flatGround), so walls and
//   roofs are compared alone (terrain_render_test compares the fitted terrain). Linz's ground slopes, so walls stand at different heights; the column
//   renderer continues a raised facade down to the ground plane, so the reference does too here
//   (RaisedWalls::DownToGround). The fitted terrain is checked by the runtime and bake tests.
// - Walls missing from the bake (non-rectangular) leave buildings open: where the ray meets a back
//   wall first, the column renderer draws a ceiling span from the ground up (the thesis' rule), the
//   reference the back wall's inner side.
// - Flat roof parts with no kept wall reaching up to them (a flat top on a sloped roof) are drawn by
//   the reference and not by the column renderer, whose lids are back walls' tops: a few pixels
//   where the column renderer shows sky or ground through such a roof.
// So against walls + roofs the bounds are measured ones (interior at most 5%, see-through at most
// 0.1% of the pixels); against the walls alone the column renderer must show every wall the
// reference shows (no see-through at all), and one fragment a pixel holds exactly everywhere.

const Scenario& linz() {
    static const Scenario s = makeScenario(readObj(std::filesystem::path(CITY_SHARED_DIR) / "data/linz/linz_a_00_10.obj"),
                                           flatGround(), RaisedWalls::DownToGround);
    return s;
}

TEST_F(GlTest, LinzTileAtUtmCoordinates) {
    const Scenario& s = linz();
    const Manifest& m = s.baked.manifest;
    ASSERT_GT(m.segmentCount, 100u);
    std::printf("[ linz     ] %llu walls, ground y %.2f, x %.1f..%.1f, y %.1f..%.1f, z %.1f..%.1f, %u x %u cells of %.2f m\n",
                static_cast<unsigned long long>(m.segmentCount), m.origin[1] + m.groundHeight, m.origin[0] + m.sceneMin[0],
                m.origin[0] + m.sceneMax[0], m.origin[1] + m.sceneMin[1], m.origin[1] + m.sceneMax[1],
                m.origin[2] + m.sceneMin[2], m.origin[2] + m.sceneMax[2], m.grid.cellsX, m.grid.cellsZ, double(m.grid.cellSize));
    Scenario wallsOnly = s;
    wallsOnly.reference.roofs.clear();
    const uint64_t pixels = uint64_t(kView.width) * uint64_t(kView.height);
    const CameraPose cameras[] = {
        {{444100, 262, 5350760}, 0, 0},   // west of the tile, 6 m above its ground, looking east into it
        {{444090, 300, 5350650}, 35, 0},  // above the roofs, south-west, looking in
        {{444227, 262, 5350900}, 270, 0}, // north of the tile looking south
    };
    for (const CameraPose& pose : cameras) {
        const RenderPair p = renderBoth(s, pose);
        EXPECT_LE(p.comparison.interiorFraction(), 0.05) << describe(p.comparison);
        EXPECT_LE(double(p.comparison.seeThrough), 0.001 * double(pixels)) << describe(p.comparison);
        EXPECT_EQ(p.comparison.unclassifiedTest, 0u);
        EXPECT_EQ(p.fragments, pixels);
        const RenderPair w = renderBoth(wallsOnly, pose);
        EXPECT_EQ(w.comparison.seeThrough, 0u) << "walls only: " << describe(w.comparison);
    }
}

} // namespace
} // namespace city::test

// Checked by hand once, on a private copy of the tree (not kept as code):
// - Hit order: accepting a segment's hit outside the current cell's [tEnter, tExit] (dropping that test
//   in column.geom.glsl's intersectSegment) fails FarWallListedInNearCellsIsDrawnInDistanceOrder with
//   about 120 see-through pixels per view, exactly the ground under the box. (No other camera here
//   catches it: box walls are short against the cells.)
// - Non-conservative grid: listing each segment in one cell per grid row instead of its supercover
//   (grid_rasterizer.cpp) fails all 24 tests, with 0.4-60% interior differences and see-through pixels.
