#include "city/wall_extractor.h"

#include "wall_cover.h"
#include "wall_extractor_stages.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

namespace city {

const char* discardReasonName(DiscardReason reason) {
    switch (reason) {
    case DiscardReason::NotVertical: return "not_vertical";
    case DiscardReason::NotRectangle: return "not_rectangle";
    case DiscardReason::Degenerate: return "degenerate";
    case DiscardReason::NonPlanar: return "non_planar";
    case DiscardReason::Duplicate: return "duplicate";
    case DiscardReason::InvalidNumbers: return "invalid_numbers";
    case DiscardReason::Sliver: return "sliver";
    case DiscardReason::RoofSurface: return "roof_surface";
    case DiscardReason::GroundSurface: return "ground_surface";
    case DiscardReason::Count: break;
    }
    return "unknown";
}

uint64_t ExtractResult::discardedTotal() const { return std::accumulate(discarded.begin(), discarded.end(), uint64_t(0)); }

using detail::Candidate;
using detail::CoverEdge;
using detail::CoverScratch;
using detail::CoverStrip;
using detail::PendingWall;

namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

uint64_t mix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

int64_t quantize(double v, double inverseStep) { return static_cast<int64_t>(std::floor(v * inverseStep + 0.5)); }

// Open-addressing table from a hash to a chain of item ids; the caller compares the items itself.
class HashIndex {
public:
    explicit HashIndex(size_t expected) { // at most `expected` items: filled to 2/3 at most
        size_t cap = 16;
        while (cap < expected + expected / 2) cap *= 2;
        slots_.assign(cap, Slot{});
        mask_ = cap - 1;
    }
    // Returns the slot's item for this hash (kNone if new) and the slot to update.
    uint32_t* find(uint64_t hash) {
        size_t i = size_t(hash) & mask_;
        for (;;) {
            Slot& s = slots_[i];
            if (s.item == kNone) {
                s.hash = hash;
                return &s.item;
            }
            if (s.hash == hash) return &s.item;
            i = (i + 1) & mask_;
        }
    }

private:
    struct Slot {
        uint64_t hash = 0;
        uint32_t item = kNone;
    };
    std::vector<Slot> slots_;
    size_t mask_ = 0;
};

// A vertical plane's horizontal frame: u runs along the wall (d), w across it (nh, outward).
struct Frame {
    glm::dvec3 origin{0};
    glm::dvec3 normal{0}; // unit 3D normal
    glm::dvec2 nh{0}, d{0}; // (x, z) unit vectors: outward normal and along-wall direction, nh = (-d.z, d.x)

    static Frame make(const glm::dvec3& origin, const glm::dvec3& n) {
        Frame f;
        f.origin = origin;
        f.normal = glm::normalize(n);
        f.nh = glm::normalize(glm::dvec2(n.x, n.z));
        f.d = glm::dvec2(f.nh.y, -f.nh.x);
        return f;
    }
    double u(const glm::dvec3& p) const { return (p.x - origin.x) * d.x + (p.z - origin.z) * d.y; }
    double dist(const glm::dvec3& p) const { return glm::dot(p - origin, normal); }
};

// Accumulates the (u, y) box, plane distances and the bottom corners of a candidate wall.
struct Box {
    double umin = std::numeric_limits<double>::infinity(), umax = -umin, ymin = umin, ymax = -umin;
    double wmin = umin, wmax = -umin;
    double smin = umin, smax = -umin, tmin = umin, tmax = -umin; // texture coordinates
    double signedArea = 0; // in (u, y), positive for faces counter-clockwise seen from outside

    void add(double u, double y, double w) {
        umin = std::min(umin, u), umax = std::max(umax, u);
        ymin = std::min(ymin, y), ymax = std::max(ymax, y);
        wmin = std::min(wmin, w), wmax = std::max(wmax, w);
    }
    void addUV(const glm::dvec2& t) {
        smin = std::min(smin, t.x), smax = std::max(smax, t.x);
        tmin = std::min(tmin, t.y), tmax = std::max(tmax, t.y);
    }
    double width() const { return umax - umin; }
    double height() const { return ymax - ymin; }
    bool planar(double tol) const { return (wmax - wmin) * 0.5 <= tol; }
    bool onBoundary(double u, double y, double tol) const {
        return std::min({u - umin, umax - u, y - ymin, ymax - y}) <= tol;
    }
    // The covered area equals the box within a strip of about tol/2 along the perimeter.
    bool filled(double tol) const {
        double w = width(), h = height();
        return w > tol && h > tol && std::abs(signedArea - w * h) <= tol * (w + h);
    }
};

// Tracks the input corners nearest to the box's bottom-left and bottom-right corners (after the box is known).
struct BottomCorners {
    double bestL = std::numeric_limits<double>::infinity(), bestR = bestL;
    glm::dvec3 left{0}, right{0};
    void add(const Box& b, double u, const glm::dvec3& p) {
        double dy = p.y - b.ymin;
        double dl = (u - b.umin) * (u - b.umin) + dy * dy, dr = (u - b.umax) * (u - b.umax) + dy * dy;
        if (dl < bestL) bestL = dl, left = p;
        if (dr < bestR) bestR = dr, right = p;
    }
};

void discard(ExtractResult& result, DiscardReason reason, uint64_t n = 1) { result.discarded[size_t(reason)] += n; }

double addWallArea(WallCoverage& cov, const Wall& w) {
    const double a = glm::length(w.p1 - w.p0) * (w.ymax - w.ymin - 0.5 * std::abs(w.topDrop)); // a trapezoid
    cov.segmentArea += a;
    return a;
}

enum class FaceClass : uint8_t { Invalid, Collapsed, Sliver, NotVertical, NonPlanar, Rectangle, Candidate };

// One input face, reduced to its distinct corners, with its Newell normal.
struct FaceGeometry {
    std::vector<uint32_t> vertex; // distinct corner vertex ids (consecutive repeats removed)
    std::vector<uint32_t> corner; // the corner index (into cornerVertex/cornerUV) of each
    glm::dvec3 normal{0};         // Newell normal, length = 2 * area
};

// `flip`: the face belongs to an inside-out building; its corners are taken in reverse order.
FaceClass analyzeFace(const InputScene& scene, const InputFace& face, const ExtractOptions& opt, const detail::ExtractLimits& lim,
                      bool flip, FaceGeometry& g) {
    g.vertex.clear();
    g.corner.clear();
    const size_t end = size_t(face.firstCorner) + face.cornerCount;
    if (end > scene.cornerVertex.size() || (scene.hasUVs() && end > scene.cornerUV.size())) return FaceClass::Invalid;
    for (size_t c = face.firstCorner; c < end; ++c) {
        const uint32_t v = scene.cornerVertex[c];
        if (v >= scene.vertices.size()) return FaceClass::Invalid;
        const glm::dvec3& p = scene.vertices[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return FaceClass::Invalid;
        if (scene.hasUVs() && (!std::isfinite(scene.cornerUV[c].x) || !std::isfinite(scene.cornerUV[c].y)))
            return FaceClass::Invalid;
        if (!g.vertex.empty() && (g.vertex.back() == v || scene.vertices[g.vertex.back()] == p)) continue;
        g.vertex.push_back(v);
        g.corner.push_back(uint32_t(c));
    }
    while (g.vertex.size() > 1 &&
           (g.vertex.back() == g.vertex.front() || scene.vertices[g.vertex.back()] == scene.vertices[g.vertex.front()])) {
        g.vertex.pop_back();
        g.corner.pop_back();
    }
    const size_t n = g.vertex.size();
    if (n < 3) return FaceClass::Collapsed;
    if (flip) {
        std::reverse(g.vertex.begin(), g.vertex.end());
        std::reverse(g.corner.begin(), g.corner.end());
    }

    // Relative to the first corner: exact enough at UTM magnitudes.
    const glm::dvec3 o = scene.vertices[g.vertex[0]];
    glm::dvec3 N(0);
    double longest = 0;
    for (size_t k = 0; k < n; ++k) {
        const glm::dvec3 a = scene.vertices[g.vertex[k]] - o, b = scene.vertices[g.vertex[(k + 1) % n]] - o;
        N += glm::cross(a, b);
        longest = std::max(longest, glm::length(b - a));
    }
    g.normal = N;
    const double len = glm::length(N), area = 0.5 * len;
    if (area < opt.degenerateArea || len / longest < opt.sliverAltitude) return FaceClass::Sliver;
    if (std::abs(N.y) > lim.sinLean * len) return FaceClass::NotVertical;
    // Leaning: only as a group, unless the input says it is a wall.
    if (std::abs(N.y) > opt.verticalTolerance * len && face.surface != SurfaceKind::Wall) return FaceClass::Candidate;

    const Frame f = Frame::make(o, N);
    Box box;
    for (size_t k = 0; k < n; ++k) {
        const glm::dvec3& p = scene.vertices[g.vertex[k]];
        box.add(f.u(p), p.y, f.dist(p));
    }
    if (!box.planar(opt.planarTolerance)) return box.planar(0.5 * lim.plane) ? FaceClass::Candidate : FaceClass::NonPlanar;
    for (size_t k = 0; k < n; ++k) {
        const glm::dvec3& p = scene.vertices[g.vertex[k]];
        const glm::dvec3& q = scene.vertices[g.vertex[(k + 1) % n]];
        const double up = f.u(p), uq = f.u(q);
        box.signedArea += 0.5 * (up * (q.y - o.y) - uq * (p.y - o.y));
        if (!box.onBoundary(up, p.y, opt.rectangleTolerance)) return FaceClass::Candidate;
    }
    return box.filled(opt.rectangleTolerance) ? FaceClass::Rectangle : FaceClass::Candidate;
}

void setRepeats(Wall& w, const Box& box, bool haveUVs, const ExtractOptions& opt) {
    const double width = glm::length(w.p1 - w.p0), height = w.ymax - w.ymin;
    if (haveUVs && (box.smax - box.smin > 1e-12 || box.tmax - box.tmin > 1e-12)) {
        w.sRepeat = box.smax - box.smin;
        w.tRepeat = box.tmax - box.tmin;
    } else {
        w.sRepeat = width / opt.textureMetres;
        w.tRepeat = height / opt.textureMetres;
    }
}

// A wall from the faces' corners: box and bottom corners computed in the frame.
template <class ForEachCorner>
Wall makeWall(const Frame& f, const ForEachCorner& forEachCorner, const InputScene& scene, const ExtractOptions& opt) {
    Box box;
    forEachCorner([&](const glm::dvec3& p, uint32_t corner) {
        box.add(f.u(p), p.y, 0.0);
        if (scene.hasUVs()) box.addUV(scene.cornerUV[corner]);
    });
    BottomCorners bottom;
    forEachCorner([&](const glm::dvec3& p, uint32_t) { bottom.add(box, f.u(p), p); });
    Wall w;
    w.p0 = glm::dvec2(bottom.left.x, bottom.left.z);
    w.p1 = glm::dvec2(bottom.right.x, bottom.right.z);
    w.ymin = box.ymin;
    w.ymax = box.ymax;
    setRepeats(w, box, scene.hasUVs(), opt);
    return w;
}

struct EdgeEntry {
    uint64_t key;
    uint32_t candidate;
};

// Stable LSD radix sort by key (16 bits a pass, only as many passes as the largest key needs): the edge
// lists of triangulated cities hold millions of entries, and entries come in candidate order, which the
// stable sort keeps within equal keys.
void radixSortEdges(std::vector<EdgeEntry>& v) {
    uint64_t maxKey = 0;
    for (const EdgeEntry& e : v) maxKey = std::max(maxKey, e.key);
    std::vector<EdgeEntry> tmp(v.size());
    std::vector<size_t> count(size_t(1) << 16);
    for (int shift = 0; shift < 64 && (maxKey >> shift) != 0; shift += 16) {
        std::fill(count.begin(), count.end(), size_t(0));
        for (const EdgeEntry& e : v) ++count[(e.key >> shift) & 0xFFFF];
        size_t sum = 0;
        for (size_t& c : count) {
            const size_t n = c;
            c = sum;
            sum += n;
        }
        for (const EdgeEntry& e : v) tmp[count[(e.key >> shift) & 0xFFFF]++] = e;
        v.swap(tmp);
    }
}

// Rectangle test of a vertex loop with normal N (same as analyzeFace's last step).
bool loopIsRectangle(const InputScene& scene, const uint32_t* loop, size_t n, const glm::dvec3& N, const ExtractOptions& opt) {
    const glm::dvec3 o = scene.vertices[loop[0]];
    const Frame f = Frame::make(o, N);
    Box box;
    for (size_t k = 0; k < n; ++k) {
        const glm::dvec3& p = scene.vertices[loop[k]];
        box.add(f.u(p), p.y, f.dist(p));
    }
    if (!box.planar(opt.planarTolerance)) return false;
    for (size_t k = 0; k < n; ++k) {
        const glm::dvec3& p = scene.vertices[loop[k]];
        const glm::dvec3& q = scene.vertices[loop[(k + 1) % n]];
        const double up = f.u(p), uq = f.u(q);
        box.signedArea += 0.5 * (up * (q.y - o.y) - uq * (p.y - o.y));
        if (!box.onBoundary(up, p.y, opt.rectangleTolerance)) return false;
    }
    return box.filled(opt.rectangleTolerance);
}

// Two triangles sharing an edge with consistent winding, as one quad loop (vertex ids and corner ids).
bool pairAsQuad(const InputScene& scene, const FaceGeometry& t1, const FaceGeometry& t2, FaceGeometry& quad) {
    if (t1.vertex.size() != 3 || t2.vertex.size() != 3) return false;
    auto same = [&](uint32_t a, uint32_t b) { return a == b || scene.vertices[a] == scene.vertices[b]; };
    for (int k = 0; k < 3; ++k) {
        const uint32_t x = t1.vertex[size_t(k)], y = t1.vertex[size_t(k + 1) % 3], z = t1.vertex[size_t(k + 2) % 3];
        for (int m = 0; m < 3; ++m) {
            // t2 must hold the edge y -> x (opposite direction: consistent winding).
            if (!same(t2.vertex[size_t(m)], y) || !same(t2.vertex[size_t(m + 1) % 3], x)) continue;
            const size_t w = size_t(m + 2) % 3;
            if (same(t2.vertex[w], z)) return false;
            quad.vertex = {x, t2.vertex[w], y, z};
            quad.corner = {t1.corner[size_t(k)], t2.corner[w], t1.corner[size_t(k + 1) % 3], t1.corner[size_t(k + 2) % 3]};
            quad.normal = t1.normal + t2.normal;
            return true;
        }
    }
    return false;
}

} // namespace

namespace detail {

// Closed buildings (vector area ~ 0) with a negative signed volume are inside out.
std::vector<uint8_t> insideOutBuildings(const InputScene& scene, const ExtractOptions& opt, uint64_t& flipped) {
    flipped = 0;
    uint32_t buildings = scene.buildingCount;
    for (const InputFace& f : scene.faces) buildings = std::max(buildings, f.building + 1);
    std::vector<uint8_t> flip(buildings, 0);
    if (!opt.fixInsideOut || buildings == 0) return flip;
    struct Acc {
        glm::dvec3 ref{0};
        bool haveRef = false;
        double volume = 0, absArea = 0;
        glm::dvec3 vecArea{0}, absAxes{0}; // sum of vector areas, and of their absolute components
    };
    std::vector<Acc> acc(buildings);
    const auto finite = [](const glm::dvec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
    for (const InputFace& f : scene.faces) {
        const size_t end = size_t(f.firstCorner) + f.cornerCount;
        if (f.cornerCount < 3 || end > scene.cornerVertex.size()) continue;
        bool ok = true;
        for (size_t c = f.firstCorner; c < end && ok; ++c)
            ok = scene.cornerVertex[c] < scene.vertices.size() && finite(scene.vertices[scene.cornerVertex[c]]);
        if (!ok) continue;
        Acc& a = acc[f.building];
        const glm::dvec3& first = scene.vertices[scene.cornerVertex[f.firstCorner]];
        if (!a.haveRef) a.ref = first, a.haveRef = true;
        const glm::dvec3 p0 = first - a.ref;
        glm::dvec3 n(0);
        double vol = 0;
        for (size_t c = f.firstCorner + 1; c + 1 < end; ++c) {
            const glm::dvec3 p1 = scene.vertices[scene.cornerVertex[c]] - a.ref;
            const glm::dvec3 p2 = scene.vertices[scene.cornerVertex[c + 1]] - a.ref;
            n += glm::cross(p1 - p0, p2 - p0);
            vol += glm::dot(p0, glm::cross(p1, p2));
        }
        a.vecArea += 0.5 * n;
        a.absAxes += 0.5 * glm::abs(n);
        a.absArea += 0.5 * glm::length(n);
        a.volume += vol / 6.0;
    }
    for (uint32_t b = 0; b < buildings; ++b) {
        const Acc& a = acc[b];
        // Closed: the vector areas cancel (within closedTolerance) and the surface faces every axis both ways
        // (a tube or a lone wall cancels too, but has nothing facing up or down). Then the sign of the
        // volume is meaningful; ignore a volume that is only rounding.
        const bool faces3 = std::min({a.absAxes.x, a.absAxes.y, a.absAxes.z}) > 1e-3 * a.absArea;
        const bool closed = a.absArea > 0 && faces3 && glm::length(a.vecArea) <= opt.closedTolerance * a.absArea;
        if (closed && a.volume < -1e-6 * a.absArea * std::sqrt(a.absArea)) {
            flip[b] = 1;
            ++flipped;
        }
    }
    return flip;
}

ExtractLimits ExtractLimits::of(const ExtractOptions& opt) {
    const double planeTol = opt.planeTolerance >= 0 ? opt.planeTolerance : opt.wallTolerance;
    const double angle = std::clamp(opt.angleTolerance, 0.0, 89.0) * 3.14159265358979323846 / 180.0;
    return {std::max(opt.verticalTolerance, std::sin(angle)), std::cos(angle), planeTol};
}

ClassifiedFaces classifyFaces(const InputScene& scene, const ExtractOptions& opt, const std::vector<uint8_t>& flip,
                              ExtractResult& result) {
    const ExtractLimits lim = ExtractLimits::of(opt);
    WallCoverage& cov = result.coverage;
    ClassifiedFaces out;
    std::vector<PendingWall>& single = out.single;
    single.reserve(scene.faces.size());
    FaceGeometry g, g2, quad;
    auto faceArea = [&](const FaceGeometry& fg, FaceClass cls) {
        if (cls == FaceClass::Invalid || cls == FaceClass::Collapsed || cls == FaceClass::Sliver) return;
        const double len = glm::length(fg.normal);
        if (std::abs(fg.normal.y) <= opt.verticalTolerance * len) cov.inputWallArea += 0.5 * len;
        else if (std::abs(fg.normal.y) <= lim.sinLean * len) cov.inputLeaningArea += 0.5 * len;
    };
    auto emitSingle = [&](const FaceGeometry& fg, uint32_t faceIndex, uint32_t faceCount) {
        const Frame f = Frame::make(scene.vertices[fg.vertex[0]], fg.normal);
        Wall w = makeWall(
            f,
            [&](auto&& fn) {
                for (size_t k = 0; k < fg.vertex.size(); ++k) fn(scene.vertices[fg.vertex[k]], fg.corner[k]);
            },
            scene, opt);
        const InputFace& face = scene.faces[faceIndex];
        w.sourceTexture = face.texture;
        w.building = face.building;
        w.sourceFaceCount = faceCount;
        single.push_back({w, faceIndex});
    };
    // The lean up to which a face counts as vertical: the vertical tolerance, or for a face the input calls
    // a wall, the angle tolerance.
    const auto verticalLimit = [&](const InputFace& face) {
        return face.surface == SurfaceKind::Wall ? lim.sinLean : opt.verticalTolerance;
    };
    for (uint32_t i = 0; i < scene.faces.size(); ++i) {
        const InputFace& face = scene.faces[i];
        if (face.surface == SurfaceKind::Roof || face.surface == SurfaceKind::Ground) {
            discard(result, face.surface == SurfaceKind::Roof ? DiscardReason::RoofSurface : DiscardReason::GroundSurface);
            continue;
        }
        const bool flipped = face.building < flip.size() && flip[face.building];
        const FaceClass cls = analyzeFace(scene, face, opt, lim, flipped, g);
        faceArea(g, cls);
        switch (cls) {
        case FaceClass::Invalid: discard(result, DiscardReason::InvalidNumbers); break;
        case FaceClass::Collapsed: discard(result, DiscardReason::Degenerate); break;
        case FaceClass::NotVertical: discard(result, DiscardReason::NotVertical); break;
        case FaceClass::NonPlanar: discard(result, DiscardReason::NonPlanar); break;
        case FaceClass::Rectangle: emitSingle(g, i, 1); break;
        case FaceClass::Sliver:
        case FaceClass::Candidate:
            if (cls == FaceClass::Candidate && g.vertex.size() == 3 && i + 1 < scene.faces.size() &&
                scene.faces[i + 1].building == face.building && scene.faces[i + 1].texture == face.texture &&
                scene.faces[i + 1].surface == face.surface &&
                std::abs(g.normal.y) <= verticalLimit(face) * glm::length(g.normal)) {
                // Fast path: the next face completes a rectangle (the usual triangulated quad).
                const InputFace& next = scene.faces[i + 1];
                const bool nextFlipped = next.building < flip.size() && flip[next.building];
                const FaceClass cls2 = analyzeFace(scene, next, opt, lim, nextFlipped, g2);
                if (cls2 == FaceClass::Candidate && glm::dot(g.normal, g2.normal) > 0 && pairAsQuad(scene, g, g2, quad) &&
                    std::abs(quad.normal.y) <= verticalLimit(face) * glm::length(quad.normal) &&
                    loopIsRectangle(scene, quad.vertex.data(), 4, quad.normal, opt)) {
                    faceArea(g2, cls2);
                    emitSingle(quad, i, 2);
                    ++result.mergedTrianglePairs;
                    ++result.mergedGroups;
                    ++i;
                    break;
                }
            }
            if (!opt.mergeCoplanarFaces) {
                discard(result, cls == FaceClass::Sliver ? DiscardReason::Sliver : DiscardReason::NotRectangle);
                break;
            }
            out.candidates.push_back({i, uint32_t(out.vertices.size()), uint32_t(g.vertex.size()), cls == FaceClass::Sliver,
                                      false, cls == FaceClass::Sliver ? glm::dvec3(0) : g.normal});
            out.vertices.insert(out.vertices.end(), g.vertex.begin(), g.vertex.end());
            out.corners.insert(out.corners.end(), g.corner.begin(), g.corner.end());
            break;
        }
    }
    for (const PendingWall& p : single) cov.coveredArea += addWallArea(cov, p.wall);
    return out;
}

std::vector<uint32_t> weldCorners(const InputScene& scene, double weldTolerance, std::vector<uint32_t>& vertices) {
    const double inv = 1.0 / weldTolerance;
    const auto key = [inv](const glm::dvec3& p) {
        return std::array<int64_t, 3>{quantize(p.x, inv), quantize(p.y, inv), quantize(p.z, inv)};
    };
    std::vector<uint32_t> weldOf(scene.vertices.size(), kNone);
    std::vector<uint32_t> weldVertex; // welded id -> a representative input vertex
    size_t distinct = 0; // input vertices among the corners: the most welded ids there can be (a corner is
                         // shared by several faces, so far fewer than the corners: a smaller table)
    {
        std::vector<uint8_t> seen(scene.vertices.size(), 0);
        for (uint32_t v : vertices) {
            distinct += !seen[v];
            seen[v] = 1;
        }
    }
    weldVertex.reserve(distinct);
    HashIndex weldIndex(distinct);
    for (uint32_t& v : vertices) {
        if (weldOf[v] == kNone) {
            const glm::dvec3& p = scene.vertices[v];
            const std::array<int64_t, 3> k = key(p);
            uint64_t h = mix64(mix64(mix64(uint64_t(k[0])) ^ uint64_t(k[1])) ^ uint64_t(k[2]));
            for (;;) { // resolve hash collisions by rehashing (rare)
                uint32_t* slot = weldIndex.find(h);
                if (*slot == kNone) {
                    *slot = uint32_t(weldVertex.size());
                    weldVertex.push_back(v);
                }
                if (key(scene.vertices[weldVertex[*slot]]) == k) { // the welded id's key: its first vertex's
                    weldOf[v] = *slot;
                    break;
                }
                h = mix64(h + 1);
            }
        }
        v = weldOf[v];
    }
    return weldVertex;
}

void markCopies(const InputScene& scene, const ExtractOptions& opt, const std::vector<uint32_t>& vertices,
                std::vector<Candidate>& candidates, ExtractResult& result) {
    std::vector<std::pair<uint64_t, uint32_t>> sig;
    std::vector<uint32_t> sa, sb;
    auto sorted = [&](const Candidate& cd, std::vector<uint32_t>& out) {
        out.assign(vertices.begin() + cd.firstVertex, vertices.begin() + cd.firstVertex + cd.vertexCount);
        std::sort(out.begin(), out.end());
    };
    for (uint32_t c = 0; c < candidates.size(); ++c) {
        if (candidates[c].sliver) continue;
        sorted(candidates[c], sa);
        uint64_t h = mix64(sa.size());
        for (uint32_t id : sa) h = mix64(h ^ id);
        sig.push_back({h, c});
    }
    std::sort(sig.begin(), sig.end());
    for (size_t x = 0; x < sig.size();) {
        size_t y = x + 1;
        while (y < sig.size() && sig[y].first == sig[x].first) ++y;
        for (size_t m = x + 1; m < y; ++m) {
            Candidate& later = candidates[sig[m].second];
            sorted(later, sb);
            for (size_t e = x; e < m; ++e) {
                const Candidate& earlier = candidates[sig[e].second];
                if (earlier.duplicate) continue;
                sorted(earlier, sa);
                if (sa != sb) continue;
                const bool sameWinding = glm::dot(earlier.normal, later.normal) > 0;
                const bool sameBuilding = scene.faces[earlier.face].building == scene.faces[later.face].building;
                if (sameWinding || (sameBuilding && opt.reversedCopyInBuildingIsDuplicate)) {
                    later.duplicate = true;
                    break;
                }
            }
        }
        x = y;
    }
    for (const Candidate& cd : candidates)
        if (cd.duplicate) discard(result, DiscardReason::Duplicate);
}

FaceGroups groupFaces(const InputScene& scene, const ExtractOptions& opt, const ClassifiedFaces& faces,
                      const std::vector<uint32_t>& weldVertex, ExtractResult& result) {
    const ExtractLimits lim = ExtractLimits::of(opt);
    const std::vector<Candidate>& candidates = faces.candidates;
    const std::vector<uint32_t>& candidateVertices = faces.vertices;
    auto weldPos = [&](uint32_t w) -> const glm::dvec3& { return scene.vertices[weldVertex[w]]; };

    // Edges between welded corners and the adjacency between faces sharing one.
    std::vector<EdgeEntry> edges;
    edges.reserve(candidateVertices.size());
    for (uint32_t c = 0; c < candidates.size(); ++c) {
        const Candidate& cd = candidates[c];
        if (cd.duplicate) continue;
        for (uint32_t k = 0; k < cd.vertexCount; ++k) {
            uint32_t a = candidateVertices[cd.firstVertex + k];
            uint32_t b = candidateVertices[cd.firstVertex + (k + 1) % cd.vertexCount];
            if (a == b) continue;
            if (a > b) std::swap(a, b);
            edges.push_back({uint64_t(a) << 32 | b, c});
        }
    }
    radixSortEdges(edges); // by key, candidates in order within a key
    FaceGroups out;
    std::vector<uint32_t> adjStart(candidates.size() + 1, 0), adj;
    for (int pass = 0; pass < 2; ++pass) {
        std::vector<uint32_t> fill;
        if (pass == 1) {
            std::partial_sum(adjStart.begin(), adjStart.end(), adjStart.begin());
            adj.resize(adjStart.back());
            fill.assign(adjStart.begin(), adjStart.end() - 1);
        }
        for (size_t i = 0; i < edges.size();) {
            size_t j = i + 1;
            while (j < edges.size() && edges[j].key == edges[i].key) ++j;
            // An edge shared by many faces (junk, or a fuzzed file) links them in a chain, not all pairs:
            // the adjacency stays linear in the input.
            const bool chain = j - i > 8;
            for (size_t x = i; x < j; ++x)
                for (size_t y = x + 1; y < (chain ? std::min(j, x + 2) : j); ++y) {
                    const uint32_t a = edges[x].candidate, b = edges[y].candidate;
                    if (a == b) continue;
                    if (pass == 0) {
                        ++adjStart[a + 1], ++adjStart[b + 1];
                        ++out.adjacentPairs;
                    } else {
                        adj[fill[a]++] = b;
                        adj[fill[b]++] = a;
                    }
                }
            i = j;
        }
    }
    edges = {};

    // Region growing from each face in input order: the running vertical plane of the group.
    std::vector<uint8_t> assigned(candidates.size(), 0);
    std::vector<uint32_t>& members = out.members;
    members.reserve(candidates.size());
    const double halfPlane = 0.5 * lim.plane;
    struct Plane {
        glm::dvec2 n{0};      // sum of horizontal Newell normals
        glm::dvec2 centre{0}; // sum of area * centroid
        double area = 0;
        glm::dvec2 unit() const { return glm::normalize(n); }
        glm::dvec2 c() const { return centre / area; }
    };
    auto addToPlane = [&](Plane& pl, const Candidate& cd) {
        if (cd.sliver) return;
        const double a = 0.5 * glm::length(cd.normal);
        glm::dvec2 mean(0);
        for (uint32_t k = 0; k < cd.vertexCount; ++k) {
            const glm::dvec3& p = weldPos(candidateVertices[cd.firstVertex + k]);
            mean += glm::dvec2(p.x, p.z);
        }
        mean /= double(cd.vertexCount);
        pl.n += glm::dvec2(cd.normal.x, cd.normal.z);
        pl.centre += a * mean;
        pl.area += a;
    };
    auto withinPlane = [&](const Plane& pl, const Candidate& cd) {
        const glm::dvec2 n = pl.unit(), c = pl.c();
        for (uint32_t k = 0; k < cd.vertexCount; ++k) {
            const glm::dvec3& p = weldPos(candidateVertices[cd.firstVertex + k]);
            if (std::abs(glm::dot(glm::dvec2(p.x, p.z) - c, n)) > halfPlane) return false;
        }
        return true;
    };
    for (uint32_t seed = 0; seed < candidates.size(); ++seed) {
        const Candidate& sc = candidates[seed];
        if (sc.sliver || sc.duplicate || assigned[seed]) continue;
        assigned[seed] = 1;
        Plane plane;
        addToPlane(plane, sc);
        if (!withinPlane(plane, sc)) { // leans (or bends) more than the tolerance allows
            discard(result, DiscardReason::NonPlanar);
            continue;
        }
        const uint32_t building = scene.faces[sc.face].building;
        const int32_t texture = scene.faces[sc.face].texture;
        const size_t first = members.size();
        members.push_back(seed);
        for (size_t q = first; q < members.size(); ++q) { // the members are the breadth-first queue
            const uint32_t m = members[q];
            for (uint32_t a = adjStart[m]; a < adjStart[m + 1]; ++a) {
                const uint32_t nb = adj[a];
                if (assigned[nb]) continue;
                const Candidate& cd = candidates[nb];
                // One building, one material: a texture change (shop storey / facade) is a wall boundary.
                if (scene.faces[cd.face].building != building || scene.faces[cd.face].texture != texture) continue;
                if (!cd.sliver) {
                    const glm::dvec2 nh(cd.normal.x, cd.normal.z);
                    const double l = glm::length(nh);
                    if (!(l > 0) || glm::dot(nh / l, plane.unit()) < lim.cosAngle) continue;
                }
                if (!withinPlane(plane, cd)) continue;
                assigned[nb] = 1;
                members.push_back(nb);
                addToPlane(plane, cd);
            }
        }
        out.groups.push_back({seed, uint32_t(first), uint32_t(members.size() - first), plane.unit(), plane.c()});
    }
    for (uint32_t c = 0; c < candidates.size(); ++c)
        if (!assigned[c] && !candidates[c].duplicate) discard(result, DiscardReason::Sliver); // slivers no group took
    return out;
}

std::vector<PendingWall> coverGroups(const InputScene& scene, const ExtractOptions& opt, const ClassifiedFaces& faces,
                                     const std::vector<uint32_t>& weldVertex, const FaceGroups& groups,
                                     ExtractResult& result) {
    const std::vector<Candidate>& candidates = faces.candidates;
    const std::vector<uint32_t>& candidateVertices = faces.vertices;
    auto weldPos = [&](uint32_t w) -> const glm::dvec3& { return scene.vertices[weldVertex[w]]; };
    WallCoverage& cov = result.coverage;
    std::vector<PendingWall> grouped;
    std::vector<CoverEdge> coverEdges;
    std::vector<CoverStrip> strips;
    CoverScratch scratch;
    for (const FaceGroup& group : groups.groups) {
        const Candidate& sc = candidates[group.seed];
        const uint32_t* members = groups.members.data() + group.firstMember;
        // The group's frame: u along the wall, outline edges (used an odd number of times).
        const glm::dvec2 nh = group.normal, centre = group.centre;
        const glm::dvec2 d(nh.y, -nh.x);
        coverEdges.clear();
        double smin = std::numeric_limits<double>::infinity(), smax = -smin, tmin = smin, tmax = -smin;
        double umin = smin, umax = -smin, ymin = smin, ymax = -smin;
        uint32_t solid = 0, slivers = 0, triangles = 0;
        for (uint32_t mi = 0; mi < group.memberCount; ++mi) {
            const Candidate& cd = candidates[members[mi]];
            solid += !cd.sliver;
            slivers += cd.sliver;
            triangles += (!cd.sliver && cd.vertexCount == 3);
            for (uint32_t k = 0; k < cd.vertexCount; ++k) {
                const uint32_t a = candidateVertices[cd.firstVertex + k];
                const uint32_t b = candidateVertices[cd.firstVertex + (k + 1) % cd.vertexCount];
                const glm::dvec3& p = weldPos(a);
                const double u = glm::dot(glm::dvec2(p.x, p.z) - centre, d);
                umin = std::min(umin, u), umax = std::max(umax, u), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
                if (scene.hasUVs()) {
                    const glm::dvec2& t = scene.cornerUV[faces.corners[cd.firstVertex + k]];
                    smin = std::min(smin, t.x), smax = std::max(smax, t.x), tmin = std::min(tmin, t.y), tmax = std::max(tmax, t.y);
                }
                if (a == b) continue;
                const glm::dvec3& q = weldPos(b);
                coverEdges.push_back({u, p.y, glm::dot(glm::dvec2(q.x, q.z) - centre, d), q.y, glm::dvec2(p.x, p.z),
                                      glm::dvec2(q.x, q.z), mi});
            }
        }
        // Lay strips out from the same world end for both faces of a back-to-back wall.
        const bool fromHighU = std::abs(d.x) >= std::abs(d.y) ? d.x < 0 : d.y < 0;
        strips.clear();
        if (coverFace(coverEdges, opt.wallTolerance,
                      opt.uncoveredTolerance >= 0 ? opt.uncoveredTolerance : 4.0 * opt.wallTolerance, 1e-6,
                      opt.minCoverHeight, fromHighU, opt.maxCoverRectangles, scratch, strips, opt.slopedTops))
            ++cov.coarsenedFaces;
        if (strips.empty()) {
            for (uint32_t mi = 0; mi < group.memberCount; ++mi)
                discard(result, candidates[members[mi]].sliver ? DiscardReason::Sliver : DiscardReason::NotRectangle);
            continue;
        }
        const InputFace& firstFace = scene.faces[sc.face];
        const bool uv = scene.hasUVs() && (smax - smin > 1e-12 || tmax - tmin > 1e-12);
        for (size_t k = 0; k < strips.size(); ++k) {
            const CoverStrip& st = strips[k];
            Wall w;
            w.p0 = st.p0;
            w.p1 = st.p1;
            w.ymin = st.ybot;
            w.ymax = st.ytop;
            w.topDrop = st.top0 - st.top1;
            const double width = glm::length(w.p1 - w.p0), height = w.ymax - w.ymin;
            if (uv) {
                w.sRepeat = (smax - smin) * (umax > umin ? (st.u1 - st.u0) / (umax - umin) : 1.0);
                w.tRepeat = (tmax - tmin) * (ymax > ymin ? height / (ymax - ymin) : 1.0);
            } else {
                w.sRepeat = width / opt.textureMetres;
                w.tRepeat = height / opt.textureMetres;
            }
            w.sourceTexture = firstFace.texture;
            w.building = firstFace.building;
            w.sourceFaceCount = k == 0 ? group.memberCount : 0u;
            addWallArea(cov, w);
            cov.coveredArea += st.coveredArea;
            cov.outsideArea += std::max(0.0, (st.u1 - st.u0) * (height - 0.5 * std::abs(w.topDrop)) - st.coveredArea);
            cov.maxOutside = std::max(cov.maxOutside, st.maxOutside);
            grouped.push_back({w, sc.face});
        }
        result.absorbedSlivers += slivers;
        ++cov.coveredFaces;
        cov.coverRectangles += strips.size();
        if (solid > 1) ++result.mergedGroups;
        if (solid == 2 && triangles == 2 && strips.size() == 1) ++result.mergedTrianglePairs;
    }
    return grouped;
}

void mergeWalls(const std::vector<PendingWall>& single, const std::vector<PendingWall>& grouped,
                const ExtractOptions& opt, ExtractResult& result) {
    WallCoverage& cov = result.coverage;
    const size_t total = single.size() + grouped.size();
    result.walls.reserve(result.walls.size() + total);
    const double invTol = 1.0 / opt.rectangleTolerance;
    struct WallKey {
        std::array<int64_t, 7> q;
        bool reversed;
    };
    // Bottom edge (ends in order) and heights, rounded; computed again for a kept wall when a new one meets
    // it in the table (rarely: a copy or a hash collision) rather than stored for every wall.
    const auto keyOf = [invTol](const Wall& w) {
        std::array<int64_t, 2> a{quantize(w.p0.x, invTol), quantize(w.p0.y, invTol)};
        std::array<int64_t, 2> b{quantize(w.p1.x, invTol), quantize(w.p1.y, invTol)};
        const bool reversed = b < a;
        if (reversed) std::swap(a, b);
        // A sloped top's drop runs from p0 to p1: a reversed copy's drop has the other sign.
        const int64_t drop = quantize(reversed ? -w.topDrop : w.topDrop, invTol);
        return WallKey{{a[0], a[1], b[0], b[1], quantize(w.ymin, invTol), quantize(w.ymax, invTol), drop}, reversed};
    };
    std::vector<uint32_t> nextSame; // chain of kept walls with the same hash
    nextSame.reserve(total);
    HashIndex wallIndex(total);
    const size_t base = result.walls.size(); // nextSame[k] belongs to result.walls[base + k]
    auto accept = [&](const Wall& w) {
        const WallKey key = keyOf(w);
        uint64_t h = 0;
        for (int64_t v : key.q) h = mix64(h ^ uint64_t(v));
        uint32_t* slot = wallIndex.find(h);
        for (uint32_t other = *slot; other != kNone; other = nextSame[other]) {
            const Wall& kept = result.walls[base + other];
            const WallKey keptKey = keyOf(kept);
            if (keptKey.q != key.q) continue;
            const bool sameFacing = keptKey.reversed == key.reversed;
            if (sameFacing || (opt.reversedCopyInBuildingIsDuplicate && kept.building == w.building)) {
                discard(result, DiscardReason::Duplicate, w.sourceFaceCount);
                const double area = glm::length(w.p1 - w.p0) * (w.ymax - w.ymin);
                cov.segmentArea -= area;
                cov.coveredArea -= area; // a duplicate wall represents nothing new
                return;
            }
        }
        nextSame.push_back(*slot); // a hash collision only lengthens the chain; keys are compared exactly
        *slot = uint32_t(nextSame.size() - 1);
        result.walls.push_back(w);
        result.keptFaces += w.sourceFaceCount;
    };
    size_t si = 0, gi = 0;
    while (si < single.size() || gi < grouped.size()) {
        if (gi == grouped.size() || (si < single.size() && single[si].firstFace < grouped[gi].firstFace))
            accept(single[si++].wall);
        else
            accept(grouped[gi++].wall);
    }
}

} // namespace detail

ExtractResult extractWalls(const InputScene& scene, const ExtractOptions& opt) {
    using namespace detail;
    ExtractResult result;
    result.inputFaces = scene.faces.size();
    result.insideOut = insideOutBuildings(scene, opt, result.flippedBuildings);
    const std::vector<uint8_t>& flip = result.insideOut;
    ClassifiedFaces faces = classifyFaces(scene, opt, flip, result);
    std::vector<PendingWall> grouped;
    if (!faces.candidates.empty()) {
        const std::vector<uint32_t> weldVertex = weldCorners(scene, opt.weldTolerance, faces.vertices);
        markCopies(scene, opt, faces.vertices, faces.candidates, result);
        const FaceGroups groups = groupFaces(scene, opt, faces, weldVertex, result);
        grouped = coverGroups(scene, opt, faces, weldVertex, groups, result);
    }
    mergeWalls(faces.single, grouped, opt, result);
    return result;
}

std::vector<double> defaultToleranceSweep() { return {0.05, 0.1, 0.25, 0.5, 1.0, 2.0}; }

std::vector<ToleranceSweepRow> sweepWallTolerance(const InputScene& scene, const ExtractOptions& base,
                                                  const std::vector<double>& tolerances) {
    std::vector<ToleranceSweepRow> rows;
    for (double tol : tolerances) {
        ExtractOptions o = base;
        o.wallTolerance = tol;
        const auto start = std::chrono::steady_clock::now();
        const ExtractResult r = extractWalls(scene, o);
        ToleranceSweepRow row;
        row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        row.tolerance = tol;
        row.walls = r.walls.size();
        row.coverage = r.coverage;
        rows.push_back(row);
    }
    return rows;
}

} // namespace city
