// Column renderer, the resolve pass: one full-screen triangle, so exactly one fragment per pixel by
// construction. Each pixel finds the ray that owns it (its screen column, or the wedge of the exact
// projection whose boundaries enclose its centre: the rasterizer's rule for the quads of
// column.geom.glsl), finds the span of that ray covering its row (binary search over the recorded tops)
// and shades it (column.shade.glsl). Neighbouring pixels belong to neighbouring rays, so texture
// derivatives see both screen axes. Location 1 receives 1.0 for a pixel that found its span, 0.0 for
// one that did not (RenderTarget's fragment counter: exactly 1.0 per pixel when the trace is right).
//
// Picking (ColumnRenderer::render with a pick pixel): the one pixel at uPickPixel (window coordinates,
// -1 when not picking) also writes the info word of the span it shaded: exactly what drew that pixel.

layout(location = 0) out vec4 outColor;
layout(location = 1) out float outCount;

layout(binding = CITY_TEX_SPANS) uniform usampler2D uSpanTexture;

layout(std430, binding = CITY_SSBO_PICK) buffer PickResult { uint pickWords[CITY_PICK_WORDS]; };


// Where wedge boundary k crosses the middle of row `row`: the mean of its whole-row points at row and
// row + 1 (boundaryX), both taken from the one polyline segment that holds the two rows, so two fetches
// instead of four. The same numbers: where row or row + 1 is a fixed vertex, the segment's end gives
// that vertex exactly (all multiples of 2^-8, S a power of two).
float boundaryAtCentre(int k, int row)
{
    int u = rowsFromAnchor(row), next = rowsFromAnchor(row + 1);
    int j = fixedSegmentOf(min(u, next));
    vec2 segment = fixedSegment(k, j);
    return 0.5 * (onSegment(segment, j, u) + onSegment(segment, j, next));
}

// The ray owning pixel p, or -1. A wedge owns the centres in [left boundary, right boundary).
// The guess from the pixel's angle seen from V is nearly always right or one off; the walk from it
// reads one boundary a step (llvmpipe runs a loop's body at least once, so one loop, not two).
int rayOfPixel(ivec2 p)
{
    if (uWedgeMode == 0) {
        return p.x;
    }
    float x = float(p.x) + 0.5;
    float t = (x - uVanish.x) / vanishDistance(float(p.y) + 0.5);
    int k = clamp(int(floor((atan(t) + uWedgeAngles.x) / uWedgeAngles.y)), 0, uRayCount - 1);
    float left = boundaryAtCentre(k, p.y);
    float right = boundaryAtCentre(k + 1, p.y);
    for (int i = 0; i < 32; ++i) {
        bool down = x < left && k > 0;
        bool up = x >= right && k < uRayCount - 1;
        if (!down && !up) {
            break;
        }
        k += down ? -1 : 1;
        float next = boundaryAtCentre(down ? k : k + 1, p.y);
        float shifted = down ? left : right; // the boundary between the old wedge and the new one
        left = down ? next : shifted;
        right = down ? shifted : next;
    }
    return x >= left && x < right ? k : -1;
}

void main()
{
    ivec2 p = ivec2(gl_FragCoord.xy);
    int ray = rayOfPixel(p);
    int found = -1;
    if (ray >= 0) {
        int n = min(int(texelFetch(uSpanTexture, spanTexel(ray, 0), 0).r), uSpanCapacity - 1);
        int lo = 1, hi = n + 1; // the first span whose top lies above row p.y
        while (lo < hi) {
            int mid = (lo + hi) >> 1;
            if (int(texelFetch(uSpanTexture, spanTexel(ray, mid), 0).w) > p.y) {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        found = lo <= n ? lo : -1;
    }
    uvec4 span = found >= 0 ? texelFetch(uSpanTexture, spanTexel(ray, found), 0) : uvec4(uint(CITY_CLASS_SKY) << 24, 0u, 0u, 0u);
    vec3 color;
    float depth;
    shadeFragment(gl_FragCoord.xy, span.x, uintBitsToFloat(span.yz), color, depth);
    gl_FragDepth = depth;
    outColor = vec4(color, 1.0);
    outCount = found >= 0 ? 1.0 : 0.0;
    if (p == uPickPixel) {
        pickWords[0] = found >= 0 ? 2u : 1u;
        pickWords[1] = span.x;
    }
}
