// PSNR against a supersampled rendering of the same frame.
#include "city/image_quality.h"

#include "city/error.h"
#include "city/render_target.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace city {
namespace {

const std::array<double, 256>& decodeTable()
{
    static const std::array<double, 256> table = [] {
        std::array<double, 256> t{};
        for (int i = 0; i < 256; ++i) {
            const double c = i / 255.0;
            t[size_t(i)] = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
        }
        return t;
    }();
    return table;
}

uint8_t encode(double linear)
{
    linear = std::clamp(linear, 0.0, 1.0);
    const double c = linear <= 0.0031308 ? linear * 12.92 : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
    return uint8_t(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

} // namespace

ImageRGBA8 downsampleLinear(const ImageRGBA8& image, int factor)
{
    if (factor < 1 || image.width % factor != 0 || image.height % factor != 0) {
        throw Error(ExitCode::Usage, "downsampling " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                         " by " + std::to_string(factor) + ": not a multiple");
    }
    const auto& decode = decodeTable();
    ImageRGBA8 out;
    out.width = image.width / factor;
    out.height = image.height / factor;
    out.pixels.assign(size_t(out.width) * size_t(out.height) * 4, 255);
    for (int y = 0; y < out.height; ++y) {
        for (int x = 0; x < out.width; ++x) {
            for (int c = 0; c < 3; ++c) {
                double sum = 0;
                for (int dy = 0; dy < factor; ++dy) {
                    for (int dx = 0; dx < factor; ++dx) {
                        sum += decode[image.pixels[(size_t(y * factor + dy) * size_t(image.width) + size_t(x * factor + dx)) * 4 + size_t(c)]];
                    }
                }
                out.pixels[(size_t(y) * size_t(out.width) + size_t(x)) * 4 + size_t(c)] = encode(sum / double(factor * factor));
            }
        }
    }
    return out;
}

double psnr(const ImageRGBA8& test, const ImageRGBA8& reference)
{
    if (test.width != reference.width || test.height != reference.height || test.pixels.size() != reference.pixels.size()) {
        throw Error(ExitCode::Usage, "PSNR of images of different sizes");
    }
    double squared = 0;
    for (size_t i = 0; i < test.pixels.size(); ++i) {
        if (i % 4 == 3) {
            continue;
        }
        const double d = double(test.pixels[i]) - double(reference.pixels[i]);
        squared += d * d;
    }
    const double samples = double(test.pixels.size() / 4 * 3);
    if (squared == 0 || samples == 0) {
        return std::numeric_limits<double>::infinity();
    }
    return 10.0 * std::log10(255.0 * 255.0 / (squared / samples));
}

SupersampledQuality supersampledQuality(ColumnRenderer& renderer, const CameraPose& pose, const Viewport& viewport,
                                        Shading shading, int factor)
{
    SupersampledQuality q;
    {
        RenderTarget target(viewport.width, viewport.height);
        target.bind();
        renderer.render(pose, viewport, shading, false);
        q.frame = target.readColor();
    }
    {
        const Viewport big{viewport.width * factor, viewport.height * factor};
        RenderTarget target(big.width, big.height);
        target.bind();
        renderer.render(pose, big, shading, false);
        q.reference = downsampleLinear(target.readColor(), factor);
    }
    q.psnr = psnr(q.frame, q.reference);
    return q;
}

} // namespace city
