#include "city/baked_city.h"
#include "city/error.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace city {

uint32_t packCell(uint32_t count, uint32_t offset) {
    if (offset > CITY_CELL_OFFSET_MASK)
        throw Error(ExitCode::Input, "list offset " + std::to_string(offset) + " does not fit in 24 bits");
    return std::min(count, CITY_CELL_COUNT_IN_LIST) << CITY_CELL_OFFSET_BITS | offset;
}

uint32_t appendCellList(std::vector<uint32_t>& entries, const uint32_t* ids, uint32_t count) {
    if (count == 0)
        return packCell(0, 0);
    const uint32_t word = packCell(count, uint32_t(std::min<size_t>(entries.size(), CITY_CELL_OFFSET_MASK + 1u)));
    if (count >= CITY_CELL_COUNT_IN_LIST)
        entries.push_back(count);
    entries.insert(entries.end(), ids, ids + count);
    return word;
}

CellList cellList(uint32_t packed, const Texture& lists) {
    const uint32_t count = cellCount(packed), offset = cellOffset(packed);
    if (count < CITY_CELL_COUNT_IN_LIST)
        return {offset, count};
    return {uint64_t(offset) + 1, listEntry(lists, offset)};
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
                                 s.textureLayer,       s.flags,              s.building,           floatBits(s.topDrop)};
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
    s.topDrop = bitsFloat(t[11]);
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

std::array<uint32_t, 2> roofTextureSize(uint64_t roofs) {
    static_assert(CITY_ROOF_TEXELS == CITY_SEGMENT_TEXELS && CITY_ROW_ROOFS == CITY_ROW_SEGMENTS,
                  "roofs are laid out like segments");
    return segmentTextureSize(roofs);
}

void writeRoof(Texture& roofs, uint32_t id, const RoofTriangle& r) {
    uint32_t* t = roofs.texels.data() + segmentBase(roofs, id);
    const uint32_t values[12] = {floatBits(r.ax), floatBits(r.az), floatBits(r.bx), floatBits(r.bz),
                                 floatBits(r.cx), floatBits(r.cz), floatBits(r.ay), floatBits(r.by),
                                 floatBits(r.cy), r.building,      r.fan,           floatBits(r.top)};
    std::copy(values, values + 12, t);
}

RoofTriangle readRoof(const Texture& roofs, uint32_t id) {
    const uint32_t* t = roofs.texels.data() + segmentBase(roofs, id);
    RoofTriangle r;
    r.ax = bitsFloat(t[0]);
    r.az = bitsFloat(t[1]);
    r.bx = bitsFloat(t[2]);
    r.bz = bitsFloat(t[3]);
    r.cx = bitsFloat(t[4]);
    r.cz = bitsFloat(t[5]);
    r.ay = bitsFloat(t[6]);
    r.by = bitsFloat(t[7]);
    r.cy = bitsFloat(t[8]);
    r.building = t[9];
    r.fan = t[10];
    r.top = bitsFloat(t[11]);
    return r;
}

float roofTopInRectangle(const RoofTriangle& r, float x0, float z0, float x1, float z1) {
    // Sutherland-Hodgman against the four sides; the plane's maximum is at a vertex of the clipped polygon.
    struct P {
        double x, y, z;
    };
    std::vector<P> poly = {{r.ax, r.ay, r.az}, {r.bx, r.by, r.bz}, {r.cx, r.cy, r.cz}}, next;
    const auto clip = [&](auto inside, auto cross) {
        next.clear();
        for (size_t i = 0; i < poly.size(); ++i) {
            const P& a = poly[i];
            const P& b = poly[(i + 1) % poly.size()];
            const bool ia = inside(a), ib = inside(b);
            if (ia)
                next.push_back(a);
            if (ia != ib) {
                const double t = cross(a, b);
                next.push_back({a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t});
            }
        }
        poly.swap(next);
    };
    const double lo[2] = {x0, z0}, hi[2] = {x1, z1};
    for (int axis = 0; axis < 2 && !poly.empty(); ++axis) {
        const auto coord = [axis](const P& p) { return axis == 0 ? p.x : p.z; };
        clip([&](const P& p) { return coord(p) >= lo[axis]; },
             [&](const P& a, const P& b) { return (lo[axis] - coord(a)) / (coord(b) - coord(a)); });
        if (poly.empty())
            break;
        clip([&](const P& p) { return coord(p) <= hi[axis]; },
             [&](const P& a, const P& b) { return (hi[axis] - coord(a)) / (coord(b) - coord(a)); });
    }
    double top = -std::numeric_limits<double>::infinity();
    for (const P& p : poly)
        top = std::max(top, p.y);
    // Interpolated heights never exceed the corners'; clamp so rounding cannot either.
    top = std::min(top, double(std::max({r.ay, r.by, r.cy})));
    const float f = float(top);
    return double(f) < top ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

float roofTopInCell(const RoofTriangle& r, const GridSpec& grid, uint32_t i, uint32_t j) {
    const float x0 = grid.originX + float(i) * grid.cellSize, z0 = grid.originZ + float(j) * grid.cellSize;
    return roofTopInRectangle(r, x0, z0, x0 + grid.cellSize, z0 + grid.cellSize);
}

double roofPlaneHeight(const RoofTriangle& t, double x, double z) {
    const double ux = double(t.bx) - t.ax, uy = double(t.by) - t.ay, uz = double(t.bz) - t.az;
    const double vx = double(t.cx) - t.ax, vy = double(t.cy) - t.ay, vz = double(t.cz) - t.az;
    const double det = ux * vz - uz * vx;
    const double gx = (uy * vz - vy * uz) / det, gz = (ux * vy - vx * uy) / det;
    return t.ay + gx * (x - t.ax) + gz * (z - t.az);
}

double roofOffPlane(const RoofTriangle& t, float x, float y, float z) { return std::abs(double(y) - roofPlaneHeight(t, x, z)); }

float roofPolygonTopInCell(const RoofTriangle* polygon, size_t triangles, const GridSpec& grid, uint32_t i, uint32_t j) {
    float top = -std::numeric_limits<float>::infinity();
    for (size_t k = 0; k < triangles; ++k)
        top = std::max(top, roofTopInCell(polygon[k], grid, i, j));
    return top;
}

void setRoofPolygonTops(std::vector<RoofTriangle>& roofs) {
    for (size_t first = 0; first < roofs.size();) {
        const size_t end = std::min(roofs.size(), first + 1 + size_t(roofs[first].fan));
        float top = std::max({roofs[first].ay, roofs[first].by, roofs[first].cy});
        for (size_t k = first + 1; k < end; ++k)
            top = std::max(top, roofs[k].cy);
        for (size_t k = first; k < end; ++k)
            roofs[k].top = top;
        first = end;
    }
}

double roofWinding(const RoofTriangle& r) {
    return (double(r.bx) - r.ax) * (double(r.cz) - r.az) - (double(r.bz) - r.az) * (double(r.cx) - r.ax);
}

} // namespace city
