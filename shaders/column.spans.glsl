// Column renderer: where a ray's recorded spans live, shared by the trace stage (column.record.glsl
// writes them) and the resolve pass (column.resolve.frag.glsl reads them). Textures rather than storage
// buffers: Mesa llvmpipe loads a storage buffer lane by lane when the lanes' addresses differ, a texel
// fetch as one vector gather (the resolve pass reads spans of 8 different rays per vector).
//
// Ray r owns the linear texels [r * uSpanCapacity, (r + 1) * uSpanCapacity) of the span texture
// (RGBA32UI, CITY_LINEAR_ROW_TEXELS wide): its first texel is (span count, 0, 0, 0), span i (from 0) is
// texel i + 1 = (class << 24 | segment, hit x bits, hit z bits, top row). Spans are stored bottom to top
// and cover the rows from the previous span's top (that of the first: below every row the ray owns on
// screen) to their own.

ivec2 linearTexel(int index) { return ivec2(index % CITY_LINEAR_ROW_TEXELS, index / CITY_LINEAR_ROW_TEXELS); }

ivec2 spanTexel(int ray, int i) { return linearTexel(ray * uSpanCapacity + i); }
