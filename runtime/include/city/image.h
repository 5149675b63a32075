// RGBA8 images: screenshots, class views, comparisons.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace city {

struct ImageRGBA8 {
    int width = 0, height = 0;
    std::vector<uint8_t> pixels; // row 0 is the TOP row of the picture, 4 bytes per pixel

    uint32_t rgb(int x, int y) const; // 0xRRGGBB
};

// Writes a PNG atomically (temporary name, then rename). Throws city::Error(ExitCode::Output).
void writePng(const ImageRGBA8& image, const std::filesystem::path& file);
ImageRGBA8 readPng(const std::filesystem::path& file);

// A repeating texture at width x height: by repeating each texel where that is a whole multiple of its
// size (its mipmaps from that multiple down then equal the original's), else bilinear with wrap-around.
ImageRGBA8 resampled(const ImageRGBA8& image, int width, int height);

} // namespace city
