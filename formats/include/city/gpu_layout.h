/* The contract between citybake, cityplay and the shaders, written once.
 *
 * This file is valid C++ and valid GLSL: it holds only #define lines with integer literals. C++ includes
 * it directly; the player prepends it to every shader source at build time. Change a value here and
 * both sides change together; bump CITY_FORMAT_VERSION whenever a layout below changes.
 *
 * Layouts (all data textures are unsigned-integer textures, read with texelFetch only):
 *
 *  grid     RG32UI, cellsX x cellsZ texels, texel (i, j) is cell (i, j).
 *           R = count << CITY_CELL_OFFSET_BITS | offset   (count of list entries, first index in lists)
 *           (v4) a count of CITY_CELL_COUNT_IN_LIST or more is stored as CITY_CELL_COUNT_IN_LIST: the list
 *           entry at offset then holds the count (>= CITY_CELL_COUNT_IN_LIST) and the cell's entries follow
 *           it, so one dense cell does not force small cells on the whole grid.
 *           G = bits of a float32: the highest ymax of any segment listed in the cell (0 when empty)
 *           (v3: the highest point of any wall or roof triangle listed in the cell, within the cell)
 *  lists    R32UI, CITY_ROW_TEXELS wide (or less for a small scene), entry k at (k % width, k / width).
 *           Each entry is a segment id below 2^CITY_CELL_OFFSET_BITS, or (v3) CITY_LIST_ROOF_BIT | a roof
 *           triangle id below 2^CITY_CELL_OFFSET_BITS; the other high bits are zero. A cell lists its
 *           segments first (ascending), then its roof triangles (ascending).
 *  segments RGBA32UI, CITY_SEGMENT_TEXELS texels per segment, CITY_ROW_SEGMENTS segments per row
 *           (or fewer for a small scene); segment s starts at texel
 *           (CITY_SEGMENT_TEXELS * (s % rowSegments), s / rowSegments).
 *           texel 0 = float bits of (x0, z0, x1, z1), local metres; the wall's outward normal in XZ is
 *                     (-(z1 - z0), x1 - x0): the segment runs along the wall's bottom edge in the
 *                     face's counter-clockwise winding seen from outside.
 *           texel 1 = float bits of (ymin, ymax, sRepeat, tRepeat): heights in local metres and the
 *                     number of texture repeats across the wall's width and height.
 *           texel 2 = (texture layer, flags, building, top drop): layer in the facade or shop array,
 *                     CITY_FLAG_*, (v3) the wall's building: an index into buildings.json's "buildings",
 *                     below its count (FORMAT.md "Buildings"), and (v5) float bits of the top's drop: the
 *                     top falls linearly from ymax at one end by |drop| at the other, toward (x1, z1) if
 *                     drop > 0, toward (x0, z0) if < 0 (a gable's half); 0 for a rectangle;
 *                     |drop| <= ymax - ymin. ymax is the highest point of the top either way.
 *  terrain  R32UI, samplesX x samplesZ texels (manifest "terrain"; v2). Texel (i, j) = float bits of the
 *           ground height (local y, metres) at the local point
 *           (terrain.originX + i * terrain.cellSize, terrain.originZ + j * terrain.cellSize).
 *           Between samples the ground is the bilinear interpolation of the four surrounding samples;
 *           outside the sampled rectangle it continues the nearest edge (clamp i and j). A flat scene
 *           has a 1x1 terrain: the ground is its one sample everywhere. Every sample >= groundHeight.
 *  roofs    RGBA32UI (v3), CITY_ROOF_TEXELS texels per roof triangle, laid out like the segments
 *           (CITY_ROW_ROOFS a row, or fewer for a small scene); triangle r starts at texel
 *           (CITY_ROOF_TEXELS * (r % rowRoofs), r / rowRoofs). A roof triangle is a piece of the input's
 *           upward-facing surface (a roof, flat or sloped), corners a, b, c in local metres:
 *           texel 0 = float bits of (a.x, a.z, b.x, b.z)
 *           texel 1 = float bits of (c.x, c.z, a.y, b.y)
 *           texel 2 = (float bits of c.y, building index, fan, float bits of the polygon's top)
 *           Seen from above the corners run counter-clockwise in the XZ plane as the renderer walks it:
 *           (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x) > 0. The triangle is never vertical.
 *           (v6) Triangles come in convex roof polygons, each a fan of consecutive triangles around its
 *           first triangle's corner a: `fan` (at most CITY_MAX_ROOF_FAN) on a polygon's first triangle
 *           counts the triangles after it that belong to it (0 on those, and on a lone triangle); each
 *           of them shares corner a and takes its b from the previous one's c, so polygon r's corners
 *           are a, b, c of r, then c of r + 1 ... r + fan, and it lies in the plane of triangle r. The
 *           lists name a polygon by its first triangle only. `top` is the polygon's highest corner on
 *           each of its triangles.
 */
#ifndef CITY_GPU_LAYOUT_H
#define CITY_GPU_LAYOUT_H

/* v1: grid, lists, segments. v2: adds the terrain texture and the manifest's "terrain" object.
 * v3: adds the roofs texture, roof entries in the lists and counts.roofs.
 * v4: a cell may list more than 254 entries (CITY_CELL_COUNT_IN_LIST).
 * v5: the files store the terrain in 16-bit steps and the roofs as indexed triangles (FORMAT.md "Compact
 *     storage"); segments may have a sloped top (texel 2 A).
 * v6: roof triangles form convex polygons (fans, texel 2 B), listed once per cell; texel 2 A the
 *     polygon's top; the files add the polygons' sizes to the roofs' stream. */
#define CITY_FORMAT_VERSION 6

#define CITY_CELL_OFFSET_BITS 24
#define CITY_CELL_OFFSET_MASK 0xFFFFFFu
/* A grid count of this value: the count is the cell's first list entry (gpu_layout.h "grid"). */
#define CITY_CELL_COUNT_IN_LIST 255u
/* Both the list texture and the segment texture are addressed with 24-bit indices. */
#define CITY_MAX_LIST_ENTRIES 16777216u
#define CITY_MAX_SEGMENTS 16777216u

#define CITY_ROW_TEXELS 4096
#define CITY_SEGMENT_TEXELS 3
#define CITY_ROW_SEGMENTS 4096
#define CITY_ROOF_TEXELS 3
#define CITY_ROW_ROOFS 4096
#define CITY_MAX_ROOFS 16777216u
/* The most triangles after a roof polygon's first (v6): polygons of at most 8 corners. */
#define CITY_MAX_ROOF_FAN 5u
/* A list entry with this bit names a roof triangle (its low CITY_CELL_OFFSET_BITS bits), else a segment. */
#define CITY_LIST_ROOF_BIT 0x80000000u

/* Segment flags (texel 2, channel G). */
#define CITY_FLAG_SHOP 1u

/* Line classes: what a span of a screen column shows. */
#define CITY_CLASS_GROUND 0
#define CITY_CLASS_WALL 1
#define CITY_CLASS_SHOP 2
#define CITY_CLASS_CEILING 3
#define CITY_CLASS_SKY 4
/* A piece of the input's own roof (a roof triangle, v3); the class view shows it as CEILING does. */
#define CITY_CLASS_ROOF 5

/* The player's GPU bindings and buffer layouts (cityplay and its shaders only; not stored in baked files).
 * Texture units: */
#define CITY_TEX_GRID 0
#define CITY_TEX_LISTS 1
#define CITY_TEX_SEGMENTS 2
#define CITY_TEX_SURFACES 3       /* one texture array: the facades, the shop fronts, then (natural look) the materials */
/* 4: free (the shop fronts had a unit of their own) */
#define CITY_TEX_GROUND 5
#define CITY_TEX_SKY 6
#define CITY_TEX_EMPTY_DISTANCE 7
#define CITY_TEX_TERRAIN 8
#define CITY_TEX_HEIGHT_PYRAMID 9
#define CITY_TEX_SPANS 10         /* the recorded spans, read by the resolve pass */
#define CITY_TEX_WEDGE_FIXED 11   /* R32F: wedge boundaries' fixed vertices */
#define CITY_TEX_ROOFS 12
#define CITY_TEX_GROUND_LAYOUT 13    /* RGBA8UI: the ground layout from the walls (runtime ground_layout.h) */
/* 14: free (the natural look's materials had an array of their own) */
#define CITY_TEX_UNITS 15
/* Image units: */
#define CITY_IMAGE_SPANS 0        /* RGBA32UI: the recorded spans, written by the trace stage */
/* Linear texel arrays (spans, fixed vertices) wrap at this many texels a row. */
#define CITY_LINEAR_ROW_TEXELS 4096
/* Uniform buffers: */
#define CITY_UBO_FRAME 0 /* the Frame block (column.common.glsl), mirrored by runtime city/frame_uniforms.h */
/* Shader storage buffers: */
#define CITY_SSBO_PASSES 0     /* uint pending rays, uint most output of any ray (CITY_PASS_WORDS) */
#define CITY_SSBO_COUNTERS 1   /* CITY_COUNTER_WORDS uints: cells, segment tests, hits, spans, rays */
#define CITY_SSBO_WEDGES 2     /* vec4 per wedge boundary: (t_k, 0, t of wedge k's middle line, 0) */
#define CITY_SSBO_RAY_STATES 4 /* CITY_RAY_STATE_WORDS words per ray (column.trace.glsl RayState) */
#define CITY_SSBO_PICK 5       /* CITY_PICK_WORDS uints: found (0 none, 1 sky fill, 2 span), span info word */
#define CITY_PASS_WORDS 2
#define CITY_COUNTER_WORDS 5
#define CITY_RAY_STATE_WORDS 14
#define CITY_PICK_WORDS 2
/* Hit sort key (column.trace.glsl intersectSegment): order class << 30 | whole metres above the ground
 * (8 bits) << CITY_SORT_ID_BITS | the segment id's low CITY_SORT_ID_BITS bits (ties only). */
#define CITY_SORT_ID_BITS 22

/* Class view colours, 0xRRGGBB, indexed by CITY_CLASS_* (the thesis' figure colours). */
#define CITY_COLOR_GROUND 0x00FF00
#define CITY_COLOR_WALL 0xFFFF00
#define CITY_COLOR_SHOP 0xFF8000
#define CITY_COLOR_CEILING 0x0000FF
#define CITY_COLOR_SKY 0x00FFFF

/* Procedural texture set sizes (thesis 4.1.1: 20 facades, 20 shops). */
#define CITY_FACADE_TEXTURES 20
#define CITY_SHOP_TEXTURES 20
/* The natural look's materials, layers of CITY_TEX_SURFACES after the shop fronts: the ground's, then the roofs'. */
#define CITY_MATERIAL_PAVEMENT 0
#define CITY_MATERIAL_ASPHALT 1
#define CITY_MATERIAL_EARTH 2
#define CITY_MATERIAL_GRASS 3
#define CITY_MATERIAL_ROOF_TILES 4 /* sloped roofs: u along the contour lines, v up the slope */
#define CITY_MATERIAL_GRAVEL 5     /* flat roofs */
#define CITY_GROUND_MATERIAL_LAYERS 6

#endif
