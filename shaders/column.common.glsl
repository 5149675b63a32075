// Column renderer: declarations shared by every stage that reads the baked city (traversal, shading).
// Compiled in front of column.trace.glsl / column.shade.glsl by the renderer.

layout(binding = 2) uniform usampler2D uSegments;

uniform int uRowSegments;
uniform mat4 uViewProj;
uniform vec3 uEye;
uniform ivec2 uViewport;
uniform float uGroundHeight;

ivec2 segmentTexel(uint id, int k)
{
    return ivec2(CITY_SEGMENT_TEXELS * int(id % uint(uRowSegments)) + k, int(id / uint(uRowSegments)));
}
