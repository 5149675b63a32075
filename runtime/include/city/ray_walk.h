// A CPU mirror of one ray of the column renderer (shaders/column.trace.glsl), GL-free: the same 2D ray
// clipped to the grid box, the same Amanatides & Woo walk and tie rules, the same hit acceptance inside
// each cell's [tEnter, tExit] with the same slack, the same sort key, the same spans (ground, gap,
// wall/shop, ceiling; lastPoint), the same terrain (the ground rises at every line of terrain samples crossed,
// inside the grid and beyond it) and the same finish (ground to the horizon, sky). Tests use it as an
// oracle for the shader, and it explains differences against other renderers one ray at a time.
//
// Templated on the scalar type: RayWalker<float> does the shader's float arithmetic in the shader's
// order (so its spans equal the GPU's), RayWalker<double> the same rules in double. The chapter-6
// optimisations (skipped cells and segments, early exit, empty-space jumps) are left out: each leaves the
// image unchanged. There is no loop budget and no pass: a CPU walk runs to its end. Roof triangles (format
// v3) are not mirrored: it walks the walls as the renderer does with ColumnRendererOptions::roofs off.
#pragma once

#include "city/baked_city.h"
#include "city/camera.h"
#include "city/wedge_fan.h"
#include "city/image.h"

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace city {

// What the shader's uniforms give one ray: the camera and the viewport.
template <typename Real> struct RayWalkView {
    glm::mat<4, 4, Real> viewProjection{Real(1)};
    glm::vec<3, Real> eye{Real(0)};
    Viewport viewport;
};

// The renderer's own view: makeLocalCamera's float matrices (pitch clamped to +-89 degrees, as the
// renderer clamps it).
RayWalkView<float> rayWalkView(const CameraPose& pose, const std::array<double, 3>& sceneOrigin,
                               const Viewport& viewport);
// The same camera computed in double throughout (eye, axes, lookAt, perspective).
RayWalkView<double> rayWalkViewDouble(const CameraPose& pose, const std::array<double, 3>& sceneOrigin,
                                      const Viewport& viewport);

// One span: rows [bottom, top) of the ray's column (row 0 at the bottom of the screen), its class
// (CITY_CLASS_*), its segment (0 for ground and sky) and the XZ hit it was drawn for (ground spans: the
// ground height in x; sky: the eye's XZ), exactly as the shader's outputQuad receives them.
struct RaySpan {
    int bottom = 0, top = 0;
    uint32_t cls = CITY_CLASS_GROUND;
    uint32_t segment = 0;
    glm::dvec2 hit{0.0};
};

// The shader's counters for one ray with every optimisation off (column.trace.glsl Counters).
struct RayWalkCounters {
    uint64_t cellsVisited = 0; // cells whose list was looked at
    uint64_t segmentTests = 0; // segments intersected
    uint64_t hitsAccepted = 0; // intersections inside their cell, passed on to span generation
};

// One hit passed on to span generation, in walk order (for explaining a ray).
struct RayHit {
    double t = 0; // distance along the normalised 2D ray
    uint32_t segment = 0;
    uint32_t key = 0; // the sort key: order class << 30 | height order << 22 | id
    int rowMax = 0;   // the row of the wall's top, as span generation computed it
};

struct RayWalkResult {
    std::vector<RaySpan> spans; // bottom to top, contiguous from row 0 to the viewport's height
    std::vector<RayHit> hits;
    RayWalkCounters counters;
    int horizonRow = 0;
};

template <typename Real> class RayWalker {
  public:
    // Keeps a reference to `city`: it must outlive the walker.
    RayWalker(const BakedCity& city, const RayWalkView<Real>& view);

    // Traces the 2D ray along `direction` (XZ, any length but not zero) from the eye: the shader's
    // traceRay for one ray, uninterrupted.
    RayWalkResult walk(glm::vec<2, Real> direction) const;

    // The thesis' ray of screen column `column` (column.trace.glsl columnRay, from the renderer's uniforms).
    glm::vec<2, Real> columnRay(const CameraPose& pose, int column) const;

    bool hasTerrain() const { return hasTerrain_; }

  private:
    const BakedCity& city_;
    RayWalkView<Real> view_;
    bool hasTerrain_ = false;
    Real tallestWall_ = 0;
};

// The class view the column renderer draws (Shading::Classes: kClassColors, row 0 of the image at the
// top), built from RayWalker<float> walks: screen columns for Projection::Thesis, wedges for
// Projection::Exact (columns where the renderer draws columns). `counters`, if given, receives the sum
// over all rays.
ImageRGBA8 rayWalkClassImage(const BakedCity& city, const CameraPose& pose, const Viewport& viewport,
                             bool exactProjection, RayWalkCounters* counters = nullptr,
                             double wedgeWidth = 0.5);
// The same with another camera matrix and eye for the walks (the rays' directions still come from
// `pose`): what the renderer would draw with that camera.
ImageRGBA8 rayWalkClassImage(const BakedCity& city, const CameraPose& pose, const RayWalkView<float>& view,
                             bool exactProjection, RayWalkCounters* counters = nullptr,
                             double wedgeWidth = 0.5);

} // namespace city
