// The column renderer's height hierarchy (issue: long rays): maximum mipmaps over the grid, as in
// height-field ray casting. Level 0 holds, per grid cell, the highest thing a ray can meet in it (its
// tallest wall, and with terrain the highest terrain sample whose bilinear support reaches into the
// cell); level L holds the maximum over 2^L x 2^L cells. A ray whose column cannot rise above its filled
// rows anywhere in a block skips the block in one step (column.trace.glsl). GL-free.
#pragma once

#include "city/baked_city.h"

#include <cstdint>
#include <vector>

namespace city {

struct HeightPyramid {
    uint32_t width = 0, height = 0;  // level 0, padded to a multiple of 2^(levels - 1) cells per axis
    int levels = 0;                  // level L is (width >> L) x (height >> L)
    std::vector<std::vector<float>> level; // row-major; padding cells hold kEmpty
};

// A block no ray can meet anything in (padding, and empty cells of a scene without terrain).
constexpr float kHeightPyramidEmpty = -1e30f;

// The pyramid of `city` with at most `maxLevels` levels and level 0 no wider than `maxSize` texels.
// `terrain`: whether the renderer draws the height field (CITY_TERRAIN), so terrain heights count.
HeightPyramid makeHeightPyramid(const BakedCity& city, bool terrain, int maxLevels = 9, uint32_t maxSize = 16384);

} // namespace city
