// Tests of the oracle itself: the reference renderer against hand-computed pictures, polygon
// triangulation, and the image comparison. If these are wrong, every render comparison is meaningless.
#include "city/error.h"
#include "city/image_compare.h"
#include "city/reference_renderer.h"
#include "city/render_target.h"

#include "gl_fixture.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace city::test {
namespace {

constexpr uint32_t kGround = kClassColors[CITY_CLASS_GROUND], kWall = kClassColors[CITY_CLASS_WALL],
                   kShop = kClassColors[CITY_CLASS_SHOP], kRoof = kClassColors[CITY_CLASS_CEILING],
                   kSky = kClassColors[CITY_CLASS_SKY];

double xzArea(const std::vector<glm::vec3>& tris) {
    double area = 0;
    for (size_t i = 0; i + 2 < tris.size(); i += 3) {
        const glm::dvec3 a = tris[i], b = tris[i + 1], c = tris[i + 2];
        area += 0.5 * std::abs((b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x));
    }
    return area;
}

TEST(Triangulate, SquareEitherWinding) {
    std::vector<glm::vec3> square = {{0, 5, 0}, {4, 5, 0}, {4, 5, 4}, {0, 5, 4}}, tris;
    ASSERT_TRUE(triangulatePolygonXZ(square, tris));
    EXPECT_EQ(tris.size(), 6u);
    EXPECT_DOUBLE_EQ(xzArea(tris), 16.0);
    tris.clear();
    std::reverse(square.begin(), square.end());
    ASSERT_TRUE(triangulatePolygonXZ(square, tris));
    EXPECT_DOUBLE_EQ(xzArea(tris), 16.0);
}

TEST(Triangulate, NonConvexLShapeAndCollinearCorners) {
    // An L of area 3 with a collinear corner on the long edge.
    const std::vector<glm::vec3> l = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 0, 1}, {1, 0, 1}, {1, 0, 2}, {0, 0, 2}};
    std::vector<glm::vec3> tris;
    ASSERT_TRUE(triangulatePolygonXZ(l, tris));
    EXPECT_DOUBLE_EQ(xzArea(tris), 3.0);
}

TEST(Triangulate, CourtyardRingThroughABridge) {
    // A 10x10 block around a 4x4 courtyard, written as one polygon with a zero-width bridge (how a
    // ring arrives as a single face).
    const std::vector<glm::vec3> ring = {{0, 0, 0}, {10, 0, 0}, {10, 0, 10}, {0, 0, 10}, {0, 0, 0},
                                         {3, 0, 3}, {3, 0, 7},  {7, 0, 7},   {7, 0, 3},  {3, 0, 3}};
    std::vector<glm::vec3> tris;
    EXPECT_TRUE(triangulatePolygonXZ(ring, tris));
    EXPECT_NEAR(xzArea(tris), 100.0 - 16.0, 1e-9);
}

TEST(Triangulate, DegenerateIsRefused) {
    std::vector<glm::vec3> tris;
    EXPECT_FALSE(triangulatePolygonXZ({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, tris));
    EXPECT_FALSE(triangulatePolygonXZ({{0, 0, 0}, {1, 0, 0}}, tris));
}

ImageRGBA8 flat(int w, int h, uint32_t rgb) {
    ImageRGBA8 image;
    image.width = w;
    image.height = h;
    image.pixels.resize(size_t(w) * size_t(h) * 4);
    for (size_t i = 0; i < image.pixels.size(); i += 4) {
        image.pixels[i] = uint8_t(rgb >> 16);
        image.pixels[i + 1] = uint8_t(rgb >> 8);
        image.pixels[i + 2] = uint8_t(rgb);
        image.pixels[i + 3] = 255;
    }
    return image;
}

void put(ImageRGBA8& image, int x, int y, uint32_t rgb) {
    uint8_t* p = &image.pixels[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
    p[0] = uint8_t(rgb >> 16);
    p[1] = uint8_t(rgb >> 8);
    p[2] = uint8_t(rgb);
}

TEST(ImageCompare, CountsEdgeInteriorSeeThroughAndUnclassified) {
    ImageRGBA8 ref = flat(20, 10, kWall);
    for (int y = 0; y < 10; ++y)
        for (int x = 10; x < 20; ++x)
            put(ref, x, y, kSky);
    ImageRGBA8 test = ref;
    EXPECT_EQ(compareClassImages(test, ref).differing, 0u);

    put(test, 10, 5, kWall); // on the reference's boundary: an edge difference
    put(test, 3, 3, kSky);   // inside the wall: see-through
    put(test, 6, 6, kRoof);  // inside the wall: interior, not see-through
    put(test, 15, 2, 0x123456); // unclassified
    const ImageComparison c = compareClassImages(test, ref);
    EXPECT_EQ(c.pixels, 200u);
    EXPECT_EQ(c.differing, 4u);
    EXPECT_EQ(c.edge, 1u);
    EXPECT_EQ(c.interior, 3u);
    EXPECT_EQ(c.seeThrough, 1u);
    EXPECT_EQ(c.unclassifiedTest, 1u);
    EXPECT_EQ(c.unclassifiedReference, 0u);
    EXPECT_EQ(c.confusion[CITY_CLASS_WALL][CITY_CLASS_SKY], 1u);
    EXPECT_EQ(c.confusion[CITY_CLASS_WALL][CITY_CLASS_CEILING], 1u);

    // A lone wrong pixel inside a flat region is interior, although it is a boundary in the test image.
    ImageRGBA8 one = ref;
    put(one, 4, 4, kGround);
    const ImageComparison d = compareClassImages(one, ref);
    EXPECT_EQ(d.differing, 1u);
    EXPECT_EQ(d.interior, 1u);
    EXPECT_EQ(d.seeThrough, 1u);

    // A boundary moved by one pixel is all edge; moved by two, the second column is interior.
    ImageRGBA8 shifted = ref;
    for (int y = 0; y < 10; ++y) {
        put(shifted, 8, y, kSky);
        put(shifted, 9, y, kSky);
    }
    const ImageComparison e = compareClassImages(shifted, ref);
    EXPECT_EQ(e.differing, 20u);
    EXPECT_EQ(e.edge, 10u);
    EXPECT_EQ(e.interior, 10u);

    const ImageRGBA8 diff = diffImage(test, ref);
    EXPECT_EQ(diff.rgb(3, 3), 0xFF00FFu);
    EXPECT_EQ(diff.rgb(6, 6), 0xFF0000u);
    EXPECT_EQ(diff.rgb(15, 2), 0xFFFFFFu);
    EXPECT_THROW(compareClassImages(flat(3, 3, kSky), flat(3, 4, kSky)), Error);
}

class ReferenceRender : public GlTest {};

ImageRGBA8 renderReference(const ReferenceScene& scene, const CameraPose& pose, int w, int h) {
    RenderTarget target(w, h);
    target.bind();
    ReferenceRenderer renderer(scene);
    renderer.render(pose, {w, h});
    ImageRGBA8 image = target.readColor();
    if (const auto dir = artifactDir()) {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        writePng(image, *dir / (std::string("reference_") + info->name() + ".png"));
    }
    return image;
}

// One wall 10 m ahead (x = 10, z in [-5, 5], 10 m tall, facing the eye) and a shop wall beside it at
// z in [5, 8]; eye at 1.7 m looking along +X. Every number below is worked out by hand from the DESIGN
// camera convention: yaw 0 looks along +X, +Z is to the right, 60 degrees vertical field of view.
TEST_F(ReferenceRender, WallAheadMatchesHandComputedPixels) {
    ReferenceScene scene;
    scene.walls.push_back({10, -5, 10, 5, 0, 10});
    Segment shop{10, 5, 10, 8, 0, 10};
    shop.flags = CITY_FLAG_SHOP;
    scene.walls.push_back(shop);
    const ImageRGBA8 image = renderReference(scene, {{0, 1.7, 0}, 0, 0}, 320, 180);
    // Columns: z = +-5 at 10 m project to x = 160 +- 160 * 0.5 * tan(60deg/2)^-1 / (16/9) = 82.06 / 237.94.
    // Rows: y = 0 at 10 m projects 0.17 * 1.732 = 0.294 below the centre: row 116.5.
    EXPECT_EQ(image.rgb(160, 20), kWall);
    EXPECT_EQ(image.rgb(83, 20), kWall);
    EXPECT_EQ(image.rgb(237, 20), kWall);
    EXPECT_EQ(image.rgb(81, 20), kSky);
    EXPECT_EQ(image.rgb(160, 116), kWall);
    EXPECT_EQ(image.rgb(160, 117), kGround);
    EXPECT_EQ(image.rgb(30, 89), kSky);    // the horizon lies between rows 89 and 90
    EXPECT_EQ(image.rgb(30, 90), kGround);
    // z = 6.5 projects to x = 261.3: the shop is on the right (+Z), nothing on the mirrored side.
    EXPECT_EQ(image.rgb(261, 20), kShop);
    EXPECT_EQ(image.rgb(59, 20), kSky);
}

// pixelShift moves the picture by whole pixels exactly: 3 right, 2 up is the same image, offset.
TEST_F(ReferenceRender, PixelShiftMovesThePicture) {
    ReferenceScene scene;
    scene.walls.push_back({10, -5, 10, 5, 0, 10});
    scene.roofs.push_back({{20, 4, -8}, {20, 4, 8}, {30, 4, 8}, {30, 4, -8}});
    const CameraPose pose{{0, 7, 0}, 10, -5};
    const int w = 160, h = 90;
    const ImageRGBA8 plain = renderReference(scene, pose, w, h);
    RenderTarget target(w, h);
    target.bind();
    ReferenceOptions options;
    options.pixelShift = {3, 2};
    ReferenceRenderer shifted(scene, options);
    shifted.render(pose, {w, h});
    const ImageRGBA8 moved = target.readColor();
    int differing = 0, changed = 0;
    for (int y = 0; y + 2 < h; ++y) // image rows run top-down: up 2 = 2 rows nearer the top
        for (int x = 3; x < w; ++x) {
            differing += moved.rgb(x, y) != plain.rgb(x - 3, y + 2) ? 1 : 0;
            changed += moved.rgb(x, y) != plain.rgb(x, y) ? 1 : 0;
        }
    EXPECT_EQ(differing, 0);
    EXPECT_GT(changed, 100); // the shift is visible
}

TEST_F(ReferenceRender, RoofSeenFromAboveAndGroundToTheHorizon) {
    ReferenceScene scene;
    scene.roofs.push_back({{20, 10, -5}, {20, 10, 5}, {30, 10, 5}, {30, 10, -5}});
    // (25, 10, 0) from (0, 15, 0): 5 m down at 25 m ahead, 0.2 * 1.732 = 0.346 below centre: row 121.2.
    const ImageRGBA8 image = renderReference(scene, {{0, 15, 0}, 0, 0}, 320, 180);
    EXPECT_EQ(image.rgb(160, 121), kRoof);
    EXPECT_EQ(image.rgb(160, 150), kGround);
    EXPECT_EQ(image.rgb(160, 60), kSky);
    // From 15 m up the ground at the far plane (20 km) is 0.04 degrees below the horizon: row 90.
    EXPECT_EQ(image.rgb(5, 90), kGround);
    EXPECT_EQ(image.rgb(5, 89), kSky);
}

// A wall parallel to the view, 1 cm to the right of the eye, is hit at a few centimetres by the right
// half of the columns. A near plane of 0.1 m would clip it away and show what is behind it; the
// reference draws it, like any pinhole camera would.
TEST_F(ReferenceRender, GrazingWallOneCentimetreAwayIsNotNearClipped) {
    ReferenceScene scene;
    scene.walls.push_back({50, 0.01f, -1, 0.01f, 0, 10});
    const ImageRGBA8 image = renderReference(scene, {{0, 1.7, 0}, 0, 0}, 320, 180);
    EXPECT_EQ(image.rgb(300, 90), kWall);
    EXPECT_EQ(image.rgb(300, 10), kWall);
    EXPECT_EQ(image.rgb(170, 10), kWall);
    EXPECT_EQ(image.rgb(100, 10), kSky);
    EXPECT_EQ(image.rgb(100, 170), kGround);
}

// The world origin is subtracted in double: a scene at UTM coordinates renders exactly as at home.
TEST_F(ReferenceRender, UtmOffsetGivesTheSameImage) {
    const std::vector<Box> boxes = boxGrid(3, 3, 0, 0, 10, 6, 5, 30, 7);
    const std::array<double, 3> utm{447000, 0, 5350000};
    ReferenceScene home, away;
    away.origin = utm;
    for (const Box& b : boxes)
        home.walls.push_back({float(b.x1), float(b.z0), float(b.x0), float(b.z0), float(b.ymin), float(b.ymax)});
    away.walls = home.walls;
    home.roofs = upFacingPolygons(boxScene(boxes), home.origin);
    away.roofs = upFacingPolygons(boxScene(boxes, utm), away.origin);
    ASSERT_EQ(home.roofs.size(), 9u);
    const ImageRGBA8 a = renderReference(home, {{-10, 20, -10}, 40, 0}, 160, 90);
    const ImageRGBA8 b = renderReference(away, {{-10 + utm[0], 20, -10 + utm[2]}, 40, 0}, 160, 90);
    EXPECT_EQ(a.pixels, b.pixels);
}

// --- Terrain (format v2): the ground is the bilinear, clamped height field, drawn as triangles. ---

// Rows, top to bottom, 0-based, of the first pixel centre below NDC height `ndcY` in an h-row image.
int firstRowBelow(double ndcY, int h) { return int(std::ceil((1.0 - ndcY) * 0.5 * h - 0.5)); }

// The first ground row from the top in column x (h when the column shows no ground).
int firstGroundRow(const ImageRGBA8& image, int x) {
    for (int y = 0; y < image.height; ++y)
        if (image.rgb(x, y) == kGround)
            return y;
    return image.height;
}

// A slope rising along +X: samples every 10 m from x = 0 (height 0) to x = 100 (height 20), z in
// [-100, 100]; clamped outside, so x < 0 is flat at 0 and x > 100 a plateau at 20.
ReferenceScene slopeAlongX() {
    ReferenceScene scene;
    scene.terrain = TerrainSpec{0, -100, 10, 11, 21};
    for (uint32_t j = 0; j < 21; ++j)
        for (uint32_t i = 0; i < 11; ++i)
            scene.terrainHeights.push_back(2.0f * float(i));
    return scene;
}

TEST_F(ReferenceRender, SlopeRisingAboveTheEyeHidesTheSkyUpToItsCrest) {
    const ReferenceScene scene = slopeAlongX();
    // Eye 10 m up at x = -40, looking along +X: the crest (x = 100, y = 20) is 140 m ahead and 10 m above
    // the eye. At pitch 0 a point's NDC y is (y - eye y) / depth / tan(30 deg) whatever its column, so
    // the ground ends in one straight row: ndc 0.1237, image row 78.87. Rows 0..78 are sky, 79 on ground.
    const int w = 320, h = 180;
    const double focal = 1.0 / std::tan(30.0 * std::numbers::pi / 180.0);
    const double crest = 10.0 / 140.0 * focal;
    const int crestRow = firstRowBelow(crest, h);
    ASSERT_EQ(crestRow, 79);
    const ImageRGBA8 image = renderReference(scene, {{-40, 10, 0}, 0, 0}, w, h);
    for (int x : {0, 5, 80, 160, 240, 319})
        EXPECT_EQ(firstGroundRow(image, x), crestRow) << "column " << x;
    for (int x = 0; x < w; x += 7)
        for (int y = crestRow; y < h; y += 3)
            ASSERT_EQ(image.rgb(x, y), kGround) << x << "," << y;
    // The flat plane at 0 puts sky on rows 79..89, where the slope is.
    ReferenceScene flat;
    const ImageRGBA8 plane = renderReference(flat, {{-40, 10, 0}, 0, 0}, w, h);
    EXPECT_EQ(firstGroundRow(plane, 160), 90); // the plane's horizon
    for (int y = crestRow; y < 90; ++y)
        EXPECT_EQ(image.rgb(160, y), kGround) << "row " << y << " (sky above a flat plane)";
}

TEST_F(ReferenceRender, PlateauBeyondTheSamplesRunsOnToTheHorizon) {
    const ReferenceScene scene = slopeAlongX();
    const int w = 320, h = 180;
    // From 25 m up over the slope's middle, looking uphill: the plateau at 20 (clamped beyond x = 100)
    // runs on to the far plane, so the ground reaches the vanishing line, between rows 89 and 90, in
    // every column. Were the terrain's edge not continued, the ground would end at its last sample
    // (x = 100: 5 m below the eye, 50 m ahead: NDC -0.173, row 105).
    const ImageRGBA8 uphill = renderReference(scene, {{50, 25, 0}, 0, 0}, w, h);
    for (int x : {0, 80, 160, 240, 319})
        EXPECT_EQ(firstGroundRow(uphill, x), 90) << "column " << x;
    // Sideways, along +Z at x = 50 (height 10): the terrain is clamped in z beyond z = 100, continuing
    // the slope; the ground still reaches the horizon. At the screen's left edge (direction (1, 0, 1)/sqrt2
    // ... +X is to the left when looking along +Z) the ground rises towards the plateau, on the right it
    // falls towards the flat part at 0: both end at the horizon too.
    const ImageRGBA8 sideways = renderReference(scene, {{50, 25, 0}, 90, 0}, w, h);
    for (int x : {0, 160, 319})
        EXPECT_EQ(firstGroundRow(sideways, x), 90) << "column " << x;
    // Looking straight down from 10 m above the plateau at x = 150 (height 20): all ground.
    const ImageRGBA8 down = renderReference(scene, {{150, 30, 0}, 0, -89}, w, h);
    for (int y = 0; y < h; y += 10)
        for (int x = 0; x < w; x += 10)
            ASSERT_EQ(down.rgb(x, y), kGround) << x << "," << y;
}

// A wall standing on the slope: its foot is where the terrain is, so the terrain hides the part of a
// wall below it (depth test against the ground triangles) and the wall hides the terrain behind it.
TEST_F(ReferenceRender, WallFootOnTheSlopeIsAtTheTerrainHeight) {
    ReferenceScene scene = slopeAlongX();
    // A wall across the view at x = 50 (terrain height 10), from y = 5 (buried 5 m) to y = 30.
    scene.walls.push_back({50, -20, 50, 20, 5, 30});
    const int w = 320, h = 180;
    const double focal = 1.0 / std::tan(30.0 * std::numbers::pi / 180.0);
    // Eye at x = 0, y = 16: the foot line (y = 10 at 50 m) at NDC -0.2078, row 108.7 (the first pixel
    // centre below it: row 109); the top (y = 30) at NDC 0.4850, row 46.4 (first wall row 46).
    const ImageRGBA8 image = renderReference(scene, {{0, 16, 0}, 0, 0}, w, h);
    const int footRow = firstRowBelow(-6.0 / 50.0 * focal, h), topRow = firstRowBelow(14.0 / 50.0 * focal, h);
    ASSERT_EQ(footRow, 109);
    ASSERT_EQ(topRow, 46);
    EXPECT_EQ(image.rgb(160, topRow - 1), kSky);
    EXPECT_EQ(image.rgb(160, topRow), kWall);
    EXPECT_EQ(image.rgb(160, footRow - 1), kWall);
    EXPECT_EQ(image.rgb(160, footRow), kGround); // the buried 5 m are hidden by the terrain in front
}

// A flat terrain is the plane: one sample draws exactly what groundHeight draws, and a constant 4x4
// height field (its triangles and edge skirts instead of the rings around the eye) the same picture.
TEST_F(ReferenceRender, FlatTerrainDrawsThePlane) {
    ReferenceScene plane;
    plane.groundHeight = 3;
    plane.walls.push_back({10, -5, 10, 5, 3, 13});
    plane.walls.push_back({30, 8, 40, 8, 0, 20}); // a wall reaching below the ground
    plane.roofs.push_back({{20, 9, -15}, {20, 9, -8}, {28, 9, -8}, {28, 9, -15}});
    ReferenceScene one = plane;
    one.groundHeight = -50; // ignored: the terrain is the ground
    one.terrain = TerrainSpec{7, -2, 5, 1, 1};
    one.terrainHeights = {3};
    ReferenceScene grid = one;
    grid.terrain = TerrainSpec{-20, -20, 15, 4, 4};
    grid.terrainHeights.assign(16, 3.0f);
    for (const CameraPose& pose : {CameraPose{{0, 4.7, 0}, 10, 0}, CameraPose{{-30, 40, -30}, 30, -30},
                                   CameraPose{{60, 1.7, 20}, 200, 5}}) {
        const ImageRGBA8 a = renderReference(plane, pose, 320, 180);
        const ImageRGBA8 b = renderReference(one, pose, 320, 180);
        const ImageRGBA8 c = renderReference(grid, pose, 320, 180);
        EXPECT_EQ(a.pixels, b.pixels);
        const ImageComparison d = compareClassImages(c, a);
        EXPECT_EQ(d.interior, 0u) << describe(d);
        EXPECT_LE(d.differing, 4u) << describe(d);
        std::printf("[ terrain  ] constant 4x4 terrain vs plane: %s\n", describe(d).c_str());
    }
    ReferenceRenderer flat(plane), mesh(grid);
    EXPECT_GT(mesh.triangleCount(), flat.triangleCount());
}

// A 2 m terrain of 97 x 81 samples: flat at 0 for x < 60 m, a tilted plane beyond x = 120 m, and a
// curved hill between that meets both (fine blocks there, coarse ones on the planes).
ReferenceScene hillAndPlains() {
    ReferenceScene scene;
    scene.terrain = TerrainSpec{-40, -80, 2, 97, 81};
    for (uint32_t j = 0; j < 81; ++j)
        for (uint32_t i = 0; i < 97; ++i) {
            const double x = -40.0 + 2.0 * i, z = -80.0 + 2.0 * j;
            const double hill = x < 60 ? 0.0
                                : x > 120
                                    ? 0.1 * (x - 120)
                                    : 1.5 * std::sin(std::numbers::pi * (x - 60) / 60.0) * std::cos(z / 30.0);
            scene.terrainHeights.push_back(float(hill));
        }
    return scene;
}

// Points of the triangles' XZ projection (vertical skirts have none) against the bilinear field: every
// sampled point covered, and within `tolerance` of the field (float rounding aside).
void expectWithinTolerance(const ReferenceScene& scene, const TerrainTriangles& t) {
    Texture texture{scene.terrain.samplesX, scene.terrain.samplesZ, 1, {}};
    for (float h : scene.terrainHeights)
        texture.texels.push_back(floatBits(h));
    const double x0 = scene.terrain.originX, z0 = scene.terrain.originZ;
    const double sx = double(scene.terrain.samplesX - 1) * scene.terrain.cellSize,
                 sz = double(scene.terrain.samplesZ - 1) * scene.terrain.cellSize;
    double worst = 0;
    int uncovered = 0;
    for (int k = 0; k < 400; ++k) {
        const double x = x0 + sx * std::fmod(0.6180339887 * (k + 0.5), 1.0),
                     z = z0 + sz * std::fmod(0.7548776662 * (k + 0.5) + 0.13, 1.0);
        bool covered = false;
        for (size_t c = 0; c + 2 < t.corners.size(); c += 3) {
            const glm::dvec3 a = t.corners[c], b = t.corners[c + 1], d = t.corners[c + 2];
            const double area = (b.x - a.x) * (d.z - a.z) - (b.z - a.z) * (d.x - a.x);
            if (std::abs(area) < 1e-9)
                continue;
            const double wb = ((x - a.x) * (d.z - a.z) - (z - a.z) * (d.x - a.x)) / area;
            const double wd = ((b.x - a.x) * (z - a.z) - (b.z - a.z) * (x - a.x)) / area;
            if (wb < -1e-9 || wd < -1e-9 || wb + wd > 1 + 1e-9)
                continue;
            covered = true;
            const double y = a.y + wb * (b.y - a.y) + wd * (d.y - a.y);
            worst = std::max(worst, std::abs(y - double(terrainHeightAt(scene.terrain, texture, x, z))));
        }
        uncovered += covered ? 0 : 1;
    }
    EXPECT_EQ(uncovered, 0);
    EXPECT_LE(worst, t.tolerance + 1e-4);
    std::printf("[ terrain  ] %llu triangles within %.4f m: worst %.4f m\n",
                (unsigned long long)t.triangles(), t.tolerance, worst);
}

TEST(TriangulateTerrain, CoarsensPlanarGroundAndStaysWithinItsTolerance) {
    const ReferenceScene scene = hillAndPlains();
    const TerrainTriangles fine = triangulateTerrain(scene.terrain, scene.terrainHeights, 5e-3);
    EXPECT_EQ(fine.tolerance, 5e-3);
    // The plains (more than half the rectangle) take a few triangles a block, the hill is subdivided.
    EXPECT_LT(fine.triangles(), 96u * 80u * 2u);
    expectWithinTolerance(scene, fine);
    // A budget: the tolerance doubles until the triangles fit, and the bound still holds.
    const TerrainTriangles coarse = triangulateTerrain(scene.terrain, scene.terrainHeights, 5e-3, 2000);
    EXPECT_LE(coarse.triangles(), 2000u);
    EXPECT_GT(coarse.tolerance, 5e-3);
    expectWithinTolerance(scene, coarse);
    EXPECT_TRUE(
        triangulateTerrain(TerrainSpec{0, 0, 1, 5, 1}, std::vector<float>(5, 1.0f), 5e-3).corners.empty());
}

// Over its triangle budget the reference switches from the exact tensor mesh to the adaptive blocks (and
// their skirts): the same picture, no sky through cracks.
TEST_F(ReferenceRender, AdaptiveTerrainDrawsTheExactMeshPicture) {
    ReferenceScene scene = hillAndPlains();
    scene.walls.push_back({70, -10, 70, 10, -8, 12});
    ReferenceRenderer exact(scene);
    ReferenceOptions limited;
    limited.maxTerrainTriangles =
        exact.triangleCount() - 3; // one less than the exact terrain's (+ 2 wall triangles)
    ReferenceRenderer adaptive(scene, limited);
    EXPECT_EQ(exact.terrainTolerance(), 5e-3);
    EXPECT_EQ(adaptive.terrainTolerance(), 5e-3);
    EXPECT_LT(adaptive.triangleCount(), exact.triangleCount());
    const int w = 320, h = 180;
    RenderTarget target(w, h);
    for (const CameraPose& pose : {CameraPose{{30, 1.7, 3}, 0, 0}, CameraPose{{90, 8, -70}, 100, -10},
                                   CameraPose{{-30, 80, -60}, 40, -45}, CameraPose{{150, 9, 60}, 200, -5}}) {
        target.bind();
        exact.render(pose, {w, h});
        const ImageRGBA8 a = target.readColor();
        target.bind();
        adaptive.render(pose, {w, h});
        const ImageRGBA8 b = target.readColor();
        const ImageComparison d = compareClassImages(b, a);
        EXPECT_EQ(d.confusion[CITY_CLASS_GROUND][CITY_CLASS_SKY], 0u) << describe(d);
        EXPECT_LE(d.differing, 6u) << describe(d);
        std::printf("[ terrain  ] adaptive vs exact terrain mesh: %s\n", describe(d).c_str());
    }
}

TEST_F(ReferenceRender, MismatchedTerrainIsRefused) {
    ReferenceScene scene;
    scene.terrain = TerrainSpec{0, 0, 10, 3, 3};
    scene.terrainHeights = {1, 2, 3};
    EXPECT_THROW(ReferenceRenderer{scene}, Error);
}

TEST(ReferenceSceneFromBaked, TakesTheTerrainUnlessItIsTheGroundPlane) {
    BakedCity city;
    city.manifest.groundHeight = 2;
    city.terrain = Texture{1, 1, 1, {floatBits(2)}};
    EXPECT_TRUE(referenceSceneFromBaked(city).terrainHeights.empty());
    EXPECT_EQ(referenceSceneFromBaked(city).groundHeight, 2.0f);
    city.manifest.terrain = TerrainSpec{-5, 5, 20, 3, 2};
    city.terrain = Texture{3, 2, 1, {floatBits(2), floatBits(2), floatBits(2), floatBits(2), floatBits(2), floatBits(2)}};
    EXPECT_TRUE(referenceSceneFromBaked(city).terrainHeights.empty());
    city.terrain.texels[4] = floatBits(7.5f); // sample (1, 1)
    const ReferenceScene scene = referenceSceneFromBaked(city);
    ASSERT_EQ(scene.terrainHeights.size(), 6u);
    EXPECT_EQ(scene.terrainHeights[4], 7.5f);
    EXPECT_EQ(scene.terrainHeights[0], 2.0f);
    EXPECT_EQ(scene.terrain.samplesX, 3u);
    EXPECT_EQ(scene.terrain.cellSize, 20.0f);
    EXPECT_EQ(scene.terrain.originZ, 5.0f);
}

} // namespace
} // namespace city::test
