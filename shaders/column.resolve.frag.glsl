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


// Where wedge boundary k crosses the middle of row `row` (its vertices at row and row + 1 are exact).
float boundaryAtCentre(int k, int row) { return 0.5 * (boundaryX(k, row) + boundaryX(k, row + 1)); }

// The ray owning pixel p, or -1. A wedge owns the centres in [left boundary, right boundary).
int rayOfPixel(ivec2 p)
{
    if (uWedgeMode == 0) {
        return p.x;
    }
    float x = float(p.x) + 0.5;
    float t = (x - uVanish.x) / vanishDistance(float(p.y) + 0.5);
    int k = clamp(int(floor((atan(t) + uWedgeAngles.x) / uWedgeAngles.y)), 0, uRayCount - 1);
    // The fixed vertices are rounded to a subpixel grid: correct the guess by the exact boundaries.
    for (int i = 0; i < 16 && k > 0 && x < boundaryAtCentre(k, p.y); ++i) {
        --k;
    }
    for (int i = 0; i < 16 && k < uRayCount - 1 && x >= boundaryAtCentre(k + 1, p.y); ++i) {
        ++k;
    }
    return x >= boundaryAtCentre(k, p.y) && x < boundaryAtCentre(k + 1, p.y) ? k : -1;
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
