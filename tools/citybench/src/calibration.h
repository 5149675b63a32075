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

// Needs a current GL 4.5 context. spansPerColumn quads stacked in every column (rows split evenly).
std::vector<CalibrationRow> runCalibration(const Viewport& viewport, int spansPerColumn, int maxVerticesLarge, int repeats = 3);

} // namespace city
