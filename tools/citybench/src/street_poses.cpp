#include "city/street_poses.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace city {

namespace {

struct Candidate {
    uint32_t i = 0, j = 0;
    double free = 0, wall = 0, yaw = 0, eyeY = 0, score = 0;
    bool corridor = false; // walls on both sides of the view
};

// Chamfer (3-4) distance in cells from every cell to the nearest non-empty one (a large value when none).
std::vector<double> wallDistance(const std::vector<uint8_t>& built, uint32_t w, uint32_t h) {
    constexpr int kFar = std::numeric_limits<int>::max() / 4;
    std::vector<int> d(built.size());
    for (size_t k = 0; k < built.size(); ++k)
        d[k] = built[k] ? 0 : kFar;
    const auto at = [&](int64_t i, int64_t j) -> int& { return d[size_t(j) * w + size_t(i)]; };
    const auto relax = [&](int64_t i, int64_t j, int64_t di, int64_t dj, int cost) {
        const int64_t a = i + di, b = j + dj;
        if (a >= 0 && b >= 0 && a < int64_t(w) && b < int64_t(h))
            at(i, j) = std::min(at(i, j), at(a, b) + cost);
    };
    for (int64_t j = 0; j < int64_t(h); ++j)
        for (int64_t i = 0; i < int64_t(w); ++i) {
            relax(i, j, -1, 0, 3), relax(i, j, 0, -1, 3), relax(i, j, -1, -1, 4), relax(i, j, 1, -1, 4);
        }
    for (int64_t j = int64_t(h) - 1; j >= 0; --j)
        for (int64_t i = int64_t(w) - 1; i >= 0; --i) {
            relax(i, j, 1, 0, 3), relax(i, j, 0, 1, 3), relax(i, j, 1, 1, 4), relax(i, j, -1, 1, 4);
        }
    std::vector<double> cells(d.size());
    for (size_t k = 0; k < d.size(); ++k)
        cells[k] = double(d[k]) / 3.0;
    return cells;
}

} // namespace

std::vector<StreetPose> chooseStreetPoses(const BakedCity& city, int frames,
                                          const StreetPoseOptions& options) {
    const GridSpec& g = city.manifest.grid;
    const uint32_t w = g.cellsX, h = g.cellsZ;
    const double cell = double(g.cellSize);
    std::vector<StreetPose> out;
    if (frames < 1 || w < 3 || h < 3 || !(cell > 0))
        return out;
    // Built: the cell's highest wall top (the grid's G channel) rises above a pedestrian's eye over the
    // terrain there. Cells of low or buried walls (on real data: fences, walls the fitted terrain covers)
    // neither make a street nor block the view.
    const auto groundAt = [&](double x, double z) {
        return std::max(double(city.manifest.groundHeight),
                        double(terrainHeightAt(city.manifest.terrain, city.terrain, x, z)));
    };
    std::vector<uint8_t> built(size_t(w) * h);
    for (uint32_t j = 0; j < h; ++j)
        for (uint32_t i = 0; i < w; ++i) {
            const double x = double(g.originX) + (double(i) + 0.5) * cell,
                         z = double(g.originZ) + (double(j) + 0.5) * cell;
            const uint32_t packed = city.grid.at(i, j, 0);
            const double top = double(bitsFloat(city.grid.at(i, j, 1)));
            built[size_t(j) * w + i] =
                cellCount(packed) > 0 && top > groundAt(x, z) + options.eyeHeight + 1.0 ? 1 : 0;
        }
    const std::vector<double> distance = wallDistance(built, w, h);
    // Built cells in any window: a summed-area table.
    std::vector<uint32_t> sat(size_t(w + 1) * (h + 1), 0);
    for (uint32_t j = 0; j < h; ++j)
        for (uint32_t i = 0; i < w; ++i)
            sat[size_t(j + 1) * (w + 1) + i + 1] =
                built[size_t(j) * w + i] + sat[size_t(j) * (w + 1) + i + 1] +
                sat[size_t(j + 1) * (w + 1) + i] - sat[size_t(j) * (w + 1) + i];
    const auto builtIn = [&](uint32_t i0, uint32_t j0, uint32_t i1,
                             uint32_t j1) { // cells [i0, i1) x [j0, j1)
        return sat[size_t(j1) * (w + 1) + i1] - sat[size_t(j0) * (w + 1) + i1] -
               sat[size_t(j1) * (w + 1) + i0] + sat[size_t(j0) * (w + 1) + i0];
    };
    const uint32_t k = uint32_t(std::max(2.0, std::round(options.neighbourhood / cell)));

    // Street cells: empty, near walls, among dense buildings (the outermost ring of cells left out).
    std::vector<std::pair<uint32_t, uint32_t>> streets;
    for (uint32_t j = 1; j + 1 < h; ++j)
        for (uint32_t i = 1; i + 1 < w; ++i) {
            const size_t id = size_t(j) * w + i;
            if (built[id] || distance[id] * cell > options.maxWallDistance)
                continue;
            const uint32_t i0 = i > k ? i - k : 0, j0 = j > k ? j - k : 0, i1 = std::min(w, i + k + 1),
                           j1 = std::min(h, j + k + 1);
            if (double(builtIn(i0, j0, i1, j1)) < options.minBuiltShare * double(i1 - i0) * double(j1 - j0))
                continue;
            streets.emplace_back(i, j);
        }
    // Rays from at most ~20,000 of them (evenly through the list: the cost stays bounded on a whole city).
    const size_t stride = std::max<size_t>(1, streets.size() / 20000);
    const auto& o = city.manifest.origin;
    const double minFree = std::min(options.minFreeMetres, 8.0 * cell), step = 0.5 * cell;
    std::vector<Candidate> candidates;
    for (size_t s = 0; s < streets.size(); s += stride) {
        const auto [i, j] = streets[s];
        Candidate c;
        c.i = i;
        c.j = j;
        c.wall = distance[size_t(j) * w + i] * cell;
        const double x = double(g.originX) + (double(i) + 0.5) * cell,
                     z = double(g.originZ) + (double(j) + 0.5) * cell;
        c.eyeY = groundAt(x, z) + options.eyeHeight;
        // Metres free along (dx, dz), up to `reach`: no built cell, no ground near the eye, inside the grid.
        // wallsOnly (the sides of a street): only a built cell stops it; a slope or the grid's edge does not.
        const auto freeAlong = [&](double dx, double dz, double reach, bool wallsOnly = false) {
            double t = step;
            for (; t < reach; t += step) {
                const double px = x + t * dx, pz = z + t * dz;
                const double fi = std::floor((px - double(g.originX)) / cell),
                             fj = std::floor((pz - double(g.originZ)) / cell);
                if (fi < 0 || fj < 0 || fi >= double(w) || fj >= double(h))
                    return wallsOnly ? reach : t;
                if (built[size_t(fj) * w + size_t(fi)] || (!wallsOnly && groundAt(px, pz) > c.eyeY - 0.3))
                    break;
            }
            return t;
        };
        double dx = 1, dz = 0;
        for (int d = 0; d < options.directions; ++d) {
            const double angle = 2.0 * std::numbers::pi * double(d) / double(options.directions);
            const double t = freeAlong(std::cos(angle), std::sin(angle), options.maxFreeMetres);
            if (t > c.free) {
                c.free = t;
                c.yaw = angle * 180.0 / std::numbers::pi;
                dx = std::cos(angle);
                dz = std::sin(angle);
            }
        }
        if (c.free < minFree)
            continue;
        // A street has walls on both sides of the view (a square or a field's edge has one at most): the
        // nearer side's distance, when both lie within maxWallDistance, centres the eye across it.
        const double left = freeAlong(-dz, dx, options.maxWallDistance, true),
                     right = freeAlong(dz, -dx, options.maxWallDistance, true);
        c.corridor = left < options.maxWallDistance && right < options.maxWallDistance;
        c.score = std::min(c.free, options.maxFreeMetres) + 2.0 * std::min(left, right);
        candidates.push_back(c);
    }
    std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
        return a.corridor != b.corridor ? a.corridor : a.score > b.score;
    });

    // Spread over the city: greedily the best places at least `separation` apart, halving it until enough.
    std::vector<const Candidate*> chosen;
    for (double separation = 0.5 * std::sqrt(double(w) * double(h) / double(frames));
         chosen.size() < size_t(frames); separation *= 0.5) {
        chosen.clear();
        for (const Candidate& c : candidates) {
            const bool apart = std::all_of(chosen.begin(), chosen.end(), [&](const Candidate* p) {
                return std::hypot(double(c.i) - double(p->i), double(c.j) - double(p->j)) >= separation;
            });
            if (apart)
                chosen.push_back(&c);
            if (chosen.size() == size_t(frames))
                break;
        }
        if (separation < 0.5)
            break;
    }
    for (const Candidate* c : chosen) {
        StreetPose p;
        const double x = double(g.originX) + (double(c->i) + 0.5) * cell,
                     z = double(g.originZ) + (double(c->j) + 0.5) * cell;
        p.pose.position = {o[0] + x, o[1] + c->eyeY, o[2] + z};
        p.pose.yawDegrees = c->yaw;
        p.pose.pitchDegrees = 0;
        p.freeMetres = c->free;
        p.wallDistanceMetres = c->wall;
        out.push_back(p);
    }
    return out;
}

} // namespace city
