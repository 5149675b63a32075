// Column renderer, the exact projection's geometry (hard case 8), shared by the traversal (which traces
// one ray per wedge) and the resolve pass (which finds the wedge that owns a pixel).
// Every vertical world line projects onto a screen line through V, and the world points seen along one
// such line are those of one vertical plane through the eye: its 2D ray is the thesis' ray, exactly.
// Screen lines are x = V.x + D(y) * t in pixels, D(y) = |y - V.y| (V lies above or below the screen);
// wedge k lies between boundaries t_k and t_k+1 (uWedges[k].x), traced with the ray of its middle line
// (uWedges[k].z), spaced by the renderer so that no wedge is wider than a pixel on screen.
// Rows still index the spans: along a line through V, rows rise with the elevation seen from the eye.

layout(std430, binding = CITY_SSBO_WEDGES) readonly buffer Wedges { vec4 uWedges[]; };

float vanishDistance(float row) { return uVanish.z * (uVanish.y - row); }

vec2 wedgeRay(int wedge) { return uWedgeBase + uWedgeStep * uWedges[wedge].z; }


// Wedge boundaries are polylines with fixed vertices every S rows, rounded to a grid of S subpixels
// (see column.geom.glsl for why). Fixed rows are counted from the screen edge nearest to V
// (uFixedAnchor: the top row for V above, 0 for V below), so no polyline segment reaches past V, where
// the lines' order flips. The fixed vertices are computed once per frame on the CPU (so neighbouring
// wedges read the very same numbers): boundary k's vertex j, at row anchor -+ j * S, is
// linear texel k * uFixedCount + j of uFixed (CITY_LINEAR_ROW_TEXELS wide).
layout(binding = CITY_TEX_WEDGE_FIXED) uniform sampler2D uFixed;

float fixedVertex(int index) { return texelFetch(uFixed, ivec2(index % CITY_LINEAR_ROW_TEXELS, index / CITY_LINEAR_ROW_TEXELS), 0).r; }

// Rows `row` lies away from the anchor (>= 0 on screen).
int rowsFromAnchor(int row) { return (uVanish.z > 0.0 ? 1 : -1) * (uFixedAnchor - row); }

// The polyline segment holding the point u rows from the anchor (the last one past the end).
int fixedSegmentOf(int u) { return clamp(u / uFixedRows, 0, uFixedCount - 2); }

// Boundary k's segment j: its vertex at u = j S, and its step per row.
vec2 fixedSegment(int k, int j)
{
    float f0 = fixedVertex(k * uFixedCount + j);
    float f1 = fixedVertex(k * uFixedCount + j + 1);
    return vec2(f0, (f1 - f0) / float(uFixedRows));
}

// The point of segment j (from fixedSegment) u rows from the anchor: exact, all multiples of 2^-8.
float onSegment(vec2 segment, int j, int u)
{
    precise float x = segment.x + float(u - j * uFixedRows) * segment.y;
    return x;
}

// Boundary `k` at a whole row: exactly on its polyline, exactly on a subpixel.
float boundaryX(int k, int row)
{
    int u = rowsFromAnchor(row);
    int j = fixedSegmentOf(u);
    return onSegment(fixedSegment(k, j), j, u);
}

