#include "city/roof_merger.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <map>
#include <unordered_map>

namespace city {

namespace {

struct Corner {
    double x, y, z;
};

struct Polygon {
    std::vector<uint32_t> corners; // counter-clockwise in plan
    RoofTriangle plane;            // its largest input triangle, whose plane it lies in (roofPlaneHeight)
    double area = 0;               // of that triangle (plan): which plane wins a join
    bool joined = false;
    bool alive = true;
};

// The turn at q (plan, normalised by the edges' lengths: the sine of the angle): > 0 left, ~0 straight.
double turnSine(const Corner& p, const Corner& q, const Corner& r) {
    const double ax = q.x - p.x, az = q.z - p.z, bx = r.x - q.x, bz = r.z - q.z;
    const double l = std::sqrt((ax * ax + az * az) * (bx * bx + bz * bz));
    return l > 0 ? (ax * bz - az * bx) / l : 0.0;
}

constexpr double kStraight = 1e-7; // sine below which three corners are one line
constexpr double kConvex = 1e-5;   // sine a corner must turn by: fan triangles keep an area in float

// P and Q joined across P's edge (u, v) = Q's (v, u), corners in a straight line dropped; empty if the
// result is not a strictly convex polygon of at most kMaxCorners distinct corners.
std::vector<uint32_t> joined(const Polygon& p, size_t i, const Polygon& q, size_t j, const std::vector<Corner>& c) {
    constexpr size_t kMaxCorners = CITY_MAX_ROOF_FAN + 3;
    const size_t n = p.corners.size(), m = q.corners.size();
    std::vector<uint32_t> out;
    for (size_t k = 0; k < n; ++k) // from v around P to u
        out.push_back(p.corners[(i + 1 + k) % n]);
    for (size_t k = 0; k + 2 < m; ++k) // then Q's corners strictly between u and v
        out.push_back(q.corners[(j + 2 + k) % m]);
    for (size_t k = 0; k < out.size() && out.size() >= 3;) {
        const size_t s = out.size();
        const double sine = turnSine(c[out[(k + s - 1) % s]], c[out[k]], c[out[(k + 1) % s]]);
        if (std::abs(sine) <= kStraight) {
            out.erase(out.begin() + ptrdiff_t(k));
            k = 0;
            continue;
        }
        ++k;
    }
    if (out.size() < 3 || out.size() > kMaxCorners)
        return {};
    std::vector<uint32_t> sorted = out;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
        return {}; // touches itself
    for (size_t k = 0; k < out.size(); ++k)
        if (!(turnSine(c[out[(k + out.size() - 1) % out.size()]], c[out[k]], c[out[(k + 1) % out.size()]]) > kConvex))
            return {};
    return out;
}

// One building's triangles into polygons.
std::vector<Polygon> mergeBuilding(const std::vector<RoofTriangle>& triangles, const std::vector<uint32_t>& ids,
                                   double tolerance, std::vector<Corner>& corners) {
    corners.clear();
    std::map<std::array<float, 3>, uint32_t> index; // exact float corners: the input's shared vertices
    const auto corner = [&](float x, float y, float z) {
        const auto [it, added] = index.try_emplace({x, y, z}, uint32_t(corners.size()));
        if (added)
            corners.push_back({x, y, z});
        return it->second;
    };
    std::vector<Polygon> polygons;
    for (uint32_t id : ids) {
        const RoofTriangle& t = triangles[id];
        Polygon p;
        p.corners = {corner(t.ax, t.ay, t.az), corner(t.bx, t.by, t.bz), corner(t.cx, t.cy, t.cz)};
        p.plane = t;
        p.area = 0.5 * roofWinding(t);
        polygons.push_back(std::move(p));
    }
    const auto within = [&](const Polygon& on, const Polygon& other) {
        for (uint32_t k : other.corners)
            if (!(std::abs(corners[k].y - roofPlaneHeight(on.plane, corners[k].x, corners[k].z)) <= tolerance))
                return false;
        return true;
    };
    for (bool changed = true; changed;) {
        changed = false;
        std::unordered_map<uint64_t, std::pair<uint32_t, uint32_t>> edges; // (from, to) -> (polygon, index)
        const auto key = [](uint32_t from, uint32_t to) { return uint64_t(from) << 32 | to; };
        for (uint32_t pi = 0; pi < polygons.size(); ++pi)
            if (polygons[pi].alive)
                for (uint32_t k = 0; k < polygons[pi].corners.size(); ++k)
                    edges[key(polygons[pi].corners[k], polygons[pi].corners[(k + 1) % polygons[pi].corners.size()])] = {pi, k};
        // Larger triangles first, so that a roof plane grows from its largest piece.
        std::vector<uint32_t> order;
        for (uint32_t pi = 0; pi < polygons.size(); ++pi)
            if (polygons[pi].alive)
                order.push_back(pi);
        std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return polygons[a].area > polygons[b].area; });
        for (uint32_t pi : order) {
            Polygon& p = polygons[pi];
            if (!p.alive)
                continue;
            for (size_t i = 0; i < p.corners.size(); ++i) {
                const uint32_t u = p.corners[i], v = p.corners[(i + 1) % p.corners.size()];
                const auto other = edges.find(key(v, u));
                if (other == edges.end())
                    continue;
                const auto [qi, j] = other->second;
                Polygon& q = polygons[qi];
                if (qi == pi || !q.alive || q.corners[j] != v || q.corners[(j + 1) % q.corners.size()] != u)
                    continue; // stale: the polygon changed this pass
                Polygon& base = p.area >= q.area ? p : q;
                if (!within(base, &base == &p ? q : p))
                    continue;
                std::vector<uint32_t> result = joined(p, i, q, j, corners);
                if (result.empty())
                    continue;
                p.corners = std::move(result);
                if (&base == &q) {
                    p.plane = q.plane;
                    p.area = q.area;
                }
                p.joined = true;
                q.alive = false;
                changed = true;
                break; // p's edges changed: the edge map is rebuilt next pass
            }
        }
    }
    std::vector<Polygon> alive;
    for (Polygon& p : polygons)
        if (p.alive)
            alive.push_back(std::move(p));
    return alive;
}

} // namespace

std::vector<RoofTriangle> mergeCoplanarRoofs(const std::vector<RoofTriangle>& triangles, double tolerance,
                                             RoofMergeStats& stats) {
    stats = {};
    std::vector<uint32_t> buildingOrder;
    std::unordered_map<uint32_t, std::vector<uint32_t>> byBuilding;
    for (uint32_t id = 0; id < triangles.size(); ++id) {
        auto [it, added] = byBuilding.try_emplace(triangles[id].building);
        if (added)
            buildingOrder.push_back(triangles[id].building);
        it->second.push_back(id);
    }
    std::vector<RoofTriangle> out;
    out.reserve(triangles.size());
    std::vector<Corner> corners;
    for (uint32_t building : buildingOrder) {
        const std::vector<uint32_t>& ids = byBuilding[building];
        if (tolerance < 0) { // no joining: every triangle its own polygon
            for (uint32_t id : ids)
                out.push_back(triangles[id]), out.back().fan = 0;
            stats.polygons += ids.size();
            continue;
        }
        for (const Polygon& p : mergeBuilding(triangles, ids, tolerance, corners)) {
            ++stats.polygons;
            const size_t n = p.corners.size();
            // The fan starts where its first triangle is largest: the renderer takes the polygon's plane
            // from that triangle, and a sliver's plane in float tilts.
            size_t start = 0;
            double largest = -1;
            for (size_t k = 0; k < n; ++k) {
                const Corner &a = corners[p.corners[k]], &b = corners[p.corners[(k + 1) % n]], &c = corners[p.corners[(k + 2) % n]];
                const double area = (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
                if (area > largest) {
                    largest = area;
                    start = k;
                }
            }
            std::vector<Corner> at(n);
            for (size_t k = 0; k < n; ++k) {
                at[k] = corners[p.corners[(start + k) % n]];
                if (p.joined) {
                    const double y = roofPlaneHeight(p.plane, at[k].x, at[k].z);
                    stats.worstSnap = std::max(stats.worstSnap, std::abs(y - at[k].y));
                    at[k].y = double(float(y));
                }
            }
            const size_t first = out.size();
            for (size_t k = 1; k + 1 < n; ++k) {
                RoofTriangle t;
                t.ax = float(at[0].x), t.ay = float(at[0].y), t.az = float(at[0].z);
                t.bx = float(at[k].x), t.by = float(at[k].y), t.bz = float(at[k].z);
                t.cx = float(at[k + 1].x), t.cy = float(at[k + 1].y), t.cz = float(at[k + 1].z);
                t.building = building;
                t.fan = k == 1 ? uint32_t(n - 3) : 0u;
                out.push_back(t);
            }
            // In float the first triangle's plane may tilt past the format's slack over a long polygon:
            // then its triangles stay apart (each exact on its own corners).
            for (size_t k = first + 1; k < out.size(); ++k)
                if (roofOffPlane(out[first], out[k].cx, out[k].cy, out[k].cz) > 0.5 * kRoofPlaneSlack) {
                    for (size_t r = first; r < out.size(); ++r)
                        out[r].fan = 0;
                    stats.polygons += out.size() - first - 1;
                    break;
                }
        }
    }
    setRoofPolygonTops(out);
    return out;
}

} // namespace city
