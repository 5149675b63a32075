// The textured looks of issue 12 on small in-memory scenes (offscreen, EGL): the classic look must give
// the old image (its shading computed here from uniform textures), the class view must not depend on
// the look, the natural look's ground must follow the walls (pavement, roadway, grass where
// ground_layout.h says), slopes must be lit by their normal, and its texture filtering must come close
// to a supersampled frame.
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/ground_layout.h"
#include "city/image_quality.h"
#include "city/render_target.h"
#include "city/texture_set.h"
#include "scene_fixture.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace city {
namespace {

using test::Box;
using test::pose;

ImageRGBA8 solid(int r, int g, int b)
{
    ImageRGBA8 image;
    image.width = image.height = 4;
    for (int i = 0; i < 16; ++i) {
        image.pixels.insert(image.pixels.end(), {uint8_t(r), uint8_t(g), uint8_t(b), 255});
    }
    return image;
}

TextureSet uniformTextures()
{
    TextureSet set;
    set.facades = {solid(200, 100, 50)};
    set.shops = {solid(200, 100, 50)};
    set.ground = solid(90, 150, 210);
    set.sky = solid(10, 20, 30);
    return set;
}

ImageRGBA8 render(ColumnRenderer& renderer, const CameraPose& p, Shading shading, int width = 160, int height = 90)
{
    RenderTarget target(width, height);
    target.bind();
    renderer.render(p, {width, height}, shading, false);
    return target.readColor();
}

std::array<int, 3> at(const ImageRGBA8& image, int x, int yFromTop)
{
    if (x < 0 || yFromTop < 0 || x >= image.width || yFromTop >= image.height) {
        ADD_FAILURE() << "pixel (" << x << ", " << yFromTop << ") is outside the image";
        return {-1, -1, -1};
    }
    const uint8_t* p = &image.pixels[(size_t(yFromTop) * size_t(image.width) + size_t(x)) * 4];
    return {p[0], p[1], p[2]};
}

// The window pixel (x, row from the top) where local point p appears.
std::array<int, 2> pixelOf(const CameraPose& p, const glm::vec3& point, int width, int height)
{
    const LocalCamera camera = makeLocalCamera(p, {0, 0, 0}, {width, height});
    const glm::vec4 c = camera.viewProjection * glm::vec4(point, 1.0f);
    const float x = (c.x / c.w * 0.5f + 0.5f) * float(width), y = (c.y / c.w * 0.5f + 0.5f) * float(height);
    return {int(std::floor(x)), height - 1 - int(std::floor(y))};
}

class NaturalLookTest : public ::testing::Test {
protected:
    OffscreenContext context; // no context is a failure, never a skip
};

TEST_F(NaturalLookTest, ClassicLookIsTheOldShading)
{
    // A wall facing -x (away from the sun (0.42, 0.80, 0.43): the old shade 0.5 + 0.5 max(n.sun, 0) = 0.5)
    // and the ground (0.5 + 0.5 * 0.80 = 0.9).
    const BakedCity city = test::makeCity(test::boxWalls({{0, -60, 10, 60, 30}}));
    ColumnRendererOptions options;
    options.look = Look::Classic;
    options.textures = uniformTextures();
    ColumnRenderer renderer(city, options);
    const ImageRGBA8 image = render(renderer, pose(-20, 1.7, 0, 0), Shading::Textured);
    const std::array<int, 3> wall = at(image, 80, 30), ground = at(image, 80, 85);
    const std::array<int, 3> wallExpected = {100, 50, 25}, groundExpected = {81, 135, 189};
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(wall[size_t(c)], wallExpected[size_t(c)], 1) << "channel " << c;
        EXPECT_NEAR(ground[size_t(c)], groundExpected[size_t(c)], 1) << "channel " << c;
    }
    // The natural look shades the same wall differently (linear light, sky light, haze).
    ColumnRendererOptions natural;
    natural.textures = uniformTextures();
    ColumnRenderer other(city, natural);
    const ImageRGBA8 changed = render(other, pose(-20, 1.7, 0, 0), Shading::Textured);
    EXPECT_NE(at(changed, 80, 30), wall);
}

TEST_F(NaturalLookTest, ClassViewDoesNotDependOnTheLook)
{
    const BakedCity city = test::makeCity(test::boxWalls({{0, 0, 10, 10, 12}, {20, 0, 30, 12, 25, true}, {5, 25, 18, 40, 8}}));
    ColumnRendererOptions classic;
    classic.look = Look::Classic;
    ColumnRenderer a(city, classic), b(city, ColumnRendererOptions{});
    for (const CameraPose& p : {pose(-15, 1.7, -10, 40), pose(-30, 40, -30, 45, -35)}) {
        EXPECT_EQ(render(a, p, Shading::Classes).pixels, render(b, p, Shading::Classes).pixels);
    }
}

TEST_F(NaturalLookTest, GroundFollowsTheWalls)
{
    // A 20 m street (z 30..50) between two blocks, open land east of them; seen from 100 m above.
    const BakedCity city = test::makeCity(test::boxWalls({{0, 0, 40, 30, 20}, {0, 50, 40, 80, 20}}), 4.0f,
                                          GridSpec{-40, -60, 4.0f, 40, 40});
    ColumnRenderer renderer(city, ColumnRendererOptions{});
    const CameraPose above = pose(20, 100, 40, 90, -89);
    const int w = 320, h = 180;
    const ImageRGBA8 image = render(renderer, above, Shading::Textured, w, h);
    const GroundLayout layout = makeGroundLayout(city);
    const auto colourAt = [&](float x, float z, GroundKind expected) -> std::array<int, 3> {
        EXPECT_EQ(classifyGround(sampleGroundLayout(layout, x, z), x), expected) << x << ", " << z;
        const std::array<int, 2> px = pixelOf(above, {x, 0.0f, z}, w, h);
        return at(image, px[0], px[1]);
    };
    const std::array<int, 3> pavement = colourAt(20, 48.8f, GroundKind::Pavement);
    const std::array<int, 3> road = colourAt(20.5f, 44, GroundKind::Roadway);
    const std::array<int, 3> grass = colourAt(70, 15, GroundKind::Grass);
    EXPECT_GT(pavement[0] + pavement[1] + pavement[2], road[0] + road[1] + road[2] + 90) << "pavement brighter than asphalt";
    EXPECT_LT(std::abs(road[0] - road[2]), 20) << "asphalt is grey";
    EXPECT_GT(grass[1], grass[0] + 20) << "grass is green";
    EXPECT_GT(grass[1], grass[2] + 20) << "grass is green";
}

TEST_F(NaturalLookTest, SlopesAreLitByTheirNormal)
{
    // A ridge along x: the south side slopes down toward -z (facing the sun's z = 0.43 away), the north
    // side toward +z. Seen from high above, the north slope (normal toward +z, like the sun) is brighter.
    BakedCity city = test::makeCity(test::boxWalls({{500, 500, 501, 501, 1}}), 4.0f, GridSpec{-100, -100, 4.0f, 50, 50});
    TerrainSpec& t = city.manifest.terrain;
    t.originX = -100, t.originZ = -100, t.cellSize = 10, t.samplesX = 21, t.samplesZ = 21;
    city.terrain = Texture{21, 21, 1, {}};
    for (uint32_t j = 0; j < 21; ++j) {
        for (uint32_t i = 0; i < 21; ++i) {
            const float z = -100.0f + 10.0f * float(j);
            city.terrain.texels.push_back(floatBits(40.0f - 0.4f * std::abs(z)));
        }
    }
    ColumnRenderer renderer(city, ColumnRendererOptions{});
    const CameraPose above = pose(0, 300, 0, 90, -89);
    const int w = 160, h = 90;
    const ImageRGBA8 image = render(renderer, above, Shading::Textured, w, h);
    const std::array<int, 2> north = pixelOf(above, {0, 28, 30}, w, h), south = pixelOf(above, {0, 28, -30}, w, h);
    const std::array<int, 3> n = at(image, north[0], north[1]), s = at(image, south[0], south[1]);
    EXPECT_GT(n[0] + n[1] + n[2], s[0] + s[1] + s[2] + 15) << "north slope " << n[1] << ", south slope " << s[1];
}

TEST_F(NaturalLookTest, FilteringComesCloseToSupersampling)
{
    // A street between long facades at eye height, as in the sample city: the natural look's frame
    // against its own 4x4 supersampled frame, and better than the classic look against its own.
    const BakedCity city = test::makeCity(test::boxWalls({{0, 0, 400, 30, 25}, {0, 50, 400, 80, 18, true}}), 4.0f);
    ColumnRenderer natural(city, ColumnRendererOptions{});
    ColumnRendererOptions classicOptions;
    classicOptions.look = Look::Classic;
    ColumnRenderer classic(city, classicOptions);
    const CameraPose street = pose(-5, 1.7, 40, 2, 0);
    const double n = supersampledQuality(natural, street, {160, 90}).psnr;
    const double c = supersampledQuality(classic, street, {160, 90}).psnr;
    EXPECT_GT(n, 30.0) << "natural " << n << " dB, classic " << c << " dB";
    EXPECT_GT(n, c) << "natural " << n << " dB, classic " << c << " dB";
}

TEST(ImageQualityTest, PsnrAndLinearDownsampling)
{
    ImageRGBA8 a = solid(0, 0, 0), b = solid(0, 0, 0);
    EXPECT_TRUE(std::isinf(psnr(a, b)));
    b.pixels[0] = 255; // one channel of one of 16 pixels: MSE = 255^2 / 48
    EXPECT_NEAR(psnr(a, b), 10.0 * std::log10(48.0), 1e-9);
    // Half black, half white averages to linear 0.5 = sRGB 188, not 128.
    ImageRGBA8 checker = solid(0, 0, 0);
    for (int i = 0; i < 16; i += 2) {
        for (int c = 0; c < 3; ++c) {
            checker.pixels[size_t(i) * 4 + size_t(c)] = 255;
        }
    }
    const ImageRGBA8 down = downsampleLinear(checker, 2);
    ASSERT_EQ(down.width, 2);
    EXPECT_EQ(down.pixels[0], 188);
}

} // namespace
} // namespace city
