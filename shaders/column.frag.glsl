// Column renderer, fragment stage (thesis 4.2.4). Every attribute is flat: the span's class, its segment
// and the XZ of the ray hit; column.shade.glsl (compiled in front) computes colour and depth per pixel.
// Location 1 receives 1.0 per fragment: the exact fragment counter.

flat in uint gInfo;
flat in vec2 gHit;

layout(location = 0) out vec4 outColor;
layout(location = 1) out float outCount;

void main()
{
    vec3 color;
    float depth;
    shadeFragment(gl_FragCoord.xy, gInfo, gHit, color, depth);
    gl_FragDepth = depth;
    outColor = vec4(color, 1.0);
    outCount = 1.0;
}
