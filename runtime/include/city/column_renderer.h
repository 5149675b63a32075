// The thesis' renderer: one GL_POINT per screen column, a geometry shader that walks the grid and
// records the column's spans (ground, shop, wall, ceiling, sky), one full-screen pass that shades them
// (or, as in the thesis, quads emitted by the geometry shader and textured by a fragment shader).
// Draws into the currently bound framebuffer; needs a current GL 4.5 core context. The fragment shader
// writes colour to location 0 and 1.0 to location 1 (RenderTarget's fragment counter).
#pragma once

#include "city/baked_city.h"
#include "city/camera.h"
#include "city/texture_set.h"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace city {

enum class Shading { Textured, Classes };

// How hit points reach the screen (DESIGN hard case 8).
enum class Projection {
    // One 2D ray per screen line through the vertical vanishing point: vertical world lines are exactly
    // those screen lines, so the image is exact at any pitch within +-60 degrees (beyond, and at
    // |pitch| < 1e-4 degrees, screen columns: exact at pitch 0).
    Exact,
    // The thesis: one ray per screen column, hit points projected with the view-projection matrix;
    // exact only at pitch 0.
    Thesis,
};

// Which GPU stage traces the rays.
enum class Pipeline {
    Geometry, // the thesis: one geometry-shader invocation per ray traces it (and records or emits its spans)
    Compute,  // one compute invocation per ray traces it and records its spans (SpanOutput::Resolve only)
};

// How the traced spans become pixels.
enum class SpanOutput {
    // Each ray records its spans compactly; one full-screen pass shades every pixel from its ray's spans
    // (exactly one fragment per pixel by construction, texture derivatives along both screen axes).
    Resolve,
    // The thesis: the geometry shader emits each span as a 1-pixel-wide quad (Pipeline::Geometry only;
    // kept for comparison). Bounded output: a ray that fills its window resumes in another pass.
    Quads,
};

// How the textured view looks (the class view is the same in both).
enum class Look {
    // Ground from the city (ground_layout.h: pavement, roadway, markings, earth, grass), one sun and
    // distance haze for walls and terrain (by the surface's normal), sRGB textures shaded in linear light,
    // texture gradients from the pixel's own surface in both screen axes, anisotropic filtering.
    Natural,
    // The look before issue 12: one street texture everywhere, a fixed wall shade, no haze.
    Classic,
};

struct ColumnRendererOptions {
    // Spans one geometry-shader invocation may emit per pass; 0 = the most the GL output limit allows.
    // Smaller values force extra passes (tests use them to exercise the overflow path cheaply).
    int spansPerPass = 0;
    // Textures for Shading::Textured; empty = makeProceduralTextures().
    std::optional<TextureSet> textures;

    Look look = Look::Natural;
    // Look::Natural: the most samples of anisotropic texture filtering (where the driver has it); 0 =
    // automatic: 8, or 1 (off) on Mesa llvmpipe, whose shader compiler spends 15-20 s on the sampling code.
    int anisotropy = 0;
    Projection projection = Projection::Exact;
    // Exact projection: the widest a wedge may be anywhere on screen, in pixels (0.05..4). Each wedge is
    // drawn with its middle ray, so pixels are up to about half this (plus 1/8 px) off their ray: a speed
    // against error knob (rays ~ 1 / width). 0.5 keeps the sample scenes within the 0.5% mismatch target at
    // every pitch (1 reached 0.54%) for 1.6-2x the time of pitched frames (pitch 0 draws columns either way).
    float wedgeWidth = 0.5f;
    Pipeline pipeline = Pipeline::Geometry;
    SpanOutput spanOutput = SpanOutput::Resolve; // Quads needs Pipeline::Geometry
    // Per-frame work counters from the shader (FrameStats::counters). Off: compiled out, no cost.
    bool gpuCounters = false;
    // The thesis' future work (chapter 6); each leaves the image unchanged and only saves work.
    bool skipLowCells = true;    // a cell whose tallest wall (grid G channel) cannot rise above the filled rows is not opened
    bool skipLowSegments = true; // a segment whose top cannot rise above the filled rows is not intersected
    bool earlyExit = true;       // the walk stops once the ray is above the tallest wall (manifest tallestWall) for good
    bool emptySpaceSkipping = true; // the walk jumps over empty cells (distance texture derived at upload)
    // The walk skips whole blocks of 2^L x 2^L cells in which nothing can rise above the filled rows
    // (a maximum-height pyramid over the grid, terrain included, derived at upload): long rays from above.
    bool heightPyramid = true;
    // The baked roof triangles (format v3) are hit, so a ray inside a footprint meets the input's roof, not
    // the ground. false: the thesis' model, every roof a flat lid at the top of the back wall.
    bool roofs = true;
    // Loop iterations a ray's walk may spend in one pass before it pauses at a cell boundary and the next
    // pass resumes it: 0 = automatic (Mesa llvmpipe ends every loop of an invocation for good after 65535
    // iterations in all, so a budget that keeps it below that there; no limit elsewhere), < 0 = no limit.
    int iterationBudget = 0;
};

// Work done by the shader in one frame (all passes; ColumnRendererOptions::gpuCounters).
struct GpuCounters {
    bool valid = false;        // false when the renderer was built without counters
    uint64_t cellsVisited = 0; // grid cells looked at (a jump over empty space visits one)
    uint64_t segmentTests = 0; // segments whose intersection with a ray was computed
    uint64_t hitsAccepted = 0; // intersections inside their cell, passed on to line generation
    uint64_t spansEmitted = 0; // quads drawn: spans, or pieces of spans (exact projection splits them)
    uint64_t rays = 0;         // rays traced: screen columns, or screen lines through the vanishing point
};

// What the resolve pass shaded at one pixel (FrameStats::picked): the info word of the span, as the trace
// recorded it (column.spans.glsl: class << 24 | id; the id is a segment for wall, shop and ceiling).
struct PickedSpan {
    uint32_t info = 0;
    bool recorded = false; // false: no span covered the pixel, which was filled as sky (info: sky)
    uint32_t spanClass() const { return info >> 24; }
    uint32_t id() const { return info & 0xFFFFFFu; }
};

struct FrameStats {
    double gpuMilliseconds = 0; // GL timer query around all passes of the draw
    // GL_FRAGMENT_SHADER_INVOCATIONS pipeline-statistics query (only when counting was requested): a
    // cross-check; the exact count is RenderTarget::countFragments.
    uint64_t fragments = 0;
    uint32_t passes = 0;        // passes drawn or dispatched (more than 1 when a ray overflowed the GS output or paused)
    uint32_t maxColumnSpans = 0; // the most spans (recorded spans, or strip quads) any ray needed
    uint32_t traces = 0;         // Resolve: times the frame was traced (more than 1 when the span capacity grew)
    GpuCounters counters;
    std::optional<PickedSpan> picked; // set when render() was given a pick pixel
};

// Empty-space skipping's distance field, derived from a baked grid (RG32UI, cellsX x cellsZ): for each
// cell, the Chebyshev distance in cells to the nearest non-empty cell (0 for a non-empty cell; capped at
// 65535, also when no cell holds a segment). Two-pass distance transform, O(cells).
std::vector<uint16_t> emptyCellDistance(const Texture& grid);

class ColumnRenderer {
public:
    // Uploads the textures; validates sizes against GL limits. Throws city::Error(ExitCode::Runtime).
    explicit ColumnRenderer(const BakedCity& city, ColumnRendererOptions options = {});
    ~ColumnRenderer();
    ColumnRenderer(const ColumnRenderer&) = delete;
    ColumnRenderer& operator=(const ColumnRenderer&) = delete;

    // Renders one frame of viewport size into the bound framebuffer (colour + depth), with the depth test
    // (GL_LEQUAL) on. Exactly one fragment per pixel of the viewport.
    // With `pickPixel` (window coordinates: x from the left, y from the BOTTOM, as gl_FragCoord) the frame also
    // reports the span its resolve pass shaded at that pixel (FrameStats::picked): exact picking, the
    // very span that drew the pixel. Throws Error(Usage) for a pixel outside the viewport or with
    // SpanOutput::Quads (no resolve pass).
    FrameStats render(const CameraPose& pose, const Viewport& viewport, Shading shading, bool countFragments = false,
                      std::optional<std::array<int, 2>> pickPixel = std::nullopt);

    int spansPerPass() const; // K: spans per column and pass (SpanOutput::Quads)
    std::string glRenderer() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace city
