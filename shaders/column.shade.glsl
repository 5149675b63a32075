// Column renderer, shading: the colour and depth of one pixel of a span (thesis 4.2.4), shared by the
// geometry pipeline's fragment stage and the compute pipeline's copy pass. Texture coordinates and depth are computed per pixel from the
// view ray, which makes ground and roof texturing perspective-correct (hard case 9) and writes true
// depth so other geometry can share the frame.
// The facades (layers [0, uFacadeLayers)), the shop fronts (uShopLayers more) and, in the natural look,
// the ground's and roofs' materials (CITY_MATERIAL_*, from layer uMaterialBase), all one size in one
// array: with arrays of their own, llvmpipe sampled all of them for every pixel (it runs both sides of
// a branch).
layout(binding = CITY_TEX_SURFACES) uniform sampler2DArray uSurfaces;
layout(binding = CITY_TEX_GROUND) uniform sampler2D uGroundTexture;
layout(binding = CITY_TEX_SKY) uniform sampler2D uSkyTexture;

// The shading and the look are fixed when the program is built (ColumnRenderer builds one program per
// shading): llvmpipe runs both sides of a branch even when its condition is a uniform, so with the
// textured code behind a uniform a class view paid for all of it (whole Linz, street view, CPU per
// frame: 0.50 s with the uniform, 0.17 s with the constant).
#ifdef CITY_SHADE_CLASSES
const bool kClassShading = true; // flat class colours (the class view)
#else
const bool kClassShading = false; // textured
#endif

// The layer of uSurfaces a wall of class `cls` (wall or shop) with texture layer `layer` shows: the layer
// modulo its set's size, in float (exact for these small numbers: llvmpipe divides integers by a uniform
// lane by lane), shop fronts after the facades.
float wallSlice(uint cls, uint layer)
{
    bool shop = cls == uint(CITY_CLASS_SHOP);
    float layers = float(shop ? uShopLayers : uFacadeLayers);
    return float(layer) - layers * floor(float(layer) / layers) + (shop ? float(uFacadeLayers) : 0.0);
}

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
    return normalize(uForward.xyz + ndc.x * uTanHalf.x * uRight.xyz + ndc.y * uTanHalf.y * uUp.xyz);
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
    return uEye.xyz + ray * t;
}

// Where the sky texture is read for view direction r: azimuth across, elevation (0 at the horizon) up.
vec2 skyCoordinates(vec3 r)
{
    float azimuth = atan(r.z, r.x) / 6.2831853 + 0.5;
    float elevation = clamp(asin(clamp(r.y, -1.0, 1.0)) / 1.5707963, 0.0, 1.0);
    return vec2(azimuth, elevation);
}

float shade(vec3 normal) { return 0.5 + 0.5 * max(dot(normal, kSun), 0.0); }

// The point on the hit's vertical line that projects to this pixel's row: clip = A + y * B, solved for y.
vec3 wallPointOfRow(vec2 fragCoord, vec2 gHit)
{
    vec4 A = uViewProj * vec4(gHit.x, 0.0, gHit.y, 1.0);
    vec4 B = uViewProj[1];
    float ndcY = fragCoord.y / float(uViewport.y) * 2.0 - 1.0;
    float den = B.y - ndcY * B.w;
    float y = abs(den) > 1e-12 ? (ndcY * A.w - A.y) / den : uEye.y;
    return vec3(gHit.x, y, gHit.y);
}

// The point of roof triangle `id`'s plane seen along the pixel's view ray r, and the plane's upward unit
// normal.
vec3 roofPoint(vec3 r, uint id, out vec3 normal)
{
    vec2 a, b, c;
    vec3 h;
    roofCorners(id, a, b, c, h);
    vec3 pa = vec3(a.x, h.x, a.y);
    normal = normalize(cross(vec3(c.x, h.z, c.y) - pa, vec3(b.x, h.y, b.y) - pa)); // counter-clockwise seen from above: up
    float den = dot(normal, r);
    float t = abs(den) > 1e-9 ? dot(normal, pa - uEye.xyz) / den : -1.0;
    if (!(t > 0.0) || t > uFarDistance) {
        t = uFarDistance;
    }
    return uEye.xyz + r * t;
}

// The classic look (and the class view): the colour and depth of the pixel at fragCoord (window
// coordinates) in a span of class and segment `info` (class << 24 | id) with attribute `hit`.
// Each class finds its point, one depth follows (llvmpipe runs every branch: one projection, not four).
void shadeClassic(vec2 fragCoord, uint info, vec2 gHit, out vec3 color, out float depth)
{
    uint cls = info >> 24;
    uint id = info & 0xFFFFFFu;
    bool wall = cls == uint(CITY_CLASS_WALL) || cls == uint(CITY_CLASS_SHOP);
    bool roof = cls == uint(CITY_CLASS_ROOF);
    bool plane = cls == uint(CITY_CLASS_GROUND) || cls == uint(CITY_CLASS_CEILING);
    vec3 r = viewRay(fragCoord);
    vec3 p = uEye.xyz, normal = vec3(0.0, 1.0, 0.0);
    if (wall) {
        p = wallPointOfRow(fragCoord, gHit);
    } else if (roof) {
        p = roofPoint(r, id, normal);
    } else if (plane) {
        float planeY = uGroundHeight;
#ifdef CITY_TERRAIN
        if (cls == uint(CITY_CLASS_GROUND)) {
            // Start from the terrain height where the span ends and settle on the height field seen
            // through this pixel (a few fixed-point steps: the terrain is smooth and coarse).
            planeY = gHit.x;
            for (int i = 0; i < 3; ++i) {
                planeY = terrainAt(planePoint(planeY, r).xz);
            }
        }
#endif
        if (cls == uint(CITY_CLASS_CEILING)) {
            planeY = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 1), 0).g);
        }
        p = planePoint(planeY, r);
    }
    depth = wall || roof || plane ? windowDepth(p) : 1.0;
    if (kClassShading) {
        color = classColor(cls);
        return;
    }
    vec3 ground = texture(uGroundTexture, p.xz / uGroundTile).rgb; // roofs and planes
    if (wall) {
        vec4 ends = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 0), 0));
        vec4 h = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 1), 0));
        uint layer = texelFetch(uSegments, segmentTexel(id, 2), 0).r;
        vec2 along = ends.zw - ends.xy;
        float s = dot(gHit - ends.xy, along) / max(dot(along, along), 1e-12) * h.z;
        float t = (p.y - h.x) / max(h.y - h.x, 1e-6) * h.w;
        vec3 wallNormal = normalize(vec3(-along.y, 0.0, along.x));
        vec4 texel = texture(uSurfaces, vec3(s, t, wallSlice(cls, layer)));
        color = texel.rgb * shade(wallNormal);
    } else if (roof) {
        // Flat roofs as the lids always were (grey, gravel-like); sloped ones tiled red-brown.
        vec3 tone = normal.y > 0.99 ? vec3(0.45, 0.42, 0.40) : vec3(0.55, 0.30, 0.24);
        color = mix(tone, ground, normal.y > 0.99 ? 0.35 : 0.25) * shade(normal);
    } else if (plane) {
        color = cls == uint(CITY_CLASS_GROUND) ? ground * shade(vec3(0, 1, 0))
                                               : mix(vec3(0.45, 0.42, 0.40), ground, 0.35) * shade(vec3(0, 1, 0));
    } else {
        color = texture(uSkyTexture, skyCoordinates(r)).rgb;
    }
}

// ---- The natural look (ColumnRendererOptions::look): ground from the city's layout, one sun and haze
// for every surface, linear light (textures are sRGB, decoded by the sampler; the output is encoded
// here), texture gradients computed on the pixel's own surface. ----
layout(binding = CITY_TEX_GROUND_LAYOUT) uniform usampler2D uGroundLayout; // ground_layout.h, RGBA8UI
#ifdef CITY_LOOK_NATURAL
const int kLook = 1; // natural
#else
const int kLook = 0; // classic
#endif
const float kHazeScaleHeight = 1500.0; // metres up over which the air's haze thins to 37 % (aerosols)

const vec3 kSunColor = vec3(0.95, 0.90, 0.80);
const vec3 kSkyLight = vec3(0.55, 0.60, 0.70);
const vec3 kHaze = vec3(0.578, 0.753, 0.913); // the sky texture's horizon, sRGB (200, 225, 245), in linear
const float kLayoutUnit = 0.25;               // ground_layout.h kGroundUnit

vec3 srgbToLinear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c)); }
vec3 linearToSrgb(vec3 c)
{
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}

// The one lighting function of the natural look: sun and sky light on a surface of linear `albedo` at
// local point p with unit normal n, then the haze between the eye and p. Walls, ground on any slope and
// roofs all come here (a roof plane passes its own normal).
vec3 lightSurface(vec3 albedo, vec3 p, vec3 n)
{
    float sun = max(dot(n, kSun), 0.0);
    float sky = 0.5 + 0.5 * n.y; // the part of the sky a surface faces: all of it facing up, half facing sideways
    vec3 lit = albedo * (kSunColor * sun + kSkyLight * sky);
    // Haze thins with height: the optical depth of exp(-h / H) air along the straight path (a street
    // view meets ground air all the way; from above the city a view crosses thinner air).
    float a = (uEye.y - uGroundHeight) / kHazeScaleHeight, b = (p.y - uGroundHeight) / kHazeScaleHeight;
    float density = abs(b - a) > 1e-4 ? (exp(-a) - exp(-b)) / (b - a) : exp(-a);
    float haze = 1.0 - exp(-length(p - uEye.xyz) * density / uHazeDistance);
    return mix(lit, kHaze, haze);
}

#ifdef CITY_TERRAIN
// The bilinear height field at local xz and its gradient (zero across the clamped border), from one
// set of four samples: terrainAt's height, exactly.
float terrainWithSlope(vec2 xz, out vec2 slope)
{
    vec2 f, g;
    vec4 h = terrainCorners(xz, f, g);
    slope = vec2(mix(h.y - h.x, h.w - h.z, f.y), mix(h.z - h.x, h.w - h.y, f.x)) / uTerrainCell;
    slope *= vec2(equal(g, clamp(g, vec2(0.0), vec2(uTerrainSamples - 1))));
    return mix(mix(h.x, h.y, f.x), mix(h.z, h.w, f.x), f.y);
}

// Where the view ray r meets the height field, from the plane y = startY (the terrain height where the
// span ends), and the ground's normal there (the bilinear field's gradient): Newton steps on
// f(t) = eye.y + r.y t - h(eye + r t). The classic fixed point (y = h(x(y))) diverges where the ground
// is steeper than the ray, as seen from above a hillside: neighbouring pixels then settle on different
// heights (the classic look's moire bands). The steps stop once they move the point less than 1e-5 of
// its distance (llvmpipe leaves a loop when all the lanes of a block have).
vec3 onTerrain(vec3 r, float startY, out vec3 normal)
{
    vec3 p = planePoint(startY, r);
    float t = length(p - uEye.xyz);
    vec2 slope;
    for (int i = 0; i < 6; ++i) {
        float f = uEye.y + r.y * t - terrainWithSlope(p.xz, slope);
        float df = r.y - dot(slope, r.xz); // d/dt of f
        if (!(df < -1e-5)) {
            break;
        }
        float step = f / df;
        t = clamp(t - step, 0.0, uFarDistance);
        p = uEye.xyz + r * t;
        if (abs(step) <= 1e-5 * t) {
            break;
        }
    }
    terrainWithSlope(p.xz, slope);
    normal = normalize(vec3(-slope.x, 1.0, -slope.y));
    return p;
}
#endif

// Where the view ray through window point fc meets the plane through p with normal n (clamped to the far
// distance): the pixel's neighbours on the pixel's own surface, for texture gradients that do not depend
// on what the neighbouring pixels show.
vec3 onPlane(vec2 fc, vec3 p, vec3 n)
{
    vec3 r = viewRay(fc);
    float den = dot(r, n);
    float t = abs(den) > 1e-7 ? dot(p - uEye.xyz, n) / den : uFarDistance;
    t = t > 0.0 ? min(t, uFarDistance) : uFarDistance;
    return uEye.xyz + r * t;
}

// The layout at local xz (ground_layout.h sampleGroundLayout): x = open (1) or street (0), y = distance
// to the nearest wall, z = street width, w = signed offset from the centre line; angle: the wall's direction.
vec4 groundLayoutAt(vec2 xz, out float angle, out bool corner)
{
    vec2 g = (xz - uLayoutOrigin) / uLayoutTexel - 0.5;
    angle = 0.0;
    corner = false;
    if (any(lessThan(g, vec2(-0.5))) || any(greaterThan(g, vec2(uLayoutSize) - 0.5))) {
        return vec4(1.0, 64.0, 0.0, 0.0);
    }
    ivec2 i = ivec2(floor(g));
    vec2 f = g - vec2(i);
    ivec2 top = uLayoutSize - 1;
    uvec4 t00 = texelFetch(uGroundLayout, clamp(i, ivec2(0), top), 0);
    uvec4 t10 = texelFetch(uGroundLayout, clamp(i + ivec2(1, 0), ivec2(0), top), 0);
    uvec4 t01 = texelFetch(uGroundLayout, clamp(i + ivec2(0, 1), ivec2(0), top), 0);
    uvec4 t11 = texelFetch(uGroundLayout, clamp(i + ivec2(1, 1), ivec2(0), top), 0);
    // Open or street: the side the bilinear weights favour (a smooth boundary, not the texel grid), then
    // the bilinear mean of that side's texels alone; the angle of its heaviest texel.
    vec4 w = vec4((1.0 - f.x) * (1.0 - f.y), f.x * (1.0 - f.y), (1.0 - f.x) * f.y, f.x * f.y);
    vec4 isOpen = vec4(equal(uvec4(t00.a, t10.a, t01.a, t11.a), uvec4(255u)));
    bool open = dot(w, isOpen) >= 0.5;
    vec4 side = open ? w * isOpen : w * (1.0 - isOpen);
    vec2 ra = (side.x * vec2(t00.ra) + side.y * vec2(t10.ra) + side.z * vec2(t01.ra) + side.w * vec2(t11.ra)) / max(side.x + side.y + side.z + side.w, 1e-6);
    float heaviest = max(max(side.x, side.y), max(side.z, side.w));
    uvec4 h = side.x == heaviest ? t00 : side.y == heaviest ? t10 : side.z == heaviest ? t01 : t11;
    uint dir = h.g;
    corner = h.b != 0u;
    angle = float(dir) / 256.0 * 3.14159265;
    if (open) {
        return vec4(1.0, ra.x * kLayoutUnit, 0.0, 0.0);
    }
    float width = ra.y * kLayoutUnit, centre = (ra.x - 128.0) * kLayoutUnit;
    return vec4(0.0, max(0.0, 0.5 * width - abs(centre)), width, centre);
}

// The part of a pixel footprint [v - w/2, v + w/2] beyond `edge` (a box filter of a step).
float beyond(float edge, float v, float w) { return clamp((v - edge) / w + 0.5, 0.0, 1.0); }

// Box-filtered dashes: the part of [a - w/2, a + w/2] where fract(a / period) < duty.
float dashes(float a, float w, float period, float duty)
{
    float lo = a - 0.5 * w, hi = a + 0.5 * w;
    float fl = floor(lo / period) * duty + min(fract(lo / period), duty);
    float fh = floor(hi / period) * duty + min(fract(hi / period), duty);
    return clamp((fh - fl) / max(hi / period - lo / period, 1e-6), 0.0, 1.0);
}

// Metres of one repeat of the roof materials: 8 tiles of 0.25 m along the contour lines by 8 rows of
// 0.35 m up the slope; gravel as the ground's materials.
const vec2 kRoofTileRepeat = vec2(2.0, 2.8);
const float kGravelRepeat = 4.0;

// Building `building`'s shade of its roof's linear albedo: brightness 0.85-1.1, and a quarter of the
// tiled roofs grey-brown (concrete tiles).
vec3 roofShade(vec3 albedo, bool level, uint building)
{
    uint h = building * 0x9E3779B1u;
    h = (h ^ (h >> 15)) * 0x2C1B3C6Du;
    h ^= h >> 12;
    float bright = 0.85 + 0.25 * float(h & 255u) / 255.0;
    float grey = level ? 0.0 : ((h >> 8) & 3u) == 0u ? 0.7 : 0.2 * float((h >> 10) & 255u) / 255.0;
    float luma = dot(albedo, vec3(0.2126, 0.7152, 0.0722));
    return mix(albedo, luma * vec3(1.05, 1.0, 0.95), grey) * bright;
}

// The ground's weights of pavement, roadway, earth and grass (the textured materials, CITY_MATERIAL_*
// order) at p, and of the kerb and the centre line (plain colours): the classes of classifyGround
// (ground_layout.cpp), each edge box-filtered over the pixel's footprint (dx, dy: one pixel right and
// up on the ground). `along`: the nearest facade's direction (the slabs and the dashes follow it).
vec4 groundWeights(vec3 p, vec2 dx, vec2 dy, out vec2 along, out vec2 kerbAndMark)
{
    float angle;
    bool corner;
    vec4 l = groundLayoutAt(p.xz, angle, corner);
    along = vec2(cos(angle), sin(angle));
    vec2 across = vec2(-along.y, along.x);
    float wAcross = max(abs(dot(dx, across)) + abs(dot(dy, across)), 0.02);
    float wAlong = max(abs(dot(dx, along)) + abs(dot(dy, along)), 0.02);
    float d = l.y;
    float pave, kerb = 0.0, road = 0.0, mark = 0.0, earth = 0.0, grass = 0.0;
    if (l.x > 0.5) {
        pave = 1.0 - beyond(2.5, d, wAcross);
        earth = beyond(2.5, d, wAcross) - beyond(5.0, d, wAcross);
        grass = beyond(5.0, d, wAcross);
    } else if (l.z < 6.0) {
        pave = 1.0;
    } else {
        float kerbAt = clamp(0.15 * l.z, 1.5, 4.0);
        pave = 1.0 - beyond(kerbAt, d, wAcross);
        road = beyond(kerbAt + 0.15, d, wAcross);
        kerb = 1.0 - pave - road;
        if (l.z >= 9.0 && !corner) {
            float line = beyond(-0.075, l.w, wAcross) - beyond(0.075, l.w, wAcross);
            mark = road * line * dashes(dot(p.xz, along), wAlong, 6.0, 0.5);
            road -= mark;
        }
    }
    kerbAndMark = vec2(kerb, mark);
    return vec4(pave, road, earth, grass);
}

// One tap of the surfaces array in the texture frame o, u, v (uv = (dot(q - o, u), dot(q - o, v))) at
// the pixel's point p moved `shift` pixels along dx (one pixel right on the surface) and dy (one up),
// filtered over extent.x pixels right and extent.y pixels up.
vec3 surfaceTap(vec3 p, vec3 dx, vec3 dy, vec3 o, vec3 u, vec3 v, float layer, vec2 shift, vec2 extent)
{
    vec3 q = p - o + shift.x * dx + shift.y * dy;
    vec2 gx = extent.x * vec2(dot(dx, u), dot(dx, v)), gy = extent.y * vec2(dot(dy, u), dot(dy, v));
    return textureGrad(uSurfaces, vec3(dot(q, u), dot(q, v), layer), gx, gy).rgb;
}

// The natural look. Every surface takes the same path: its class finds the point p seen through the
// pixel, the normal n and how the surfaces array lies on it (a frame and layers for four taps); then
// one set of four taps, the light and the depth. llvmpipe runs the code of every branch some lane of a
// pixel block takes, so each class with taps of its own made every pixel pay for all of them (whole
// Linz, street view: 161 ms textured against 69 ms for the class view).
void shadeNatural(vec2 fragCoord, uint info, vec2 gHit, out vec3 color, out float depth)
{
    uint cls = info >> 24;
    uint id = info & 0xFFFFFFu;
    bool wall = cls == uint(CITY_CLASS_WALL) || cls == uint(CITY_CLASS_SHOP);
    bool roof = cls == uint(CITY_CLASS_ROOF) || cls == uint(CITY_CLASS_CEILING);
    bool ground = cls == uint(CITY_CLASS_GROUND);
    vec3 r = viewRay(fragCoord);
    vec3 p = planePoint(uGroundHeight, r), n = vec3(0.0, 1.0, 0.0);
    // The frame of the taps, their layers, weights, offsets (pixels) and extents (pixels right and up).
    // Walls and roofs: one layer, 2 x 2 taps a quarter pixel off the centre, each filtered over its
    // quarter (a box filter over the pixel, as the supersampled frame sees it). The ground: its heaviest
    // material in four taps along the pixel footprint's longer axis (a line of quarter pixels: the
    // anisotropic filtering llvmpipe cannot afford to compile), or, where two materials meet, the two
    // heaviest in two taps each.
    vec3 o = vec3(0.0), u = vec3(0.25, 0.0, 0.0), v = vec3(0.0, 0.0, 0.25), u0 = u, v0 = v;
    vec4 layers = vec4(0.0), weights = vec4(0.25);
    vec4 shiftX = vec4(-0.25, 0.25, -0.25, 0.25), shiftY = vec4(-0.25, -0.25, 0.25, 0.25);
    vec2 extent = vec2(0.5);
    bvec4 paving = bvec4(false); // taps in the pavement's frame (u0, v0): slabs along the facade
    vec2 kerbAndMark = vec2(0.0);
    uint building = 0u; // roofs: each building its own shade
    if (wall) {
        p = wallPointOfRow(fragCoord, gHit);
        vec4 ends = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 0), 0));
        vec4 h = uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 1), 0));
        uint layer = texelFetch(uSegments, segmentTexel(id, 2), 0).r;
        vec2 along = ends.zw - ends.xy;
        n = normalize(vec3(-along.y, 0.0, along.x));
        vec2 scale = vec2(h.z / max(dot(along, along), 1e-12), h.w / max(h.y - h.x, 1e-6));
        o = vec3(ends.x, h.x, ends.y);
        u = vec3(along.x, 0.0, along.y) * scale.x;
        v = vec3(0.0, scale.y, 0.0);
        layers = vec4(wallSlice(cls, layer));
    } else if (cls == uint(CITY_CLASS_ROOF)) {
        // The input's roof (format v3) on its own plane.
        p = roofPoint(r, id, n);
        building = texelFetch(uRoofs, roofTexel(id, 2), 0).g;
    } else if (cls == uint(CITY_CLASS_CEILING)) {
        // The thesis' flat lid at its back wall's top.
        p = planePoint(uintBitsToFloat(texelFetch(uSegments, segmentTexel(id, 1), 0).g), r);
        building = texelFetch(uSegments, segmentTexel(id, 2), 0).b;
    } else if (ground) {
#ifdef CITY_TERRAIN
        p = onTerrain(r, gHit.x, n);
#endif
    }
    bool level = n.y > 0.99;
    if (roof) {
        // Clay tiles in rows along the contour lines (u along the plane's horizontal direction, v up its
        // slope, both from n, so every pitch and orientation tiles the right way) where the roof slopes,
        // gravel where it is flat (within 8 degrees: flat roofs and the lids).
        vec3 along = level ? vec3(1.0, 0.0, 0.0) : normalize(vec3(n.z, 0.0, -n.x)); // along x up-slope = n: not mirrored
        vec3 upSlope = level ? vec3(0.0, 0.0, 1.0) : normalize(vec3(0.0, 1.0, 0.0) - n * n.y);
        vec2 repeat = level ? vec2(kGravelRepeat) : kRoofTileRepeat;
        u = along / repeat.x;
        v = upSlope / repeat.y;
        layers = vec4(float(uMaterialBase + (level ? CITY_MATERIAL_GRAVEL : CITY_MATERIAL_ROOF_TILES)));
    }
    // The pixel's neighbours on its own surface, for texture gradients that do not depend on what the
    // neighbouring pixels show; differences taken between points found the same way (onPlane), whose
    // rounding errors then cancel.
    vec3 q = onPlane(fragCoord, p, n);
    vec3 dx = onPlane(fragCoord + vec2(1.0, 0.0), p, n) - q, dy = onPlane(fragCoord + vec2(0.0, 1.0), p, n) - q;
    if (ground) {
        // The ground's classes need the footprint. Pavement slabs follow the nearest facade (2.4 m); the
        // other materials repeat every 4 m (CITY_MATERIAL_PAVEMENT .. CITY_MATERIAL_GRASS are layers 0-3
        // of the materials, as w's order).
        vec2 along;
        vec4 w = groundWeights(p, dx.xz, dy.xz, along, kerbAndMark);
        u0 = vec3(along.x, 0.0, along.y) / 2.4;
        v0 = vec3(-along.y, 0.0, along.x) / 2.4;
        const vec4 kinds = vec4(0.0, 1.0, 2.0, 3.0);
        float wa = max(max(w.x, w.y), max(w.z, w.w));
        float a = w.x == wa ? 0.0 : w.y == wa ? 1.0 : w.z == wa ? 2.0 : 3.0;
        vec4 rest = mix(w, vec4(-1.0), equal(kinds, vec4(a)));
        float wb = max(max(rest.x, rest.y), max(rest.z, rest.w));
        float b = rest.x == wb ? 0.0 : rest.y == wb ? 1.0 : rest.z == wb ? 2.0 : 3.0;
        float total = w.x + w.y + w.z + w.w;
        bool single = wb <= 0.0;
        vec4 kind = single ? vec4(a) : vec4(a, a, b, b);
        layers = vec4(uMaterialBase) + kind;
        paving = equal(kind, vec4(float(CITY_MATERIAL_PAVEMENT)));
        weights = single ? vec4(0.25 * total) : 0.5 * total / max(wa + wb, 1e-6) * vec4(wa, wa, wb, wb);
        vec4 line = single ? vec4(-0.375, -0.125, 0.125, 0.375) : vec4(-0.25, 0.25, -0.25, 0.25);
        float part = single ? 0.25 : 0.5;
        bool upright = dot(dy.xz, dy.xz) > dot(dx.xz, dx.xz); // the footprint is longer up the screen
        shiftX = upright ? vec4(0.0) : line;
        shiftY = upright ? line : vec4(0.0);
        extent = upright ? vec2(1.0, part) : vec2(part, 1.0);
    }
    vec3 albedo = vec3(0.0);
    for (int k = 0; k < 4; ++k) { // unrolled by the compiler: constant indices
        albedo += weights[k] * surfaceTap(p, dx, dy, o, paving[k] ? u0 : u, paving[k] ? v0 : v, layers[k],
                                          vec2(shiftX[k], shiftY[k]), extent);
    }
    albedo = roof ? roofShade(albedo, level, building) : albedo;
    albedo += kerbAndMark.x * vec3(0.42, 0.41, 0.39) + kerbAndMark.y * vec3(0.75, 0.75, 0.70);

    depth = 1.0;
    if (wall || roof || ground) {
        depth = windowDepth(p);
        color = lightSurface(albedo, p, n);
    } else {
        color = textureLod(uSkyTexture, skyCoordinates(r), 0.0).rgb; // smooth: no mip needed
    }
    color = linearToSrgb(color);
}

// The colour (display-encoded) and depth of the pixel at fragCoord in a span `info` with attribute `hit`.
void shadeFragment(vec2 fragCoord, uint info, vec2 gHit, out vec3 color, out float depth)
{
    if (kLook == 0 || kClassShading) {
        shadeClassic(fragCoord, info, gHit, color, depth);
    } else {
        shadeNatural(fragCoord, info, gHit, color, depth);
    }
}
