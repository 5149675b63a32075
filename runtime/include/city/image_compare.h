// Pixel-by-pixel comparison of two class-view images (DESIGN "Measuring"): a rendering under test
// against a reference rendering of the same camera.
#pragma once

#include "city/gpu_layout.h"
#include "city/image.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace city {

// The class-view colours (DESIGN conventions, gpu_layout.h), indexed by CITY_CLASS_*.
constexpr std::array<uint32_t, 5> kClassColors = {CITY_COLOR_GROUND, CITY_COLOR_WALL, CITY_COLOR_SHOP, CITY_COLOR_CEILING,
                                                   CITY_COLOR_SKY};

// The class of a 0xRRGGBB colour, or -1 when it is none of the five.
int classOfColor(uint32_t rgb);

struct ImageComparison {
    int width = 0, height = 0;
    uint64_t pixels = 0;
    uint64_t differing = 0; // pixels whose colours differ
    // Differing pixels that a class boundary moved by one pixel explains: the test's colour there is
    // found in the reference's 3x3 neighbourhood of the pixel, i.e. within 1 pixel of a reference
    // boundary on the side of that colour. (Not "near a boundary in either image": a one-pixel speck
    // of sky in a wall is its own boundary in the test image, and would never count as an error.)
    uint64_t edge = 0;
    uint64_t interior = 0; // differing pixels that are not edge pixels
    // Interior pixels where the test shows ground or sky and the reference a wall, shop or roof:
    // the renderer looked through a surface.
    uint64_t seeThrough = 0;
    uint64_t unclassifiedTest = 0, unclassifiedReference = 0; // pixels of neither of the five colours
    // Where the first see-through pixels are (x, y from the top left), up to 8, for failure messages.
    std::vector<std::array<int, 2>> seeThroughAt;
    // Interior differences by class: confusion[reference class][test class].
    std::array<std::array<uint64_t, 5>, 5> confusion{};

    double interiorFraction() const { return pixels ? double(interior) / double(pixels) : 0.0; }
    double differingFraction() const { return pixels ? double(differing) / double(pixels) : 0.0; }
};

// Compares `test` with `reference`; both must have the same size (throws city::Error otherwise).
ImageComparison compareClassImages(const ImageRGBA8& test, const ImageRGBA8& reference);

// The image with shop pixels recoloured as walls: for comparisons of buildings only (wall, roof, not a
// building), where which storey texture a facade got does not matter.
ImageRGBA8 shopsAsWalls(const ImageRGBA8& image);

// A picture of the differences, same size: matching pixels are the reference colour dimmed to a
// quarter, edge differences are grey, interior differences red, see-through pixels magenta and
// unclassified colours white.
ImageRGBA8 diffImage(const ImageRGBA8& test, const ImageRGBA8& reference);

// One line for test logs: "differing 1.23% (edge 1.10%, interior 0.13% = 75 px), see-through 0,
// unclassified 0/0", followed by the first see-through pixels when there are any.
std::string describe(const ImageComparison& comparison);

// Writes test, reference and diff side by side (three panels, left to right) as one PNG.
void writeComparisonPng(const ImageRGBA8& test, const ImageRGBA8& reference, const std::filesystem::path& file);

} // namespace city
