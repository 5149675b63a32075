#include "city/wall_extractor.h"

#include <glm/geometric.hpp>

#include <algorithm>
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
    case DiscardReason::Count: break;
    }
    return "unknown";
}

uint64_t ExtractResult::discardedTotal() const { return std::accumulate(discarded.begin(), discarded.end(), uint64_t(0)); }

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
    explicit HashIndex(size_t expected) {
        size_t cap = 16;
        while (cap < expected * 2) cap *= 2;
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

enum class FaceClass : uint8_t { Invalid, Collapsed, Sliver, NotVertical, NonPlanar, Rectangle, Candidate };

// One input face, reduced to its distinct corners, with its Newell normal.
struct FaceGeometry {
    std::vector<uint32_t> vertex; // distinct corner vertex ids (consecutive repeats removed)
    std::vector<uint32_t> corner; // the corner index (into cornerVertex/cornerUV) of each
    glm::dvec3 normal{0};         // Newell normal, length = 2 * area
};

FaceClass analyzeFace(const InputScene& scene, const InputFace& face, const ExtractOptions& opt, FaceGeometry& g) {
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
    if (std::abs(N.y) > opt.verticalTolerance * len) return FaceClass::NotVertical;

    const Frame f = Frame::make(o, N);
    Box box;
    for (size_t k = 0; k < n; ++k) {
        const glm::dvec3& p = scene.vertices[g.vertex[k]];
        box.add(f.u(p), p.y, f.dist(p));
    }
    if (!box.planar(opt.planarTolerance)) return FaceClass::NonPlanar;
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

// A non-rectangular vertical face (or a sliver) waiting to be grouped.
struct Candidate {
    uint32_t face;
    uint32_t firstVertex; // into the flat welded-vertex list
    uint32_t vertexCount;
    bool sliver;
    glm::dvec3 normal; // Newell normal (zero for slivers)
};

struct EdgeEntry {
    uint64_t key;
    uint32_t candidate;
};

uint32_t findRoot(std::vector<uint32_t>& parent, uint32_t x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

struct PendingWall {
    Wall wall;
    uint32_t firstFace;
};

} // namespace

ExtractResult extractWalls(const InputScene& scene, const ExtractOptions& opt) {
    ExtractResult result;
    result.inputFaces = scene.faces.size();
    auto discard = [&](DiscardReason r, uint64_t n = 1) { result.discarded[size_t(r)] += n; };

    // Pass 1: classify every face on its own. Rectangles become walls at once, others may be grouped.
    std::vector<PendingWall> single;
    single.reserve(scene.faces.size());
    std::vector<Candidate> candidates;
    std::vector<uint32_t> candidateVertices; // input vertex ids, later replaced by welded ids
    FaceGeometry g;
    for (uint32_t i = 0; i < scene.faces.size(); ++i) {
        const InputFace& face = scene.faces[i];
        const FaceClass cls = analyzeFace(scene, face, opt, g);
        switch (cls) {
        case FaceClass::Invalid: discard(DiscardReason::InvalidNumbers); break;
        case FaceClass::Collapsed: discard(DiscardReason::Degenerate); break;
        case FaceClass::NotVertical: discard(DiscardReason::NotVertical); break;
        case FaceClass::NonPlanar: discard(DiscardReason::NonPlanar); break;
        case FaceClass::Rectangle: {
            const Frame f = Frame::make(scene.vertices[g.vertex[0]], g.normal);
            Wall w = makeWall(
                f,
                [&](auto&& fn) {
                    for (size_t k = 0; k < g.vertex.size(); ++k) fn(scene.vertices[g.vertex[k]], g.corner[k]);
                },
                scene, opt);
            w.sourceTexture = face.texture;
            w.building = face.building;
            w.sourceFaceCount = 1;
            single.push_back({w, i});
            break;
        }
        case FaceClass::Sliver:
        case FaceClass::Candidate:
            if (!opt.mergeCoplanarFaces) {
                discard(cls == FaceClass::Sliver ? DiscardReason::Degenerate : DiscardReason::NotRectangle);
                break;
            }
            candidates.push_back({i, uint32_t(candidateVertices.size()), uint32_t(g.vertex.size()),
                                  cls == FaceClass::Sliver, cls == FaceClass::Sliver ? glm::dvec3(0) : g.normal});
            candidateVertices.insert(candidateVertices.end(), g.vertex.begin(), g.vertex.end());
            break;
        }
    }

    std::vector<PendingWall> grouped;
    if (!candidates.empty()) {
        // Weld candidate corners by position (rounded to weldTolerance), so that faces with separate
        // vertex indices for the same point still share edges.
        const double inv = 1.0 / opt.weldTolerance;
        std::vector<uint32_t> weldOf(scene.vertices.size(), kNone);
        std::vector<uint32_t> weldVertex; // welded id -> a representative input vertex
        std::vector<std::array<int64_t, 3>> weldKey;
        HashIndex weldIndex(candidateVertices.size());
        for (uint32_t& v : candidateVertices) {
            if (weldOf[v] == kNone) {
                const glm::dvec3& p = scene.vertices[v];
                const std::array<int64_t, 3> k{quantize(p.x, inv), quantize(p.y, inv), quantize(p.z, inv)};
                uint64_t h = mix64(mix64(mix64(uint64_t(k[0])) ^ uint64_t(k[1])) ^ uint64_t(k[2]));
                for (;;) { // resolve hash collisions by rehashing (rare)
                    uint32_t* slot = weldIndex.find(h);
                    if (*slot == kNone) {
                        *slot = uint32_t(weldVertex.size());
                        weldVertex.push_back(v);
                        weldKey.push_back(k);
                    }
                    if (weldKey[*slot] == k) {
                        weldOf[v] = *slot;
                        break;
                    }
                    h = mix64(h + 1);
                }
            }
            v = weldOf[v];
        }
        auto weldPos = [&](uint32_t w) -> const glm::dvec3& { return scene.vertices[weldVertex[w]]; };

        // Edges between welded corners; union faces across an edge when they can be one wall.
        std::vector<EdgeEntry> edges;
        edges.reserve(candidateVertices.size());
        for (uint32_t c = 0; c < candidates.size(); ++c) {
            const Candidate& cd = candidates[c];
            for (uint32_t k = 0; k < cd.vertexCount; ++k) {
                uint32_t a = candidateVertices[cd.firstVertex + k];
                uint32_t b = candidateVertices[cd.firstVertex + (k + 1) % cd.vertexCount];
                if (a == b) continue;
                if (a > b) std::swap(a, b);
                edges.push_back({uint64_t(a) << 32 | b, c});
            }
        }
        std::sort(edges.begin(), edges.end(),
                  [](const EdgeEntry& x, const EdgeEntry& y) { return x.key != y.key ? x.key < y.key : x.candidate < y.candidate; });

        const double groupTol = std::max({opt.groupTolerance, opt.planarTolerance, opt.rectangleTolerance});
        // All corners of `of` within groupTolerance of the plane of non-sliver `plane`.
        auto inPlane = [&](const Candidate& plane, const Candidate& of) {
            const glm::dvec3 n = glm::normalize(plane.normal);
            const glm::dvec3 o = weldPos(candidateVertices[plane.firstVertex]);
            for (uint32_t k = 0; k < of.vertexCount; ++k)
                if (std::abs(glm::dot(weldPos(candidateVertices[of.firstVertex + k]) - o, n)) > groupTol)
                    return false;
            return true;
        };
        auto compatible = [&](const Candidate& a, const Candidate& b) {
            if (scene.faces[a.face].building != scene.faces[b.face].building) return false;
            if (a.sliver && b.sliver) return false;
            if (a.sliver) return inPlane(b, a);
            if (b.sliver) return inPlane(a, b);
            return glm::dot(a.normal, b.normal) > 0 && inPlane(a, b) && inPlane(b, a);
        };
        std::vector<uint32_t> parent(candidates.size());
        std::iota(parent.begin(), parent.end(), 0u);
        for (size_t i = 0; i < edges.size();) {
            size_t j = i + 1;
            while (j < edges.size() && edges[j].key == edges[i].key) ++j;
            for (size_t x = i; x < j; ++x)
                for (size_t y = x + 1; y < j; ++y) {
                    const uint32_t a = edges[x].candidate, b = edges[y].candidate;
                    uint32_t ra = findRoot(parent, a), rb = findRoot(parent, b);
                    if (ra == rb || !compatible(candidates[a], candidates[b])) continue;
                    if (ra > rb) std::swap(ra, rb);
                    parent[rb] = ra; // the root is the group's first candidate, hence its first face
                }
            i = j;
        }

        // Members of each group, in face order (CSR over roots).
        std::vector<uint32_t> groupStart(candidates.size() + 1, 0);
        for (uint32_t c = 0; c < candidates.size(); ++c) {
            parent[c] = findRoot(parent, c);
            ++groupStart[parent[c] + 1];
        }
        std::partial_sum(groupStart.begin(), groupStart.end(), groupStart.begin());
        std::vector<uint32_t> members(candidates.size());
        {
            std::vector<uint32_t> fill(groupStart.begin(), groupStart.end() - 1);
            for (uint32_t c = 0; c < candidates.size(); ++c) members[fill[parent[c]]++] = c;
        }

        // Each group: drop exact copies of a member, then test planarity and the rectangle outline.
        std::vector<uint64_t> localEdges;
        std::vector<std::pair<uint64_t, uint32_t>> signatures;
        std::vector<uint32_t> sortedIds;
        std::vector<uint8_t> isCopy;
        for (uint32_t root = 0; root < candidates.size(); ++root) {
            const uint32_t begin = groupStart[root], end = groupStart[root + 1];
            if (begin == end) continue;
            const uint32_t count = end - begin;

            // Same-facing copies of a face (same welded corners) would double the area.
            isCopy.assign(count, 0);
            if (count > 1) {
                signatures.clear();
                for (uint32_t m = 0; m < count; ++m) {
                    const Candidate& cd = candidates[members[begin + m]];
                    if (cd.sliver) continue;
                    sortedIds.assign(candidateVertices.begin() + cd.firstVertex,
                                     candidateVertices.begin() + cd.firstVertex + cd.vertexCount);
                    std::sort(sortedIds.begin(), sortedIds.end());
                    uint64_t h = mix64(cd.vertexCount);
                    for (uint32_t id : sortedIds) h = mix64(h ^ id);
                    signatures.push_back({h, m});
                }
                std::sort(signatures.begin(), signatures.end());
                for (size_t s = 1; s < signatures.size(); ++s)
                    if (signatures[s].first == signatures[s - 1].first) isCopy[signatures[s].second] = 1;
            }

            glm::dvec3 N(0);
            uint32_t solid = 0;
            for (uint32_t m = 0; m < count; ++m) {
                const Candidate& cd = candidates[members[begin + m]];
                if (!cd.sliver && !isCopy[m]) N += cd.normal, ++solid;
            }
            auto discardGroup = [&](DiscardReason solidReason) {
                for (uint32_t m = 0; m < count; ++m) {
                    const Candidate& cd = candidates[members[begin + m]];
                    discard(cd.sliver ? DiscardReason::Degenerate : isCopy[m] ? DiscardReason::Duplicate : solidReason);
                }
            };
            const double nlen = glm::length(N);
            if (solid == 0 || nlen == 0) {
                discardGroup(DiscardReason::NotRectangle);
                continue;
            }
            if (std::abs(N.y) > opt.verticalTolerance * nlen) {
                discardGroup(DiscardReason::NotVertical);
                continue;
            }

            const Candidate& first = candidates[members[begin]];
            const Frame f = Frame::make(weldPos(candidateVertices[first.firstVertex]), N);
            Box box;
            for (uint32_t m = 0; m < count; ++m) {
                const Candidate& cd = candidates[members[begin + m]];
                if (isCopy[m]) continue;
                for (uint32_t k = 0; k < cd.vertexCount; ++k) {
                    const glm::dvec3& p = weldPos(candidateVertices[cd.firstVertex + k]);
                    const glm::dvec3& q = weldPos(candidateVertices[cd.firstVertex + (k + 1) % cd.vertexCount]);
                    const double up = f.u(p), uq = f.u(q);
                    box.add(up, p.y, f.dist(p));
                    if (!cd.sliver) box.signedArea += 0.5 * (up * (q.y - f.origin.y) - uq * (p.y - f.origin.y));
                }
            }
            const double planarTol = solid > 1 ? groupTol : opt.planarTolerance;
            const double rectTol = solid > 1 ? groupTol : opt.rectangleTolerance;
            if (!box.planar(planarTol)) {
                discardGroup(DiscardReason::NonPlanar);
                continue;
            }
            // Outline: edges used once within the group; their corners must lie on the box.
            localEdges.clear();
            for (uint32_t m = 0; m < count; ++m) {
                const Candidate& cd = candidates[members[begin + m]];
                if (isCopy[m]) continue;
                for (uint32_t k = 0; k < cd.vertexCount; ++k) {
                    uint32_t a = candidateVertices[cd.firstVertex + k];
                    uint32_t b = candidateVertices[cd.firstVertex + (k + 1) % cd.vertexCount];
                    if (a == b) continue;
                    if (a > b) std::swap(a, b);
                    localEdges.push_back(uint64_t(a) << 32 | b);
                }
            }
            std::sort(localEdges.begin(), localEdges.end());
            bool outlineOk = box.filled(rectTol);
            for (size_t e = 0; outlineOk && e < localEdges.size();) {
                size_t e2 = e + 1;
                while (e2 < localEdges.size() && localEdges[e2] == localEdges[e]) ++e2;
                if (e2 - e == 1) {
                    for (uint32_t id : {uint32_t(localEdges[e] >> 32), uint32_t(localEdges[e])}) {
                        const glm::dvec3& p = weldPos(id);
                        if (!box.onBoundary(f.u(p), p.y, rectTol)) outlineOk = false;
                    }
                }
                e = e2;
            }
            if (!outlineOk) {
                discardGroup(DiscardReason::NotRectangle);
                continue;
            }

            // One wall from the input corners of the group's faces (their own vertices and UVs).
            Wall w = makeWall(
                f,
                [&](auto&& fn) {
                    for (uint32_t m = 0; m < count; ++m) {
                        const Candidate& cd = candidates[members[begin + m]];
                        if (cd.sliver || isCopy[m]) continue;
                        const InputFace& face = scene.faces[cd.face];
                        for (uint32_t k = 0; k < face.cornerCount; ++k)
                            fn(scene.vertices[scene.cornerVertex[face.firstCorner + k]], face.firstCorner + k);
                    }
                },
                scene, opt);
            const InputFace& firstFace = scene.faces[first.face];
            w.sourceTexture = firstFace.texture;
            w.building = firstFace.building;
            uint32_t copies = 0, slivers = 0, triangles = 0;
            for (uint32_t m = 0; m < count; ++m) {
                const Candidate& cd = candidates[members[begin + m]];
                copies += isCopy[m];
                slivers += cd.sliver;
                triangles += (!cd.sliver && !isCopy[m] && cd.vertexCount == 3);
            }
            discard(DiscardReason::Duplicate, copies);
            w.sourceFaceCount = count - copies;
            result.absorbedSlivers += slivers;
            if (solid > 1) ++result.mergedGroups;
            if (solid == 2 && triangles == 2) ++result.mergedTrianglePairs;
            grouped.push_back({w, first.face});
        }
    }

    // Merge both lists by first face, dropping duplicate walls on the way.
    const size_t total = single.size() + grouped.size();
    result.walls.reserve(total);
    const double invTol = 1.0 / opt.rectangleTolerance;
    struct WallKey {
        std::array<int64_t, 6> q;
        bool reversed;
    };
    std::vector<WallKey> keys;
    keys.reserve(total);
    std::vector<uint32_t> nextSame; // chain of kept walls with the same key
    nextSame.reserve(total);
    HashIndex wallIndex(total);
    auto accept = [&](const Wall& w) {
        std::array<int64_t, 2> a{quantize(w.p0.x, invTol), quantize(w.p0.y, invTol)};
        std::array<int64_t, 2> b{quantize(w.p1.x, invTol), quantize(w.p1.y, invTol)};
        const bool reversed = b < a;
        if (reversed) std::swap(a, b);
        const WallKey key{{a[0], a[1], b[0], b[1], quantize(w.ymin, invTol), quantize(w.ymax, invTol)}, reversed};
        uint64_t h = 0;
        for (int64_t v : key.q) h = mix64(h ^ uint64_t(v));
        uint32_t* slot = wallIndex.find(h);
        for (uint32_t other = *slot; other != kNone; other = nextSame[other]) {
            if (keys[other].q != key.q) continue;
            const bool sameFacing = keys[other].reversed == key.reversed;
            if (sameFacing || (opt.reversedCopyInBuildingIsDuplicate && result.walls[other].building == w.building)) {
                discard(DiscardReason::Duplicate, w.sourceFaceCount);
                return;
            }
        }
        keys.push_back(key);
        nextSame.push_back(*slot); // a hash collision only lengthens the chain; keys are compared exactly
        *slot = uint32_t(result.walls.size());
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
    return result;
}

} // namespace city
