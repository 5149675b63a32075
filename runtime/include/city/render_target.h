// An offscreen framebuffer: RGBA8 colour, 32-bit float depth, and an optional R32F counter attachment
// into which every fragment adds exactly 1.0 (additive blending), so fragments per pixel are counted
// exactly rather than through the pipeline-statistics query. Needs a current GL 4.5 core context.
#pragma once

#include "city/image.h"

#include <cstdint>
#include <memory>

namespace city {

class RenderTarget {
public:
    RenderTarget(int width, int height);
    ~RenderTarget();
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;

    int width() const;
    int height() const;
    void bind();  // binds the framebuffer, sets the viewport, clears colour (black), depth (1) and counter (0)
    ImageRGBA8 readColor() const;         // top row first
    std::vector<float> readDepth() const; // window-space depth in [0,1], top row first
    // Sum of the counter attachment and per-pixel counts: fragments written since bind().
    uint64_t countFragments(std::vector<uint32_t>* perPixel = nullptr) const;

    unsigned framebuffer() const; // GL name
private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace city
