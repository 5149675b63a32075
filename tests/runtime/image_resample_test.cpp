// Resampling of repeating textures (city/image.h resampled): the natural look puts facades and
// materials of different sizes into one texture array at the largest size.
#include "city/image.h"

#include <gtest/gtest.h>

namespace city {
namespace {

ImageRGBA8 grey(int width, int height, std::initializer_list<int> values)
{
    ImageRGBA8 image{width, height, {}};
    for (const int v : values) {
        image.pixels.insert(image.pixels.end(), {uint8_t(v), uint8_t(v), uint8_t(v), 255});
    }
    return image;
}

int at(const ImageRGBA8& image, int x, int y) { return image.pixels[(size_t(y) * size_t(image.width) + size_t(x)) * 4]; }

TEST(ImageResample, AWholeMultipleRepeatsEachTexelSoItsMipmapIsTheOriginal)
{
    const ImageRGBA8 source = grey(2, 3, {10, 20, 30, 40, 50, 60});
    const ImageRGBA8 big = resampled(source, 4, 6);
    ASSERT_EQ(big.width, 4);
    ASSERT_EQ(big.height, 6);
    for (int y = 0; y < 3; ++y) {
        for (int x = 0; x < 2; ++x) {
            const int sum = at(big, 2 * x, 2 * y) + at(big, 2 * x + 1, 2 * y) + at(big, 2 * x, 2 * y + 1) + at(big, 2 * x + 1, 2 * y + 1);
            EXPECT_EQ(sum, 4 * at(source, x, y)) << x << ", " << y;
        }
    }
    EXPECT_EQ(big.pixels[3], 255);
}

TEST(ImageResample, OtherSizesInterpolateAcrossTheRepeat)
{
    // Texel centres of 3 texels over 2: at -1/6, 1/2 and 7/6 of the source, the first and the last
    // interpolating across the repeat's seam: 0 * 5/6 + 100 * 1/6, the mean, 100 * 5/6 + 0 * 1/6.
    const ImageRGBA8 wide = resampled(grey(2, 1, {0, 100}), 3, 1);
    ASSERT_EQ(wide.width, 3);
    EXPECT_EQ(at(wide, 0, 0), 17);
    EXPECT_EQ(at(wide, 1, 0), 50);
    EXPECT_EQ(at(wide, 2, 0), 83);
}

} // namespace
} // namespace city
