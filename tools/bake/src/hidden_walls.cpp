// Hidden-wall removal. Walls are keyed by their unsigned line (direction canonicalised so that the two
// faces of a back-to-back pair share it; angle and offset bucketed, the offset measured from a 512 m tile
// anchor so that it tolerates small direction differences). Walls of one key are swept along the line
// and opposite-facing walls that overlap are compared exactly (distance of each overlap end from the
// other's line, equal tops); the common stretch is marked hidden on both. Exactly coincident walls always
// share a key (their canonical directions are bit-identical); nearly coincident ones may straddle a bucket
// boundary and then stay (a missed removal only costs bytes). Cost: one sort plus the overlapping pairs.
#include "city/hidden_walls.h"
#include "city/baked_city.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace city {

namespace {

constexpr double kTile = 512.0;     // metres: anchor spacing for line offsets
constexpr double kAngleStep = 2e-3; // radians per angle bucket
constexpr double kOffsetStep = 0.25; // metres per offset bucket (and at least 4x the tolerance)

struct LineRecord {
    uint64_t key;       // hash of (tile x, tile z, angle bucket, offset bucket); a collision only adds pairs to test
    double smin, smax;  // extent along the canonical direction, from the tile anchor
    double top;         // the wall's ymax (kept here: the records are visited in line order, not wall order)
    uint32_t wall, building;
    bool positive; // the wall runs along the canonical direction
};


uint64_t mix(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

struct Hidden {
    uint32_t wall;
    double lo, hi; // along the wall from p0, metres
};

double distanceToLine(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& dir) {
    const glm::dvec2 q = p - a;
    return std::abs(q.x * dir.y - q.y * dir.x);
}

uint64_t segmentBytes(uint64_t segments) {
    const auto [w, h] = segmentTextureSize(segments);
    return uint64_t(w) * h * 4 * sizeof(uint32_t);
}

} // namespace

HiddenWallStats removeHiddenWalls(std::vector<Wall>& walls, const HiddenWallOptions& opt) {
    HiddenWallStats stats;
    stats.wallsBefore = stats.wallsAfter = walls.size();
    if (!opt.enabled || walls.size() < 2) return stats;
    const double tol = opt.tolerance;
    const double offsetStep = std::max(kOffsetStep, 4.0 * tol);

    std::vector<LineRecord> records;
    records.reserve(walls.size());
    std::vector<glm::dvec2> dirs(walls.size(), glm::dvec2(0));
    for (uint32_t i = 0; i < walls.size(); ++i) {
        const Wall& w = walls[i];
        const glm::dvec2 d = w.p1 - w.p0;
        const double len = glm::length(d);
        if (!(len > 0) || !std::isfinite(len)) continue;
        const glm::dvec2 t = d / len;
        dirs[i] = t;
        const bool positive = std::abs(t.x) >= std::abs(t.y) ? t.x > 0 : t.y > 0;
        const glm::dvec2 c = positive ? t : -t;
        const glm::dvec2 mid = 0.5 * (w.p0 + w.p1);
        const int64_t tx = int64_t(std::floor(mid.x / kTile)), tz = int64_t(std::floor(mid.y / kTile));
        const glm::dvec2 anchor(double(tx) * kTile, double(tz) * kTile);
        const glm::dvec2 r0 = w.p0 - anchor, r1 = w.p1 - anchor;
        const double offset = c.x * r0.y - c.y * r0.x;
        const double s0 = glm::dot(c, r0), s1 = glm::dot(c, r1);
        const int64_t angle = int64_t(std::floor(std::atan2(c.y, c.x) / kAngleStep));
        const int64_t off = int64_t(std::floor(offset / offsetStep));
        const uint64_t key = mix(mix(mix(mix(uint64_t(tx)) ^ uint64_t(tz)) ^ uint64_t(angle)) ^ uint64_t(off));
        records.push_back({key, std::min(s0, s1), std::max(s0, s1), w.ymax, i, w.building, positive});
    }
    // By line, then along it; walls stacked on one footprint edge (same line and extent, one building)
    // come together.
    std::sort(records.begin(), records.end(), [](const LineRecord& a, const LineRecord& b) {
        if (a.key != b.key) return a.key < b.key;
        if (a.smin != b.smin) return a.smin < b.smin;
        if (a.smax != b.smax) return a.smax < b.smax;
        return a.building != b.building ? a.building < b.building : a.wall < b.wall;
    });

    // Each building's lowest facade top: the highest top of the walls stacked on one footprint edge, lowest
    // over its edges. A back face whose top is above that can be seen over the lower facade from below its
    // top (e.g. a gable end's strips over the eaves): it draws the building's upper part.
    uint32_t buildings = 0;
    for (const Wall& w : walls) buildings = std::max(buildings, w.building + 1);
    std::vector<double> lowestTop(buildings, std::numeric_limits<double>::infinity());
    std::vector<double> stackTop(walls.size(), 0.0); // the highest top stacked on each wall's footprint edge
    for (size_t x = 0; x < records.size();) {
        size_t y = x;
        double top = -std::numeric_limits<double>::infinity();
        const LineRecord& r = records[x];
        while (y < records.size() && records[y].key == r.key && records[y].smin == r.smin && records[y].smax == r.smax &&
               records[y].building == r.building)
            top = std::max(top, records[y++].top);
        lowestTop[r.building] = std::min(lowestTop[r.building], top);
        for (size_t k = x; k < y; ++k) stackTop[records[k].wall] = top;
        x = y;
    }

    std::vector<Hidden> hidden;
    auto tryPair = [&](uint32_t ia, uint32_t ib) { // ia runs along the canonical direction, ib against it
        ++stats.pairsTested;
        const Wall& a = walls[ia];
        const Wall& b = walls[ib];
        if (std::abs(a.ymax - b.ymax) > tol || std::min(a.ymax, b.ymax) <= std::max(a.ymin, b.ymin)) return;
        // A sloped top (a gable's half) meets no neighbour's top along its length: it stays, and hides nothing
        // (it still counts in the stacks above, as the top of its edge).
        if (a.topDrop != 0 || b.topDrop != 0) return;
        // A wall with more of its building stacked above it on its edge is hidden on its own: the part above
        // draws the roof edge and the facade over the neighbour. Two facade tops go together or not at all
        // (each one's back face is its roof's edge until the other is gone too), and only when no higher
        // than their buildings' lowest facades.
        const bool stackedA = a.ymax < stackTop[ia] - tol, stackedB = b.ymax < stackTop[ib] - tol;
        const bool tops = !stackedA && !stackedB && a.ymax <= lowestTop[a.building] + tol && b.ymax <= lowestTop[b.building] + tol;
        const bool hideA = stackedA || tops, hideB = stackedB || tops;
        if (!hideA && !hideB) return;
        const glm::dvec2 ta = dirs[ia], tb = dirs[ib];
        if (glm::dot(ta, tb) > -0.999) return; // not opposite (more than ~2.6 degrees apart)
        // The common stretch along a, from a.p0.
        const double la = glm::length(a.p1 - a.p0);
        const double b0 = glm::dot(b.p0 - a.p0, ta), b1 = glm::dot(b.p1 - a.p0, ta);
        const double lo = std::max(0.0, std::min(b0, b1)), hi = std::min(la, std::max(b0, b1));
        if (hi - lo <= opt.minPiece) return;
        // Both ends of the stretch lie on both lines within the tolerance.
        const glm::dvec2 e0 = a.p0 + ta * lo, e1 = a.p0 + ta * hi;
        if (distanceToLine(e0, b.p0, tb) > tol || distanceToLine(e1, b.p0, tb) > tol) return;
        if (hideA) hidden.push_back({ia, lo, hi});
        const double lb = glm::length(b.p1 - b.p0);
        const double c0 = glm::dot(e0 - b.p0, tb), c1 = glm::dot(e1 - b.p0, tb);
        if (hideB) hidden.push_back({ib, std::max(0.0, std::min(c0, c1)), std::min(lb, std::max(c0, c1))});
    };
    // Each run of one key, swept along the line: a wall meets the opposite-facing walls still open. More
    // than 64 walls of one facing open at once on one line is junk (or a fuzzed file): later ones are not
    // opened (they stay unless an open one hides them), so the work stays linear.
    std::vector<const LineRecord*> open[2];
    for (size_t x = 0; x < records.size();) {
        size_t y = x + 1;
        while (y < records.size() && records[y].key == records[x].key) ++y;
        if (y - x >= 2) {
            open[0].clear(), open[1].clear();
            for (size_t k = x; k < y; ++k) {
                const LineRecord& r = records[k];
                std::vector<const LineRecord*>& other = open[r.positive ? 0 : 1];
                other.erase(std::remove_if(other.begin(), other.end(), [&](const LineRecord* o) { return o->smax <= r.smin; }),
                            other.end());
                for (const LineRecord* o : other) r.positive ? tryPair(r.wall, o->wall) : tryPair(o->wall, r.wall);
                if (open[r.positive ? 1 : 0].size() < 64) open[r.positive ? 1 : 0].push_back(&r);
            }
        }
        x = y;
    }
    if (hidden.empty()) return stats;
    std::sort(hidden.begin(), hidden.end(), [](const Hidden& x, const Hidden& y) {
        return x.wall != y.wall ? x.wall < y.wall : x.lo != y.lo ? x.lo < y.lo : x.hi < y.hi;
    });

    std::vector<Wall> out;
    out.reserve(walls.size());
    size_t h = 0;
    for (uint32_t i = 0; i < walls.size(); ++i) {
        const Wall& w = walls[i];
        if (h == hidden.size() || hidden[h].wall != i) {
            out.push_back(w);
            continue;
        }
        const double len = glm::length(w.p1 - w.p0), height = w.ymax - w.ymin;
        const glm::dvec2 t = dirs[i];
        // Exposed pieces: [0, len] minus the union of hidden stretches; short pieces go with the hidden part.
        double at = 0, removed = 0;
        size_t pieces = 0;
        auto emit = [&](double lo, double hi) {
            if (hi - lo < opt.minPiece) {
                removed += std::max(0.0, hi - lo);
                return;
            }
            Wall p = w;
            p.p0 = lo <= 0 ? w.p0 : w.p0 + t * lo;
            p.p1 = hi >= len ? w.p1 : w.p0 + t * hi;
            p.sRepeat = w.sRepeat * (hi - lo) / len;
            p.sourceFaceCount = pieces == 0 ? w.sourceFaceCount : 0u;
            out.push_back(p);
            ++pieces;
        };
        for (; h < hidden.size() && hidden[h].wall == i; ++h) {
            const Hidden& s = hidden[h];
            if (s.lo > at) emit(at, s.lo);
            removed += std::max(0.0, s.hi - std::max(at, s.lo));
            at = std::max(at, s.hi);
        }
        if (at < len) emit(at, len);
        stats.areaRemoved += removed * height;
        if (pieces == 0) ++stats.wallsRemoved;
        else ++stats.wallsSplit, stats.piecesKept += pieces;
    }
    walls.swap(out);
    stats.wallsAfter = walls.size();
    const uint64_t before = segmentBytes(stats.wallsBefore), after = segmentBytes(stats.wallsAfter);
    stats.segmentBytesSaved = before > after ? before - after : 0;
    return stats;
}

} // namespace city
