// Resampling of repeating textures to another size (a texture array's layers must share one size).
#include "city/image.h"

#include <cmath>

namespace city {

ImageRGBA8 resampled(const ImageRGBA8& image, int width, int height)
{
    ImageRGBA8 out;
    out.width = width;
    out.height = height;
    out.pixels.resize(size_t(width) * size_t(height) * 4);
    const bool multiple = width % image.width == 0 && height % image.height == 0;
    const auto texel = [&](int x, int y, int c) {
        x = ((x % image.width) + image.width) % image.width;
        y = ((y % image.height) + image.height) % image.height;
        return float(image.pixels[(size_t(y) * size_t(image.width) + size_t(x)) * 4 + size_t(c)]);
    };
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            uint8_t* p = &out.pixels[(size_t(y) * size_t(width) + size_t(x)) * 4];
            if (multiple) {
                const int sx = x / (width / image.width), sy = y / (height / image.height);
                for (int c = 0; c < 4; ++c) {
                    p[c] = uint8_t(texel(sx, sy, c));
                }
                continue;
            }
            // The source position of this texel's centre, bilinear between the four texels around it.
            const double fx = (x + 0.5) * image.width / width - 0.5, fy = (y + 0.5) * image.height / height - 0.5;
            const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
            const float ax = float(fx - x0), ay = float(fy - y0);
            for (int c = 0; c < 4; ++c) {
                const float top = texel(x0, y0, c) * (1 - ax) + texel(x0 + 1, y0, c) * ax;
                const float bottom = texel(x0, y0 + 1, c) * (1 - ax) + texel(x0 + 1, y0 + 1, c) * ax;
                p[c] = uint8_t(std::lround(top * (1 - ay) + bottom * ay));
            }
        }
    }
    return out;
}

} // namespace city
