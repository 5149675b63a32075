// Column renderer, compute pipeline: one invocation per ray (screen column, or wedge of the exact
// projection) runs the same traversal as the geometry shader (column.trace.glsl) and, instead of emitting
// quads, stores each span's attributes (class, segment, hit: what the geometry shader's quads carry) into
// every pixel of the span, with a per-pixel write count. No output limit, so passes only for the loop
// budget (a walk that spends it pauses and the next dispatch resumes it: column.trace.glsl "Passes").
// The copy pass (column.blit.frag.glsl) shades every pixel from them with the fragment stage's code, in
// parallel: shading inside the ray's loop over its pixels was 4 times slower on llvmpipe (the SIMD lanes
// of a workgroup wait for the longest span). A wedge owns the pixels whose centres lie in
// [left boundary, right boundary) on the pixel's row, the rule rasterization applies to the geometry
// shader's quads (a centre on a shared edge belongs to the triangle on its right: top-left rule), so both
// pipelines give the same pixels to the same ray.

layout(local_size_x = 64) in;

layout(binding = 0, rgba32ui) uniform writeonly uimage2D uSpanImage; // class << 24 | segment, hit x, hit z bits
layout(binding = 1, r32ui) uniform uimage2D uCountImage;

uniform int uRayCount;

int gColumn = 0;
#ifdef CITY_COUNTERS
uint gCountSpans = 0u;
#endif

void storePixel(int x, int row, uint info, vec2 hit)
{
    ivec2 p = ivec2(x, row);
    imageStore(uSpanImage, p, uvec4(info, floatBitsToUint(hit), 0u));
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
    CITY_ITERATE;
    for (int row = bottom; row < top; ++row) {
        CITY_ITERATE;
        int x0 = gColumn, x1 = gColumn + 1; // pixels [x0, x1)
        if (gWedge >= 0) {
            // The boundaries at the pixel centres' height: midway between their vertices at row, row + 1.
            float left = 0.5 * (boundaryX(gWedge, row) + boundaryX(gWedge, row + 1));
            float right = 0.5 * (boundaryX(gWedge + 1, row) + boundaryX(gWedge + 1, row + 1));
            x0 = int(clamp(ceil(left - 0.5), 0.0, float(uViewport.x)));
            x1 = int(clamp(ceil(right - 0.5), 0.0, float(uViewport.x)));
        }
        CITY_ITERATE;
        for (int x = x0; x < x1; ++x) {
            CITY_ITERATE;
            storePixel(x, row, info, hit);
        }
    }
}

bool outputFull() { return false; }
int outputCount() { return 0; }
void outputResume(int count, int windowBegin) {}
int outputNextBegin(bool full) { return 0; }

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
        traceRay(ray, columnRay(ray));
    }
#ifdef CITY_COUNTERS
    atomicAdd(uCellsVisited, gCountCells);
    atomicAdd(uSegmentTests, gCountTests);
    atomicAdd(uHitsAccepted, gCountHits);
    atomicAdd(uSpansEmitted, gCountSpans);
    if (uPass == 0) {
        atomicAdd(uRays, 1u);
    }
#endif
}
