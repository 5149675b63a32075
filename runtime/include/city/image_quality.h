// Image quality of the textured view (issue 12): PSNR of a frame against the same renderer's frame at
// factor x factor the resolution, box-filtered down in linear light (the supersampled ground truth of
// what a pixel should show: texture filtering, edges, thin lines).
#pragma once

#include "city/camera.h"
#include "city/column_renderer.h"
#include "city/image.h"

namespace city {

// The mean of each factor x factor block, averaged in linear light (sRGB decoded, re-encoded).
// Both sides must be multiples of factor (throws city::Error otherwise).
ImageRGBA8 downsampleLinear(const ImageRGBA8& image, int factor);

// Peak signal-to-noise ratio over R, G and B (8-bit peak 255), in dB; infinity for identical images.
// Same sizes (throws city::Error otherwise).
double psnr(const ImageRGBA8& test, const ImageRGBA8& reference);

struct SupersampledQuality {
    double psnr = 0;          // dB, the frame against the supersampled reference
    ImageRGBA8 frame, reference; // the frame and the reference (downsampled), same size
};

// Renders pose at viewport and at factor times its size (one renderer, the current GL context), and
// compares. Needs factor * viewport within GL_MAX_TEXTURE_SIZE / GL_MAX_VIEWPORT_DIMS.
SupersampledQuality supersampledQuality(ColumnRenderer& renderer, const CameraPose& pose, const Viewport& viewport,
                                        Shading shading = Shading::Textured, int factor = 4);

} // namespace city
