// Strip cover of a vertical face. The face's outline edges split the u axis into slabs (between
// consecutive corner u values); inside a slab the face's lowest interval is bounded below and above by
// one edge each, so its bottom b(u) and top t(u) are linear there (with jumps only at slab ends: steps).
// Strips are grown greedily from one end: a strip takes slabs (or a part of the last one) while the top's
// and the bottom's range within it stays at most 2 * tolerance, so that the rectangle [max b - tol,
// min t + tol] (clamped to the ranges) deviates from the outline by at most the tolerance both ways.
// Greedy growth gives the fewest strips for this bound. Footprint kinks: a strip also ends where the
// footprint under it bends away from its chord by more than the tolerance. With sloped tops (format v5,
// the default) a strip's top is instead the chord from the outline's top at its start to its top at its
// end, kept while the outline's top corners lie within the tolerance of it both ways: a gable's half, or
// a wall under a roof's verge, is one trapezoid; only the bottom keeps the band.
#include "wall_cover.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace city::detail {

namespace {

constexpr double kEps = 1e-7; // metres: u values closer than this are one corner
constexpr size_t kMaxChordSlabs = 64; // sloped tops: slabs one strip may span (each extension checks them all)

double lerpAt(double a0, double a1, double t) { return (1.0 - t) * a0 + t * a1; } // exact at t = 0 and t = 1

struct EdgeEval {
    const std::vector<CoverEdge>& edges;
    double t(unsigned e, double u) const {
        const CoverEdge& c = edges[e];
        return (u - c.u0) / (c.u1 - c.u0);
    }
    double y(int e, double u) const {
        const CoverEdge& c = edges[unsigned(e)];
        return lerpAt(c.y0, c.y1, t(unsigned(e), u));
    }
    glm::dvec2 p(int e, double u) const {
        const CoverEdge& c = edges[unsigned(e)];
        const double s = t(unsigned(e), u);
        return {lerpAt(c.p0.x, c.p1.x, s), lerpAt(c.p0.y, c.p1.y, s)};
    }
};

// Integral over [x0, x1] of the positive part of the linear function from g0 to g1.
double positivePart(double x0, double x1, double g0, double g1) {
    const double w = x1 - x0;
    if (w <= 0) return 0;
    if (g0 >= 0 && g1 >= 0) return 0.5 * w * (g0 + g1);
    if (g0 <= 0 && g1 <= 0) return 0;
    const double pos = std::max(g0, g1);
    return 0.5 * w * pos * pos / std::abs(g1 - g0);
}

// Area of {(u, y): u in [x0, x1], max(bot(u), ybot) <= y <= min(top(u), clip(u))} for linear top, bot and
// clip (the strip's top: c0 at x0, c1 at x1; flat for a rectangle).
double clippedArea(double x0, double x1, double t0, double t1, double b0, double b1, double c0, double c1, double ybot) {
    double cuts[4] = {x0, x1, x0, x0};
    int n = 2;
    auto cross = [&](double v0, double v1) { // where the linear v (v0 at x0, v1 at x1) crosses 0
        if (v0 * v1 < 0) cuts[n++] = x0 + v0 / (v0 - v1) * (x1 - x0);
    };
    cross(t0 - c0, t1 - c1);
    cross(b0 - ybot, b1 - ybot);
    for (int x = 1; x < n; ++x) // insertion sort of at most 4 values
        for (int y = x; y > 0 && cuts[y] < cuts[y - 1]; --y) std::swap(cuts[y], cuts[y - 1]);
    double area = 0;
    auto g = [&](double x) {
        const double s = x1 > x0 ? (x - x0) / (x1 - x0) : 0.0;
        const double top = std::min(lerpAt(t0, t1, s), lerpAt(c0, c1, s)), bot = std::max(lerpAt(b0, b1, s), ybot);
        return top - bot;
    };
    for (int k = 0; k + 1 < n; ++k) area += positivePart(cuts[k], cuts[k + 1], g(cuts[k]), g(cuts[k + 1]));
    return area;
}

double distanceToChord(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b) {
    const glm::dvec2 d = b - a, q = p - a;
    const double len2 = d.x * d.x + d.y * d.y;
    if (len2 <= 0) return std::sqrt(q.x * q.x + q.y * q.y);
    const double s = std::clamp((q.x * d.x + q.y * d.y) / len2, 0.0, 1.0);
    const glm::dvec2 r = q - s * d;
    return std::sqrt(r.x * r.x + r.y * r.y);
}

} // namespace

bool coverFace(std::vector<CoverEdge>& edges, double tol, double under, double minWidth, double minHeight, bool fromHighU,
               size_t maxStrips, CoverScratch& sc, std::vector<CoverStrip>& out, bool slopedTops) {
    // Normalise: u0 < u1; drop vertical edges (they bound no slab). Mirror u for fromHighU.
    size_t kept = 0;
    for (CoverEdge e : edges) {
        if (fromHighU) e.u0 = -e.u0, e.u1 = -e.u1;
        if (e.u1 < e.u0) std::swap(e.u0, e.u1), std::swap(e.y0, e.y1), std::swap(e.p0, e.p1);
        if (e.u1 - e.u0 <= kEps) continue;
        edges[kept++] = e;
    }
    edges.resize(kept);
    if (edges.empty()) return false;
    const EdgeEval ev{edges};

    // Slabs between consecutive distinct corner u values.
    sc.breaks.clear();
    for (const CoverEdge& e : edges) sc.breaks.push_back(e.u0), sc.breaks.push_back(e.u1);
    std::sort(sc.breaks.begin(), sc.breaks.end());
    size_t nb = 0;
    for (double u : sc.breaks)
        if (nb == 0 || u - sc.breaks[nb - 1] > kEps) sc.breaks[nb++] = u;
    sc.breaks.resize(nb);
    sc.order.resize(edges.size());
    for (unsigned k = 0; k < edges.size(); ++k) sc.order[k] = k;
    std::sort(sc.order.begin(), sc.order.end(), [&](unsigned x, unsigned y) { return edges[x].u0 < edges[y].u0; });
    sc.active.clear();
    sc.slabs.clear();
    size_t next = 0;
    for (size_t k = 0; k + 1 < nb; ++k) {
        const double a = sc.breaks[k], b = sc.breaks[k + 1], mid = 0.5 * (a + b);
        while (next < sc.order.size() && edges[sc.order[next]].u0 < mid) sc.active.push_back(sc.order[next++]);
        sc.active.erase(std::remove_if(sc.active.begin(), sc.active.end(), [&](unsigned e) { return edges[e].u1 <= mid; }),
                        sc.active.end());
        // Each polygon's chords at mid (pairs of crossings), then their union from the bottom: the lowest
        // interval of non-zero height bounds the slab.
        sc.crossings.clear();
        for (unsigned e : sc.active) sc.crossings.push_back({edges[e].face, ev.y(int(e), mid), e});
        std::sort(sc.crossings.begin(), sc.crossings.end(), [](const CoverScratch::Crossing& x, const CoverScratch::Crossing& y) {
            return x.face != y.face ? x.face < y.face : x.y != y.y ? x.y < y.y : x.edge < y.edge;
        });
        sc.intervals.clear();
        for (size_t c = 0; c < sc.crossings.size();) {
            size_t c2 = c;
            while (c2 < sc.crossings.size() && sc.crossings[c2].face == sc.crossings[c].face) ++c2;
            for (size_t x = c; x + 1 < c2; x += 2)
                sc.intervals.push_back({sc.crossings[x].y, sc.crossings[x + 1].y, sc.crossings[x].edge, sc.crossings[x + 1].edge});
            c = c2;
        }
        std::sort(sc.intervals.begin(), sc.intervals.end(), [](const CoverScratch::Interval& x, const CoverScratch::Interval& y) {
            return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi > y.hi : x.loEdge < y.loEdge;
        });
        int found[2] = {-1, -1}, nf = 0;
        for (size_t x = 0; x < sc.intervals.size();) {
            CoverScratch::Interval cur = sc.intervals[x++];
            while (x < sc.intervals.size() && sc.intervals[x].lo <= cur.hi + 1e-6) {
                if (sc.intervals[x].hi > cur.hi) cur.hi = sc.intervals[x].hi, cur.hiEdge = sc.intervals[x].hiEdge;
                ++x;
            }
            if (cur.hi - cur.lo > 1e-6) {
                found[0] = int(cur.loEdge), found[1] = int(cur.hiEdge), nf = 2;
                break;
            }
        }
        sc.slabs.push_back({a, b, nf == 2 ? found[0] : -1, nf == 2 ? found[1] : -1});
    }

    const size_t firstOut = out.size();
    const double inf = std::numeric_limits<double>::infinity();
    const size_t ns = sc.slabs.size();
    // The outline's total rise and fall (top and bottom, steps included) bounds the strips the height band
    // needs: about variation / span. A face too tall for maxStrips at this band (a fuzzed 900 km wall) gets a
    // wider band, leaving more of it uncovered; rectangles still reach at most `tol` outside.
    double variation = 0;
    for (size_t k = 0; k < ns; ++k) {
        const CoverScratch::Slab& sl = sc.slabs[k];
        if (sl.bot < 0) continue;
        variation += std::abs(ev.y(sl.top, sl.b) - ev.y(sl.top, sl.a)) + std::abs(ev.y(sl.bot, sl.b) - ev.y(sl.bot, sl.a));
        if (k + 1 < ns && sc.slabs[k + 1].bot >= 0) {
            const CoverScratch::Slab& nx = sc.slabs[k + 1];
            variation += std::abs(ev.y(nx.top, nx.a) - ev.y(sl.top, sl.b)) + std::abs(ev.y(nx.bot, nx.a) - ev.y(sl.bot, sl.b));
        }
    }
    const bool coarsened = maxStrips > 0 && variation / (tol + under) > double(maxStrips);
    const double span = coarsened ? variation / double(maxStrips) : tol + under, thin = 0.02 * tol;
    // Sloped tops: the chord over [x0, x1] from the top of the first non-thin slab of i..last at x0 to that of
    // the last at x1, and how far it passes above (outside) and below (uncovered) the outline's top at the
    // non-thin slabs' ends in between (the top is linear inside a slab, so its ends bound the deviation).
    struct Chord {
        double y0 = 0, y1 = 0, outside = 0, uncovered = 0;
    };
    const auto chordOf = [&](size_t first, size_t last, double x0, double x1) {
        Chord c;
        size_t a = first, b = last;
        while (a < last && sc.slabs[a].b - sc.slabs[a].a < thin) ++a;
        while (b > a && sc.slabs[b].b - sc.slabs[b].a < thin) --b;
        c.y0 = ev.y(sc.slabs[a].top, std::max(x0, sc.slabs[a].a));
        c.y1 = ev.y(sc.slabs[b].top, std::min(x1, sc.slabs[b].b));
        for (size_t k = a; k <= b; ++k) {
            const CoverScratch::Slab& sl = sc.slabs[k];
            if (sl.b - sl.a < thin) continue;
            for (double x : {std::max(x0, sl.a), std::min(x1, sl.b)}) {
                const double chord = x1 > x0 ? lerpAt(c.y0, c.y1, (x - x0) / (x1 - x0)) : c.y0;
                const double top = ev.y(sl.top, x);
                c.outside = std::max(c.outside, chord - top);
                c.uncovered = std::max(c.uncovered, top - chord);
            }
        }
        return c;
    };
    const auto chordFits = [&](size_t first, size_t last, double x0, double x1) {
        const Chord c = chordOf(first, last, x0, x1);
        return c.outside <= tol + 1e-9 && c.uncovered <= tol + 1e-9; // the top matched within tol both ways
    };
    size_t i = 0;
    double s = ns ? sc.slabs[0].a : 0;
    bool havePrev = false; // the previous strip ended at s: its end point is this one's start
    glm::dvec2 prevEnd{0};
    while (i < ns) {
        const CoverScratch::Slab& first = sc.slabs[i];
        if (first.bot < 0) {
            ++i;
            havePrev = false;
            if (i < ns) s = sc.slabs[i].a;
            continue;
        }
        // Grow the strip from s. Thin slabs (a steep edge over less than `thin` of u, e.g. a vertical edge
        // tilted by rounding or a slight lean) do not count in the ranges and are never split: a rectangle
        // over one is within its width of the outline.
        double tmin = inf, tmax = -inf, bmin = inf, bmax = -inf;
        auto take = [&](double t, double b) {
            tmin = std::min(tmin, t), tmax = std::max(tmax, t), bmin = std::min(bmin, b), bmax = std::max(bmax, b);
        };
        // Sloped tops: the strip's top is the chord from the outline's top at s to its top at the strip's
        // end, and only the bottom keeps a band (the top never ends a strip inside a slab: it is linear there).
        auto fitsWith = [&](double t, double b) {
            return (slopedTops || std::max(tmax, t) - std::min(tmin, t) <= span + 1e-9) &&
                   std::max(bmax, b) - std::min(bmin, b) <= span + 1e-9;
        };
        size_t j = i;
        double cur = s, end = s;
        for (;;) {
            const CoverScratch::Slab& sl = sc.slabs[j];
            const bool isThin = sl.b - sl.a < thin;
            const double tS = ev.y(sl.top, cur), bS = ev.y(sl.bot, cur);
            const double tE = ev.y(sl.top, sl.b), bE = ev.y(sl.bot, sl.b);
            bool whole = isThin;
            if (!isThin) {
                if (!fitsWith(tS, bS)) {
                    end = cur; // a step at the slab boundary
                    break;
                }
                take(tS, bS);
                whole = fitsWith(tE, bE);
            }
            double uEnd = sl.b;
            if (!whole) {
                // Part of this slab: where the linear top or bottom leaves the allowed band.
                auto limit = [&](double v0, double v1, double lo, double hi) {
                    const double bound = v1 > v0 ? lo + span : hi - span;
                    if (v1 != v0) uEnd = std::min(uEnd, cur + (bound - v0) / (v1 - v0) * (sl.b - cur));
                };
                if (!slopedTops) limit(tS, tE, tmin, tmax);
                limit(bS, bE, bmin, bmax);
                uEnd = std::max(uEnd, cur);
                if (uEnd <= s) uEnd = std::min(sl.b, s + kEps); // always make progress
                if (sl.b - uEnd < 1e-6) whole = true;          // the band ends at the slab end (rounding)
            }
            // Sloped tops: a slab (or part) joins only while the chord from s still follows the outline's top
            // within the band; a strip of many slabs ends (bounds the checks on a fuzzed face).
            if (slopedTops && !isThin && cur > s &&
                (j - i >= kMaxChordSlabs || !chordFits(i, j, s, whole ? sl.b : uEnd))) {
                end = cur;
                break;
            }
            if (whole) {
                if (!isThin) take(tE, bE);
                cur = end = sl.b;
                if (j + 1 < ns && sc.slabs[j + 1].bot >= 0) {
                    ++j;
                    continue;
                }
                break;
            }
            take(ev.y(sl.top, uEnd), ev.y(sl.bot, uEnd));
            end = uEnd;
            break;
        }
        // The slab holding the end, seen from the left.
        size_t last = j;
        while (last > i && sc.slabs[last].a >= end) --last;

        // Footprint bend: interior slab boundaries must stay within the tolerance of the chord; otherwise
        // end the strip at an earlier slab boundary.
        // Strip ends on a thin slab take the footprint where the thin slab meets the rest of the strip
        // (the thin slab's lower edge is the steep edge itself, not the footprint).
        auto isThinSlab = [&](size_t k) { return sc.slabs[k].b - sc.slabs[k].a < thin; };
        auto footAtStart = [&]() {
            for (size_t k = i; k <= last; ++k)
                if (!isThinSlab(k)) return ev.p(sc.slabs[k].bot, std::max(s, sc.slabs[k].a));
            return ev.p(first.bot, s);
        };
        auto footAtEnd = [&]() {
            for (size_t k = last + 1; k-- > i;)
                if (!isThinSlab(k)) return ev.p(sc.slabs[k].bot, std::min(end, sc.slabs[k].b));
            return ev.p(sc.slabs[last].bot, end);
        };
        const glm::dvec2 pStart = havePrev ? prevEnd : footAtStart();
        while (last > i) {
            const glm::dvec2 pEnd = footAtEnd();
            bool bent = false;
            for (size_t k = i; k < last && !bent; ++k)
                bent = distanceToChord(ev.p(sc.slabs[k].bot, sc.slabs[k].b), pStart, pEnd) > tol;
            if (!bent && (!slopedTops || chordFits(i, last, s, end))) break;
            --last;
            end = sc.slabs[last].b;
        }
        // Ranges over the final [s, end].
        tmin = bmin = std::numeric_limits<double>::infinity();
        tmax = bmax = -tmin;
        double thinWidth = 0;
        for (int pass = 0; pass < 2 && !(tmin <= tmax); ++pass) // pass 1: a strip of thin slabs only
            for (size_t k = i; k <= last; ++k) {
                const CoverScratch::Slab& sl = sc.slabs[k];
                const double x0 = std::max(s, sl.a), x1 = std::min(end, sl.b);
                if (pass == 0 && sl.b - sl.a < thin) {
                    thinWidth = std::max(thinWidth, x1 - x0);
                    continue;
                }
                for (double x : {x0, x1}) {
                    const double t = ev.y(sl.top, x), b = ev.y(sl.bot, x);
                    tmin = std::min(tmin, t), tmax = std::max(tmax, t), bmin = std::min(bmin, b), bmax = std::max(bmax, b);
                }
            }
        const glm::dvec2 pEnd = footAtEnd();
        const double ybot = std::max(bmin, bmax - tol); // at most tol outside
        // The strip's top at s and at end: flat (min top + tol, clamped to the range), or the chord.
        double top0 = std::min(tmax, tmin + tol), top1 = top0, outsideTop = top0 - tmin;
        bool anyWide = false; // a strip of thin slabs only keeps the flat top (their corners are within
        for (size_t k = i; k <= last && !anyWide; ++k) // their width of the outline, steep edges between)
            anyWide = !isThinSlab(k);
        if (slopedTops && anyWide) {
            const Chord c = chordOf(i, last, s, end);
            top0 = std::max(c.y0, ybot), top1 = std::max(c.y1, ybot), outsideTop = c.outside;
        }
        const double ytop = std::max(top0, top1);
        if (end - s >= minWidth && ytop - ybot >= minHeight) {
            CoverStrip st{s, end, pStart, pEnd, ybot, ytop, 0.0, std::max({0.0, outsideTop, bmax - ybot, thinWidth})};
            st.top0 = top0, st.top1 = top1;
            for (size_t k = i; k <= last; ++k) {
                const CoverScratch::Slab& sl = sc.slabs[k];
                const double x0 = std::max(s, sl.a), x1 = std::min(end, sl.b);
                if (x1 <= x0) continue;
                const double c0 = lerpAt(top0, top1, (x0 - s) / (end - s)), c1 = lerpAt(top0, top1, (x1 - s) / (end - s));
                st.coveredArea += clippedArea(x0, x1, ev.y(sl.top, x0), ev.y(sl.top, x1), ev.y(sl.bot, x0), ev.y(sl.bot, x1), c0, c1, ybot);
            }
            for (size_t k = i; k < last; ++k)
                st.maxOutside = std::max(st.maxOutside, distanceToChord(ev.p(sc.slabs[k].bot, sc.slabs[k].b), pStart, pEnd));
            out.push_back(st);
        }
        havePrev = true; // a dropped strip still hands its end point on, so that neighbours meet
        prevEnd = pEnd;
        s = end;
        i = (end >= sc.slabs[last].b) ? last + 1 : last;
        if (i < ns && end < sc.slabs[i].a) { // cannot happen (slabs are contiguous); keep s inside slab i
            s = sc.slabs[i].a;
            havePrev = false;
        }
    }
    if (fromHighU) {
        for (size_t k = firstOut; k < out.size(); ++k) {
            CoverStrip& st = out[k];
            const double u0 = -st.u1, u1 = -st.u0;
            st.u0 = u0, st.u1 = u1;
            std::swap(st.p0, st.p1);
            std::swap(st.top0, st.top1);
        }
        std::reverse(out.begin() + std::ptrdiff_t(firstOut), out.end());
    }
    return coarsened;
}

} // namespace city::detail
