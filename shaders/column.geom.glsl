// Column renderer, geometry stage (thesis 4.2.3 and 4.2.5). One invocation per screen column:
//   1. build the column's 2D ray (XZ) from the eye, clip it to the grid box;
//   2. walk the grid cell by cell (Amanatides & Woo), read each cell's segment list, intersect, keep only
//      hits inside the cell's [tEnter, tExit] (a segment listed in several cells is met in each of them),
//      sort them near to far;
//   3. per hit, project ymin / ymax and fill the column upwards from lastPoint (the first pixel row not
//      yet covered): front face -> ground up to ymin, then wall/shop up to ymax; back face -> ceiling
//      up to ymax;
//   4. finish with ground up to the horizon and sky up to the top.
// Spans are whole pixel rows [lastPoint, top), emitted as one triangle strip of 1-pixel-wide quads whose
// edges lie on pixel boundaries. Pixel centres are never on an edge, so each pixel of the column is
// covered by exactly one triangle of exactly one span: one fragment per pixel, independent of line
// rasterization rules (GL_LINES would rely on the diamond-exit rule, where llvmpipe and drivers differ at
// endpoints). Adjacent spans share their edge vertices exactly. The strip costs 2 vertices a span.
// Every attribute is flat; the provoking vertex (the last of each triangle, i.e. the span's top pair)
// carries the span's class and segment, and the fragment shader derives texture coordinates and depth
// per pixel from them (perspective-correct by construction).
//
// Output is bounded (CITY_GS_MAX_VERTICES, from GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS): pass k emits
// spans [k*K, (k+1)*K) of its column (K = uSpansPerPass) and records in uNeeded the most spans any
// column reached; the renderer draws another pass while some column needs more.

layout(points) in;
layout(triangle_strip, max_vertices = CITY_GS_MAX_VERTICES) out;

flat in int vColumn[];
flat out uint gInfo; // class << 24 | segment id
flat out vec2 gHit;  // XZ of the ray hit for wall, shop and ceiling spans

layout(binding = 0) uniform usampler2D uGrid;
layout(binding = 1) uniform usampler2D uLists;
layout(binding = 2) uniform usampler2D uSegments;

layout(std430, binding = 0) buffer Needed { uint uNeeded; };

uniform vec2 uGridOrigin;
uniform float uCellSize;
uniform ivec2 uCells;
uniform int uListWidth;
uniform int uRowSegments;
uniform mat4 uViewProj;
uniform vec3 uEye;
uniform ivec2 uViewport;
uniform vec2 uColumnBase; // horizontal ray of the centre column (never zero)
uniform vec2 uColumnStep; // added per unit of NDC x
uniform float uGroundHeight;
uniform float uTallestWall;
uniform int uPass;
uniform int uSpansPerPass;

const float kBig = 4.0;        // NDC beyond the screen: clamped projections of near / behind points
const float kInf = 1e30;
const float kHitSlack = 1e-3;  // metres: segment ends and cell bounds, so no crack opens at corners
const int kMaxHits = 16;       // hits sorted in registers; more fall back to repeated selection

int gLast = 0;      // lastPoint: first pixel row of the column not yet covered
int gSpans = 0;     // spans generated so far (emitted or not)
bool gOpen = false; // strip started in this pass
int gWindowBegin, gWindowEnd;
float gX0, gX1;     // NDC x of the column's left and right pixel edges
int gHorizonRow;
vec2 gEye = vec2(0.0), gDir = vec2(1.0, 0.0);

float rowToNdc(int row) { return 2.0 * float(row) / float(uViewport.y) - 1.0; }

int ndcToRow(float ndc)
{
    // Rows whose pixel centres lie below ndc: the span boundary nearest to the projected point.
    return clamp(int(floor((ndc + 1.0) * 0.5 * float(uViewport.y) + 0.5)), 0, uViewport.y);
}

// NDC y of the point (xz.x, y, xz.y), clamped (hard case 7): behind the eye plane a point is below or
// above every row depending on its height against the eye, which keeps the projection monotonic.
float projectNdcY(vec2 xz, float y)
{
    vec4 c = uViewProj * vec4(xz.x, y, xz.y, 1.0);
    if (c.w <= 1e-6) {
        return y > uEye.y ? kBig : -kBig;
    }
    return clamp(c.y / c.w, -kBig, kBig);
}

int rowAt(float t, float y) { return ndcToRow(projectNdcY(gEye + gDir * t, y)); }

void emitPair(int row, uint info, vec2 hit)
{
    float y = rowToNdc(row);
    gInfo = info;
    gHit = hit;
    gl_Position = vec4(gX0, y, 0.0, 1.0);
    EmitVertex();
    gInfo = info;
    gHit = hit;
    gl_Position = vec4(gX1, y, 0.0, 1.0);
    EmitVertex();
}

// Fills rows [gLast, top) with one span, if top is above gLast.
void span(int top, uint cls, uint segment, vec2 hit)
{
    top = min(top, uViewport.y);
    if (top <= gLast) {
        return;
    }
    uint info = (cls << 24) | segment;
    if (gSpans >= gWindowBegin && gSpans < gWindowEnd) {
        if (!gOpen) {
            emitPair(gLast, info, hit);
            gOpen = true;
        }
        emitPair(top, info, hit);
    }
    ++gSpans;
    gLast = top;
}

bool columnDone() { return gLast >= uViewport.y || gSpans > gWindowEnd; }

ivec2 segmentTexel(uint id, int k)
{
    return ivec2(CITY_SEGMENT_TEXELS * int(id % uint(uRowSegments)) + k, int(id / uint(uRowSegments)));
}

uint listEntry(uint index)
{
    return texelFetch(uLists, ivec2(int(index % uint(uListWidth)), int(index / uint(uListWidth))), 0).r;
}

// Ray against segment `id`; a hit counts only inside [tEnter, tExit] (hard case 2).
// key orders equal distances deterministically (hard cases 4 and 5): back faces first (leaving one
// building through a party wall before entering its neighbour: its roof, then the taller neighbour's
// wall above it), then lower walls (stacked parts of one facade fill bottom-up), then the segment id.
bool intersectSegment(uint id, float tEnter, float tExit, out float t, out uint key)
{
    vec4 p = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 0), 0));
    vec2 a = p.xy;
    vec2 s = p.zw - p.xy;
    float len = length(s);
    float denom = gDir.x * s.y - gDir.y * s.x; // cross(dir, s); > 0 means front facing
    if (abs(denom) <= 1e-9 * len) {
        return false; // parallel: grazing rays see the wall's neighbours instead
    }
    vec2 ae = a - gEye;
    t = (ae.x * s.y - ae.y * s.x) / denom;
    float u = (ae.x * gDir.y - ae.y * gDir.x) / denom;
    float uSlack = kHitSlack / len;
    float tSlack = kHitSlack + 1e-6 * abs(t);
    if (u < -uSlack || u > 1.0 + uSlack || t < tEnter - tSlack || t > tExit + tSlack) {
        return false;
    }
    float ymin = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 1), 0).r);
    uint heightOrder = uint(clamp(ymin - uGroundHeight, 0.0, 255.0)); // whole metres are enough
    key = (denom > 0.0 ? 1u : 0u) << 31 | heightOrder << 23 | (id & 0x7FFFFFu); // id: ties only
    return true;
}

// Distances within a few ulps are ties: back-to-back walls are stored with swapped ends, and their hit
// distances differ by rounding only.
bool before(float ta, uint ka, float tb, uint kb)
{
    float tie = 1e-5 + 1e-6 * abs(ta);
    return abs(ta - tb) <= tie ? ka < kb : ta < tb;
}

void generateLines(uint id, float t, uint key)
{
    vec2 hit = gEye + gDir * t;
    uvec4 heights = texelFetch(uSegments, segmentTexel(id, 1), 0);
    float ymin = uintBitsToFloat(heights.r);
    float ymax = uintBitsToFloat(heights.g);
    uint flags = texelFetch(uSegments, segmentTexel(id, 2), 0).g;
    int rowMax = ndcToRow(projectNdcY(hit, ymax));
    if ((key >> 31) != 0u) { // front facing
        uint wallClass = (flags & CITY_FLAG_SHOP) != 0u ? uint(CITY_CLASS_SHOP) : uint(CITY_CLASS_WALL);
        // Below the wall's bottom: the ground between us and a wall standing on it; for a raised wall
        // (nothing stacked below it) its own facade continued downwards.
        uint gapClass = ymin <= uGroundHeight + 0.01 ? uint(CITY_CLASS_GROUND) : wallClass;
        span(ndcToRow(projectNdcY(hit, ymin)), gapClass, gapClass == uint(CITY_CLASS_GROUND) ? 0u : id, hit);
        span(rowMax, wallClass, id, hit);
    } else {
        span(rowMax, uint(CITY_CLASS_CEILING), id, hit);
    }
}

void processCell(ivec2 cell, float tEnter, float tExit)
{
    uvec2 g = texelFetch(uGrid, cell, 0).rg;
    uint count = g.r >> CITY_CELL_OFFSET_BITS;
    if (count == 0u) {
        return;
    }
    // Thesis ch. 6: nothing in the cell can rise above lastPoint (projections of a fixed height are
    // monotonic along the ray, so the cell's ends bound them).
    float cellMax = uintBitsToFloat(g.g);
    if (max(rowAt(tEnter, cellMax), rowAt(tExit, cellMax)) <= gLast) {
        return;
    }
    uint offset = g.r & CITY_CELL_OFFSET_MASK;

    float hitT[kMaxHits];
    uint hitKey[kMaxHits];
    uint hitId[kMaxHits];
    int n = 0;
    bool overflow = false;
    for (uint i = 0u; i < count; ++i) {
        uint id = listEntry(offset + i);
        float t;
        uint key;
        if (!intersectSegment(id, tEnter, tExit, t, key)) {
            continue;
        }
        if (n == kMaxHits) {
            overflow = true;
            break;
        }
        int j = n++;
        while (j > 0 && before(t, key, hitT[j - 1], hitKey[j - 1])) { // insertion sort, near to far
            hitT[j] = hitT[j - 1];
            hitKey[j] = hitKey[j - 1];
            hitId[j] = hitId[j - 1];
            --j;
        }
        hitT[j] = t;
        hitKey[j] = key;
        hitId[j] = id;
    }
    if (!overflow) {
        for (int j = 0; j < n && !columnDone(); ++j) {
            generateLines(hitId[j], hitT[j], hitKey[j]);
        }
        return;
    }
    // More hits than registers: select the next nearest hit repeatedly (order is the same).
    float lastT = -kInf;
    uint lastKey = 0u;
    for (uint round = 0u; round <= count && !columnDone(); ++round) {
        float bestT = kInf;
        uint bestKey = 0xFFFFFFFFu, bestId = 0u;
        bool found = false;
        for (uint i = 0u; i < count; ++i) {
            uint id = listEntry(offset + i);
            float t;
            uint key;
            if (intersectSegment(id, tEnter, tExit, t, key) && before(lastT, lastKey, t, key) &&
                (!found || before(t, key, bestT, bestKey))) {
                bestT = t;
                bestKey = key;
                bestId = id;
                found = true;
            }
        }
        if (!found) {
            break;
        }
        generateLines(bestId, bestT, bestKey);
        lastT = bestT;
        lastKey = bestKey;
    }
}

// Axis-wise next grid line crossing along the ray, in absolute ray distance.
float nextCrossing(int axis, ivec2 cell, ivec2 stepDir)
{
    if (stepDir[axis] == 0) {
        return kInf;
    }
    float line = uGridOrigin[axis] + float(cell[axis] + (stepDir[axis] > 0 ? 1 : 0)) * uCellSize;
    return (line - gEye[axis]) / gDir[axis];
}

void traverse()
{
    vec2 lo = uGridOrigin;
    vec2 hi = uGridOrigin + vec2(uCells) * uCellSize;
    float t0 = 0.0, t1 = kInf;
    ivec2 stepDir = ivec2(0);
    for (int axis = 0; axis < 2; ++axis) {
        if (gDir[axis] == 0.0) { // exactly parallel to the axis: inside the slab or never
            if (gEye[axis] < lo[axis] || gEye[axis] > hi[axis]) {
                return;
            }
        } else {
            stepDir[axis] = gDir[axis] > 0.0 ? 1 : -1;
            float ta = (lo[axis] - gEye[axis]) / gDir[axis];
            float tb = (hi[axis] - gEye[axis]) / gDir[axis];
            t0 = max(t0, min(ta, tb));
            t1 = min(t1, max(ta, tb));
        }
    }
    if (t0 > t1) {
        return; // the ray misses the grid (eye outside, looking away)
    }
    vec2 start = gEye + gDir * t0;
    ivec2 cell = clamp(ivec2(floor((start - lo) / uCellSize)), ivec2(0), uCells - 1);
    // A start exactly on a grid line going backwards begins in the cell behind the line.
    for (int axis = 0; axis < 2; ++axis) {
        if (stepDir[axis] < 0 && cell[axis] > 0 && start[axis] <= lo[axis] + float(cell[axis]) * uCellSize) {
            cell[axis] -= 1;
        }
    }
    float tEnter = t0;
    int maxSteps = uCells.x + uCells.y + 4;
    for (int k = 0; k < maxSteps; ++k) {
        // Ray above the tallest wall and unable to rise in the column any more: stop (thesis ch. 6).
        if (max(rowAt(tEnter, uTallestWall), gHorizonRow) <= gLast) {
            return;
        }
        float tx = nextCrossing(0, cell, stepDir);
        float tz = nextCrossing(1, cell, stepDir);
        float tExit = max(tEnter, min(min(tx, tz), t1));
        processCell(cell, tEnter, tExit);
        if (columnDone() || tExit >= t1) {
            return;
        }
        if (tx <= tz) { // ties (a grid corner) step x first, then z through a zero-length cell
            cell.x += stepDir.x;
        } else {
            cell.y += stepDir.y;
        }
        if (any(lessThan(cell, ivec2(0))) || any(greaterThanEqual(cell, uCells))) {
            return;
        }
        tEnter = tExit;
    }
}

void main()
{
    int column = vColumn[0];
    gWindowBegin = uPass * uSpansPerPass;
    gWindowEnd = gWindowBegin + uSpansPerPass;
    gX0 = 2.0 * float(column) / float(uViewport.x) - 1.0;
    gX1 = 2.0 * float(column + 1) / float(uViewport.x) - 1.0;
    float ndcX = (2.0 * (float(column) + 0.5)) / float(uViewport.x) - 1.0;
    gEye = uEye.xz;
    gDir = normalize(uColumnBase + uColumnStep * ndcX);

    // Horizon: the vanishing row of horizontal directions along this column's ray.
    vec4 h = uViewProj * vec4(gDir.x, 0.0, gDir.y, 0.0);
    // h.w = dot(dir, forward) > 0 for every column while |pitch| < 90 degrees (the camera clamps it).
    gHorizonRow = h.w > 1e-6 ? ndcToRow(clamp(h.y / h.w, -kBig, kBig)) : uViewport.y;

    traverse();
    if (!columnDone()) { // finishColumn (thesis 4.2.5)
        span(gHorizonRow, uint(CITY_CLASS_GROUND), 0u, gEye);
        span(uViewport.y, uint(CITY_CLASS_SKY), 0u, gEye);
    }
    atomicMax(uNeeded, uint(gSpans));
}
