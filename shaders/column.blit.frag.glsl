// Compute pipeline, copy pass: the compute shader's colour and depth into the bound framebuffer, and its
// per-pixel write count into the fragment counter (location 1), so RenderTarget::countFragments counts
// what the compute shader wrote (exactly one per pixel when it is right).
layout(binding = 0) uniform sampler2D uColorImage;
layout(binding = 1) uniform sampler2D uDepthImage;
layout(binding = 2) uniform usampler2D uCountImage;

layout(location = 0) out vec4 outColor;
layout(location = 1) out float outCount;

void main()
{
    ivec2 p = ivec2(gl_FragCoord.xy);
    outColor = texelFetch(uColorImage, p, 0);
    gl_FragDepth = texelFetch(uDepthImage, p, 0).r;
    outCount = float(texelFetch(uCountImage, p, 0).r);
}
