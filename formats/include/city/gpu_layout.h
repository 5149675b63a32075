/* The contract between citybake, cityplay and the shaders, written once.
 *
 * This file is valid C++ and valid GLSL: it holds only #define lines with integer literals. C++ includes
 * it directly; the player prepends it to every shader source at build time. Change a value here and
 * both sides change together; bump CITY_FORMAT_VERSION whenever a layout below changes.
 *
 * Layouts (all data textures are unsigned-integer textures, read with texelFetch only):
 *
 *  grid     RG32UI, cellsX x cellsZ texels, texel (i, j) is cell (i, j).
 *           R = count << CITY_CELL_OFFSET_BITS | offset   (count of segments, first index in lists)
 *           G = bits of a float32: the highest ymax of any segment listed in the cell (0 when empty)
 *  lists    R32UI, CITY_ROW_TEXELS wide (or less for a small scene), entry k at (k % width, k / width).
 *           Each entry is a segment id below 2^CITY_CELL_OFFSET_BITS; the high bits are zero.
 *  segments RGBA32UI, CITY_SEGMENT_TEXELS texels per segment, CITY_ROW_SEGMENTS segments per row
 *           (or fewer for a small scene); segment s starts at texel
 *           (CITY_SEGMENT_TEXELS * (s % rowSegments), s / rowSegments).
 *           texel 0 = float bits of (x0, z0, x1, z1), local metres; the wall's outward normal in XZ is
 *                     (-(z1 - z0), x1 - x0): the segment runs along the wall's bottom edge in the
 *                     face's counter-clockwise winding seen from outside.
 *           texel 1 = float bits of (ymin, ymax, sRepeat, tRepeat): heights in local metres and the
 *                     number of texture repeats across the wall's width and height.
 *           texel 2 = (texture layer, flags, 0, 0): layer in the facade or shop array, CITY_FLAG_*.
 *  terrain  R32UI, samplesX x samplesZ texels (manifest "terrain"; v2). Texel (i, j) = float bits of the
 *           ground height (local y, metres) at the local point
 *           (terrain.originX + i * terrain.cellSize, terrain.originZ + j * terrain.cellSize).
 *           Between samples the ground is the bilinear interpolation of the four surrounding samples;
 *           outside the sampled rectangle it continues the nearest edge (clamp i and j). A flat scene
 *           has a 1x1 terrain: the ground is its one sample everywhere. Every sample >= groundHeight.
 */
#ifndef CITY_GPU_LAYOUT_H
#define CITY_GPU_LAYOUT_H

/* v1: grid, lists, segments. v2: adds the terrain texture and the manifest's "terrain" object. */
#define CITY_FORMAT_VERSION 2

#define CITY_CELL_OFFSET_BITS 24
#define CITY_CELL_OFFSET_MASK 0xFFFFFFu
#define CITY_MAX_SEGMENTS_PER_CELL 255u
/* Both the list texture and the segment texture are addressed with 24-bit indices. */
#define CITY_MAX_LIST_ENTRIES 16777216u
#define CITY_MAX_SEGMENTS 16777216u

#define CITY_ROW_TEXELS 4096
#define CITY_SEGMENT_TEXELS 3
#define CITY_ROW_SEGMENTS 4096

/* Segment flags (texel 2, channel G). */
#define CITY_FLAG_SHOP 1u

/* Line classes: what a span of a screen column shows. */
#define CITY_CLASS_GROUND 0
#define CITY_CLASS_WALL 1
#define CITY_CLASS_SHOP 2
#define CITY_CLASS_CEILING 3
#define CITY_CLASS_SKY 4

/* Procedural texture set sizes (thesis 4.1.1: 20 facades, 20 shops). */
#define CITY_FACADE_TEXTURES 20
#define CITY_SHOP_TEXTURES 20

#endif
