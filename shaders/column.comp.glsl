// Column renderer, compute pipeline: one invocation per ray (screen column, or wedge of the exact
// projection) runs the same traversal as the geometry shader (column.trace.glsl) and records the ray's
// spans the same way (column.record.glsl); the same resolve pass shades the pixels. Without a geometry
// shader's output limit or primitive assembly, passes are needed only for the loop budget
// (column.trace.glsl "Passes").

layout(local_size_x = 64) in;


void main()
{
    int ray = int(gl_GlobalInvocationID.x);
    if (ray < uRayCount) {
        traceOne(ray);
    }
}
