// Compute pipeline, copy pass: shades every pixel from the span attributes the compute shader stored
// (column.shade.glsl, the geometry pipeline's fragment code), writes colour and depth into the bound
// framebuffer and the compute shader's per-pixel write count into the fragment counter (location 1), so
// RenderTarget::countFragments counts what the compute shader wrote (exactly one per pixel when right).
layout(binding = 9) uniform usampler2D uSpanImage;
layout(binding = 10) uniform usampler2D uCountImage;

layout(location = 0) out vec4 outColor;
layout(location = 1) out float outCount;

void main()
{
    ivec2 p = ivec2(gl_FragCoord.xy);
    uvec4 span = texelFetch(uSpanImage, p, 0);
    vec3 color;
    float depth;
    shadeFragment(gl_FragCoord.xy, span.x, uintBitsToFloat(span.yz), color, depth);
    gl_FragDepth = depth;
    outColor = vec4(color, 1.0);
    outCount = float(texelFetch(uCountImage, p, 0).r);
}
