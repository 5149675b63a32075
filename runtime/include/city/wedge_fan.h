// The exact projection's fan of wedges (DESIGN hard case 8): screen lines x = V.x + D(y) t through the
// vertical vanishing point V, D(y) = |y - V.y| in pixels. Wedge k lies between boundaries k and k + 1
// and is traced with the ray of its middle line. Boundaries are polylines whose fixed vertices, every
// fixedRows rows from the screen edge nearest to V, are rounded to a grid of fixedRows subpixels (see
// shaders/column.geom.glsl for why); the column renderer uploads exactly these numbers, and the CPU
// mirror of its walk (ray_walk.h) uses the same object. GL-free.
#pragma once

#include "city/camera.h"

#include <glm/vec2.hpp>

#include <utility>
#include <vector>

namespace city {

struct WedgeFan {
    int wedges = 0; // 0: the renderer draws screen columns at this pitch
    float vanishX = 0, vanishY = 0, side = 1; // V in pixels; side +1 when V is above the screen
    double phiMax = 0, dPhi = 0;  // boundary k at the angle -phiMax + k dPhi of atan(t)
    int fixedRows = 64;           // S, a power of two
    int fixedAnchor = 0;          // the screen row nearest to V
    float fixedGrid = 0.25f;      // S subpixels
    float vertexBias = 0;         // a quarter subpixel
    std::vector<float> boundaryT; // t_k of boundary k, wedges + 1 of them
    std::vector<float> middleT;   // t of wedge k's middle line (its ray)
    int fixedCount = 0;           // fixed vertices per boundary
    std::vector<float> fixed;     // boundary k's vertex j, at row anchor -+ j * S: fixed[k * fixedCount + j]
    glm::vec2 rayBase{0}, rayStep{0}; // the 2D ray (XZ) of the screen line t: rayBase + t * rayStep

    // tan of wedge `wedge`'s middle angle in double (its ray without float rounding).
    double exactMiddleT(int wedge) const;
    // Boundary k at a whole row, as the shaders compute it (column.wedge.glsl boundaryX).
    float boundaryX(int k, int row) const;
    // Where boundary k crosses the middle of `row`: the mean of boundaryX at row and row + 1, both taken
    // from the one polyline segment that holds the two rows (as column.resolve.frag.glsl computes it,
    // with two vertex fetches instead of four); the same number exactly.
    float boundaryAtCentre(int k, int row) const;
    // Pixels [x0, x1) of `row` that wedge `wedge` owns: centres in [left boundary, right boundary).
    std::pair<int, int> ownedPixels(int wedge, int row, int width) const;
    // The rows [lo, hi) the wedge draws (column.trace.glsl traceWedge).
    std::pair<int, int> drawnRows(int wedge, const Viewport& viewport) const;
    // The wedge's 2D ray (XZ), in the float the shaders compute it in (column.wedge.glsl wedgeRay).
    glm::vec2 ray(int wedge) const;
    // The boundary table the shaders read (column.wedge.glsl uWedges): (t_k, 0, middle t_k, 0) per boundary.
    std::vector<float> shaderTable() const;
};

// Pixels a wedge row reaches beyond the screen's sides and still draws (column.wedge.glsl uOffscreenMargin).
constexpr float kWedgeOffscreenMargin = 2.0f;

// The fan for `pose` (pitch clamped to +-89 degrees) at `viewport`: no wedge wider than `wedgeWidth`
// pixels (clamped to 0.05..4) anywhere on screen, fixed vertices on the rasterizer's grid of
// `subpixelBits`. No wedges (columns) at |pitch| < 1e-4 degrees and beyond +-60 degrees.
WedgeFan makeWedgeFan(const CameraPose& pose, const Viewport& viewport, double wedgeWidth, int subpixelBits = 8);

} // namespace city
