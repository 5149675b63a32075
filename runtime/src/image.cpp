// PNG reading and writing through libpng's simplified API (png_image), which reports errors by value.
#include "city/image.h"

#include "city/error.h"

#include <png.h>

#include <cstdio>
#include <string>
#include <system_error>

namespace city {

uint32_t ImageRGBA8::rgb(int x, int y) const
{
    const uint8_t* p = &pixels[(size_t(y) * size_t(width) + size_t(x)) * 4];
    return uint32_t(p[0]) << 16 | uint32_t(p[1]) << 8 | uint32_t(p[2]);
}

void writePng(const ImageRGBA8& image, const std::filesystem::path& file)
{
    if (image.width <= 0 || image.height <= 0 || image.pixels.size() != size_t(image.width) * size_t(image.height) * 4) {
        throw Error(ExitCode::Output, "cannot write '" + file.string() + "': the image is empty or inconsistent");
    }
    const std::filesystem::path parent = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    std::error_code ec;
    if (!std::filesystem::is_directory(parent, ec)) {
        throw Error(ExitCode::Output, "cannot write '" + file.string() + "': folder '" + parent.string() + "' does not exist");
    }
    const std::filesystem::path temporary = file.string() + ".tmp";
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(image.width);
    png.height = static_cast<png_uint_32>(image.height);
    png.format = PNG_FORMAT_RGBA;
    if (png_image_write_to_file(&png, temporary.c_str(), 0, image.pixels.data(), image.width * 4, nullptr) == 0) {
        const std::string why = png.message;
        std::filesystem::remove(temporary, ec);
        throw Error(ExitCode::Output, "cannot write '" + file.string() + "': " + why);
    }
    std::filesystem::rename(temporary, file, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        throw Error(ExitCode::Output, "cannot write '" + file.string() + "': " + ec.message());
    }
}

ImageRGBA8 readPng(const std::filesystem::path& file)
{
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
        throw Error(ExitCode::NoInput, "cannot read '" + file.string() + "': no such file");
    }
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    if (png_image_begin_read_from_file(&png, file.c_str()) == 0) {
        throw Error(ExitCode::Input, "cannot read '" + file.string() + "': " + png.message);
    }
    constexpr png_uint_32 kMaxSide = 16384;
    if (png.width == 0 || png.height == 0 || png.width > kMaxSide || png.height > kMaxSide) {
        png_image_free(&png);
        throw Error(ExitCode::Input, "cannot read '" + file.string() + "': image size " + std::to_string(png.width) +
                                         "x" + std::to_string(png.height) + " is outside 1.." + std::to_string(kMaxSide));
    }
    png.format = PNG_FORMAT_RGBA;
    ImageRGBA8 image;
    image.width = static_cast<int>(png.width);
    image.height = static_cast<int>(png.height);
    image.pixels.resize(PNG_IMAGE_SIZE(png));
    if (png_image_finish_read(&png, nullptr, image.pixels.data(), 0, nullptr) == 0) {
        const std::string why = png.message;
        png_image_free(&png);
        throw Error(ExitCode::Input, "cannot read '" + file.string() + "': " + why);
    }
    return image;
}

} // namespace city
