#include "city/roof_extractor.h"

#include "wall_extractor_stages.h"

#include <GL/glu.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <unordered_map>

namespace city {

const char* roofFaceFateName(RoofFaceFate fate) {
    switch (fate) {
    case RoofFaceFate::Roof: return "roof";
    case RoofFaceFate::Downward: return "downward";
    case RoofFaceFate::Floor: return "floor";
    case RoofFaceFate::Degenerate: return "degenerate";
    case RoofFaceFate::Untriangulated: return "untriangulated";
    case RoofFaceFate::Count: break;
    }
    return "?";
}

namespace {

#ifndef CALLBACK
#define CALLBACK
#endif

// One GLU tessellator for the whole scene. The edge-flag callback makes it emit separate triangles only
// (no fans or strips); the combine callback gives points where an outline crosses itself.
class PlanTessellator {
public:
    PlanTessellator() : tess_(gluNewTess()) {
        gluTessCallback(tess_, GLU_TESS_VERTEX_DATA, reinterpret_cast<void(CALLBACK*)()>(&vertex));
        gluTessCallback(tess_, GLU_TESS_EDGE_FLAG_DATA, reinterpret_cast<void(CALLBACK*)()>(&edgeFlag));
        gluTessCallback(tess_, GLU_TESS_COMBINE_DATA, reinterpret_cast<void(CALLBACK*)()>(&combine));
        gluTessCallback(tess_, GLU_TESS_ERROR_DATA, reinterpret_cast<void(CALLBACK*)()>(&error));
        gluTessProperty(tess_, GLU_TESS_WINDING_RULE, GLU_TESS_WINDING_ODD);
        gluTessNormal(tess_, 0, 1, 0); // project onto the XZ plane: the plan
    }
    ~PlanTessellator() { gluDeleteTess(tess_); }
    PlanTessellator(const PlanTessellator&) = delete;
    PlanTessellator& operator=(const PlanTessellator&) = delete;

    // Triangles of the polygon (corners relative to its first corner), as corner triples; false on a
    // tessellator error.
    bool triangulate(const std::vector<glm::dvec3>& corners, std::vector<glm::dvec3>& triangles) {
        points_.assign(corners.begin(), corners.end());
        out_ = &triangles;
        failed_ = false;
        gluTessBeginPolygon(tess_, this);
        gluTessBeginContour(tess_);
        for (glm::dvec3& p : points_) {
            GLdouble xyz[3] = {p.x, p.y, p.z};
            gluTessVertex(tess_, xyz, &p);
        }
        gluTessEndContour(tess_);
        gluTessEndPolygon(tess_);
        out_ = nullptr;
        return !failed_;
    }

private:
    static void CALLBACK vertex(void* data, void* self) {
        static_cast<PlanTessellator*>(self)->out_->push_back(*static_cast<glm::dvec3*>(data));
    }
    static void CALLBACK edgeFlag(GLboolean, void*) {}
    static void CALLBACK combine(GLdouble coords[3], void*[4], GLfloat[4], void** out, void* self) {
        auto* t = static_cast<PlanTessellator*>(self);
        t->points_.push_back({coords[0], coords[1], coords[2]}); // a deque: earlier addresses stay valid
        *out = &t->points_.back();
    }
    static void CALLBACK error(GLenum, void* self) { static_cast<PlanTessellator*>(self)->failed_ = true; }

    GLUtesselator* tess_;
    std::deque<glm::dvec3> points_;
    std::vector<glm::dvec3>* out_ = nullptr;
    bool failed_ = false;
};

double planCross(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    return (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
}

// Each building's lowest and highest corner (+infinity / -infinity for a building without faces).
struct HeightRange {
    double lowest = std::numeric_limits<double>::infinity();
    double highest = -std::numeric_limits<double>::infinity();
};

std::vector<HeightRange> buildingHeights(const InputScene& scene) {
    std::vector<HeightRange> heights(scene.buildingCount);
    for (const InputFace& face : scene.faces) {
        if (face.building >= heights.size())
            heights.resize(size_t(face.building) + 1);
        HeightRange& range = heights[face.building];
        const size_t end = std::min(size_t(face.firstCorner) + face.cornerCount, scene.cornerVertex.size());
        for (size_t c = face.firstCorner; c < end; ++c)
            if (scene.cornerVertex[c] < scene.vertices.size()) {
                const double y = scene.vertices[scene.cornerVertex[c]].y;
                range.lowest = std::min(range.lowest, y); // NaN changes neither
                range.highest = std::max(range.highest, y);
            }
    }
    return heights;
}

// Is anything of the scene directly below one of `corners` (a vertex within 1 cm in plan, more than 5 cm
// lower)? A floor at a building's foot has nothing under it; a low terrace's top stands on its walls.
// The lowest vertex of every 1 cm column, built on the first question.
class StandsOnSomething {
public:
    explicit StandsOnSomething(const InputScene& scene) : scene_(scene) {}
    bool operator()(const std::vector<glm::dvec3>& corners) {
        if (lowest_.empty())
            build();
        for (const glm::dvec3& p : corners) {
            const int64_t qx = column(p.x), qz = column(p.z);
            for (int64_t dz = -1; dz <= 1; ++dz)
                for (int64_t dx = -1; dx <= 1; ++dx) {
                    const auto it = lowest_.find(key(qx + dx, qz + dz));
                    if (it != lowest_.end() && it->second < p.y - kBelow)
                        return true;
                }
        }
        return false;
    }

private:
    static constexpr double kColumn = 0.01, kBelow = 0.05; // metres
    static int64_t column(double v) { return int64_t(std::clamp(std::floor(v / kColumn), -4e18, 4e18)); } // finite v
    // Exact for |coordinate| < 21,000 km (32 bits of centimetres each); beyond, columns may share a key.
    static uint64_t key(int64_t qx, int64_t qz) { return uint64_t(uint32_t(qx)) << 32 | uint64_t(uint32_t(qz)); }
    void build() {
        lowest_.reserve(scene_.vertices.size());
        for (const glm::dvec3& v : scene_.vertices) {
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                continue;
            const auto [it, added] = lowest_.try_emplace(key(column(v.x), column(v.z)), v.y);
            if (!added)
                it->second = std::min(it->second, v.y);
        }
    }
    const InputScene& scene_;
    std::unordered_map<uint64_t, double> lowest_;
};

} // namespace

RoofResult extractRoofs(const InputScene& scene, const ExtractOptions& options, const std::vector<uint8_t>& flip) {
    RoofResult result;
    const double sinLean = detail::ExtractLimits::of(options).sinLean; // the wall extractor's limit
    const std::vector<HeightRange> heights = buildingHeights(scene);
    StandsOnSomething standsOnSomething(scene);
    PlanTessellator tessellator;
    std::vector<glm::dvec3> corners, triangles;
    for (const InputFace& face : scene.faces) {
        if (face.surface == SurfaceKind::Wall || face.surface == SurfaceKind::Ground)
            continue;
        const size_t end = size_t(face.firstCorner) + face.cornerCount;
        corners.clear();
        bool valid = end <= scene.cornerVertex.size();
        for (size_t c = face.firstCorner; valid && c < end; ++c) {
            const uint32_t v = scene.cornerVertex[c];
            valid = v < scene.vertices.size();
            if (!valid)
                break;
            const glm::dvec3& p = scene.vertices[v];
            valid = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
            if (valid && (corners.empty() || corners.back() != p))
                corners.push_back(p);
        }
        while (corners.size() > 1 && corners.back() == corners.front())
            corners.pop_back();
        // Relative to the first corner: exact enough at UTM magnitudes.
        glm::dvec3 normal(0);
        const glm::dvec3 o = corners.empty() ? glm::dvec3(0) : corners[0];
        for (size_t k = 0; k < corners.size(); ++k)
            normal += glm::cross(corners[k] - o, corners[(k + 1) % corners.size()] - o);
        if (face.building < flip.size() && flip[face.building])
            normal = -normal;
        const double len = glm::length(normal);
        if (face.surface != SurfaceKind::Roof && !(std::abs(normal.y) > sinLean * len))
            continue; // (near-)vertical: the wall extractor's
        if (!valid || corners.size() < 3 || !(0.5 * std::abs(normal.y) >= options.degenerateArea)) {
            ++result.faces[size_t(RoofFaceFate::Degenerate)];
            continue;
        }
        if (face.surface != SurfaceKind::Roof && normal.y < 0) {
            ++result.faces[size_t(RoofFaceFate::Downward)];
            continue;
        }
        if (face.surface != SurfaceKind::Roof) {
            double top = -std::numeric_limits<double>::infinity();
            for (const glm::dvec3& p : corners)
                top = std::max(top, p.y);
            // At the foot of a building that rises above it, and on nothing: a lone plate (a canopy without
            // posts) stays a roof, and so does a low terrace on its walls.
            const HeightRange& range = heights[face.building];
            if (top <= range.lowest + kFloorBand && range.highest > range.lowest + kFloorBand &&
                !standsOnSomething(corners)) {
                ++result.faces[size_t(RoofFaceFate::Floor)];
                continue;
            }
        }
        for (glm::dvec3& p : corners)
            p -= o;
        triangles.clear();
        const bool ok = tessellator.triangulate(corners, triangles);
        const size_t before = result.triangles.size();
        for (size_t t = 0; ok && t + 2 < triangles.size(); t += 3) {
            glm::dvec3 a = triangles[t] + o, b = triangles[t + 1] + o, c = triangles[t + 2] + o;
            const double cross = planCross(a, b, c);
            if (!(std::abs(cross) * 0.5 >= options.degenerateArea))
                continue; // a sliver of the tessellation
            if (cross < 0)
                std::swap(b, c);
            result.triangles.push_back({a, b, c, face.building});
            result.planArea += 0.5 * std::abs(cross);
            result.surfaceArea += 0.5 * glm::length(glm::cross(b - a, c - a));
        }
        ++result.faces[size_t(result.triangles.size() > before ? RoofFaceFate::Roof : RoofFaceFate::Untriangulated)];
    }
    return result;
}

} // namespace city
