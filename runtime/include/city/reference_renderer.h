// The independent oracle (DESIGN "Measuring"): a conventional depth-buffered rasterization of walls,
// flat roofs and the ground (a plane, or the baked terrain as triangles) in the class colours, with the same
// camera convention and frustum as the column renderer. It shares no shader or traversal code with
// ColumnRenderer: plain triangles, a vertex and a fragment shader, a depth test.
#pragma once

#include "city/baked_city.h"
#include "city/camera.h"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace city {

// What the reference draws, in the scene's local frame (metres, world minus `origin`).
struct ReferenceScene {
    std::array<double, 3> origin{0, 0, 0}; // world coordinates of local (0,0,0), as in the manifest
    float groundHeight = 0;                // local y of the ground plane, drawn green out to the far plane
    // Optional terrain (gpu_layout.h "terrain"): terrainHeights holds terrain.samplesX * samplesZ local
    // heights, sample (i, j) at index j * samplesX + i. When it is not empty the ground is this height
    // field instead of the plane: bilinear between samples (drawn as triangles within 5 mm of it, or within
    // ReferenceRenderer::terrainTolerance() where that takes more than
    // ReferenceOptions::maxTerrainTriangles), clamped outside the sampled rectangle, out to 2 * farPlane
    // beyond the rectangle's edges. One sample draws exactly the plane at that height. Empty: the plane y =
    // groundHeight.
    TerrainSpec terrain;
    std::vector<float> terrainHeights;
    std::vector<Segment> walls;            // vertical quads from (x0,ymin,z0) to (x1,ymax,z1) (v5: a sloped top,
                                           // Segment::topDrop); CITY_FLAG_SHOP: shop
    std::vector<std::vector<glm::vec3>> roofs; // simple polygons (any winding), drawn in the roof class
};

// The walls of a baked city, exactly as stored in its segment texture, with its origin and ground: its
// terrain when some sample differs from groundHeight (what makes the column renderer draw the terrain),
// else the plane at groundHeight, and its roof triangles (format v3; none for a bake without roofs: add
// roofs from the input where they matter, see the render tests).
ReferenceScene referenceSceneFromBaked(const BakedCity& city);

// Triangulates a simple polygon (convex or not, either winding, no holes) by ear clipping in its
// XZ projection. Appends triangles (3 corners each) to `out`; returns false when the polygon is
// degenerate or not simple and no complete triangulation was found (what was found is still appended).
bool triangulatePolygonXZ(const std::vector<glm::vec3>& polygon, std::vector<glm::vec3>& out);

// The bilinear terrain (heights as ReferenceScene::terrainHeights) inside its sampled rectangle as triangles
// within `tolerance` metres (vertically) of it, adaptively: blocks of 32 x 32 cells, each at the coarsest
// sample step whose triangles stay within the tolerance (cells subdivided where their twist needs it), with
// vertical skirts 2 * tolerance deep on every block edge whose vertices differ from its neighbour's (or on
// the rectangle's border), which close the T-junction cracks. When that takes more than maxTriangles
// (0: no limit), the tolerance is doubled until it fits; the result says which tolerance it met. A terrain
// of one sample line or one sample has no area: no triangles.
struct TerrainTriangles {
    std::vector<glm::vec3> corners; // 3 per triangle, local coordinates
    double tolerance = 0; // metres: every point of the triangles is this close to the bilinear field
    uint64_t triangles() const { return corners.size() / 3; }
};
TerrainTriangles triangulateTerrain(const TerrainSpec& spec, const std::vector<float>& heights,
                                    double tolerance, uint64_t maxTriangles = 0);

struct ReferenceOptions {
    // The frustum's x and y are those of the column renderer (60 degrees vertical, aspect from the
    // viewport). Depth is reversed float Z, so a tiny near plane costs nothing: walls a few millimetres
    // from the eye are drawn, as the column renderer draws them, instead of being clipped away.
    float nearPlane = 1e-3f;
    // The ground ends here (a terrain's edges run on to 2 * farPlane beyond its sampled rectangle, which
    // this clips); beyond is sky. Much farther than the camera's kFarPlane: the column
    // renderer's horizon is the vanishing line of horizontal directions (an endless ground), not the
    // thesis' "0-height point at the far plane", which lies atan(h / far) lower: 1.3 rows at 181 rows
    // from 150 m up. At 1e7 m it is within a thousandth of a row of the vanishing line below 1 km.
    float farPlane = 1e7f;
    // The picture moved by this many pixels (x right, y up): citybench's sampling floor, the reference
    // against itself sampled a fraction of a pixel off (what an exact renderer's edge pixels may differ by).
    std::array<float, 2> pixelShift{0, 0};
    // The terrain's triangles (skirt beyond the rectangle included): the exact tensor mesh (5 mm) when it
    // fits, else triangulateTerrain's blocks at the tolerance that fits (a whole city's terrain of 45M
    // samples would take ~100 GB as the tensor mesh; 12M triangles take 576 MB). 0: no limit.
    uint64_t maxTerrainTriangles = 12'000'000;
};

// Renders a ReferenceScene. Needs a current GL 4.5 core context.
class ReferenceRenderer {
public:
    explicit ReferenceRenderer(const ReferenceScene& scene, const ReferenceOptions& options = {});
    ~ReferenceRenderer();
    ReferenceRenderer(const ReferenceRenderer&) = delete;
    ReferenceRenderer& operator=(const ReferenceRenderer&) = delete;

    // Draws one class-view frame into the bound framebuffer: clears colour attachment 0 to sky and the
    // depth buffer, draws, and restores the GL state it changed (depth function, clip control).
    // Fragment output 1 receives 1.0 per fragment, for a RenderTarget counter attachment.
    void render(const CameraPose& pose, const Viewport& viewport);

    uint64_t triangleCount() const;
    // Metres between the drawn terrain and its bilinear field, at most (0 without a terrain).
    double terrainTolerance() const;
    // Roof polygons that ear clipping could not triangulate completely (drawn partially).
    uint32_t badRoofPolygons() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace city
