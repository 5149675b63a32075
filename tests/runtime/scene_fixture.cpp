#include "scene_fixture.h"
#include "../common/building_table.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace city::test {

std::vector<Segment> boxWalls(const std::vector<Box>& boxes)
{
    std::vector<Segment> segments;
    for (const Box& b : boxes) {
        // Outward normal of a->b is (-(z1 - z0), x1 - x0).
        const float corners[4][4] = {
            {b.x1, b.z0, b.x0, b.z0}, // z = z0, normal -Z
            {b.x0, b.z1, b.x1, b.z1}, // z = z1, normal +Z
            {b.x0, b.z0, b.x0, b.z1}, // x = x0, normal -X
            {b.x1, b.z1, b.x1, b.z0}, // x = x1, normal +X
        };
        for (const auto& c : corners) {
            Segment s;
            s.x0 = c[0];
            s.z0 = c[1];
            s.x1 = c[2];
            s.z1 = c[3];
            s.ymin = 0;
            s.ymax = b.height;
            s.sRepeat = std::max(1.0f, std::round(std::hypot(c[2] - c[0], c[3] - c[1]) / 3.0f));
            s.tRepeat = std::max(1.0f, std::round(b.height / 3.0f));
            s.textureLayer = uint32_t(segments.size() / 4) % CITY_FACADE_TEXTURES;
            s.flags = b.shop ? CITY_FLAG_SHOP : 0u;
            s.building = uint32_t(&b - boxes.data()); // each box is a building
            segments.push_back(s);
        }
    }
    return segments;
}

namespace {

// Does segment (a, b) touch the closed box [lo, hi]? Liang-Barsky clipping in double.
bool touches(const Segment& s, double lox, double loz, double hix, double hiz)
{
    double t0 = 0, t1 = 1;
    const double dx = double(s.x1) - s.x0, dz = double(s.z1) - s.z0;
    const double p[4] = {-dx, dx, -dz, dz};
    const double q[4] = {s.x0 - lox, hix - s.x0, s.z0 - loz, hiz - s.z0};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0) {
            if (q[i] < 0) {
                return false;
            }
        } else {
            const double r = q[i] / p[i];
            if (p[i] < 0) {
                t0 = std::max(t0, r);
            } else {
                t1 = std::min(t1, r);
            }
        }
    }
    return t0 <= t1;
}

} // namespace

BakedCity makeCity(const std::vector<Segment>& segments, float cellSize, std::optional<GridSpec> grid)
{
    BakedCity city;
    Manifest& m = city.manifest;
    float minX = 1e30f, minZ = 1e30f, maxX = -1e30f, maxZ = -1e30f, top = 0;
    for (const Segment& s : segments) {
        minX = std::min({minX, s.x0, s.x1});
        maxX = std::max({maxX, s.x0, s.x1});
        minZ = std::min({minZ, s.z0, s.z1});
        maxZ = std::max({maxZ, s.z0, s.z1});
        top = std::max(top, s.ymax);
    }
    if (grid) {
        m.grid = *grid;
    } else {
        m.grid.cellSize = cellSize;
        m.grid.originX = std::floor(minX / cellSize) * cellSize - cellSize;
        m.grid.originZ = std::floor(minZ / cellSize) * cellSize - cellSize;
        m.grid.cellsX = uint32_t(std::ceil((maxX - m.grid.originX) / cellSize)) + 1;
        m.grid.cellsZ = uint32_t(std::ceil((maxZ - m.grid.originZ) / cellSize)) + 1;
    }
    m.groundHeight = 0;
    m.tallestWall = top;
    m.sceneMin[0] = minX;
    m.sceneMin[2] = minZ;
    m.sceneMax[0] = maxX;
    m.sceneMax[1] = top;
    m.sceneMax[2] = maxZ;
    m.segmentCount = segments.size();
    // v3: a building table covering every index the segments use (b0, b1, ...).
    addBuildingTable(city, segments, "test");

    const GridSpec& g = m.grid;
    std::vector<uint32_t> ids;
    city.grid = {g.cellsX, g.cellsZ, 2, std::vector<uint32_t>(size_t(g.cellsX) * g.cellsZ * 2, 0)};
    // Candidates per cell from each segment's bounding box (in id order), so big test grids stay fast;
    // the exact touch test below decides.
    const double dilation = 1e-3;
    std::vector<std::vector<uint32_t>> candidates(size_t(g.cellsX) * g.cellsZ);
    const auto cellRange = [&](float a, float b, float origin, uint32_t cells) {
        const auto index = [&](double v) {
            return uint32_t(std::clamp(std::floor((v - origin) / g.cellSize), 0.0, double(cells - 1)));
        };
        return std::array<uint32_t, 2>{index(std::min(a, b) - 2 * dilation), index(std::max(a, b) + 2 * dilation)};
    };
    for (uint32_t s = 0; s < segments.size(); ++s) {
        const auto xs = cellRange(segments[s].x0, segments[s].x1, g.originX, g.cellsX);
        const auto zs = cellRange(segments[s].z0, segments[s].z1, g.originZ, g.cellsZ);
        for (uint32_t j = zs[0]; j <= zs[1]; ++j) {
            for (uint32_t i = xs[0]; i <= xs[1]; ++i) {
                candidates[size_t(j) * g.cellsX + i].push_back(s);
            }
        }
    }
    for (uint32_t j = 0; j < g.cellsZ; ++j) {
        for (uint32_t i = 0; i < g.cellsX; ++i) {
            const double lox = g.originX + double(i) * g.cellSize - dilation, hix = lox + g.cellSize + 2 * dilation;
            const double loz = g.originZ + double(j) * g.cellSize - dilation, hiz = loz + g.cellSize + 2 * dilation;
            std::vector<uint32_t> cell;
            float cellTop = 0;
            for (const uint32_t s : candidates[size_t(j) * g.cellsX + i]) {
                if (touches(segments[s], lox, loz, hix, hiz)) {
                    cell.push_back(s);
                    cellTop = std::max(cellTop, segments[s].ymax);
                }
            }
            m.maxSegmentsPerCell = std::max(m.maxSegmentsPerCell, uint32_t(cell.size()));
            const size_t texel = (size_t(j) * g.cellsX + i) * 2;
            city.grid.texels[texel] = appendCellList(ids, cell.data(), uint32_t(cell.size()));
            city.grid.texels[texel + 1] = floatBits(cellTop);
        }
    }
    m.listEntryCount = ids.size();
    const auto listSize = listTextureSize(ids.size());
    city.lists = {listSize[0], listSize[1], 1, std::vector<uint32_t>(size_t(listSize[0]) * listSize[1], 0)};
    std::copy(ids.begin(), ids.end(), city.lists.texels.begin());
    const auto segmentSize = segmentTextureSize(segments.size());
    city.segments = {segmentSize[0], segmentSize[1], 4, std::vector<uint32_t>(size_t(segmentSize[0]) * segmentSize[1] * 4, 0)};
    for (uint32_t s = 0; s < segments.size(); ++s) {
        writeSegment(city.segments, s, segments[s]);
    }
    return city;
}

} // namespace city::test
