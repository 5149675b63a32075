// Column renderer: declarations shared by every stage that reads the baked city (traversal, shading).
// Compiled in front of column.trace.glsl / column.shade.glsl by the renderer.

// The renderer's uniforms: one std140 block for every stage and program, mirrored member by member by
// the C++ struct FrameUniforms (runtime/include/city/frame_uniforms.h), which checks each linked program
// against it. The city's constants are set at load, the camera's every frame, uPass every pass.
layout(std140, binding = CITY_UBO_FRAME) uniform Frame {
    // vec4 where a vec3 would do (w unused): std140 gives a vec3 16 bytes, C++'s glm::vec3 12. And
    // components one by one, not uEye.xz: llvmpipe (Mesa 22.3) reads a gapped swizzle of a block
    // member wrongly (the trace's rays then missed walls).
    mat4 uViewProj;
    vec4 uEye;
    vec4 uForward;
    vec4 uRight;
    vec4 uUp;
    vec4 uVanish;       // exact projection: V.x, V.y (pixels), +1 when V is above the screen (pitch > 0), else -1
    vec4 uPadding;      // quads: the widened viewport, margin x, y and its size (the screen sits at the margin)
    vec2 uTanHalf;      // tan of half the horizontal and vertical field of view
    vec2 uGridOrigin;
    vec2 uColumnBase;   // horizontal ray of the centre column (never zero)
    vec2 uColumnStep;   // added per unit of NDC x
    vec2 uWedgeBase;    // 2D ray of the wedge line t = 0 ...
    vec2 uWedgeStep;    // ... plus t times this
    vec2 uWedgeAngles;  // wedge k spans the angles [-x + k y, -x + (k + 1) y] of tan^-1(t)
    vec2 uTerrainOrigin;
    vec2 uLayoutOrigin; // the natural look's ground layout (ground_layout.h)
    ivec2 uViewport;
    ivec2 uCells;
    ivec2 uTerrainSamples;
    ivec2 uLayoutSize;
    ivec2 uPickPixel;   // the resolve pass reports the span it shades at this pixel (window coordinates; -1: none)
    float uGroundHeight;
    float uTallestWall; // with terrain: the higher of the tallest wall and the highest terrain sample
    float uCellSize;
    float uFarDistance;
    float uTerrainCell;
    float uGroundTile;  // metres per repeat of the ground texture (classic look)
    float uLayoutTexel;
    float uHazeDistance; // metres of air at the lowest ground over which its colour takes 63 % of the view
    float uVertexBias;  // quads: a quarter subpixel, so the rasterizer's snapping cannot round a vertex away
    float uOffscreenMargin; // pixels
    int uSegmentsOneRow; // 1: every segment in one row; 0: CITY_ROW_SEGMENTS a row (gpu_layout.h)
    int uRoofsOneRow;   // 1: every roof triangle in one row; 0: CITY_ROW_ROOFS a row
    int uListsOneRow;   // 1: every list entry in one row; 0: CITY_ROW_TEXELS a row
    int uRayCount;
    int uSpansPerPass;
    int uFacadeLayers;
    int uShopLayers;
    int uMaterialBase;  // the first layer of the natural look's materials in uSurfaces
    int uSpanCapacity;  // texels per ray of the span texture: the count and uSpanCapacity - 1 spans
    int uWedgeMode;     // 1: wedges (exact projection), 0: columns
    int uFixedRows;     // S, a power of two
    int uFixedAnchor;
    int uFixedCount;
    int uPass;          // 0: every ray starts; later passes resume the rays that saved a state
    int uIterationBudget; // loop iterations before the walk stops at a cell boundary (0: no limit)
    int uPyramidTop;    // the height pyramid's coarsest level
};

layout(binding = CITY_TEX_SEGMENTS) uniform usampler2D uSegments;

layout(binding = CITY_TEX_ROOFS) uniform usampler2D uRoofs; // roof triangles (format v3)

ivec2 segmentTexel(uint id, int k)
{
    // Divisions by a constant power of two, not by a uniform: llvmpipe divides by a uniform lane by lane.
    uint column = uSegmentsOneRow != 0 ? id : id % uint(CITY_ROW_SEGMENTS);
    uint row = uSegmentsOneRow != 0 ? 0u : id / uint(CITY_ROW_SEGMENTS);
    return ivec2(CITY_SEGMENT_TEXELS * int(column) + k, int(row));
}

ivec2 roofTexel(uint id, int k)
{
    uint column = uRoofsOneRow != 0 ? id : id % uint(CITY_ROW_ROOFS);
    uint row = uRoofsOneRow != 0 ? 0u : id / uint(CITY_ROW_ROOFS);
    return ivec2(CITY_ROOF_TEXELS * int(column) + k, int(row));
}

// Roof triangle `id`: its corners in plan (a.xz, b.xz, c.xz as xy pairs) and heights.
void roofCorners(uint id, out vec2 a, out vec2 b, out vec2 c, out vec3 heights)
{
    vec4 t0 = uintBitsToFloat(texelFetch(uRoofs, roofTexel(id, 0), 0));
    vec4 t1 = uintBitsToFloat(texelFetch(uRoofs, roofTexel(id, 1), 0));
    float hc = uintBitsToFloat(texelFetch(uRoofs, roofTexel(id, 2), 0).r);
    a = t0.xy;
    b = t0.zw;
    c = t1.xy;
    heights = vec3(t1.zw, hc);
}

// The ground: the baked height field (format v2) with CITY_TERRAIN, else the plane y = uGroundHeight.
#ifdef CITY_TERRAIN
layout(binding = CITY_TEX_TERRAIN) uniform usampler2D uTerrain; // R32UI float bits (gpu_layout.h "terrain")

float terrainSample(ivec2 ij) { return uintBitsToFloat(texelFetch(uTerrain, clamp(ij, ivec2(0), uTerrainSamples - 1), 0).r); }

// The four samples around local xz (h00, h10, h01, h11), clamped outside (gpu_layout.h), and where xz
// lies between them (f); g: its unclamped sample coordinates.
vec4 terrainCorners(vec2 xz, out vec2 f, out vec2 g)
{
    g = (xz - uTerrainOrigin) / uTerrainCell;
    vec2 gc = clamp(g, vec2(0.0), vec2(uTerrainSamples - 1));
    ivec2 i = ivec2(floor(gc));
    f = gc - vec2(i);
    return vec4(terrainSample(i), terrainSample(i + ivec2(1, 0)), terrainSample(i + ivec2(0, 1)), terrainSample(i + ivec2(1, 1)));
}

// Bilinear between samples, clamped outside (gpu_layout.h).
float terrainAt(vec2 xz)
{
    vec2 f, g;
    vec4 h = terrainCorners(xz, f, g);
    return mix(mix(h.x, h.y, f.x), mix(h.z, h.w, f.x), f.y);
}
#else
float terrainAt(vec2 xz) { return uGroundHeight; }
#endif
