// Column renderer: declarations shared by every stage that reads the baked city (traversal, shading).
// Compiled in front of column.trace.glsl / column.shade.glsl by the renderer.

layout(binding = CITY_TEX_SEGMENTS) uniform usampler2D uSegments;

uniform int uSegmentsOneRow; // 1: every segment in one row; 0: CITY_ROW_SEGMENTS a row (gpu_layout.h)
layout(binding = CITY_TEX_ROOFS) uniform usampler2D uRoofs; // roof triangles (format v3)
uniform int uRoofsOneRow;    // 1: every roof triangle in one row; 0: CITY_ROW_ROOFS a row
uniform mat4 uViewProj;
uniform vec3 uEye;
uniform ivec2 uViewport;
uniform float uGroundHeight;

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
uniform vec2 uTerrainOrigin;
uniform float uTerrainCell;
uniform ivec2 uTerrainSamples;

float terrainSample(ivec2 ij) { return uintBitsToFloat(texelFetch(uTerrain, clamp(ij, ivec2(0), uTerrainSamples - 1), 0).r); }

// Bilinear between samples, clamped outside (gpu_layout.h).
float terrainAt(vec2 xz)
{
    vec2 g = clamp((xz - uTerrainOrigin) / uTerrainCell, vec2(0.0), vec2(uTerrainSamples - 1));
    ivec2 i = ivec2(floor(g));
    vec2 f = g - vec2(i);
    float a = mix(terrainSample(i), terrainSample(i + ivec2(1, 0)), f.x);
    float b = mix(terrainSample(i + ivec2(0, 1)), terrainSample(i + ivec2(1, 1)), f.x);
    return mix(a, b, f.y);
}
#else
float terrainAt(vec2 xz) { return uGroundHeight; }
#endif
