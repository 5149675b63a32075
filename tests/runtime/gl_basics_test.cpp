// The offscreen context, render target and PNG round trip. GL tests fail (never skip) without a context.
#include "city/error.h"
#include "city/gl_context.h"
#include "city/image.h"
#include "city/render_target.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace city {
namespace {

TEST(GlBasics, OffscreenContextAndTargetClearToZeroFragments)
{
    OffscreenContext context;
    EXPECT_FALSE(context.renderer().empty());
    RenderTarget target(32, 16);
    target.bind();
    std::vector<uint32_t> perPixel;
    EXPECT_EQ(target.countFragments(&perPixel), 0u);
    EXPECT_EQ(perPixel.size(), 32u * 16u);
    const ImageRGBA8 image = target.readColor();
    ASSERT_EQ(image.width, 32);
    EXPECT_EQ(image.rgb(3, 4), 0x000000u);
    const std::vector<float> depth = target.readDepth();
    EXPECT_EQ(depth.at(5), 1.0f);
}

TEST(GlBasics, RenderTargetRejectsBadSize)
{
    OffscreenContext context;
    EXPECT_THROW(RenderTarget(0, 10), Error);
}

TEST(Image, PngRoundTripIsExact)
{
    ImageRGBA8 image;
    image.width = 5;
    image.height = 3;
    for (int i = 0; i < 15; ++i) {
        image.pixels.insert(image.pixels.end(), {uint8_t(i * 17), uint8_t(255 - i), uint8_t(i), 255});
    }
    const auto file = std::filesystem::path(CITY_BINARY_DIR) / "image_roundtrip.png";
    writePng(image, file);
    const ImageRGBA8 back = readPng(file);
    EXPECT_EQ(back.width, 5);
    EXPECT_EQ(back.height, 3);
    EXPECT_EQ(back.pixels, image.pixels);
    EXPECT_EQ(back.rgb(1, 0), uint32_t(17) << 16 | 254u << 8 | 1u);
    EXPECT_THROW(writePng(image, "/nonexistent-folder/x.png"), Error);
    EXPECT_THROW(readPng("/nonexistent-folder/x.png"), Error);
}

} // namespace
} // namespace city
