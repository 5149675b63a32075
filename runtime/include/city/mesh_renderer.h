// The renderer a user would pick instead of the column renderer: conventional depth-buffered
// rasterization of the ORIGINAL input mesh (every face, sloped roofs and non-rectangular walls
// included), in the class view: vertical faces are walls (shops when they start less than shopHeight
// above the ground, like the baker), every other face is roof/ceiling, the ground plane is drawn at the
// baked ground height and the sky is the clear colour. citybench times it against ColumnRenderer and
// compares the two images (the modelling error). Shares no code with ColumnRenderer or
// ReferenceRenderer.
#pragma once

#include "city/camera.h"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace city {

struct MeshRendererOptions {
    std::array<double, 3> origin{0, 0, 0}; // world coordinates of local (0,0,0): the bake's manifest origin
    float groundHeight = 0;                // local y of the ground plane (manifest groundHeight)
    double shopHeight = 4.0;               // metres above the ground: vertical faces starting below are shops
    double verticalTolerance = 0.02;       // |unit normal y| at most this: a vertical face (a wall)
    // Reversed float Z: a tiny near plane costs no precision, the ground reaches far out.
    float nearPlane = 1e-3f;
    float farPlane = 1e7f;
};

struct MeshFrameStats {
    double gpuMilliseconds = 0; // GL timer query around the draw (clear included)
};

class MeshRenderer {
public:
    explicit MeshRenderer(const MeshRendererOptions& options);
    ~MeshRenderer();
    MeshRenderer(const MeshRenderer&) = delete;
    MeshRenderer& operator=(const MeshRenderer&) = delete;

    // Appends one input polygon (world coordinates, double; either winding). Convex polygons are fanned,
    // others ear-clipped in the plane of their Newell normal. Returns false (and draws nothing) for a
    // polygon with fewer than 3 distinct corners or no area; a polygon ear clipping cannot finish is
    // counted in badPolygons() and drawn as far as it got. Needs no GL context.
    bool addPolygon(std::span<const glm::dvec3> corners);
    // The same for a polygon of the ground (a terrain height field's quads): drawn in the ground class.
    bool addGroundPolygon(std::span<const glm::dvec3> corners);

    // Draws one class-view frame into the bound framebuffer (colour attachment 0 cleared to sky, depth
    // cleared), restoring the GL state it changes. Fragment output 1 receives 1.0 per fragment (the
    // RenderTarget counter). Uploads the polygons added so far on first use. Needs a GL 4.5 context.
    MeshFrameStats render(const CameraPose& pose, const Viewport& viewport);

    uint64_t triangleCount() const;  // scene triangles (the ground plane not included)
    uint64_t wallTriangles() const;  // of which walls and shops
    uint64_t skippedPolygons() const; // degenerate polygons addPolygon refused
    uint64_t badPolygons() const;     // polygons ear clipping drew only partially

private:
    bool add(std::span<const glm::dvec3> corners, bool ground);
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace city
