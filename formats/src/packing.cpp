#include "city/baked_city.h"
#include "city/error.h"

#include <algorithm>
#include <cstring>

namespace city {

uint32_t packCell(uint32_t count, uint32_t offset) {
    if (count > CITY_MAX_SEGMENTS_PER_CELL)
        throw Error(ExitCode::Input, "cell holds " + std::to_string(count) + " segments, more than " +
                                         std::to_string(CITY_MAX_SEGMENTS_PER_CELL));
    if (offset > CITY_CELL_OFFSET_MASK)
        throw Error(ExitCode::Input, "list offset " + std::to_string(offset) + " does not fit in 24 bits");
    return count << CITY_CELL_OFFSET_BITS | offset;
}

uint32_t floatBits(float value) {
    uint32_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    return bits;
}

float bitsFloat(uint32_t bits) {
    float value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
}

std::array<uint32_t, 2> listTextureSize(uint64_t entries) {
    const uint64_t n = std::max<uint64_t>(entries, 1);
    const uint64_t width = std::min<uint64_t>(n, CITY_ROW_TEXELS);
    return {uint32_t(width), uint32_t((n + width - 1) / width)};
}

std::array<uint32_t, 2> segmentTextureSize(uint64_t segments) {
    const uint64_t n = std::max<uint64_t>(segments, 1);
    const uint64_t perRow = std::min<uint64_t>(n, CITY_ROW_SEGMENTS);
    return {uint32_t(perRow * CITY_SEGMENT_TEXELS), uint32_t((n + perRow - 1) / perRow)};
}

namespace {
size_t segmentBase(const Texture& segments, uint32_t id) {
    const uint32_t perRow = segments.width / CITY_SEGMENT_TEXELS;
    const size_t x = size_t(id % perRow) * CITY_SEGMENT_TEXELS;
    const size_t y = id / perRow;
    return (y * segments.width + x) * 4;
}
} // namespace

void writeSegment(Texture& segments, uint32_t id, const Segment& s) {
    uint32_t* t = segments.texels.data() + segmentBase(segments, id);
    const uint32_t values[12] = {floatBits(s.x0),      floatBits(s.z0),      floatBits(s.x1),      floatBits(s.z1),
                                 floatBits(s.ymin),    floatBits(s.ymax),    floatBits(s.sRepeat), floatBits(s.tRepeat),
                                 s.textureLayer,       s.flags,              s.building,           0};
    std::copy(values, values + 12, t);
}

Segment readSegment(const Texture& segments, uint32_t id) {
    const uint32_t* t = segments.texels.data() + segmentBase(segments, id);
    Segment s;
    s.x0 = bitsFloat(t[0]);
    s.z0 = bitsFloat(t[1]);
    s.x1 = bitsFloat(t[2]);
    s.z1 = bitsFloat(t[3]);
    s.ymin = bitsFloat(t[4]);
    s.ymax = bitsFloat(t[5]);
    s.sRepeat = bitsFloat(t[6]);
    s.tRepeat = bitsFloat(t[7]);
    s.textureLayer = t[8];
    s.flags = t[9];
    s.building = t[10];
    return s;
}

float terrainHeightAt(const TerrainSpec& spec, const Texture& terrain, double x, double z) {
    const auto axis = [](double v, double origin, double cell, uint32_t samples, uint32_t& i0, double& f) {
        const double u = std::clamp((v - origin) / cell, 0.0, double(samples - 1));
        i0 = std::min(uint32_t(u), samples > 1 ? samples - 2 : 0u);
        f = samples > 1 ? u - double(i0) : 0.0;
    };
    uint32_t i = 0, j = 0;
    double fx = 0, fz = 0;
    axis(x, spec.originX, spec.cellSize, spec.samplesX, i, fx);
    axis(z, spec.originZ, spec.cellSize, spec.samplesZ, j, fz);
    const uint32_t i1 = std::min(i + 1, spec.samplesX - 1), j1 = std::min(j + 1, spec.samplesZ - 1);
    const auto h = [&](uint32_t a, uint32_t b) { return double(bitsFloat(terrain.at(a, b, 0))); };
    const double lo = h(i, j) + (h(i1, j) - h(i, j)) * fx;
    const double hi = h(i, j1) + (h(i1, j1) - h(i, j1)) * fx;
    return float(lo + (hi - lo) * fz);
}

uint32_t listEntry(const Texture& lists, uint64_t index) {
    return lists.texels[index]; // single channel, row-major: entry k is texel k
}

} // namespace city
