// The height hierarchy over the grid (height_pyramid.h).
#include "city/height_pyramid.h"

#include <algorithm>
#include <cmath>

namespace city {
namespace {

// The highest terrain sample that the bilinear field can use anywhere within `margin` of the cell.
float terrainMaxNear(const BakedCity& city, uint32_t i, uint32_t j)
{
    const GridSpec& g = city.manifest.grid;
    const TerrainSpec& t = city.manifest.terrain;
    const auto range = [&](float origin, float lo, float hi, uint32_t samples) {
        // One sample more on each side than the cell touches: hits are accepted a millimetre beyond it.
        const double a = std::floor((double(lo) - origin) / t.cellSize) - 1;
        const double b = std::ceil((double(hi) - origin) / t.cellSize) + 1;
        const auto clampIndex = [&](double v) { return uint32_t(std::clamp(v, 0.0, double(samples - 1))); };
        return std::pair<uint32_t, uint32_t>{clampIndex(a), clampIndex(b)};
    };
    const float x0 = g.originX + float(i) * g.cellSize, z0 = g.originZ + float(j) * g.cellSize;
    const auto [ia, ib] = range(t.originX, x0, x0 + g.cellSize, t.samplesX);
    const auto [ja, jb] = range(t.originZ, z0, z0 + g.cellSize, t.samplesZ);
    float top = kHeightPyramidEmpty;
    for (uint32_t sj = ja; sj <= jb; ++sj) {
        for (uint32_t si = ia; si <= ib; ++si) {
            top = std::max(top, bitsFloat(city.terrain.texels[size_t(sj) * t.samplesX + si]));
        }
    }
    return top;
}

} // namespace

HeightPyramid makeHeightPyramid(const BakedCity& city, bool terrain, int maxLevels, uint32_t maxSize)
{
    HeightPyramid p;
    const uint32_t w = city.grid.width, h = city.grid.height;
    if (w == 0 || h == 0) {
        return p;
    }
    p.levels = 1;
    while (p.levels < maxLevels && (std::max(w, h) - 1) >> p.levels != 0) {
        const uint32_t block = 1u << p.levels;
        const uint32_t paddedW = (w + block - 1) / block * block, paddedH = (h + block - 1) / block * block;
        if (std::max(paddedW, paddedH) > maxSize) {
            break;
        }
        ++p.levels;
    }
    const uint32_t block = 1u << (p.levels - 1);
    p.width = (w + block - 1) / block * block;
    p.height = (h + block - 1) / block * block;
    const bool withTerrain = terrain && !city.terrain.texels.empty();
    std::vector<float> base(size_t(p.width) * p.height, kHeightPyramidEmpty);
    for (uint32_t j = 0; j < h; ++j) {
        for (uint32_t i = 0; i < w; ++i) {
            const uint32_t* texel = &city.grid.texels[(size_t(j) * w + i) * city.grid.channels];
            float top = cellCount(texel[0]) != 0 ? bitsFloat(texel[1]) : kHeightPyramidEmpty;
            if (withTerrain) {
                // A few centimetres above: the shader's bilinear blend may round above its samples.
                top = std::max(top, terrainMaxNear(city, i, j) + 0.01f);
            }
            base[size_t(j) * p.width + i] = top;
        }
    }
    p.level.push_back(std::move(base));
    for (int l = 1; l < p.levels; ++l) {
        const std::vector<float>& below = p.level.back();
        const uint32_t bw = p.width >> (l - 1), lw = p.width >> l, lh = p.height >> l;
        std::vector<float> up(size_t(lw) * lh);
        for (uint32_t j = 0; j < lh; ++j) {
            for (uint32_t i = 0; i < lw; ++i) {
                const size_t a = size_t(2 * j) * bw + 2 * i;
                up[size_t(j) * lw + i] = std::max(std::max(below[a], below[a + 1]), std::max(below[a + bw], below[a + bw + 1]));
            }
        }
        p.level.push_back(std::move(up));
    }
    return p;
}

} // namespace city
