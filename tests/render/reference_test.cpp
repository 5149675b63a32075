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

} // namespace
} // namespace city::test
