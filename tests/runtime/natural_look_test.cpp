// The textured looks of issue 12 on small in-memory scenes (offscreen, EGL): the classic look must give
// the old image (its shading computed here from uniform textures), the class view must not depend on
// the look, the natural look's ground must follow the walls (pavement, roadway, grass where
// ground_layout.h says), slopes must be lit by their normal, roofs must show tiles in rows along their
// contour lines when sloped and gravel when flat, and its texture filtering must come close to a
// supersampled frame; the classic look keeps its old roofs. Set CITY_TEST_ARTIFACTS=folder to save the
// roofs' frames as roof_texture_<k>.png.
#include "city/bake.h"
#include "city/column_renderer.h"
#include "city/error.h"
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
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace city {
namespace {

using test::Box;
using test::pose;

ImageRGBA8 solid(int r, int g, int b, int width = 4, int height = 4)
{
    ImageRGBA8 image;
    image.width = width;
    image.height = height;
    for (int i = 0; i < width * height; ++i) {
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

// Facades and shop fronts share one texture array (CITY_TEX_SURFACES), the shop fronts after the facades: a
// shop wall shows the shop colour and a plain wall the facade colour, in both looks; shop fronts of
// another size than the facades are refused.
TEST_F(NaturalLookTest, ShopFrontsAndFacadesComeFromOneArray)
{
    TextureSet textures = uniformTextures();
    textures.facades = {solid(200, 40, 40), solid(200, 40, 40)};
    textures.shops = {solid(40, 40, 200)};
    for (const bool shop : {false, true}) {
        std::vector<Segment> walls = test::boxWalls({{0, -60, 10, 60, 30}});
        for (Segment& w : walls) {
            w.flags = shop ? CITY_FLAG_SHOP : 0u;
            w.textureLayer = 1; // the second facade; modulo one shop front, the first shop front
        }
        const BakedCity city = test::makeCity(walls);
        for (const Look look : {Look::Classic, Look::Natural}) {
            ColumnRendererOptions options;
            options.look = look;
            options.textures = textures;
            ColumnRenderer renderer(city, options);
            const std::array<int, 3> wall = at(render(renderer, pose(-20, 1.7, 0, 0), Shading::Textured), 80, 30);
            if (shop) {
                EXPECT_GT(wall[2], wall[0]) << "a shop wall shows the facade texture (look " << int(look) << ")";
            } else {
                EXPECT_GT(wall[0], wall[2]) << "a plain wall shows the shop texture (look " << int(look) << ")";
            }
        }
    }
    ColumnRendererOptions options;
    options.textures = textures;
    options.textures->shops = {ImageRGBA8{8, 8, std::vector<uint8_t>(8 * 8 * 4, 255)}};
    EXPECT_THROW(ColumnRenderer(test::makeCity(test::boxWalls({{0, -60, 10, 60, 30}})), options), Error);
}

// The natural look's materials join the facades in one array, every layer at the largest size: facades
// of a size that is no multiple of the materials' (3 x 5), or wider than them (512 x 4), show the colour
// 4 x 4 ones show, and beside 3 x 5 facades (the materials keep their size) the ground is unchanged.
TEST_F(NaturalLookTest, FacadesOfAnySizeShareOneArrayWithTheMaterials)
{
    const BakedCity city = test::makeCity(test::boxWalls({{0, -60, 10, 60, 30}}));
    const auto frame = [&](int width, int height) {
        ColumnRendererOptions options;
        options.textures = uniformTextures();
        options.textures->facades = {solid(200, 40, 40, width, height)};
        options.textures->shops = {solid(40, 40, 200, width, height)};
        ColumnRenderer renderer(city, options);
        return render(renderer, pose(-20, 1.7, 0, 0), Shading::Textured);
    };
    const ImageRGBA8 square = frame(4, 4);
    const std::array<int, 3> wall = at(square, 80, 30);
    EXPECT_GT(wall[0], wall[2] + 50) << "the wall does not show the facade";
    for (const auto& [width, height] : {std::pair{3, 5}, std::pair{512, 4}}) {
        const ImageRGBA8 image = frame(width, height);
        const std::array<int, 3> other = at(image, 80, 30);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(other[size_t(c)], wall[size_t(c)], 1) << width << " x " << height << ", channel " << c;
        }
        if (width == 3) {
            EXPECT_EQ(at(image, 80, 85), at(square, 80, 85)) << "the ground changed with the facades' size";
        }
    }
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

TEST_F(NaturalLookTest, HazeThinsWithHeight)
{
    // One wall face (x = 0, uniform texture) seen from 2121 m twice: level from 100 m up, and from 1,500 m
    // higher at -45 degrees. The same surface at the same distance: the view from above crosses thinner
    // air, so its colour stays farther from the haze's (the horizon's, sRGB 200, 225, 245). Before, haze
    // depended on distance alone and a whole city seen from 700 m up vanished in it.
    const BakedCity city = test::makeCity(test::boxWalls({{0, 0, 200, 200, 200}}), 8.0f);
    ColumnRendererOptions options;
    options.textures = uniformTextures();
    ColumnRenderer renderer(city, options);
    const int w = 320, h = 180;
    const glm::vec3 point(0.0f, 100.0f, 100.0f);
    const auto hazeDistance = [&](const CameraPose& p) {
        const std::array<int, 2> px = pixelOf(p, point, w, h);
        const std::array<int, 3> c = at(render(renderer, p, Shading::Textured, w, h), px[0], px[1]);
        return std::abs(c[0] - 200) + std::abs(c[1] - 225) + std::abs(c[2] - 245);
    };
    const int level = hazeDistance(pose(-2121.32, 100, 100, 0, 0));
    const int above = hazeDistance(pose(-1500, 1600, 100, 0, -45));
    EXPECT_GT(above, level + 12) << "from above " << above << ", level " << level << " (sum of |colour - haze|)";
    EXPECT_GT(level, 40) << "the wall still shows through 2 km of ground air";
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

// Grass seen at a grazing angle, far from the one building: its pixel footprints are long up the
// screen, and the ground takes its taps along that axis (llvmpipe cannot afford anisotropic filtering),
// so the frame comes closer to its own 4x4 supersampled frame than one isotropic trilinear tap did
// (measured on llvmpipe: 37.9 dB that way, 38.6 dB along the footprint).
TEST_F(NaturalLookTest, GrazingGroundIsFilteredAlongItsFootprint)
{
    const BakedCity city = test::makeCity(test::boxWalls({{380, 380, 390, 390, 10}}), 4.0f, GridSpec{0, 0, 4.0f, 100, 100});
    ColumnRenderer renderer(city, ColumnRendererOptions{});
    const double psnr = supersampledQuality(renderer, pose(20, 1.7, 20, 30, -8), {160, 90}).psnr;
    EXPECT_GT(psnr, 38.3) << psnr << " dB";
}

// A house with a one-sided (shed) roof: footprint 2 hw by 2 hd about `centre` (plan x, z), turned by
// `turn` radians, eaves at `eave` on the side toward -b and `eave + rise` on the side toward +b, where
// b = (-sin turn, cos turn) (rise 0: a flat roof). Faces wound as the OBJ reader wants them (outward).
void addShedHouse(InputScene& scene, glm::dvec2 centre, double turn, double hw, double hd, double eave, double rise)
{
    const glm::dvec2 a(std::cos(turn), std::sin(turn)), b(-std::sin(turn), std::cos(turn));
    const glm::dvec2 plan[4] = {centre - hw * a - hd * b, centre + hw * a - hd * b, centre + hw * a + hd * b, centre - hw * a + hd * b};
    const uint32_t base = uint32_t(scene.vertices.size());
    for (int top = 0; top < 2; ++top) {
        for (int k = 0; k < 4; ++k) {
            const double y = top == 0 ? 0.0 : eave + (k >= 2 ? rise : 0.0);
            scene.vertices.emplace_back(plan[k].x, y, plan[k].y);
        }
    }
    const auto face = [&](std::initializer_list<uint32_t> corners) {
        InputFace f;
        f.firstCorner = uint32_t(scene.cornerVertex.size());
        f.cornerCount = uint32_t(corners.size());
        f.building = scene.buildingCount;
        for (const uint32_t c : corners) {
            scene.cornerVertex.push_back(base + c);
        }
        scene.faces.push_back(f);
    };
    for (uint32_t k = 0; k < 4; ++k) {
        face({k, 4 + k, 4 + (k + 1) % 4, (k + 1) % 4});
    }
    face({4, 7, 6, 5});
    Building building;
    building.id = "house" + std::to_string(scene.buildingCount);
    scene.buildings.push_back(building);
    ++scene.buildingCount;
}

// The amplitude of the luminance's Fourier component of `cycles` periods over `samples` points evenly
// along [centre - half, centre + half] (local metres), against the mean of the amplitudes of 3 to 7
// periods over the same line (the texture's other, coarser content). Each point's luminance is the mean
// of 16 pixels of `image` (seen from `p`) across the line, from -spread to +spread: a single line of
// pixels would see a staggered row's joints and the next row's middle as a period of two rows.
double periodicContrast(const ImageRGBA8& image, const CameraPose& p, const std::array<double, 3>& origin, glm::vec3 centre,
                        glm::vec3 half, glm::vec3 spread, int cycles)
{
    constexpr int samples = 480, across = 16;
    const LocalCamera camera = makeLocalCamera(p, origin, {image.width, image.height});
    std::vector<double> lum;
    for (int i = 0; i < samples; ++i) {
        double sum = 0;
        for (int j = 0; j < across; ++j) {
            const glm::vec3 q = centre + half * (2.0f * float(i) / float(samples) - 1.0f) + spread * (2.0f * (float(j) + 0.5f) / float(across) - 1.0f);
            const glm::vec4 c = camera.viewProjection * glm::vec4(q, 1.0f);
            const int x = int(std::floor((c.x / c.w * 0.5f + 0.5f) * float(image.width)));
            const int y = image.height - 1 - int(std::floor((c.y / c.w * 0.5f + 0.5f) * float(image.height)));
            const std::array<int, 3> rgb = at(image, x, y);
            sum += 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
        }
        lum.push_back(sum / across);
    }
    const auto amplitude = [&](int k) {
        std::complex<double> sum = 0;
        for (int i = 0; i < samples; ++i) {
            sum += lum[size_t(i)] * std::polar(1.0, -2.0 * M_PI * double(k) * double(i) / double(samples));
        }
        return std::abs(sum) / samples;
    };
    double coarse = 0;
    for (int k = 3; k <= 7; ++k) {
        coarse += amplitude(k) / 5.0;
    }
    return amplitude(cycles) / std::max(coarse, 1e-3);
}

// Two shed roofs of 8 x 8 m, 38.7 degrees, turned differently (one falling toward -z, one turned by 120
// degrees), and a flat roof, 40 m apart; each with the pose that sees it straight on from 7 m.
struct ThreeRoofs {
    BakedCity city;
    struct Roof {
        glm::vec3 centre, upSlope, along, normal; // local; on the flat roof upSlope is +z
        CameraPose view;
    } roofs[3];
};

ThreeRoofs threeRoofs()
{
    InputScene scene;
    scene.sourceName = "roofs";
    const double turns[3] = {0.0, 2.0 * M_PI / 3.0, 0.0}, rises[3] = {6.4, 6.4, 0.0};
    ThreeRoofs t;
    glm::dvec3 centres[3];
    for (int k = 0; k < 3; ++k) {
        addShedHouse(scene, {40.0 * k, 0.0}, turns[k], 4, 4, 8, rises[k]);
        centres[k] = {40.0 * k, 8.0 + 0.5 * rises[k], 0.0};
    }
    BakeReport report;
    t.city = bakeScene(scene, BakeOptions{}, report);
    const std::array<double, 3>& o = t.city.manifest.origin;
    for (int k = 0; k < 3; ++k) {
        const glm::dvec3 b(-std::sin(turns[k]), 0.0, std::cos(turns[k])), along(std::cos(turns[k]), 0.0, std::sin(turns[k]));
        const glm::dvec3 upSlope = glm::normalize(8.0 * b + glm::dvec3(0.0, rises[k], 0.0));
        const glm::dvec3 normal = glm::normalize(glm::cross(upSlope, along));
        // The flat roof seen from above at -60 degrees (straight down would look along the view's singular pole).
        const glm::dvec3 look = rises[k] > 0 ? -normal : glm::dvec3(0.5, -std::sqrt(0.75), 0.0);
        const glm::dvec3 eye = centres[k] - 7.0 * look;
        t.roofs[k] = {glm::vec3(centres[k] - glm::dvec3(o[0], o[1], o[2])), glm::vec3(upSlope), glm::vec3(along), glm::vec3(normal),
                      pose(eye.x, eye.y, eye.z, std::atan2(look.z, look.x) * 180.0 / M_PI, std::asin(look.y) * 180.0 / M_PI)};
    }
    return t;
}

TEST_F(NaturalLookTest, RoofTilesRunAlongTheContourLinesAndFlatRoofsAreGravel)
{
    // Each roof straight on from 7 m at 640 x 360 (a 0.35 m tile row is ~13 pixels). Up the slope the
    // luminance must repeat with the rows (12 over 4.2 m), clearly above the texture's coarser content;
    // along the contour lines (joints every 0.25 m, rows staggered) and on the flat roof's gravel it must not.
    const ThreeRoofs t = threeRoofs();
    ASSERT_EQ(t.city.manifest.roofCount, 6u) << "two triangles a roof";
    ColumnRenderer renderer(t.city, ColumnRendererOptions{});
    double contrast[3][2];
    for (int k = 0; k < 3; ++k) {
        const ThreeRoofs::Roof& r = t.roofs[k];
        const ImageRGBA8 image = render(renderer, r.view, Shading::Textured, 640, 360);
        if (const char* folder = std::getenv("CITY_TEST_ARTIFACTS")) { // to look at
            writePng(image, std::filesystem::path(folder) / ("roof_texture_" + std::to_string(k) + ".png"));
        }
        // Up the slope averaged across two tiles (0.5 m), along the contour lines across two rows (0.7 m).
        const std::array<double, 3>& o = t.city.manifest.origin;
        contrast[k][0] = periodicContrast(image, r.view, o, r.centre, 2.1f * r.upSlope, 0.25f * r.along, 12);
        contrast[k][1] = periodicContrast(image, r.view, o, r.centre, 2.1f * r.along, 0.35f * r.upSlope, 12);
    }
    std::printf("rows up the slope, along the contour lines: roof 0 %.2f %.2f, roof 1 %.2f %.2f, flat %.2f %.2f\n", contrast[0][0],
                contrast[0][1], contrast[1][0], contrast[1][1], contrast[2][0], contrast[2][1]);
    for (int k = 0; k < 2; ++k) {
        EXPECT_GT(contrast[k][0], 2.5) << "sloped roof " << k << ": rows up the slope";
        EXPECT_LT(contrast[k][1], 0.25 * contrast[k][0]) << "sloped roof " << k << ": no rows along the contour lines";
    }
    EXPECT_LT(contrast[2][0], 1.6) << "flat roof: gravel, no rows";
    EXPECT_LT(contrast[2][1], 1.6) << "flat roof: gravel, no rows";
}

TEST_F(NaturalLookTest, ClassicLookKeepsTheOldRoofs)
{
    // The classic look's roofs are the old tint of the street texture (uniform here), shaded 0.5 + 0.5
    // max(n.sun, 0): red-brown mixed 25 % when sloped, grey mixed 35 % when flat.
    const ThreeRoofs t = threeRoofs();
    ColumnRendererOptions options;
    options.look = Look::Classic;
    options.textures = uniformTextures();
    ColumnRenderer renderer(t.city, options);
    const glm::vec3 ground = glm::vec3(90, 150, 210) / 255.0f, sun(0.42f, 0.80f, 0.43f);
    for (int k : {0, 2}) {
        const ThreeRoofs::Roof& r = t.roofs[k];
        const bool level = r.normal.y > 0.99f;
        const glm::vec3 tone = level ? glm::vec3(0.45f, 0.42f, 0.40f) : glm::vec3(0.55f, 0.30f, 0.24f);
        const glm::vec3 expected =
            255.0f * glm::mix(tone, ground, level ? 0.35f : 0.25f) * (0.5f + 0.5f * std::max(glm::dot(r.normal, sun), 0.0f));
        const std::array<int, 3> got = at(render(renderer, r.view, Shading::Textured), 80, 45);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(got[size_t(c)], expected[c], 1.0) << "roof " << k << ", channel " << c;
        }
    }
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
