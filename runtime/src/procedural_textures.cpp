// Deterministic procedural textures: integer hashes only, so every run and machine gets the same pixels.
#include "city/error.h"
#include "city/gpu_layout.h"
#include "city/texture_set.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace city {
namespace {

uint32_t hash(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

uint32_t hash(uint32_t a, uint32_t b, uint32_t c = 0) { return hash(a * 0x9E3779B1u ^ hash(b * 0x85EBCA77u ^ hash(c))); }

// Integer noise in [-amplitude, amplitude].
int noise(uint32_t seed, int x, int y, int amplitude)
{
    return int(hash(seed, uint32_t(x), uint32_t(y)) % uint32_t(2 * amplitude + 1)) - amplitude;
}

struct Rgb {
    int r, g, b;
};

ImageRGBA8 blank(int width, int height)
{
    ImageRGBA8 image;
    image.width = width;
    image.height = height;
    image.pixels.assign(size_t(width) * size_t(height) * 4, 255);
    return image;
}

void put(ImageRGBA8& image, int x, int y, Rgb c, int n = 0)
{
    uint8_t* p = &image.pixels[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
    p[0] = uint8_t(std::clamp(c.r + n, 0, 255));
    p[1] = uint8_t(std::clamp(c.g + n, 0, 255));
    p[2] = uint8_t(std::clamp(c.b + n, 0, 255));
    p[3] = 255;
}

constexpr int kFacadeSize = 128;

// One texture repeat is one storey by two window bays; row 0 is the TOP of the texture.
ImageRGBA8 facade(uint32_t index)
{
    static const Rgb palette[] = {{196, 170, 140}, {180, 120, 95}, {214, 200, 170}, {150, 150, 155}, {205, 180, 120},
                                  {170, 95, 80},   {225, 215, 200}, {130, 120, 110}, {190, 160, 150}, {160, 175, 170}};
    const Rgb wall = palette[hash(index, 1) % 10];
    const Rgb glass = {60 + int(hash(index, 2) % 30), 80 + int(hash(index, 3) % 30), 105 + int(hash(index, 4) % 40)};
    const Rgb frame = {235, 232, 225};
    const int bays = 2 + int(hash(index, 5) % 2);
    const int bayWidth = kFacadeSize / bays;
    const int windowWidth = bayWidth * (45 + int(hash(index, 6) % 25)) / 100;
    const int windowTop = 18 + int(hash(index, 7) % 12);
    const int windowBottom = kFacadeSize - 22 - int(hash(index, 8) % 10);
    const bool balcony = hash(index, 9) % 3 == 0;
    ImageRGBA8 image = blank(kFacadeSize, kFacadeSize);
    for (int y = 0; y < kFacadeSize; ++y) {
        for (int x = 0; x < kFacadeSize; ++x) {
            const int bx = x % bayWidth - (bayWidth - windowWidth) / 2;
            const bool inWindow = bx >= 0 && bx < windowWidth && y >= windowTop && y < windowBottom;
            const bool inFrame = bx >= -2 && bx < windowWidth + 2 && y >= windowTop - 2 && y < windowBottom + 2;
            const bool cornice = y >= kFacadeSize - 4;
            const bool rail = balcony && y >= windowBottom - 14 && y < windowBottom && bx >= -4 && bx < windowWidth + 4 &&
                              (x % 4 == 0 || y == windowBottom - 14);
            if (rail) {
                put(image, x, y, {40, 40, 45});
            } else if (inWindow) {
                const int sheen = (windowBottom - y) / 3; // sky reflected brighter at the bottom
                put(image, x, y, {glass.r + sheen, glass.g + sheen, glass.b + sheen}, noise(index, x, y, 3));
            } else if (inFrame) {
                put(image, x, y, frame, noise(index, x, y, 4));
            } else if (cornice) {
                put(image, x, y, {wall.r - 35, wall.g - 35, wall.b - 35}, noise(index, x, y, 4));
            } else {
                put(image, x, y, wall, noise(index, x, y, 9));
            }
        }
    }
    return image;
}

// A shop front: a dark display window under a coloured fascia, with a door.
ImageRGBA8 shop(uint32_t index)
{
    static const Rgb fascias[] = {{180, 30, 40}, {30, 90, 160}, {20, 120, 60}, {200, 140, 20}, {90, 40, 120}, {30, 30, 30}};
    const Rgb fascia = fascias[hash(index, 11) % 6];
    const Rgb stone = {120 + int(hash(index, 12) % 40), 110 + int(hash(index, 13) % 30), 100};
    const int doorX = 12 + int(hash(index, 14) % 70);
    ImageRGBA8 image = blank(kFacadeSize, kFacadeSize);
    for (int y = 0; y < kFacadeSize; ++y) {
        for (int x = 0; x < kFacadeSize; ++x) {
            const bool sign = y >= 8 && y < 30;
            const bool glass = y >= 36 && y < kFacadeSize - 8 && x >= 6 && x < kFacadeSize - 6;
            const bool door = glass && x >= doorX && x < doorX + 26;
            if (sign) {
                const bool letter = y >= 14 && y < 24 && x >= 20 && x < 108 && hash(index, uint32_t(x / 6), 15) % 3 != 0 && x % 6 < 4;
                put(image, x, y, letter ? Rgb{240, 240, 230} : fascia, noise(index, x, y, 4));
            } else if (door) {
                put(image, x, y, {70, 55, 45}, noise(index, x, y, 5));
            } else if (glass) {
                const int light = 40 + (y - 36) / 4;
                put(image, x, y, {light + 20, light + 15, light}, noise(index, x, y, 6));
            } else {
                put(image, x, y, stone, noise(index, x, y, 8));
            }
        }
    }
    return image;
}

// Asphalt with paving slabs along one edge, tiling seamlessly.
ImageRGBA8 ground()
{
    constexpr int size = 256;
    ImageRGBA8 image = blank(size, size);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const int coarse = noise(77, x / 8, y / 8, 6);
            const bool slab = x < 64;
            const bool joint = slab && (x % 32 == 0 || y % 32 == 0);
            const bool marking = !slab && x >= 156 && x < 162 && (y % 64) < 36;
            Rgb c = slab ? Rgb{150, 145, 138} : Rgb{78, 80, 84};
            if (joint) {
                c = {105, 100, 95};
            }
            if (marking) {
                c = {220, 220, 210};
            }
            put(image, x, y, c, coarse + noise(78, x, y, 10));
        }
    }
    return image;
}

// The ground materials of the natural look (CITY_MATERIAL_* order, one repeat each): paving slabs (4 x 4
// slabs of 0.6 m: one repeat is 2.4 m), asphalt, earth and grass (one repeat 4 m), then the roofs' roof
// tiles and gravel (roofMaterial). Low-contrast noise in blocks of a few texels: detail that mipmapping
// keeps, not speckle that only aliases.
ImageRGBA8 groundMaterial(int kind)
{
    constexpr int size = 256;
    ImageRGBA8 image = blank(size, size);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            Rgb c{};
            int n = 0;
            if (kind == CITY_MATERIAL_PAVEMENT) { // light slabs, darker joints, each slab a little different
                const int sx = x / 64, sy = y / 64;
                const bool joint = x % 64 < 2 || y % 64 < 2;
                const int slab = noise(90, sx, sy, 8);
                c = joint ? Rgb{118, 114, 108} : Rgb{170 + slab, 165 + slab, 156 + slab};
                n = noise(91, x / 2, y / 2, 5);
            } else if (kind == CITY_MATERIAL_ASPHALT) {
                c = {74, 76, 80};
                n = noise(92, x / 4, y / 4, 5) + noise(93, x, y, 4);
            } else if (kind == CITY_MATERIAL_EARTH) { // earth, gravel
                c = {128, 110, 86};
                n = noise(94, x / 8, y / 8, 10) + noise(95, x / 2, y / 2, 7);
            } else { // grass
                const int patch = noise(96, x / 16, y / 16, 10);
                c = {78 + patch / 2, 112 + patch, 52};
                n = noise(97, x / 2, y / 2, 9);
            }
            put(image, x, y, c, n);
        }
    }
    return image;
}

// The roofs' materials, the same size as the ground's (the same texture array). CITY_MATERIAL_ROOF_TILES:
// 8 rows of 8 clay tiles a repeat, x along the roof's contour lines, y DOWN the slope (row 0 is the top of
// the texture, the shader's v runs up the slope); each row laid half a tile off the one above, a tile
// rounded across its width, a shadow under the edge of the row above, its own lower edge catching the
// light, each tile a little different in tone. CITY_MATERIAL_GRAVEL: a flat roof's grey gravel,
// pebbles of 2 x 2 texels over faint larger patches (one repeat 4 m).
ImageRGBA8 roofMaterial(int kind)
{
    constexpr int size = 256, cell = size / 8;
    ImageRGBA8 image = blank(size, size);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            if (kind == CITY_MATERIAL_GRAVEL) {
                const int patch = noise(101, x / 32, y / 32, 4);
                put(image, x, y, {112 + patch, 109 + patch, 103 + patch}, noise(102, x / 2, y / 2, 14) + noise(103, x, y, 4));
                continue;
            }
            const int row = y / cell, ty = y % cell; // ty: 0 at the tile's top (under the row above), cell - 1 at its lower edge
            const int shifted = x + (row % 2) * (cell / 2);
            const int column = (shifted / cell) % 8, tx = shifted % cell;
            const int tone = noise(104, column, row, 14);
            const int sheen = int(std::lround(10.0 * std::sin(3.14159265 * (double(tx) + 0.5) / cell))); // rounded across
            int r = 146 + tone + sheen, g = 84 + tone / 2 + sheen / 2, b = 66 + tone / 3 + sheen / 3;
            if (ty < 4) { // the shadow the edge of the row above casts
                const int dark = 52 - 9 * ty;
                r -= dark, g -= dark / 2, b -= dark / 3;
            } else if (ty >= cell - 2) { // the lower edge, in the light
                r += 14, g += 8, b += 6;
            }
            if (tx < 2 || (ty >= cell - 6 && (tx < 3 || tx >= cell - 1))) { // the joint, a little wider at the rounded foot
                r = r * 5 / 8, g = g * 5 / 8, b = b * 5 / 8;
            }
            put(image, x, y, {r, g, b}, noise(105, x / 2, y / 2, 4));
        }
    }
    return image;
}

// Every layer of the ground materials array, CITY_MATERIAL_* order.
std::vector<ImageRGBA8> groundMaterials()
{
    std::vector<ImageRGBA8> layers;
    for (int kind = 0; kind < CITY_GROUND_MATERIAL_LAYERS; ++kind) {
        layers.push_back(kind < CITY_MATERIAL_ROOF_TILES ? groundMaterial(kind) : roofMaterial(kind));
    }
    return layers;
}

// Sky: zenith (top row) deep blue to a pale horizon (bottom row).
ImageRGBA8 sky()
{
    constexpr int width = 64, height = 128;
    ImageRGBA8 image = blank(width, height);
    for (int y = 0; y < height; ++y) {
        const double up = 1.0 - double(y) / (height - 1); // 1 at the top row
        const double k = std::pow(up, 0.6);
        const Rgb c = {int(std::lround(200 - 150 * k)), int(std::lround(225 - 115 * k)), int(std::lround(245 - 45 * k))};
        for (int x = 0; x < width; ++x) {
            put(image, x, y, c);
        }
    }
    return image;
}

void checkSameSize(const std::vector<ImageRGBA8>& images, const std::filesystem::path& folder, const std::string& kind)
{
    for (const ImageRGBA8& image : images) {
        if (image.width != images.front().width || image.height != images.front().height) {
            throw Error(ExitCode::Input, "textures in '" + folder.string() + "': every " + kind +
                                             "_NN.png must have the size of " + kind + "_00.png");
        }
    }
}

std::vector<ImageRGBA8> loadNumbered(const std::filesystem::path& folder, const std::string& kind)
{
    std::vector<ImageRGBA8> images;
    for (int i = 0; i < 2048; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "%s_%02d.png", kind.c_str(), i);
        const std::filesystem::path file = folder / name;
        if (!std::filesystem::exists(file)) {
            break;
        }
        images.push_back(readPng(file));
    }
    if (images.empty()) {
        throw Error(ExitCode::NoInput, "textures in '" + folder.string() + "': " + kind + "_00.png is missing");
    }
    checkSameSize(images, folder, kind);
    return images;
}

} // namespace

TextureSet makeProceduralTextures()
{
    TextureSet set;
    for (uint32_t i = 0; i < CITY_FACADE_TEXTURES; ++i) {
        set.facades.push_back(facade(i));
    }
    for (uint32_t i = 0; i < CITY_SHOP_TEXTURES; ++i) {
        set.shops.push_back(shop(i));
    }
    set.ground = ground();
    set.sky = sky();
    set.groundMaterials = groundMaterials();
    return set;
}

TextureSet loadTextureSet(const std::filesystem::path& folder)
{
    if (!std::filesystem::is_directory(folder)) {
        throw Error(ExitCode::NoInput, "textures folder '" + folder.string() + "' does not exist");
    }
    TextureSet set;
    set.facades = loadNumbered(folder, "facade");
    set.shops = loadNumbered(folder, "shop");
    if (set.shops.front().width != set.facades.front().width || set.shops.front().height != set.facades.front().height) {
        // The renderer keeps facades and shop fronts in one texture array.
        throw Error(ExitCode::Input, "textures in '" + folder.string() + "': shop_00.png is " +
                                         std::to_string(set.shops.front().width) + "x" + std::to_string(set.shops.front().height) +
                                         ", facade_00.png " + std::to_string(set.facades.front().width) + "x" +
                                         std::to_string(set.facades.front().height) + ": shop fronts must have the facades' size");
    }
    set.ground = readPng(folder / "ground.png");
    set.sky = readPng(folder / "sky.png");
    set.groundMaterials = groundMaterials();
    return set;
}

} // namespace city
