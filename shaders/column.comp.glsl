// Column renderer, compute pipeline: one invocation per ray (screen column, or wedge of the exact
// projection) runs the same traversal as the geometry shader (column.trace.glsl) and, instead of emitting
// quads, shades the pixels of each span itself (column.shade.glsl) and stores them: colour, depth and a
// per-pixel write count. No output limit, so no passes. A wedge owns the pixels whose centres lie in
// [left boundary, right boundary) on the pixel's row, the rule rasterization applies to the geometry
// shader's quads (a centre on a shared edge belongs to the triangle on its right: top-left rule), so both
// pipelines give the same pixels to the same ray. The renderer then copies the images into the frame.

layout(local_size_x = 64) in;

layout(binding = 0, rgba8) uniform writeonly image2D uColorImage;
layout(binding = 1, r32f) uniform writeonly image2D uDepthImage;
layout(binding = 2, r32ui) uniform uimage2D uCountImage;

uniform int uRayCount;

int gColumn = 0;
#ifdef CITY_COUNTERS
uint gCountSpans = 0u;
#endif

void storePixel(int x, int row, uint info, vec2 hit)
{
    vec3 color;
    float depth;
    shadeFragment(vec2(float(x) + 0.5, float(row) + 0.5), info, hit, color, depth);
    ivec2 p = ivec2(x, row);
    imageStore(uColorImage, p, vec4(color, 1.0));
    imageStore(uDepthImage, p, vec4(depth));
    imageAtomicAdd(uCountImage, p, 1u);
}

void outputQuad(int bottom, int top, uint info, vec2 hit)
{
    bottom = max(bottom, gRowLo);
    top = min(top, gRowHi);
    if (top <= bottom) {
        return;
    }
#ifdef CITY_COUNTERS
    ++gCountSpans;
#endif
    for (int row = bottom; row < top; ++row) {
        int x0 = gColumn, x1 = gColumn + 1; // pixels [x0, x1)
        if (gWedge >= 0) {
            // The boundaries at the pixel centres' height: midway between their vertices at row, row + 1.
            float left = 0.5 * (boundaryX(gWedge, row) + boundaryX(gWedge, row + 1));
            float right = 0.5 * (boundaryX(gWedge + 1, row) + boundaryX(gWedge + 1, row + 1));
            x0 = int(clamp(ceil(left - 0.5), 0.0, float(uViewport.x)));
            x1 = int(clamp(ceil(right - 0.5), 0.0, float(uViewport.x)));
        }
        for (int x = x0; x < x1; ++x) {
            storePixel(x, row, info, hit);
        }
    }
}

bool outputFull() { return false; }

void main()
{
    int ray = int(gl_GlobalInvocationID.x);
    if (ray >= uRayCount) {
        return;
    }
    if (uWedgeMode != 0) {
        traceWedge(ray);
    } else {
        gColumn = ray;
        traceRay(columnRay(ray));
    }
#ifdef CITY_COUNTERS
    atomicAdd(uCellsVisited, gCountCells);
    atomicAdd(uSegmentTests, gCountTests);
    atomicAdd(uHitsAccepted, gCountHits);
    atomicAdd(uSpansEmitted, gCountSpans);
    atomicAdd(uRays, 1u);
#endif
}
