// Column renderer, span recording: the output of column.trace.glsl for the geometry-shader and the
// compute pipelines (SpanOutput::Resolve). A ray stores each span once, compactly (column.spans.glsl),
// instead of turning it into pixels; the resolve pass (column.resolve.frag.glsl) then shades every pixel
// from its ray's spans, exactly one fragment per pixel by construction. A ray with more spans than
// fit stores the first ones and counts on: the renderer sees the count (uMaxCount), grows the capacity
// and traces the frame again.

layout(binding = CITY_IMAGE_SPANS, rgba32ui) uniform writeonly uimage2D uSpanImage;

int gSpanCount = 0;

void outputQuad(int bottom, int top, uint info, vec2 hit)
{
    if (top <= gRowLo || bottom >= gRowHi || top <= bottom) {
        return; // no pixel of this ray's wedge lies in those rows
    }
#ifdef CITY_COUNTERS
    ++gCountSpans;
#endif
    if (gSpanCount < uSpanCapacity - 1) {
        imageStore(uSpanImage, spanTexel(gRay, gSpanCount + 1), uvec4(info, floatBitsToUint(hit), uint(top)));
    }
    ++gSpanCount;
}

bool outputFull() { return false; }
int outputCount() { return gSpanCount; }
void outputResume(int count, int windowBegin) { gSpanCount = count; }
int outputNextBegin(bool full) { return 0; }
void outputDone() { imageStore(uSpanImage, spanTexel(gRay, 0), uvec4(uint(gSpanCount), 0u, 0u, 0u)); }
