// Column renderer, shading: the colour and depth of one pixel of a span (thesis 4.2.4), shared by the
// geometry pipeline's fragment stage and the compute pipeline's copy pass. Texture coordinates and depth are computed per pixel from the
// view ray, which makes ground and roof texturing perspective-correct (hard case 9) and writes true
// depth so other geometry can share the frame.
layout(binding = CITY_TEX_FACADES) uniform sampler2DArray uFacades;
layout(binding = CITY_TEX_SHOPS) uniform sampler2DArray uShops;
layout(binding = CITY_TEX_GROUND) uniform sampler2D uGroundTexture;
layout(binding = CITY_TEX_SKY) uniform sampler2D uSkyTexture;

uniform vec3 uForward;
uniform vec3 uRight;
uniform vec3 uUp;
uniform vec2 uTanHalf; // tan of half the horizontal and vertical field of view
uniform float uGroundTile; // metres per repeat of the ground texture
uniform float uFarDistance;
uniform int uClassShading; // 1: flat class colours (the class view), 0: textured
uniform int uFacadeLayers;
uniform int uShopLayers;

vec3 rgb(int c) { return vec3((c >> 16) & 255, (c >> 8) & 255, c & 255) / 255.0; }

// Selects rather than an indexed array: llvmpipe indexes a local array lane by lane.
vec3 classColor(uint cls)
{
    return cls == uint(CITY_CLASS_GROUND)    ? rgb(CITY_COLOR_GROUND)
           : cls == uint(CITY_CLASS_WALL)    ? rgb(CITY_COLOR_WALL)
           : cls == uint(CITY_CLASS_SHOP)    ? rgb(CITY_COLOR_SHOP)
           : cls == uint(CITY_CLASS_CEILING) || cls == uint(CITY_CLASS_ROOF) ? rgb(CITY_COLOR_CEILING)
                                             : rgb(CITY_COLOR_SKY);
}
const vec3 kSun = vec3(0.42, 0.80, 0.43);


vec3 viewRay(vec2 fragCoord)
{
    vec2 ndc = fragCoord / vec2(uViewport) * 2.0 - 1.0;
    return normalize(uForward + ndc.x * uTanHalf.x * uRight + ndc.y * uTanHalf.y * uUp);
}

float windowDepth(vec3 p)
{
    vec4 c = uViewProj * vec4(p, 1.0);
    if (c.w <= 0.0) {
        return 1.0;
    }
    return clamp(c.z / c.w * 0.5 + 0.5, 0.0, 1.0);
}

// The point of the horizontal plane y = planeY seen through this pixel, or the far point of the ray.
vec3 planePoint(float planeY, vec3 ray)
{
    float t = abs(ray.y) > 1e-7 ? (planeY - uEye.y) / ray.y : -1.0;
    if (!(t > 0.0) || t > uFarDistance) {
        t = uFarDistance;
    }
    return uEye + ray * t;
}

float shade(vec3 normal) { return 0.5 + 0.5 * max(dot(normal, kSun), 0.0); }

// The colour and depth of the pixel at fragCoord (window coordinates) in a span of class and segment
// `info` (class << 24 | id) with attribute `hit`.
void shadeFragment(vec2 fragCoord, uint info, vec2 gHit, out vec3 color, out float depth)
{
    uint cls = info >> 24;
    uint id = info & 0xFFFFFFu;
    if (cls == uint(CITY_CLASS_WALL) || cls == uint(CITY_CLASS_SHOP)) {
        // The height on the hit's vertical line that projects to this row: clip = A + y * B, solved for y.
        vec4 A = uViewProj * vec4(gHit.x, 0.0, gHit.y, 1.0);
        vec4 B = uViewProj[1];
        float ndcY = fragCoord.y / float(uViewport.y) * 2.0 - 1.0;
        float den = B.y - ndcY * B.w;
        float y = abs(den) > 1e-12 ? (ndcY * A.w - A.y) / den : uEye.y;
        vec3 p = vec3(gHit.x, y, gHit.y);
        depth = windowDepth(p);
        if (uClassShading != 0) {
            color = classColor(cls);
        } else {
            vec4 ends = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 0), 0));
            vec4 h = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 1), 0));
            uint layer = texelFetch(uSegments, segmentTexel(id, 2), 0).r;
            vec2 along = ends.zw - ends.xy;
            float s = dot(gHit - ends.xy, along) / max(dot(along, along), 1e-12) * h.z;
            float t = (y - h.x) / max(h.y - h.x, 1e-6) * h.w;
            vec3 normal = normalize(vec3(-along.y, 0.0, along.x));
            // The layer modulo the set's size in float (exact for these small numbers): llvmpipe divides
            // integers by a uniform lane by lane.
            float layers = float(cls == uint(CITY_CLASS_SHOP) ? uShopLayers : uFacadeLayers);
            float slice = float(layer) - layers * floor(float(layer) / layers);
            vec4 texel = cls == uint(CITY_CLASS_SHOP) ? texture(uShops, vec3(s, t, slice)) : texture(uFacades, vec3(s, t, slice));
            color = texel.rgb * shade(normal);
        }
    } else if (cls == uint(CITY_CLASS_ROOF)) {
        // The roof triangle's plane seen through this pixel.
        vec2 a, b, c;
        vec3 h;
        roofCorners(id, a, b, c, h);
        vec3 pa = vec3(a.x, h.x, a.y);
        vec3 normal = normalize(cross(vec3(c.x, h.z, c.y) - pa, vec3(b.x, h.y, b.y) - pa)); // up: y > 0
        vec3 r = viewRay(fragCoord);
        float den = dot(normal, r);
        float t = abs(den) > 1e-9 ? dot(normal, pa - uEye) / den : -1.0;
        if (!(t > 0.0) || t > uFarDistance) {
            t = uFarDistance;
        }
        vec3 p = uEye + r * t;
        depth = windowDepth(p);
        if (uClassShading != 0) {
            color = classColor(cls);
        } else {
            vec3 ground = texture(uGroundTexture, p.xz / uGroundTile).rgb;
            // Flat roofs as the lids always were (grey, gravel-like); sloped ones tiled red-brown.
            vec3 tone = normal.y > 0.99 ? vec3(0.45, 0.42, 0.40) : vec3(0.55, 0.30, 0.24);
            color = mix(tone, ground, normal.y > 0.99 ? 0.35 : 0.25) * shade(normal);
        }
    } else if (cls == uint(CITY_CLASS_GROUND) || cls == uint(CITY_CLASS_CEILING)) {
        float planeY = uGroundHeight;
#ifdef CITY_TERRAIN
        if (cls == uint(CITY_CLASS_GROUND)) {
            // Start from the terrain height where the span ends and settle on the height field seen
            // through this pixel (a few fixed-point steps: the terrain is smooth and coarse).
            planeY = gHit.x;
            vec3 r = viewRay(fragCoord);
            for (int i = 0; i < 3; ++i) {
                planeY = terrainAt(planePoint(planeY, r).xz);
            }
        }
#endif
        if (cls == uint(CITY_CLASS_CEILING)) {
            planeY = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 1), 0).g);
        }
        vec3 p = planePoint(planeY, viewRay(fragCoord));
        depth = windowDepth(p);
        if (uClassShading != 0) {
            color = classColor(cls);
        } else {
            vec3 ground = texture(uGroundTexture, p.xz / uGroundTile).rgb;
            color = cls == uint(CITY_CLASS_GROUND) ? ground * shade(vec3(0, 1, 0))
                                                   : mix(vec3(0.45, 0.42, 0.40), ground, 0.35) * shade(vec3(0, 1, 0));
        }
    } else {
        depth = 1.0;
        if (uClassShading != 0) {
            color = classColor(uint(CITY_CLASS_SKY));
        } else {
            vec3 ray = viewRay(fragCoord);
            float azimuth = atan(ray.z, ray.x) / 6.2831853 + 0.5;
            float elevation = clamp(asin(clamp(ray.y, -1.0, 1.0)) / 1.5707963, 0.0, 1.0);
            color = texture(uSkyTexture, vec2(azimuth, elevation)).rgb;
        }
    }
}
