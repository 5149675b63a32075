// Column renderer, the traversal shared by the geometry-shader and the compute-shader pipelines
// (thesis 4.2.3 and 4.2.5). The renderer compiles it in front of column.geom.glsl or column.comp.glsl.
// One ray per screen column:
//   1. build the column's 2D ray (XZ) from the eye, clip it to the grid box;
//   2. walk the grid cell by cell (Amanatides & Woo), read each cell's segment list, intersect, keep only
//      hits inside the cell's [tEnter, tExit] (a segment listed in several cells is met in each of them),
//      sort them near to far;
//   3. per hit, project ymin / ymax and fill the column upwards from lastPoint (the first pixel row not
//      yet covered): front face -> ground up to ymin, then wall/shop up to ymax; back face -> ceiling
//      up to ymax;
//   4. finish with ground up to the horizon and sky up to the top.
// The including stage provides the output of spans:
//   void outputQuad(int bottom, int top, uint info, vec2 hit): rows [bottom, top) of the ray's column;
//   bool outputFull(): no more quads are wanted from this invocation (the GS pass window is used up);
//   int outputCount(): output generated so far along the ray (GS: strip pairs, emitted or not);
//   void outputResume(int count, int windowBegin): continue a ray's output in a later pass;
//   int outputNextBegin(bool full): where the next pass's output window starts;
//   void outputDone(): the ray is complete (all passes).
//
// Passes. A ray's walk may stop at a cell boundary and resume there in the next pass (draw or
// dispatch) from the state it saved (uRayState): when the GS window is full (the pass resumes at the
// start of the cell where that happened, its output before the window skipped), or when the invocation
// has spent uIterationBudget loop iterations. The second is for Mesa llvmpipe, which ends every loop of
// an invocation for good after 65535 loop iterations in all (LP_MAX_TGSI_LOOP_ITERATIONS, shared by all
// loops, counted per SIMD vector): a long walk lost its far end silently. gIterations counts this
// invocation's own iterations (CITY_ITERATE in every loop body and before every loop: a loop left at
// once costs an iteration there too). A vector's count exceeds its lanes' by far more than the lane
// count would suggest (measured: 2000 per lane is safe, 3000 not, on a 10,000-block fly-over), so the
// renderer's budget for llvmpipe is set from measurement, not from 65535 / 8.
//
// Options (compile-time, so a disabled one costs nothing), set by ColumnRendererOptions:
//   CITY_SKIP_CELLS      a cell whose tallest wall cannot rise above lastPoint is not opened (thesis ch. 6)
//   CITY_SKIP_SEGMENTS   a segment whose top cannot rise above lastPoint is not intersected
//   CITY_EARLY_EXIT      the walk stops once the ray is above the tallest wall for good (thesis ch. 6)
//   CITY_EMPTY_SPACE     the walk jumps over empty cells with the distance texture (see traverse());
//                        not with terrain, where the height pyramid skips exactly instead
//   CITY_HEIGHT_PYRAMID  the walk skips blocks of 2^L x 2^L cells in which nothing can rise above
//                        lastPoint (maximum mipmaps over the grid, terrain included; see traverse())
//   CITY_COUNTERS        per-frame work counters (CITY_SSBO_COUNTERS)
//   CITY_ROOFS           roof triangles (format v3) listed in a cell are hit: inside a footprint the ray
//                        meets the input's roof surface, not the ground; else roof entries are skipped and
//                        the thesis' flat lid (a back face's ceiling) is the only roof
//   CITY_TERRAIN         the ground is the baked height field, not the plane y = uGroundHeight: as the
//                        ray walks, the ground between consecutive steps rises to the terrain height at
//                        each step (Voxel Space), and walls stand on it

layout(binding = CITY_TEX_GRID) uniform usampler2D uGrid;
layout(binding = CITY_TEX_LISTS) uniform usampler2D uLists;
layout(binding = CITY_TEX_EMPTY_DISTANCE) uniform usampler2D uEmptyDistance; // Chebyshev distance to the nearest non-empty cell

#ifdef CITY_COUNTERS
layout(std430, binding = CITY_SSBO_COUNTERS) buffer Counters
{
    uint uCellsVisited;  // cells whose list was looked at (one texelFetch of the grid each)
    uint uSegmentTests;  // segments whose intersection with the ray was computed
    uint uHitsAccepted;  // intersections inside the current cell, passed on to line generation
    uint uSpansEmitted;  // quads (spans, or pieces of spans) drawn
    uint uRays;          // rays traced (first pass only)
};
uint gCountCells = 0u, gCountTests = 0u, gCountHits = 0u, gCountSpans = 0u;
#define CITY_COUNT(counter) ++counter
#else
#define CITY_COUNT(counter)
#endif



const float kBig = 4.0;        // NDC beyond the screen: clamped projections of near / behind points
const float kInf = 1e30;
const float kHitSlack = 1e-3;  // metres: segment ends and cell bounds, so no crack opens at corners
const int kMaxHits = 16;       // hits sorted in registers; more fall back to repeated selection


// A paused ray (std430: CITY_RAY_STATE_WORDS words). phase: what the ray does when resumed.
const int kPhaseStart = 0;  // from the eye again (a GS window filled before the grid), output window as saved
const int kPhaseWalk = 1;   // walk on from `cell`, entered at tEnter
const int kPhaseFinish = 2; // the walk is over: ground to the horizon, then sky
const int kPhaseDone = 3;   // count: the ray's output in all (spans recorded, or GS strip pairs)
struct RoofWait { // a roof waiting for a span to rise past its near edge (span(), roofSpan())
    vec2 hit;
    int near, top;
    uint id;
    int pending; // 0 or 1
};
struct RayState {
    ivec2 cell;
    float tEnter;
    int last;       // gLast
    uint lastClass; // gLastClass
    int count;      // outputCount() at the resume point
    int windowBegin;
    int phase;
    RoofWait roof;  // kept across passes, so that where a pass ends cannot change the image
};
layout(std430, binding = CITY_SSBO_RAY_STATES) buffer RayStates { RayState uRayState[]; };

layout(std430, binding = CITY_SSBO_PASSES) buffer Passes
{
    uint uPending;  // rays that saved a state this pass: another pass is needed
    uint uMaxCount; // the most output (outputCount(): GS strip pairs, or spans recorded) any ray generated
};

int gIterations = 0;
#define CITY_ITERATE ++gIterations
int gRay = 0;         // this invocation's ray: index into uRayState
bool gPaused = false; // the walk saved its state and stops for this pass

int gLast = 0;      // lastPoint: first pixel row of the column not yet covered
uint gLastClass = uint(CITY_CLASS_GROUND); // class of the last span that covered rows
int gWedge = -1;    // exact projection: the wedge traced, else -1
int gRowLo = 0, gRowHi = 1 << 30; // rows drawn (a wedge's rows on screen)
int gHorizonRow;
vec2 gEye = vec2(0.0), gDir = vec2(1.0, 0.0);

void outputQuad(int bottom, int top, uint info, vec2 hit);
bool outputFull();
int outputCount();
void outputResume(int count, int windowBegin);
int outputNextBegin(bool full);
void outputDone();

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

// Fills rows [gLast, top) with one span, if top is above gLast.
void emitSpan(int top, uint cls, uint segment, vec2 hit)
{
    top = min(top, uViewport.y);
    if (top <= gLast) {
        return;
    }
    outputQuad(gLast, top, (cls << 24) | segment, hit);
    gLast = top;
    gLastClass = cls;
}

#ifdef CITY_ROOFS
// A roof whose near edge projects above lastPoint (an eave overhanging its wall, a wall a few centimetres
// behind the roof's outline, a carport): the rows below that edge show what lies beyond it, so the roof
// waits there (rows [gRoofNear, gRoofTop)) until a later span rises past its edge. A paused ray keeps it.
bool gRoofPending = false;
int gRoofNear = 0, gRoofTop = 0;
uint gRoofId = 0u;
vec2 gRoofHit = vec2(0.0);
#endif

RoofWait roofWaitNow()
{
#ifdef CITY_ROOFS
    return RoofWait(gRoofHit, gRoofNear, gRoofTop, gRoofId, gRoofPending ? 1 : 0);
#else
    return RoofWait(vec2(0.0), 0, 0, 0u, 0);
#endif
}

void roofWaitRestore(RoofWait wait)
{
#ifdef CITY_ROOFS
    gRoofPending = wait.pending != 0;
    gRoofNear = wait.near;
    gRoofTop = wait.top;
    gRoofId = wait.id;
    gRoofHit = wait.hit;
#endif
}

// Fills rows [gLast, top) with one span, if top is above gLast (below a waiting roof's edge, then the roof).
// One emitSpan in the code, in a loop of as many pieces as there are: llvmpipe runs every inlined copy
// of the span store for every lane, whichever branch the lane takes.
void span(int top, uint cls, uint segment, vec2 hit)
{
    int first = 2;
#ifdef CITY_ROOFS
    if (gRoofPending && min(top, uViewport.y) > gRoofNear) {
        gRoofPending = false;
        first = 0; // the rows below the waiting roof's edge, the roof, then this span
    }
#endif
    for (int k = first; k < 3; ++k) {
#ifdef CITY_ROOFS
        bool roof = k == 1;
        emitSpan(k == 0 ? gRoofNear : roof ? gRoofTop : top, roof ? uint(CITY_CLASS_ROOF) : cls, roof ? gRoofId : segment,
                 roof ? gRoofHit : hit);
#else
        emitSpan(top, cls, segment, hit);
#endif
    }
}

#ifdef CITY_ROOFS
// A roof piece seen from row `near` (its near edge) up to row `top`. A piece seen from below (an eave
// above the eye) shows nothing above its near edge: it neither waits nor joins a waiting roof.
// One roof waits at a time: a piece whose rows touch it joins it; a piece apart from it is another roof,
// and the lower of the two waits (a later span reaches it first) while the higher is not drawn. Joining
// every piece painted roof over all the rows between two eaves (whole Linz: blocks of roof beside a
// building whose eave a ray passed under, up to a far building's eave).
// True when the piece is drawn now, rows [lastPoint, top) (the caller spans it).
bool roofSpan(int near, int top, uint id, vec2 hit)
{
    if (top <= near) {
        return false;
    }
    if (gRoofPending && near <= gRoofTop && top >= gRoofNear) {
        gRoofNear = min(gRoofNear, max(near, gLast));
        gRoofTop = max(gRoofTop, top);
        return false;
    }
    if (near <= gLast) {
        return true; // a waiting roof apart from it lies above top: span() leaves it waiting
    }
    if (!gRoofPending || top < gRoofNear) {
        gRoofPending = true;
        gRoofNear = near;
        gRoofTop = top;
        gRoofId = id;
        gRoofHit = hit;
    }
    return false;
}
#endif

bool columnDone() { return gLast >= uViewport.y || outputFull(); }

uint listEntry(uint index)
{
    uint column = uListsOneRow != 0 ? index : index % uint(CITY_ROW_TEXELS);
    uint row = uListsOneRow != 0 ? 0u : index / uint(CITY_ROW_TEXELS);
    return texelFetch(uLists, ivec2(int(column), int(row)), 0).r;
}

// Can a wall top at height y, met anywhere in [tEnter, tExit] (with the hit slack), rise above
// lastPoint? Projections of a fixed height are monotonic along the ray, so the two ends bound them.
bool canRise(float y, float tEnter, float tExit)
{
    float slack = 2.0 * kHitSlack;
    return max(rowAt(max(tEnter - slack, 0.0), y), rowAt(tExit + slack + 1e-6 * tExit, y)) > gLast;
}

// Ray against segment `id`; a hit counts only inside [tEnter, tExit] (hard case 2).
// key orders equal distances deterministically (hard cases 4 and 5): back faces first (leaving one
// building through a party wall before entering its neighbour: its roof, then the taller neighbour's
// wall above it) unless met at their very end (a convex corner), then lower walls (stacked parts of one
// facade fill bottom-up), then the segment id.
bool intersectSegment(uint id, float tEnter, float tExit, out float t, out uint key, out bool low)
{
    low = false;
    vec2 heights = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 1), 0).rg);
#ifdef CITY_SKIP_SEGMENTS
    if (!canRise(heights.y, tEnter, tExit)) {
        low = true;
        return false; // its top stays below what the column already shows
    }
#endif
    CITY_COUNT(gCountTests);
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
    uint heightOrder = uint(clamp(heights.x - uGroundHeight, 0.0, 255.0)); // whole metres are enough
    // Order class: 0 back face, 1 front face, 2 back face met at its very end. A ray through a convex
    // corner enters by one wall and leaves by the other at the same distance: that is a front face, not
    // a roof seen from below (back first would fill the whole column with ceiling).
    bool atEnd = u < uSlack || u > 1.0 - uSlack;
    uint order = denom > 0.0 ? 1u : (atEnd ? 2u : 0u);
    key = order << 30 | heightOrder << CITY_SORT_ID_BITS | (id & ((1u << CITY_SORT_ID_BITS) - 1u)); // id: ties only
    return true;
}

#ifdef CITY_ROOFS
// Clips the ray's interval to the part left of the edge p -> q (inside a counter-clockwise triangle):
// range.xy grown by the hit slack, so that neighbouring triangles overlap instead of leaving a crack;
// range.z the exact entry distance, which orders the roof among the walls met there.
void clipToEdge(vec2 p, vec2 q, inout vec3 range)
{
    vec2 e = q - p;
    vec2 ep = gEye - p;
    float f0 = e.x * ep.y - e.y * ep.x;        // cross(e, eye - p): > 0 left of the edge
    float f1 = e.x * gDir.y - e.y * gDir.x;    // its change per metre along the ray
    float slack = kHitSlack * length(e);
    if (abs(f1) <= 1e-9 * length(e)) {
        if (f0 < -slack) {
            range.y = -kInf; // parallel and outside
        }
    } else if (f1 > 0.0) {
        range.x = max(range.x, (-slack - f0) / f1);
        range.z = max(range.z, -f0 / f1);
    } else {
        range.y = min(range.y, (-slack - f0) / f1);
    }
}

// The ray's distances over roof polygon `id` from tEnter on (range.xy, with the slack; range.z the exact
// entry), when the ray is over it by tExit, and the roof's heights at range.x and range.y: the piece from
// the cell on to the polygon's far edge, so that a roof crossing many cells is one hit, in the first cell
// where the ray is over it (a later cell that lists it again finds the rest of a piece already drawn, at
// or below lastPoint: dropped). The price: something inside the polygon's outline beyond that cell that
// rises above the roof (a dormer in a hole the bake covers) shows only above the roof's farthest rows.
// The polygon is the fan of its first triangle a, b, c (plan; corner heights h) and `fan` more, each
// adding its corner c (gpu_layout.h "roofs", v6), clipped edge by edge; the heights come from the first
// triangle's plane, which the whole polygon lies in.
bool roofPiece(uint id, vec2 a, vec2 b, vec2 c, vec3 h, uint fan, float tEnter, float tExit, out vec3 range,
               out float yLo, out float yHi)
{
    range = vec3(tEnter, kInf, tEnter);
    clipToEdge(a, b, range);
    clipToEdge(b, c, range);
    vec2 last = c;
    for (uint k = 1u; k <= fan; ++k) {
        vec2 next = uintBitsToFloat(texelFetch(uRoofs, roofTexel(id + k, 1), 0).xy);
        clipToEdge(last, next, range);
        last = next;
    }
    clipToEdge(last, a, range);
    vec2 ab = b - a, ac = c - a;
    float det = ab.x * ac.y - ab.y * ac.x; // > 0 (the format's winding)
    vec2 grad = vec2((h.y - h.x) * ac.y - (h.z - h.x) * ab.y, (h.z - h.x) * ab.x - (h.y - h.x) * ac.x) / det;
    yLo = h.x + dot(grad, gEye + gDir * range.x - a);
    yHi = h.x + dot(grad, gEye + gDir * range.y - a);
    return range.y > range.x && range.z <= tExit + 2.0 * kHitSlack;
}

// Ray against roof polygon `id` (its first triangle) in the cell: it counts from where the ray enters it
// (roofPiece). Roofs sort after walls at the same distance (the wall under an eave comes first, then the roof above
// it). The rows it would fill come out with it (near | top << 16, and tNear, the distance of its near
// edge), so that drawing it reads nothing again: llvmpipe runs the roof's and the wall's drawing code for
// every hit.
bool intersectRoof(uint id, float tEnter, float tExit, out float t, out uint key, out uint rows, out float tNear, out bool low)
{
    low = false;
    uvec4 t0 = texelFetch(uRoofs, roofTexel(id, 0), 0);
    uvec4 t1 = texelFetch(uRoofs, roofTexel(id, 1), 0);
    uvec4 t2 = texelFetch(uRoofs, roofTexel(id, 2), 0);
#ifdef CITY_SKIP_SEGMENTS
    if (!canRise(uintBitsToFloat(t2.a), tEnter, tExit)) {
        low = true;
        return false; // its highest corner stays below what the column already shows
    }
#endif
    CITY_COUNT(gCountTests);
    vec2 a = uintBitsToFloat(t0.xy), b = uintBitsToFloat(t0.zw), c = uintBitsToFloat(t1.xy);
    vec3 h = vec3(uintBitsToFloat(t1.zw), uintBitsToFloat(t2.r));
    vec3 range;
    float yLo, yHi;
    if (!roofPiece(id, a, b, c, h, min(t2.b, CITY_MAX_ROOF_FAN), tEnter, tExit, range, yLo, yHi)) {
        return false;
    }
    int near = rowAt(range.x, yLo);
    int top = max(near, rowAt(range.y, yHi));
#ifdef CITY_SKIP_SEGMENTS
    // A piece whose top row is at or below lastPoint changes nothing (roofSpan), and lastPoint only rises
    // (a far slope falling away behind its ridge, a roof under a nearer, taller one).
    if (top <= gLast) {
        return false;
    }
#endif
    rows = uint(near) | uint(top) << 16;
    tNear = range.x;
    t = min(range.z, range.y);
    key = 3u << 30 | (id & ((1u << CITY_SORT_ID_BITS) - 1u));
    return true;
}
#endif

// Distances within a few ulps are ties: back-to-back walls are stored with swapped ends, and their hit
// distances differ by rounding only.
// A back face met within the hit slack of its end and a front face a few millimetres apart are a ray
// grazing a convex corner from outside (both hits lie within the slack of the corner): the front face
// comes first, else the phantom exit would fill the column with ceiling.
bool before(float ta, uint ka, float tb, uint kb)
{
    float tie = 1e-5 + 1e-6 * abs(ta);
    uint ca = ka >> 30, cb = kb >> 30;
    if ((ca == 2u && cb == 1u) || (ca == 1u && cb == 2u)) {
        tie = max(tie, 4.0 * kHitSlack);
    }
    return abs(ta - tb) <= tie ? ka < kb : ta < tb;
}

// What hit `id` shows, as up to three spans from slot `first` on: 0 the ground in front of a wall, 1 the
// gap under a wall's foot (or the ground before a ceiling), 2 the wall, ceiling or roof itself. One span()
// call site: llvmpipe runs the code of every branch some lane takes, so each inlined copy costs every hit.
void generateLines(uint id, float t, uint key, uint rows, float tNear)
{
    CITY_COUNT(gCountHits);
    int first = 3;
    float ground = 0.0;
    int groundRow = 0, gapRow = 0, mainRow = 0;
    uint gapClass = 0u, gapId = 0u, mainClass = 0u, mainId = id;
    vec2 gapHit = vec2(0.0), mainHit = vec2(0.0);
#ifdef CITY_ROOFS
    if ((id & CITY_LIST_ROOF_BIT) != 0u) {
        // The roof seen across its piece (rows from intersectRoof): from lastPoint up to the higher of its
        // ends' rows (a piece rising away from the eye shows its whole slope; one falling away shows
        // nothing above its near edge).
        int near = int(rows & 0xFFFFu), top = int(rows >> 16);
        vec2 hit = gEye + gDir * tNear;
        if (roofSpan(near, top, id & ~CITY_LIST_ROOF_BIT, hit)) {
            first = 2;
            mainRow = top;
            mainClass = uint(CITY_CLASS_ROOF);
            mainId = id & ~CITY_LIST_ROOF_BIT;
            mainHit = hit;
        }
    } else
#endif
    {
        vec2 hit = gEye + gDir * t;
        uvec4 heights = texelFetch(uSegments, segmentTexel(id, 1), 0);
        float ymin = uintBitsToFloat(heights.r);
        uvec4 attributes = texelFetch(uSegments, segmentTexel(id, 2), 0);
        uint flags = attributes.g;
        // The top where the ray meets the wall: ymax, less the sloped top's drop toward one end (v5).
        vec4 ends = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 0), 0));
        vec2 along = ends.zw - ends.xy;
        float u = clamp(dot(hit - ends.xy, along) / max(dot(along, along), 1e-12), 0.0, 1.0);
        float drop = uintBitsToFloat(attributes.a);
        float ymax = uintBitsToFloat(heights.g) - (drop > 0.0 ? drop * u : -drop * (1.0 - u));
        ground = terrainAt(hit); // the ground spans carry the ground height they end at (the resolve's plane)
        groundRow = ndcToRow(projectNdcY(hit, ground));
        mainRow = ndcToRow(projectNdcY(hit, ymax));
        mainHit = hit;
        if ((key >> 30) == 1u) { // front facing
            // The shop class comes from the baker's flag only (no height threshold here, thesis ch. 6).
            uint wallClass = (flags & CITY_FLAG_SHOP) != 0u ? uint(CITY_CLASS_SHOP) : uint(CITY_CLASS_WALL);
            // Below the wall's bottom: the ground between us and a wall standing on it; for a raised wall
            // (nothing stacked below it) its own facade continued downwards.
#ifdef CITY_TERRAIN
            gapClass = ymin <= ground + 0.05 ? uint(CITY_CLASS_GROUND) : wallClass;
            float foot = max(ymin, ground); // a foot below the terrain is hidden by it
#else
            gapClass = ymin <= uGroundHeight + 0.01 ? uint(CITY_CLASS_GROUND) : wallClass;
            float foot = ymin;
#endif
            // The ground in front of the wall comes first: a raised wall stands on the ground under it, its
            // facade continued down to that ground only, never to the bottom of the screen.
            first = 0;
            gapRow = ndcToRow(projectNdcY(hit, foot));
            bool gapIsGround = gapClass == uint(CITY_CLASS_GROUND);
            gapId = gapIsGround ? 0u : id;
            gapHit = gapIsGround ? vec2(ground, 0.0) : hit;
            mainClass = wallClass;
        } else if ((key >> 30) != 2u || gLastClass != uint(CITY_CLASS_GROUND)) {
            // (A back face met only within the slack beyond its end while the column shows ground is a ray
            // passing just outside a convex corner, nearly along the other wall, whose hit lies too far
            // beyond its own end to count: it never entered the building, and draws nothing.)
            // A back face met while the column still shows ground: the building is open toward the eye
            // (walls the bake dropped, or the input's own: a part whose neighbour the input left out). The
            // ground runs on up to the foot of that wall before its ceiling, and from above no farther than
            // a waiting roof's near edge (the roof covers what lies beyond it). The thesis' ceiling from
            // lastPoint painted the whole column below such a building from above (the Rotterdam sample).
            first = gLastClass == uint(CITY_CLASS_GROUND) ? 1 : 2;
            gapRow = groundRow;
#ifdef CITY_ROOFS
            gapRow = gRoofPending ? min(groundRow, gRoofNear) : groundRow;
#endif
            gapClass = uint(CITY_CLASS_GROUND);
            gapHit = vec2(ground, 0.0);
            mainClass = uint(CITY_CLASS_CEILING);
        }
    }
    for (int k = first; k < 3; ++k) {
        span(k == 0 ? groundRow : k == 1 ? gapRow : mainRow, k == 0 ? uint(CITY_CLASS_GROUND) : k == 1 ? gapClass : mainClass,
             k == 0 ? 0u : k == 1 ? gapId : mainId, k == 0 ? vec2(ground, 0.0) : k == 1 ? gapHit : mainHit);
    }
}

// The hits met in the cell being processed (processCell): kept in the order met, then sorted near to
// far; one slot more for the nearest hit that found them full.
float gHitT[kMaxHits + 1];
uint gHitKey[kMaxHits + 1];
uint gHitId[kMaxHits + 1];
#ifdef CITY_ROOFS
uint gHitRows[kMaxHits + 1]; // a roof's rows and the distance of its near edge (intersectRoof)
float gHitNear[kMaxHits + 1];
#endif

void storeHit(int j, uint id, float t, uint key, uint rows, float tNear)
{
    gHitT[j] = t;
    gHitKey[j] = key;
    gHitId[j] = id;
#ifdef CITY_ROOFS
    gHitRows[j] = rows;
    gHitNear[j] = tNear;
#endif
}

// Keeps a hit in slot n; once kMaxHits are kept, only the nearest hit met after them (the spare, in slot
// kMaxHits). Appending costs one store: an insertion sort here ran its loop for every entry tested.
void keepHit(inout int n, inout bool spare, uint id, float t, uint key, uint rows, float tNear)
{
    bool nearer = n == kMaxHits && (!spare || before(t, key, gHitT[kMaxHits], gHitKey[kMaxHits]));
    if (n < kMaxHits || nearer) {
        storeHit(n, id, t, key, rows, tNear);
    }
    spare = spare || nearer;
    n = min(n + 1, kMaxHits);
}

// Sorts the kept hits near to far (insertion sort). With a spare, every hit nearer than it is kept (the
// ones not kept are at least as far), so the hits up to the spare are the next ones in order: the count
// becomes the spare's place + 1.
int sortHits(int n, bool spare)
{
    n += spare ? 1 : 0;
    int at = 0;
    CITY_ITERATE;
    for (int a = 1; a < n; ++a) {
        CITY_ITERATE;
        float t = gHitT[a];
        uint key = gHitKey[a], id = gHitId[a];
#ifdef CITY_ROOFS
        uint rows = gHitRows[a];
        float tNear = gHitNear[a];
#else
        uint rows = 0u;
        float tNear = 0.0;
#endif
        int j = a;
        CITY_ITERATE;
        while (j > 0 && before(t, key, gHitT[j - 1], gHitKey[j - 1])) {
            CITY_ITERATE;
            storeHit(j, gHitId[j - 1], gHitT[j - 1], gHitKey[j - 1],
#ifdef CITY_ROOFS
                     gHitRows[j - 1], gHitNear[j - 1]);
#else
                     0u, 0.0);
#endif
            --j;
        }
        storeHit(j, id, t, key, rows, tNear);
        at = j;
    }
    return spare ? at + 1 : n;
}

// Has the cell list entries, and can any of them rise above lastPoint (thesis ch. 6)?
bool cellCanDraw(uvec2 g, float tEnter, float tExit)
{
#ifdef CITY_SKIP_CELLS
    return (g.r >> CITY_CELL_OFFSET_BITS) != 0u && canRise(uintBitsToFloat(g.g), tEnter, tExit);
#else
    return (g.r >> CITY_CELL_OFFSET_BITS) != 0u;
#endif
}

// Tests and draws the entries of a cell that can draw (cellCanDraw).
void processCell(uvec2 g, float tEnter, float tExit)
{
    uint count = g.r >> CITY_CELL_OFFSET_BITS;
    uint offset = g.r & CITY_CELL_OFFSET_MASK;
    if (count == CITY_CELL_COUNT_IN_LIST) { // a long list: its count comes first (gpu_layout.h "grid")
        count = listEntry(offset);
        ++offset;
    }

    // The hits in order, in batches: all of them at once when they fit in kMaxHits (nearly always), else
    // the ones up to the nearest not kept, then the next batch from there. (A separate fallback for
    // crowded cells, its own copy of the tests and of the drawing, cost every cell a fifth of the frame on
    // llvmpipe, which runs a loop's body at least once, whichever lanes enter it.)
    float drawnT = -kInf; // the last hit drawn by earlier batches
    uint drawnKey = 0u;
    bool more = true;
    CITY_ITERATE;
    for (uint batch = 0u; more && batch <= count && !columnDone(); ++batch) {
        CITY_ITERATE;
        int n = 0;
        bool spare = false;
        // The segments, then the roof triangles (the list's order), in two loops: llvmpipe runs both sides
        // of a branch, so one loop over both kinds paid for a roof test on every segment and the reverse.
        // Segments come highest first, roofs lowest first and are read from the end (the renderer
        // orders the lists so, runtime/list_order.h): each loop stops at the first entry too low to rise
        // above lastPoint.
        CITY_ITERATE;
        for (uint i = 0u; i < count; ++i) {
            CITY_ITERATE;
            uint id = listEntry(offset + i);
            float t;
            uint key;
            bool low;
            if ((id & CITY_LIST_ROOF_BIT) != 0u) {
                break;
            }
            if (intersectSegment(id, tEnter, tExit, t, key, low) && before(drawnT, drawnKey, t, key)) {
                keepHit(n, spare, id, t, key, 0u, 0.0);
            }
            if (low) {
                break;
            }
        }
#ifdef CITY_ROOFS
        CITY_ITERATE;
        for (uint r = count; r > 0u; --r) {
            CITY_ITERATE;
            uint id = listEntry(offset + r - 1u);
            float t, tNear;
            uint key, rows;
            bool low;
            if ((id & CITY_LIST_ROOF_BIT) == 0u) {
                break;
            }
            if (intersectRoof(id & ~CITY_LIST_ROOF_BIT, tEnter, tExit, t, key, rows, tNear, low) && before(drawnT, drawnKey, t, key)) {
                keepHit(n, spare, id, t, key, rows, tNear);
            }
            if (low) {
                break;
            }
        }
#endif
        n = sortHits(n, spare);
        more = spare;
        CITY_ITERATE;
        for (int j = 0; j < n && !columnDone(); ++j) {
            CITY_ITERATE;
#ifdef CITY_ROOFS
            generateLines(gHitId[j], gHitT[j], gHitKey[j], gHitRows[j], gHitNear[j]);
#else
            generateLines(gHitId[j], gHitT[j], gHitKey[j], 0u, 0.0);
#endif
        }
        drawnT = n > 0 ? gHitT[n - 1] : drawnT;
        drawnKey = n > 0 ? gHitKey[n - 1] : drawnKey;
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

#if defined(CITY_EMPTY_SPACE) || defined(CITY_HEIGHT_PYRAMID)
// Does the cell walk, in the cell whose axis-`axis` index is k, step along that axis before it crosses
// the other axis' line at tOther? The walk's own tie rule: at equal distances it steps x first.
bool stepsFirst(int axis, int k, ivec2 cell, ivec2 stepDir, float tOther)
{
    ivec2 c = cell;
    c[axis] = k;
    float t = nextCrossing(axis, c, stepDir);
    return axis == 0 ? t <= tOther : t < tOther;
}

// Jumps over the cells from `cell` to `far` (the region's last cell along the ray on each axis, at
// most `d` cells away): the cell the walk would be in right after leaving the region, and the distance
// at which it enters it. The result is exactly what the cell-by-cell walk reaches (the same grid lines,
// the same crossing distances, the same tie rule), so the image cannot change.
void jumpPast(inout ivec2 cell, inout float tEnter, ivec2 stepDir, ivec2 far, int d)
{
    float tx = nextCrossing(0, far, stepDir);
    float tz = nextCrossing(1, far, stepDir);
    int a = tx <= tz ? 0 : 1; // the axis through which the walk leaves the square (ties: x)
    int b = 1 - a;
    float tLeave = a == 0 ? tx : tz;
    ivec2 next = cell;
    next[a] = far[a] + stepDir[a];
    if (stepDir[b] != 0) {
        // The walk's index along b when it crosses the a-line at tLeave: the first k (from cell[b], in
        // the step direction) where it does not step b first. Start from the point's own cell and
        // correct by comparisons, which are monotonic in k.
        float p = gEye[b] + gDir[b] * tLeave;
        int lo = min(cell[b], far[b]), hi = max(cell[b], far[b]);
        int k = clamp(int(floor((p - uGridOrigin[b]) / uCellSize)), lo, hi);
        CITY_ITERATE;
        for (int i = 0; i < 4 * d + 4 && k != far[b] && stepsFirst(b, k, cell, stepDir, tLeave); ++i) {
            CITY_ITERATE;
            k += stepDir[b];
        }
        CITY_ITERATE;
        for (int i = 0; i < 4 * d + 4 && k != cell[b] && !stepsFirst(b, k - stepDir[b], cell, stepDir, tLeave); ++i) {
            CITY_ITERATE;
            k -= stepDir[b];
        }
        next[b] = k;
    }
    cell = next;
    tEnter = max(tEnter, tLeave);
}
#endif

#ifdef CITY_EMPTY_SPACE
// Empty-space skipping. The cell is empty and every cell within Chebyshev distance d - 1 of it is empty
// (d = its distance-texture value): the ray cannot meet a segment before it leaves that (2d-1)-cell
// square.
void jumpEmptySquare(inout ivec2 cell, inout float tEnter, ivec2 stepDir, int d)
{
    jumpPast(cell, tEnter, stepDir, cell + stepDir * (d - 1), d);
}
#endif

#ifdef CITY_HEIGHT_PYRAMID
// The height hierarchy (runtime/include/city/height_pyramid.h): level L, texel (i, j) is the highest
// wall or terrain a ray can meet in the block of cells [i, i + 1) * 2^L x [j, j + 1) * 2^L.
layout(binding = CITY_TEX_HEIGHT_PYRAMID) uniform sampler2D uHeightPyramid;

// Can anything in `cell`'s block of level L rise above lastPoint while the ray crosses it (from tEnter
// to where it leaves the block, or the grid at t1)? `far`: the block's last cell along the ray.
bool blockCanRise(int L, ivec2 cell, ivec2 stepDir, float tEnter, float t1, out ivec2 far)
{
    ivec2 lo = (cell >> L) << L;
    ivec2 hi = min(lo + (1 << L), uCells) - 1;
    far = ivec2(stepDir.x > 0 ? hi.x : (stepDir.x < 0 ? lo.x : cell.x), stepDir.y > 0 ? hi.y : (stepDir.y < 0 ? lo.y : cell.y));
    float tLeave = min(min(nextCrossing(0, far, stepDir), nextCrossing(1, far, stepDir)), t1);
    CITY_COUNT(gCountCells);
    return canRise(texelFetch(uHeightPyramid, cell >> L, L).r, tEnter, tLeave);
}
#endif

void saveRay(int phase, ivec2 cell, float tEnter, int last, uint lastClass, int count, int windowBegin, RoofWait roof)
{
    uRayState[gRay] = RayState(cell, tEnter, last, lastClass, count, windowBegin, phase, roof);
    if (phase != kPhaseDone) {
        atomicAdd(uPending, 1u);
    }
}

// The ray's distances inside the grid box, [t0, t1]; false when it misses the box.
bool gridInterval(out float t0, out float t1)
{
    vec2 lo = uGridOrigin;
    vec2 hi = uGridOrigin + vec2(uCells) * uCellSize;
    t0 = 0.0;
    t1 = kInf;
    for (int axis = 0; axis < 2; ++axis) {
        if (gDir[axis] == 0.0) { // exactly parallel to the axis: inside the slab or never
            if (gEye[axis] < lo[axis] || gEye[axis] > hi[axis]) {
                return false;
            }
        } else {
            float ta = (lo[axis] - gEye[axis]) / gDir[axis];
            float tb = (hi[axis] - gEye[axis]) / gDir[axis];
            t0 = max(t0, min(ta, tb));
            t1 = min(t1, max(ta, tb));
        }
    }
    return t0 <= t1; // else the eye is outside, looking away
}

#ifdef CITY_TERRAIN
// The terrain march: the ground rises to the terrain at each place the ray crosses a line of terrain
// samples (there the bilinear field is linear along the line, so ridges are not missed between samples;
// beyond the samples' range on an axis the field is clamped and only the other axis' lines count). Its
// cursor is the index of the next sample line on each axis; a line's distance is computed from its index
// alone, so a march resumed anywhere (a grid step, a block skipped, a pass) meets it at the same distance.
vec2 gTerrainLine = vec2(0.0); // next sample line crossed, per axis (index from the terrain's origin)

float terrainLineAt(int axis, float line)
{
    return gDir[axis] == 0.0 ? kInf : (uTerrainOrigin[axis] + line * uTerrainCell - gEye[axis]) / gDir[axis];
}

float terrainLineT(int axis) { return terrainLineAt(axis, gTerrainLine[axis]); }

// Points the cursor at the first sample lines beyond distance t, in the ray's direction: by the lines'
// own distances, the march's rule (it takes every line at or before its end), so that a march skipped
// to t and one run to t leave the same cursor. The guess from the position at t can be a line off
// either way by rounding (a line then sampled twice, or never).
void terrainCursorAt(float t)
{
    for (int axis = 0; axis < 2; ++axis) {
        float p = (gEye[axis] + gDir[axis] * t - uTerrainOrigin[axis]) / uTerrainCell;
        float step = gDir[axis] > 0.0 ? 1.0 : -1.0;
        float line = gDir[axis] > 0.0 ? floor(p) + 1.0 : ceil(p) - 1.0;
        if (gDir[axis] != 0.0) {
            line += terrainLineAt(axis, line) <= t ? step : (terrainLineAt(axis, line - step) > t ? -step : 0.0);
        }
        gTerrainLine[axis] = line;
    }
}

#ifdef CITY_ROOFS
// Ground that would rise past a waiting roof's near edge is not drawn by the march itself: the march
// stops there and its caller draws it with span() (which draws the roof first), outside the march's loop.
// span() is a loop (one store for up to three pieces): in the march's body llvmpipe ran it at every
// sample line, a tenth of a frame from above.
bool gGroundDue = false;
int gGroundDueTop = 0;
float gGroundDueHeight = 0.0;

// Called where the ground is due (its callers test gGroundDue).
void drawGroundDue()
{
    gGroundDue = false;
    span(gGroundDueTop, uint(CITY_CLASS_GROUND), 0u, vec2(gGroundDueHeight, 0.0));
}
#endif

// The ground rises to the terrain at distance t; false (and nothing drawn) once no terrain this far or
// farther can rise above the filled rows any more, or when the ground is due past a waiting roof.
bool groundRisesAt(float t)
{
    if (max(rowAt(t, uTallestWall), gHorizonRow) <= gLast) {
        return false;
    }
    float h = terrainAt(gEye + gDir * t);
    int top = rowAt(t, h);
#ifdef CITY_ROOFS
    if (gRoofPending && min(top, uViewport.y) > gRoofNear) {
        gGroundDue = true;
        gGroundDueTop = top;
        gGroundDueHeight = h;
        return false;
    }
#endif
    emitSpan(top, uint(CITY_CLASS_GROUND), 0u, vec2(h, 0.0));
    return true;
}

bool groundDue()
{
#ifdef CITY_ROOFS
    return gGroundDue;
#else
    return false;
#endif
}

// The ground up to tTo: every sample line the cursor meets before it (the cursor moves on), then tTo.
// Stops early where the ground is due past a waiting roof (groundDue()); called again, it goes on.
void marchTerrainTo(float tTo)
{
    vec2 next = vec2(terrainLineT(0), terrainLineT(1));
    CITY_ITERATE;
    for (int i = 0; i < 514 && !columnDone(); ++i) {
        CITY_ITERATE;
        int axis = next.x <= next.y ? 0 : 1;
        float t = min(next[axis], tTo);
        if (next[axis] <= tTo) {
            gTerrainLine[axis] += gDir[axis] > 0.0 ? 1.0 : -1.0;
            next[axis] = terrainLineT(axis);
        }
        if (!groundRisesAt(t)) {
            if (!groundDue()) {
                terrainCursorAt(tTo); // the lines left before tTo cannot rise either
            }
            break;
        }
        if (t >= tTo) {
            break;
        }
    }
}

// The ground from tFrom to tTo where the ray is outside the grid (no walls there). At most 512 sample
// lines: a longer march samples evenly instead. Without it a hill beyond the grid's edge, or between an
// eye outside the grid and the grid, would be sky.
void marchTerrain(float tFrom, float tTo)
{
    if (!(tTo > tFrom)) {
        return;
    }
    vec2 stride = vec2(uTerrainCell) / max(abs(gDir), vec2(1e-30));
    bool even = (tTo - tFrom) / min(stride.x, stride.y) > 512.0;
    float step = (tTo - tFrom) / 512.0;
    float t = tFrom;
    if (!even) {
        terrainCursorAt(tFrom);
    }
    CITY_ITERATE;
    for (int round = 0; round < 514; ++round) { // more than one where the ground is due past a roof
        CITY_ITERATE;
        if (even) {
            CITY_ITERATE;
            for (int i = 0; i < 514 && t < tTo && !columnDone(); ++i) {
                CITY_ITERATE;
                t = min(t + step, tTo);
                if (!groundRisesAt(t)) {
                    t = groundDue() ? t : tTo;
                    break;
                }
            }
        } else {
            marchTerrainTo(tTo);
        }
        if (!groundDue()) {
            break;
        }
#ifdef CITY_ROOFS
        drawGroundDue();
#endif
    }
}

// Beyond this distance the clamped height field no longer changes along the ray: the ray has left the
// samples' range on every axis it moves along.
float terrainEnd()
{
    vec2 lo = uTerrainOrigin, hi = uTerrainOrigin + vec2(uTerrainSamples - 1) * uTerrainCell;
    float tEnd = 0.0;
    for (int axis = 0; axis < 2; ++axis) {
        if (gDir[axis] != 0.0) {
            tEnd = max(tEnd, max((lo[axis] - gEye[axis]) / gDir[axis], (hi[axis] - gEye[axis]) / gDir[axis]));
        }
    }
    // A ray almost along an edge stays beside it for ever: 16 field widths out is as good as the horizon.
    float width = length(hi - lo) + length(gEye - clamp(gEye, lo, hi));
    return min(tEnd, 16.0 * width + uTerrainCell);
}
#endif

// Walks the grid from the eye, or from the resumed cell (entered at tEnter), until the column is full,
// the ray leaves the grid, or it pauses (gPaused: the state is saved, see "Passes" above).
void traverse(bool resume, ivec2 resumeCell, float resumeT)
{
    vec2 lo = uGridOrigin;
    float t0, t1;
    if (!gridInterval(t0, t1)) {
        return;
    }
    ivec2 stepDir = ivec2(sign(gDir));
#ifdef CITY_TERRAIN
    if (!resume) {
        marchTerrain(0.0, t0); // an eye outside the grid: the ground up to it
        if (outputFull()) {
            saveRay(kPhaseStart, ivec2(0), 0.0, 0, uint(CITY_CLASS_GROUND), 0, outputNextBegin(true), roofWaitNow());
            gPaused = true;
            return;
        }
    }
#endif
    vec2 start = gEye + gDir * t0;
    ivec2 cell = clamp(ivec2(floor((start - lo) / uCellSize)), ivec2(0), uCells - 1);
    // A start exactly on a grid line going backwards begins in the cell behind the line.
    for (int axis = 0; axis < 2; ++axis) {
        if (stepDir[axis] < 0 && cell[axis] > 0 && start[axis] <= lo[axis] + float(cell[axis]) * uCellSize) {
            cell[axis] -= 1;
        }
    }
    float tEnter = t0;
    if (resume) {
        cell = resumeCell;
        tEnter = resumeT;
    }
#ifdef CITY_TERRAIN
    terrainCursorAt(tEnter);
#endif
    int maxSteps = uCells.x + uCells.y + 4;
#ifdef CITY_HEIGHT_PYRAMID
    int level = uPyramidTop; // the block size tried first at the next cell
    ivec2 failedPair = ivec2(-1); // the level-1 block that could rise when last tried
    int quiet = 0;                // cells walked in a row that drew nothing
#endif
    // Two loops, for llvmpipe, which runs a loop's whole body at every step for every lane, whichever
    // branches they take: the inner one walks cells (the terrain, the steps, the skips) until a cell has
    // list entries that can rise above lastPoint, the outer one tests and draws that cell's entries. A
    // cell with nothing to draw then costs the walk alone, not the tests and the drawing too.
    // A pause is saved after the loops, for the same reason.
    RayState pause;
    bool begun = false; // a cell is begun (g, tEnter, tExit and its start state below are its)
    uvec2 g = uvec2(0u);
    float tx = kInf, tz = kInf, tExit = tEnter;
    int startLast = gLast, startCount = outputCount();
    uint startClass = gLastClass;
    float startT = tEnter;
    RoofWait startRoof = roofWaitNow();
    CITY_ITERATE;
    for (int round = 0; round < 2 * maxSteps + 2; ++round) { // a drawn cell, or ground due past a roof, each
        CITY_ITERATE;
#if defined(CITY_ROOFS) && defined(CITY_TERRAIN)
        if (gGroundDue) {
            drawGroundDue();
        } else
#endif
        if (begun) {
            processCell(g, tEnter, tExit);
        }
        CITY_ITERATE;
        for (int k = 0; k < maxSteps; ++k) {
            CITY_ITERATE;
            if (begun) { // the begun cell's end: its terrain, then the step to the next cell
#ifdef CITY_TERRAIN
                // Voxel Space: the ground rises to the terrain at every line of terrain samples the step
                // crosses and at its end. Sampled at the step's end alone, a crest between (terrain samples
                // finer than the cells: the Linz tile's 2 m under 5.5 m cells) was cut off: sky over a
                // hillside's silhouette.
#ifdef CITY_HEIGHT_PYRAMID
                // Terrain that cannot rise above the filled rows anywhere in the cell (level 0 of the pyramid
                // bounds it) is not marched: the march is a third of a frame from above.
                if (canRise(texelFetch(uHeightPyramid, cell, 0).r, tEnter, tExit)) {
                    marchTerrainTo(tExit);
                } else {
                    terrainCursorAt(tExit);
                }
#else
                marchTerrainTo(tExit);
#endif
                if (groundDue()) {
                    break; // the outer loop draws it, then this loop goes on with the cell's terrain
                }
#endif
#ifdef CITY_HEIGHT_PYRAMID
                quiet = gLast == startLast ? quiet + 1 : 0;
                level = quiet >= 2 ? min(1, uPyramidTop) : 0;
#endif
                if (outputFull()) { // the next pass resumes at the start of this cell
                    pause = RayState(cell, startT, startLast, startClass, startCount, outputNextBegin(true), kPhaseWalk, startRoof);
                    gPaused = true;
                    break;
                }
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
                begun = false;
            }
            if (uIterationBudget > 0 && gIterations > uIterationBudget) {
                pause = RayState(cell, tEnter, gLast, gLastClass, outputCount(), outputNextBegin(false), kPhaseWalk, roofWaitNow());
                gPaused = true;
                break;
            }
            // Where this cell starts: the resume point if the GS window fills inside it.
            startLast = gLast;
            startCount = outputCount();
            startClass = gLastClass;
            startT = tEnter;
            startRoof = roofWaitNow();
#ifdef CITY_EARLY_EXIT
            // Ray above the tallest wall and unable to rise in the column any more: stop (thesis ch. 6).
            if (max(rowAt(tEnter, uTallestWall), gHorizonRow) <= gLast) {
                return;
            }
#endif
#ifdef CITY_HEIGHT_PYRAMID
            // Skip the largest block around the cell in which nothing can rise above the filled rows:
            // every span the walk would generate in it stays below lastPoint, so skipping changes no pixel.
            // After a skip the next block tried is one level coarser; after cells walked, the finest once
            // two in a row drew nothing, else none (where cells keep drawing, as seen from above, blocks
            // rarely skip and would only cost fetches).
            ivec2 far;
            if (level == 1 && cell >> 1 == failedPair) {
                level = 0; // tried from a cell before; it can only succeed when the walk enters another
            }
            CITY_ITERATE;
            while (level > 0 && blockCanRise(level, cell, stepDir, tEnter, t1, far)) {
                CITY_ITERATE;
                if (level == 1) {
                    failedPair = cell >> 1;
                }
                --level;
            }
            if (level > 0) {
                jumpPast(cell, tEnter, stepDir, far, 1 << level);
#ifdef CITY_TERRAIN
                terrainCursorAt(tEnter); // the skipped block's terrain stays below the filled rows
#endif
                level = (cell[0] & ((2 << level) - 1)) == 0 || (cell[1] & ((2 << level) - 1)) == 0 ? min(level + 1, uPyramidTop) : level;
                if (tEnter >= t1 || any(lessThan(cell, ivec2(0))) || any(greaterThanEqual(cell, uCells))) {
                    return;
                }
                continue;
            }
#endif
            g = texelFetch(uGrid, cell, 0).rg;
            CITY_COUNT(gCountCells);
#ifdef CITY_EMPTY_SPACE
            if ((g.r >> CITY_CELL_OFFSET_BITS) == 0u) {
                int d = int(texelFetch(uEmptyDistance, cell, 0).r);
                if (d >= 2) {
                    jumpEmptySquare(cell, tEnter, stepDir, d);
                    if (tEnter >= t1 || any(lessThan(cell, ivec2(0))) || any(greaterThanEqual(cell, uCells))) {
                        return;
                    }
                    continue;
                }
            }
#endif
            tx = nextCrossing(0, cell, stepDir);
            tz = nextCrossing(1, cell, stepDir);
            tExit = max(tEnter, min(min(tx, tz), t1));
            begun = true;
            if (cellCanDraw(g, tEnter, tExit)) {
                break; // the outer loop tests and draws its entries, then this loop ends the cell
            }
        }
        if (gPaused) {
            break;
        }
    }
    if (gPaused) {
        saveRay(pause.phase, pause.cell, pause.tEnter, pause.last, pause.lastClass, pause.count, pause.windowBegin, pause.roof);
    }
}

// Traces ray `ray` along the 2D direction `dir` (XZ) from the eye and emits its spans, bottom to top;
// in passes after the first, from where the ray paused (or not at all when it is done).
void traceRay(int ray, vec2 dir)
{
    gRay = ray;
    gEye = vec2(uEye.x, uEye.z); // not uEye.xz: llvmpipe (Mesa 22.3) reads that swizzle of a uniform block member wrongly
    gDir = normalize(dir);

    // Horizon: the vanishing row of horizontal directions along this ray.
    vec4 h = uViewProj * vec4(gDir.x, 0.0, gDir.y, 0.0);
    // h.w = dot(dir, forward) > 0 for every ray on screen while |pitch| < 90 degrees (the camera clamps it).
    gHorizonRow = h.w > 1e-6 ? ndcToRow(clamp(h.y / h.w, -kBig, kBig)) : uViewport.y;

    RayState state = RayState(ivec2(0), 0.0, 0, uint(CITY_CLASS_GROUND), 0, 0, kPhaseStart, RoofWait(vec2(0.0), 0, 0, 0u, 0));
    if (uPass > 0) {
        state = uRayState[ray];
        if (state.phase == kPhaseDone) {
            return;
        }
    }
    gLast = state.last;
    gLastClass = state.lastClass;
    roofWaitRestore(state.roof);
    outputResume(state.count, state.windowBegin);
    if (state.phase <= kPhaseWalk) {
        traverse(state.phase == kPhaseWalk, state.cell, state.tEnter);
        if (gPaused) {
            return;
        }
    }
    int finishLast = gLast, finishCount = outputCount();
    uint finishClass = gLastClass;
    RoofWait finishRoof = roofWaitNow();
#ifdef CITY_TERRAIN
    float t0, t1;
    marchTerrain(gridInterval(t0, t1) ? t1 : 0.0, terrainEnd()); // beyond the grid
#endif
    if (!columnDone()) { // finishColumn (thesis 4.2.5)
        span(gHorizonRow, uint(CITY_CLASS_GROUND), 0u, vec2(terrainAt(gEye + gDir * 1e4), 0.0));
        span(uViewport.y, uint(CITY_CLASS_SKY), 0u, gEye);
    }
    if (outputFull()) {
        saveRay(kPhaseFinish, ivec2(0), 0.0, finishLast, finishClass, finishCount, outputNextBegin(true), finishRoof);
        return;
    }
    saveRay(kPhaseDone, ivec2(0), 0.0, gLast, gLastClass, outputCount(), 0, roofWaitNow());
    atomicMax(uMaxCount, uint(outputCount()));
    outputDone();
}

// The thesis' ray of screen column `column`.
vec2 columnRay(int column)
{
    float ndcX = (2.0 * (float(column) + 0.5)) / float(uViewport.x) - 1.0;
    return uColumnBase + uColumnStep * ndcX;
}

// Traces wedge `wedge`: rows where the whole wedge is beyond the left or right screen edge are skipped.
void traceWedge(int wedge)
{
    gWedge = wedge;
    gRowLo = 0;
    gRowHi = uViewport.y;
    float tL = uWedges[wedge].x, tR = uWedges[wedge + 1].x;
    float tOut = tL > 0.0 ? tL : (tR < 0.0 ? -tR : 0.0);
    if (tOut > 0.0) {
        float reach = min((0.5 * float(uViewport.x) + uOffscreenMargin) / tOut, 1e7);
        float h = float(uViewport.y);
        if (uVanish.z > 0.0) {
            gRowLo = int(clamp(floor(uVanish.y - reach), 0.0, h));
        } else {
            gRowHi = int(clamp(ceil(uVanish.y + reach), 0.0, h));
        }
    }
    if (gRowLo < gRowHi) {
        traceRay(wedge, wedgeRay(wedge));
    }
}

// Traces ray `ray` (a wedge of the exact projection, or a screen column) and adds this invocation's work
// to the frame's counters.
void traceOne(int ray)
{
    if (uWedgeMode != 0) {
        traceWedge(ray);
    } else {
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
