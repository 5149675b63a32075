// Column renderer, geometry stage that records spans (the default): one invocation per ray (screen column,
// or wedge of the exact projection) runs the traversal (column.trace.glsl) and stores the ray's spans
// (column.record.glsl); it emits no vertex (the draw runs with GL_RASTERIZER_DISCARD). The resolve pass
// draws the pixels.

layout(points) in;
layout(points, max_vertices = 1) out;

flat in int vColumn[];

void main() { traceOne(vColumn[0]); }
