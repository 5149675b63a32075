// The thesis' renderer: one GL_POINT per screen column, a geometry shader that walks the grid and
// emits the column's spans (ground, shop, wall, ceiling, sky), a fragment shader that textures them.
// Draws into the currently bound framebuffer; needs a current GL 4.5 core context.
#pragma once

#include "city/baked_city.h"
#include "city/camera.h"

#include <memory>

namespace city {

enum class Shading { Textured, Classes };

struct FrameStats {
    double gpuMilliseconds = 0; // GL timer query around the draw
    uint64_t fragments = 0;     // exact count (only when counting was requested)
    uint32_t passes = 0;        // geometry-shader passes needed (more than 1 when a column overflowed)
};

class ColumnRenderer {
public:
    explicit ColumnRenderer(const BakedCity& city); // uploads the textures; validates GL limits
    ~ColumnRenderer();
    ColumnRenderer(const ColumnRenderer&) = delete;
    ColumnRenderer& operator=(const ColumnRenderer&) = delete;

    // Renders one frame of viewport size into the bound framebuffer (colour + depth).
    FrameStats render(const CameraPose& pose, const Viewport& viewport, Shading shading, bool countFragments = false);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace city
