#include "city/roof_rasterizer.h"

#include "city/roof_extractor.h"

#include <algorithm>
#include <cmath>

namespace city {

namespace {

// Does the triangle (plan) touch the closed rectangle? The rectangle's axes first (bounding boxes), then
// each edge of the counter-clockwise triangle: the rectangle entirely outside its half-plane separates.
bool touches(const double (&x)[3], const double (&z)[3], double x0, double z0, double x1, double z1) {
    if (std::max({x[0], x[1], x[2]}) < x0 || std::min({x[0], x[1], x[2]}) > x1 ||
        std::max({z[0], z[1], z[2]}) < z0 || std::min({z[0], z[1], z[2]}) > z1)
        return false;
    for (int k = 0; k < 3; ++k) {
        const int l = (k + 1) % 3;
        const double ex = x[l] - x[k], ez = z[l] - z[k];
        // Inside is left of the edge: cross(e, p - a) >= 0. The rectangle corner most inside decides.
        const double px = ez > 0 ? x0 : x1; // maximises -ez * px
        const double pz = ex > 0 ? z1 : z0; // maximises ex * pz
        if (ex * (pz - z[k]) - ez * (px - x[k]) < 0)
            return false;
    }
    return true;
}

} // namespace

CellLists rasterizeRoofs(const std::vector<RoofTriangle>& roofs, const GridSpec& grid, double dilation) {
    const size_t cells = size_t(grid.cellsX) * grid.cellsZ;
    std::vector<uint32_t> counts(cells + 1, 0);
    std::vector<std::pair<uint32_t, uint32_t>> hits; // (cell, polygon's first triangle), polygons ascending
    const double size = grid.cellSize;
    uint32_t head = 0, polygonEnd = 0;
    for (uint32_t r = 0; r < roofs.size(); ++r) {
        const RoofTriangle& t = roofs[r];
        if (r == polygonEnd) {
            head = r; // cells list a polygon by its first triangle (v6)
            polygonEnd = r + 1 + t.fan;
        }
        const double x[3] = {t.ax, t.bx, t.cx}, z[3] = {t.az, t.bz, t.cz};
        const auto range = [&](const double (&v)[3], float origin, uint32_t n, int64_t& lo, int64_t& hi) {
            lo = int64_t(std::floor((std::min({v[0], v[1], v[2]}) - dilation - origin) / size));
            hi = int64_t(std::floor((std::max({v[0], v[1], v[2]}) + dilation - origin) / size));
            lo = std::clamp<int64_t>(lo, 0, int64_t(n) - 1);
            hi = std::clamp<int64_t>(hi, 0, int64_t(n) - 1);
        };
        int64_t i0, i1, j0, j1;
        range(x, grid.originX, grid.cellsX, i0, i1);
        range(z, grid.originZ, grid.cellsZ, j0, j1);
        for (int64_t j = j0; j <= j1; ++j)
            for (int64_t i = i0; i <= i1; ++i) {
                const double cx0 = grid.originX + double(i) * size - dilation, cz0 = grid.originZ + double(j) * size - dilation;
                if (touches(x, z, cx0, cz0, cx0 + size + 2 * dilation, cz0 + size + 2 * dilation)) {
                    const uint32_t cell = uint32_t(j) * grid.cellsX + uint32_t(i);
                    hits.push_back({cell, head});
                }
            }
    }
    // A polygon's triangles touch some cells more than once; ids stay ascending within a cell.
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    for (const auto& hit : hits)
        ++counts[hit.first];
    CellLists lists;
    lists.first.assign(cells + 1, 0);
    for (size_t c = 0; c < cells; ++c)
        lists.first[c + 1] = lists.first[c] + counts[c];
    lists.ids.resize(hits.size());
    std::vector<uint32_t> fill(lists.first.begin(), lists.first.end() - 1);
    for (const auto& [cell, roof] : hits) // sorted by cell, then ascending ids
        lists.ids[fill[cell]++] = roof;
    return lists;
}

CellLists mergeCellLists(const CellLists& segments, const CellLists& roofs) {
    if (roofs.ids.empty())
        return segments;
    CellLists merged;
    const size_t cells = segments.first.size() - 1;
    merged.first.resize(cells + 1);
    merged.ids.reserve(segments.ids.size() + roofs.ids.size());
    merged.first[0] = 0;
    for (size_t c = 0; c < cells; ++c) {
        merged.ids.insert(merged.ids.end(), segments.ids.begin() + segments.first[c], segments.ids.begin() + segments.first[c + 1]);
        for (uint32_t k = roofs.first[c]; k < roofs.first[c + 1]; ++k)
            merged.ids.push_back(roofs.ids[k] | CITY_LIST_ROOF_BIT);
        merged.first[c + 1] = uint32_t(merged.ids.size());
    }
    return merged;
}

std::vector<RoofTriangle> localRoofs(const std::vector<WorldRoofTriangle>& roofs, const std::array<double, 3>& origin,
                                     uint64_t& dropped) {
    std::vector<RoofTriangle> local;
    local.reserve(roofs.size());
    dropped = 0;
    for (const WorldRoofTriangle& w : roofs) {
        const auto f = [&](const glm::dvec3& p, float& x, float& y, float& z) {
            x = float(p.x - origin[0]);
            y = float(p.y - origin[1]);
            z = float(p.z - origin[2]);
        };
        RoofTriangle r;
        f(w.a, r.ax, r.ay, r.az);
        f(w.b, r.bx, r.by, r.bz);
        f(w.c, r.cx, r.cy, r.cz);
        r.building = w.building;
        if (!(roofWinding(r) > 0)) {
            ++dropped;
            continue;
        }
        local.push_back(r);
    }
    return local;
}

} // namespace city
