// The thesis' renderer: one GL_POINT per screen column, a geometry shader that walks the grid and
// emits the column's spans (ground, shop, wall, ceiling, sky), a fragment shader that textures them.
// Draws into the currently bound framebuffer; needs a current GL 4.5 core context. The fragment shader
// writes colour to location 0 and 1.0 to location 1 (RenderTarget's fragment counter).
#pragma once

#include "city/baked_city.h"
#include "city/camera.h"
#include "city/texture_set.h"

#include <memory>
#include <optional>

namespace city {

enum class Shading { Textured, Classes };

struct ColumnRendererOptions {
    // Spans one geometry-shader invocation may emit per pass; 0 = the most the GL output limit allows.
    // Smaller values force extra passes (tests use them to exercise the overflow path cheaply).
    int spansPerPass = 0;
    // Textures for Shading::Textured; empty = makeProceduralTextures().
    std::optional<TextureSet> textures;
};

struct FrameStats {
    double gpuMilliseconds = 0; // GL timer query around all passes of the draw
    // GL_FRAGMENT_SHADER_INVOCATIONS pipeline-statistics query (only when counting was requested): a
    // cross-check; the exact count is RenderTarget::countFragments.
    uint64_t fragments = 0;
    uint32_t passes = 0;        // geometry-shader passes drawn (more than 1 when a column overflowed)
    uint32_t maxColumnSpans = 0; // the most spans any column needed
};

class ColumnRenderer {
public:
    // Uploads the textures; validates sizes against GL limits. Throws city::Error(ExitCode::Runtime).
    explicit ColumnRenderer(const BakedCity& city, ColumnRendererOptions options = {});
    ~ColumnRenderer();
    ColumnRenderer(const ColumnRenderer&) = delete;
    ColumnRenderer& operator=(const ColumnRenderer&) = delete;

    // Renders one frame of viewport size into the bound framebuffer (colour + depth), with the depth test
    // (GL_LEQUAL) on. Exactly one fragment per pixel of the viewport.
    FrameStats render(const CameraPose& pose, const Viewport& viewport, Shading shading, bool countFragments = false);

    int spansPerPass() const; // K: spans per column and pass
    std::string glRenderer() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace city
