// Column renderer, the thesis' geometry stage (thesis 4.2.3 and 4.2.5; SpanOutput::Quads, kept for
// comparison): one invocation per screen column traces the column's ray (column.trace.glsl, compiled in
// front of this file) and emits its spans as quads. The default records spans instead
// (column.record.glsl) and resolves them in one full-screen pass.
// Spans are whole pixel rows [lastPoint, top), emitted as one triangle strip of 1-pixel-wide quads whose
// edges lie on pixel boundaries. Pixel centres are never on an edge, so each pixel of the column is
// covered by exactly one triangle of exactly one span: one fragment per pixel, independent of line
// rasterization rules (GL_LINES would rely on the diamond-exit rule, where llvmpipe and drivers differ at
// endpoints). Adjacent spans share their edge vertices exactly. The strip costs 2 vertices a span.
// With the exact projection (uWedgeMode = 1) one invocation draws one wedge between two screen lines
// through the vertical vanishing point instead of a column: the same strip, its quads bounded by the two
// boundary lines. Neighbouring wedges must share their boundary exactly although their spans end at
// different rows (T-junctions). So each boundary is a polyline whose fixed vertices lie every
// uFixedRows = S rows on a grid of S subpixels (G = S * 2^-subpixel bits, rounded from the exact line:
// at most G/2 off it, and in the same order as the exact lines, so boundaries never cross); a vertex at
// any other whole row is interpolated between two fixed vertices and lands exactly on a subpixel and
// exactly on the polyline. Every vertex on a boundary is then exactly on the line both neighbours'
// edges follow, rasterization decides each pixel centre on it once, and every pixel gets exactly one
// fragment. Quads are split at the fixed rows, and rows where the wedge is off screen are not drawn.
// Every attribute is flat; the provoking vertex (the last of each triangle, i.e. the span's top pair)
// carries the span's class and segment, and the fragment shader derives texture coordinates and depth
// per pixel from them (perspective-correct by construction).
//
// Output is bounded (CITY_GS_MAX_VERTICES, from GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS): the strip's
// vertex pairs are numbered from 0 (the bottom of the first quad); a pass emits the pairs of its window
// [begin, begin + K] (K = uSpansPerPass quads; the first pass begins at 0). A ray whose window fills
// saves its state at the start of the cell where that happened and the next pass resumes it there, the
// next window beginning at the last pair emitted (column.trace.glsl "Passes"); the renderer draws
// passes while some ray is pending.

layout(points) in;
layout(triangle_strip, max_vertices = CITY_GS_MAX_VERTICES) out;

flat in int vColumn[];
flat out uint gInfo; // class << 24 | segment id
flat out vec2 gHit;  // XZ of the ray hit for wall, shop and ceiling spans


int gPairs = 0;      // strip pairs generated so far (emitted or not)
bool gNeedBottom = false; // resumed one pair after the window's first: the next quad emits its bottom pair
int gWindowBegin, gWindowEnd; // pair indices this pass emits: [begin, end]
float gX0, gX1;      // NDC x of the column's left and right pixel edges
int gSplit = 1 << 30; // quads are split at multiples of this row count


void emitPair(int row, uint info, vec2 hit)
{
    float y = rowToNdc(row), x0 = gX0, x1 = gX1;
    if (gWedge >= 0) {
        y = (float(row) + uPadding.y + uVertexBias) * (2.0 / uPadding.w) - 1.0;
        x0 = (boundaryX(gWedge, row) + uPadding.x + uVertexBias) * (2.0 / uPadding.z) - 1.0;
        x1 = (boundaryX(gWedge + 1, row) + uPadding.x + uVertexBias) * (2.0 / uPadding.z) - 1.0;
    }
    gInfo = info;
    gHit = hit;
    gl_Position = vec4(x0, y, 0.0, 1.0);
    EmitVertex();
    gInfo = info;
    gHit = hit;
    gl_Position = vec4(x1, y, 0.0, 1.0);
    EmitVertex();
}

void stripPair(int row, uint info, vec2 hit)
{
    if (gPairs >= gWindowBegin && gPairs <= gWindowEnd) {
        emitPair(row, info, hit);
#ifdef CITY_COUNTERS
        gCountSpans += gPairs > gWindowBegin ? 1u : 0u;
#endif
    }
    ++gPairs;
}

void outputQuad(int bottom, int top, uint info, vec2 hit)
{
    bottom = max(bottom, gRowLo);
    top = min(top, gRowHi);
    if (top <= bottom) {
        return;
    }
    if (gPairs == 0 || gNeedBottom) {
        gNeedBottom = false;
        stripPair(bottom, info, hit);
    }
    int phase = ((bottom - uFixedAnchor) % gSplit + gSplit) % gSplit;
    CITY_ITERATE;
    for (int row = bottom + gSplit - phase; row < top && !outputFull(); row += gSplit) {
        CITY_ITERATE;
        stripPair(row, info, hit);
    }
    stripPair(top, info, hit);
}

// One pair past the window is generated (not emitted): the window is full and the ray goes on next pass.
bool outputFull() { return gPairs > gWindowEnd + 1; }

int outputCount() { return gNeedBottom ? gPairs + 1 : gPairs; } // strip pairs: quads + 1

// Pairs before windowBegin are generated again but not emitted. A ray resumed at the start of a cell
// whose previous pair (count - 1) opens the window generates that pair again as its next quad's bottom.
void outputResume(int count, int windowBegin)
{
    gWindowBegin = windowBegin;
    gWindowEnd = windowBegin + uSpansPerPass;
    gPairs = count;
    gNeedBottom = windowBegin < count;
    if (gNeedBottom) {
        gPairs = windowBegin;
    }
}

// Full: the last pair emitted (gWindowEnd) starts the next window's strip. Paused for the loop budget:
// the last pair generated (emitted, unless the window was not reached yet) does.
int outputNextBegin(bool full) { return full ? gWindowEnd : max(outputCount() - 1, gWindowBegin); }

void outputDone() {}

void main()
{
    int column = vColumn[0];
    gSplit = uWedgeMode != 0 ? uFixedRows : gSplit;
    gX0 = 2.0 * float(column) / float(uViewport.x) - 1.0;
    gX1 = 2.0 * float(column + 1) / float(uViewport.x) - 1.0;
    traceOne(column);
}
