// Where the column renderer's time goes on this GL, without its traversal: the same screen filled as one
// quad, as one-pixel-wide column quads from a vertex buffer, and as the same quads emitted by a trivial
// geometry shader (small and large max_vertices), with and without gl_FragDepth.
#pragma once

#include "city/camera.h"

#include <string>
#include <vector>

namespace city {

struct CalibrationRow {
    std::string name;
    double ms = 0;        // median wall ms (glFinish to glFinish)
    double fragmentsPerPixel = 0;
};

// The calibrated floor of a textured frame: one full-screen pass (one triangle) that samples one mipmapped
// 1024 x 1024 RGBA8 texture per pixel (trilinear, derivatives from the screen), depth test on, writing the
// fragment counter: what any renderer that shades each pixel once from a texture pays at least. citybench
// times it beside every frame and reports each frame's time in multiples of it.
class TexturedFloor {
  public:
    TexturedFloor(); // needs a current GL 4.5 context
    ~TexturedFloor();
    TexturedFloor(const TexturedFloor&) = delete;
    TexturedFloor& operator=(const TexturedFloor&) = delete;
    // Draws the pass into the bound framebuffer at `viewport`; wall ms from glFinish to glFinish.
    double time(const Viewport& viewport);

  private:
    unsigned program_ = 0, texture_ = 0, vao_ = 0;
};

// Needs a current GL 4.5 context. spansPerColumn quads stacked in every column (rows split evenly).
std::vector<CalibrationRow> runCalibration(const Viewport& viewport, int spansPerColumn, int maxVerticesLarge, int repeats = 3);

} // namespace city
