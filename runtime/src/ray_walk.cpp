// RayWalker: shaders/column.trace.glsl on the CPU, statement by statement where the arithmetic matters
// (the order of float operations, the comparisons and their slack). Names follow the shader's.
#include "city/ray_walk.h"

#include "city/image_compare.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace city {
namespace {

template <typename Real> using Vec2 = glm::vec<2, Real>;

constexpr double kBig = 4.0; // NDC beyond the screen: clamped projections of near / behind points
constexpr double kInf = 1e30;
constexpr double kHitSlack = 1e-3; // metres
constexpr int kMaxHits = 16;

// GLSL normalize as Mesa lowers it: v * (1 / sqrt(dot(v, v))).
template <typename Real> Vec2<Real> normalizeLikeGlsl(Vec2<Real> v) {
    const Real inverse = Real(1) / std::sqrt(v.x * v.x + v.y * v.y);
    return v * inverse;
}

// GLSL mix(a, b, f).
template <typename Real> Real mixLikeGlsl(Real a, Real b, Real f) {
    return a * (Real(1) - f) + b * f;
}

template <typename Real> struct Walk {
    const BakedCity& city;
    const RayWalkView<Real>& view;
    bool terrain;
    Real tallestWall;
    RayWalkResult& out;

    int rows = 0; // uViewport.y
    int last = 0; // gLast
    uint32_t lastClass = CITY_CLASS_GROUND;
    Vec2<Real> eye{0}, dir{1, 0};
    Real groundHeight = 0; // uGroundHeight

    Real cellSize() const { return Real(city.manifest.grid.cellSize); }
    Vec2<Real> gridOrigin() const {
        return {Real(city.manifest.grid.originX), Real(city.manifest.grid.originZ)};
    }
    glm::ivec2 cells() const { return {int(city.manifest.grid.cellsX), int(city.manifest.grid.cellsZ)}; }

    int ndcToRow(Real ndc) const {
        const Real row = std::floor((ndc + Real(1)) * Real(0.5) * Real(rows) + Real(0.5));
        // int(floor(x)) of a huge x is undefined in GLSL; ndc is clamped to +-kBig before, so it never is.
        return std::clamp(int(row), 0, rows);
    }

    Real projectNdcY(Vec2<Real> xz, Real y) const {
        const glm::mat<4, 4, Real>& m = view.viewProjection;
        // Column by column, as the shader's matrix product is compiled.
        const Real cy = ((m[0][1] * xz.x + m[1][1] * y) + m[2][1] * xz.y) + m[3][1];
        const Real cw = ((m[0][3] * xz.x + m[1][3] * y) + m[2][3] * xz.y) + m[3][3];
        if (cw <= Real(1e-6)) {
            return y > view.eye.y ? Real(kBig) : Real(-kBig);
        }
        return std::clamp(cy / cw, Real(-kBig), Real(kBig));
    }

    int rowAt(Real t, Real y) const { return ndcToRow(projectNdcY(eye + dir * t, y)); }

    Real terrainSample(int i, int j) const {
        const TerrainSpec& spec = city.manifest.terrain;
        i = std::clamp(i, 0, int(spec.samplesX) - 1);
        j = std::clamp(j, 0, int(spec.samplesZ) - 1);
        return Real(bitsFloat(city.terrain.at(uint32_t(i), uint32_t(j), 0)));
    }

    Real terrainAt(Vec2<Real> xz) const {
        if (!terrain) {
            return groundHeight;
        }
        const TerrainSpec& spec = city.manifest.terrain;
        const Vec2<Real> origin(Real(spec.originX), Real(spec.originZ));
        const Real cell = Real(spec.cellSize);
        const Vec2<Real> g =
            glm::clamp((xz - origin) / cell, Vec2<Real>(Real(0)),
                       Vec2<Real>(Real(int(spec.samplesX) - 1), Real(int(spec.samplesZ) - 1)));
        const int i = int(std::floor(g.x)), j = int(std::floor(g.y));
        const Real fx = g.x - Real(i), fy = g.y - Real(j);
        const Real a = mixLikeGlsl(terrainSample(i, j), terrainSample(i + 1, j), fx);
        const Real b = mixLikeGlsl(terrainSample(i, j + 1), terrainSample(i + 1, j + 1), fx);
        return mixLikeGlsl(a, b, fy);
    }

    void span(int top, uint32_t cls, uint32_t segment, Vec2<Real> hit) {
        top = std::min(top, rows);
        if (top <= last) {
            return;
        }
        out.spans.push_back({last, top, cls, segment, glm::dvec2(hit)});
        last = top;
        lastClass = cls;
    }

    bool columnDone() const { return last >= rows; }

    bool intersectSegment(uint32_t id, Real tEnter, Real tExit, Real& t, uint32_t& key) {
        const Segment s = readSegment(city.segments, id);
        ++out.counters.segmentTests;
        const Vec2<Real> a(Real(s.x0), Real(s.z0));
        const Vec2<Real> d = Vec2<Real>(Real(s.x1), Real(s.z1)) - a;
        const Real len = std::sqrt(d.x * d.x + d.y * d.y);
        const Real denom = dir.x * d.y - dir.y * d.x; // > 0: front facing
        if (std::abs(denom) <= Real(1e-9) * len) {
            return false;
        }
        const Vec2<Real> ae = a - eye;
        t = (ae.x * d.y - ae.y * d.x) / denom;
        const Real u = (ae.x * dir.y - ae.y * dir.x) / denom;
        const Real uSlack = Real(kHitSlack) / len;
        const Real tSlack = Real(kHitSlack) + Real(1e-6) * std::abs(t);
        if (u < -uSlack || u > Real(1) + uSlack || t < tEnter - tSlack || t > tExit + tSlack) {
            return false;
        }
        const uint32_t heightOrder = uint32_t(std::clamp(Real(s.ymin) - groundHeight, Real(0), Real(255)));
        const bool atEnd = u < uSlack || u > Real(1) - uSlack;
        const uint32_t order = denom > Real(0) ? 1u : (atEnd ? 2u : 0u);
        key = order << 30 | heightOrder << 22 | (id & 0x3FFFFFu);
        return true;
    }

    static bool before(Real ta, uint32_t ka, Real tb, uint32_t kb) {
        Real tie = Real(1e-5) + Real(1e-6) * std::abs(ta);
        const uint32_t ca = ka >> 30, cb = kb >> 30;
        if ((ca == 2u && cb == 1u) || (ca == 1u && cb == 2u)) {
            tie = std::max(tie, Real(4.0 * kHitSlack));
        }
        return std::abs(ta - tb) <= tie ? ka < kb : ta < tb;
    }

    void generateLines(uint32_t id, Real t, uint32_t key) {
        ++out.counters.hitsAccepted;
        const Vec2<Real> hit = eye + dir * t;
        const Segment s = readSegment(city.segments, id);
        // The top where the ray meets the wall (a sloped top falls from ymax toward one end, v5).
        const Vec2<Real> a{Real(s.x0), Real(s.z0)}, along{Real(s.x1) - Real(s.x0), Real(s.z1) - Real(s.z0)};
        const Real lengthSquared = std::max(along.x * along.x + along.y * along.y, Real(1e-12));
        const Real u = std::clamp(((hit.x - a.x) * along.x + (hit.y - a.y) * along.y) / lengthSquared, Real(0), Real(1));
        const Real ymin = Real(s.ymin), ymax = slopedTopAt(Real(s.ymax), Real(s.topDrop), u);
        const int rowMax = ndcToRow(projectNdcY(hit, ymax));
        out.hits.push_back({double(t), id, key, rowMax});
        if ((key >> 30) == 1u) {
            const uint32_t wallClass =
                (s.flags & CITY_FLAG_SHOP) != 0u ? uint32_t(CITY_CLASS_SHOP) : uint32_t(CITY_CLASS_WALL);
            const Real ground = terrainAt(hit);
            const uint32_t gapClass =
                terrain ? (ymin <= ground + Real(0.05) ? uint32_t(CITY_CLASS_GROUND) : wallClass)
                        : (ymin <= groundHeight + Real(0.01) ? uint32_t(CITY_CLASS_GROUND) : wallClass);
            const Real foot = terrain ? std::max(ymin, ground) : ymin;
            span(ndcToRow(projectNdcY(hit, ground)), CITY_CLASS_GROUND, 0u, Vec2<Real>(ground, Real(0)));
            span(ndcToRow(projectNdcY(hit, foot)), gapClass,
                 gapClass == uint32_t(CITY_CLASS_GROUND) ? 0u : id,
                 gapClass == uint32_t(CITY_CLASS_GROUND) ? Vec2<Real>(ground, Real(0)) : hit);
            span(rowMax, wallClass, id, hit);
        } else {
            if ((key >> 30) == 2u && lastClass == uint32_t(CITY_CLASS_GROUND)) {
                return;
            }
            if (lastClass == uint32_t(CITY_CLASS_GROUND)) { // open toward the eye: ground to the foot first
                const Real ground = terrainAt(hit);
                span(ndcToRow(projectNdcY(hit, ground)), CITY_CLASS_GROUND, 0u, Vec2<Real>(ground, Real(0)));
            }
            span(rowMax, CITY_CLASS_CEILING, id, hit);
        }
    }

    void processCell(uint32_t packed, Real tEnter, Real tExit) {
        if (cellCount(packed) == 0u) {
            return;
        }
        const CellList list = cellList(packed, city.lists);
        const uint32_t count = list.count;
        const uint64_t offset = list.first;
        Real hitT[kMaxHits];
        uint32_t hitKey[kMaxHits], hitId[kMaxHits];
        int n = 0;
        bool overflow = false;
        for (uint32_t i = 0; i < count; ++i) {
            const uint32_t id = listEntry(city.lists, uint64_t(offset) + i);
            Real t = 0;
            uint32_t key = 0;
            if ((id & CITY_LIST_ROOF_BIT) != 0u) { // walls only: the roof triangles follow the segments
                break;
            }
            if (!intersectSegment(id, tEnter, tExit, t, key)) {
                continue;
            }
            if (n == kMaxHits) {
                overflow = true;
                break;
            }
            int j = n++;
            while (j > 0 && before(t, key, hitT[j - 1], hitKey[j - 1])) { // insertion sort, near to far
                hitT[j] = hitT[j - 1];
                hitKey[j] = hitKey[j - 1];
                hitId[j] = hitId[j - 1];
                --j;
            }
            hitT[j] = t;
            hitKey[j] = key;
            hitId[j] = id;
        }
        if (!overflow) {
            for (int j = 0; j < n && !columnDone(); ++j) {
                generateLines(hitId[j], hitT[j], hitKey[j]);
            }
            return;
        }
        // More hits than the shader's registers: repeated selection of the next nearest (the shader's order).
        Real lastT = Real(-kInf);
        uint32_t lastKey = 0u;
        for (uint32_t round = 0; round <= count && !columnDone(); ++round) {
            Real bestT = Real(kInf);
            uint32_t bestKey = 0xFFFFFFFFu, bestId = 0u;
            bool found = false;
            for (uint32_t i = 0; i < count; ++i) {
                const uint32_t id = listEntry(city.lists, uint64_t(offset) + i);
                Real t = 0;
                uint32_t key = 0;
                if ((id & CITY_LIST_ROOF_BIT) == 0u && intersectSegment(id, tEnter, tExit, t, key) && before(lastT, lastKey, t, key) &&
                    (!found || before(t, key, bestT, bestKey))) {
                    bestT = t;
                    bestKey = key;
                    bestId = id;
                    found = true;
                }
            }
            if (!found) {
                break;
            }
            generateLines(bestId, bestT, bestKey);
            lastT = bestT;
            lastKey = bestKey;
        }
    }

    Real nextCrossing(int axis, glm::ivec2 cell, glm::ivec2 stepDir) const {
        if (stepDir[axis] == 0) {
            return Real(kInf);
        }
        const Real line = gridOrigin()[axis] + Real(cell[axis] + (stepDir[axis] > 0 ? 1 : 0)) * cellSize();
        return (line - eye[axis]) / dir[axis];
    }

    bool gridInterval(Real& t0, Real& t1) const {
        const Vec2<Real> lo = gridOrigin();
        const Vec2<Real> hi = lo + Vec2<Real>(cells()) * cellSize();
        t0 = 0;
        t1 = Real(kInf);
        for (int axis = 0; axis < 2; ++axis) {
            if (dir[axis] == Real(0)) {
                if (eye[axis] < lo[axis] || eye[axis] > hi[axis]) {
                    return false;
                }
            } else {
                const Real ta = (lo[axis] - eye[axis]) / dir[axis];
                const Real tb = (hi[axis] - eye[axis]) / dir[axis];
                t0 = std::max(t0, std::min(ta, tb));
                t1 = std::min(t1, std::max(ta, tb));
            }
        }
        return t0 <= t1;
    }

    // The terrain march (column.trace.glsl): the cursor is the index of the next sample line per axis, a
    // line's distance computed from its index alone.
    Vec2<Real> terrainLine{Real(0)};

    Real terrainLineT(int axis) const {
        const TerrainSpec& spec = city.manifest.terrain;
        const Real origin = axis == 0 ? Real(spec.originX) : Real(spec.originZ);
        return dir[axis] == Real(0) ? Real(kInf)
                                    : (origin + terrainLine[axis] * Real(spec.cellSize) - eye[axis]) / dir[axis];
    }

    void terrainCursorAt(Real t) {
        const TerrainSpec& spec = city.manifest.terrain;
        const Vec2<Real> lo(Real(spec.originX), Real(spec.originZ));
        for (int axis = 0; axis < 2; ++axis) {
            const Real p = (eye[axis] + dir[axis] * t - lo[axis]) / Real(spec.cellSize);
            terrainLine[axis] = dir[axis] > Real(0) ? std::floor(p) + Real(1) : std::ceil(p) - Real(1);
        }
    }

    bool groundRisesAt(Real t) {
        if (std::max(rowAt(t, tallestWall), out.horizonRow) <= last) {
            return false;
        }
        const Real h = terrainAt(eye + dir * t);
        span(rowAt(t, h), CITY_CLASS_GROUND, 0u, Vec2<Real>(h, Real(0)));
        return true;
    }

    void marchTerrainTo(Real tTo) {
        Vec2<Real> next(terrainLineT(0), terrainLineT(1));
        for (int i = 0; i < 514 && !columnDone(); ++i) {
            const int axis = next.x <= next.y ? 0 : 1;
            const Real t = std::min(next[axis], tTo);
            if (next[axis] <= tTo) {
                terrainLine[axis] += dir[axis] > Real(0) ? Real(1) : Real(-1);
                next[axis] = terrainLineT(axis);
            }
            if (!groundRisesAt(t)) {
                terrainCursorAt(tTo);
                break;
            }
            if (t >= tTo) {
                break;
            }
        }
    }

    void marchTerrain(Real tFrom, Real tTo) {
        if (!(tTo > tFrom)) {
            return;
        }
        const Real cell = Real(city.manifest.terrain.cellSize);
        const Vec2<Real> stride(cell / std::max(std::abs(dir.x), Real(1e-30)), cell / std::max(std::abs(dir.y), Real(1e-30)));
        if ((tTo - tFrom) / std::min(stride.x, stride.y) > Real(512)) {
            const Real even = (tTo - tFrom) / Real(512);
            Real t = tFrom;
            for (int i = 0; i < 514 && t < tTo && !columnDone(); ++i) {
                t = std::min(t + even, tTo);
                if (!groundRisesAt(t)) {
                    break;
                }
            }
            return;
        }
        terrainCursorAt(tFrom);
        marchTerrainTo(tTo);
    }

    Real terrainEnd() const {
        const TerrainSpec& spec = city.manifest.terrain;
        const Vec2<Real> lo(Real(spec.originX), Real(spec.originZ));
        const Vec2<Real> hi =
            lo + Vec2<Real>(Real(int(spec.samplesX) - 1), Real(int(spec.samplesZ) - 1)) * Real(spec.cellSize);
        Real tEnd = 0;
        for (int axis = 0; axis < 2; ++axis) {
            if (dir[axis] != Real(0)) {
                tEnd = std::max(
                    tEnd, std::max((lo[axis] - eye[axis]) / dir[axis], (hi[axis] - eye[axis]) / dir[axis]));
            }
        }
        const Vec2<Real> extent = hi - lo, outside = eye - glm::clamp(eye, lo, hi);
        const Real width = std::sqrt(extent.x * extent.x + extent.y * extent.y) +
                           std::sqrt(outside.x * outside.x + outside.y * outside.y);
        return std::min(tEnd, Real(16) * width + Real(spec.cellSize));
    }

    void traverse() {
        const Vec2<Real> lo = gridOrigin();
        Real t0 = 0, t1 = 0;
        if (!gridInterval(t0, t1)) {
            return;
        }
        const glm::ivec2 stepDir(dir.x > Real(0) ? 1 : (dir.x < Real(0) ? -1 : 0),
                                 dir.y > Real(0) ? 1 : (dir.y < Real(0) ? -1 : 0));
        if (terrain) {
            marchTerrain(Real(0), t0); // an eye outside the grid: the ground up to it
        }
        const Vec2<Real> start = eye + dir * t0;
        const glm::ivec2 n = cells();
        glm::ivec2 cell(std::clamp(int(std::floor((start.x - lo.x) / cellSize())), 0, n.x - 1),
                        std::clamp(int(std::floor((start.y - lo.y) / cellSize())), 0, n.y - 1));
        for (int axis = 0; axis < 2; ++axis) {
            if (stepDir[axis] < 0 && cell[axis] > 0 &&
                start[axis] <= lo[axis] + Real(cell[axis]) * cellSize()) {
                cell[axis] -= 1;
            }
        }
        Real tEnter = t0;
        if (terrain) {
            terrainCursorAt(tEnter);
        }
        const int maxSteps = n.x + n.y + 4;
        for (int k = 0; k < maxSteps; ++k) {
            const uint32_t packed = city.grid.at(uint32_t(cell.x), uint32_t(cell.y), 0);
            ++out.counters.cellsVisited;
            const Real tx = nextCrossing(0, cell, stepDir);
            const Real tz = nextCrossing(1, cell, stepDir);
            const Real tExit = std::max(tEnter, std::min(std::min(tx, tz), t1));
            processCell(packed, tEnter, tExit);
            if (terrain) {
                marchTerrainTo(tExit); // every line of terrain samples in the step, and its end
            }
            if (columnDone() || tExit >= t1) {
                return;
            }
            if (tx <= tz) { // ties (a grid corner) step x first, then z through a zero-length cell
                cell.x += stepDir.x;
            } else {
                cell.y += stepDir.y;
            }
            if (cell.x < 0 || cell.y < 0 || cell.x >= n.x || cell.y >= n.y) {
                return;
            }
            tEnter = tExit;
        }
    }

    void traceRay(Vec2<Real> direction) {
        rows = view.viewport.height;
        eye = Vec2<Real>(view.eye.x, view.eye.z);
        dir = normalizeLikeGlsl(direction);
        groundHeight = Real(city.manifest.groundHeight);
        const glm::mat<4, 4, Real>& m = view.viewProjection;
        const Real hy = (m[0][1] * dir.x + m[1][1] * Real(0)) + m[2][1] * dir.y;
        const Real hw = (m[0][3] * dir.x + m[1][3] * Real(0)) + m[2][3] * dir.y;
        out.horizonRow = hw > Real(1e-6) ? ndcToRow(std::clamp(hy / hw, Real(-kBig), Real(kBig))) : rows;
        traverse();
        if (terrain) {
            Real t0 = 0, t1 = 0;
            marchTerrain(gridInterval(t0, t1) ? t1 : Real(0), terrainEnd()); // beyond the grid
        }
        if (!columnDone()) {
            span(out.horizonRow, CITY_CLASS_GROUND, 0u,
                 Vec2<Real>(terrainAt(eye + dir * Real(1e4)), Real(0)));
            span(rows, CITY_CLASS_SKY, 0u, eye);
        }
    }
};

void requireConsistent(const BakedCity& city) {
    const GridSpec& g = city.manifest.grid;
    if (city.grid.width != g.cellsX || city.grid.height != g.cellsZ || city.grid.channels != 2 ||
        g.cellsX == 0 || g.cellsZ == 0) {
        throw std::invalid_argument("RayWalker: the grid texture does not match the manifest");
    }
}

// The shader's constant: a camera's tan of half the vertical field of view, in float.
float tanHalfFovY() {
    return float(std::tan(glm::radians(kVerticalFovDegrees) / 2.0));
}

CameraPose clampedPose(const CameraPose& pose) {
    CameraPose clamped = pose;
    clamped.pitchDegrees = std::clamp(pose.pitchDegrees, -89.0, 89.0);
    return clamped;
}

} // namespace

RayWalkView<float> rayWalkView(const CameraPose& pose, const std::array<double, 3>& sceneOrigin,
                               const Viewport& viewport) {
    const LocalCamera camera = makeLocalCamera(clampedPose(pose), sceneOrigin, viewport);
    return {camera.viewProjection, camera.eye, viewport};
}

RayWalkView<double> rayWalkViewDouble(const CameraPose& pose, const std::array<double, 3>& sceneOrigin,
                                      const Viewport& viewport) {
    const CameraPose clamped = clampedPose(pose);
    const glm::dvec3 eye = clamped.position - glm::dvec3(sceneOrigin[0], sceneOrigin[1], sceneOrigin[2]);
    const double yaw = glm::radians(clamped.yawDegrees);
    const glm::dvec3 forward = forwardFromYawPitch(clamped.yawDegrees, clamped.pitchDegrees);
    const glm::dvec3 right(-std::sin(yaw), 0.0, std::cos(yaw));
    const glm::dvec3 up = glm::normalize(glm::cross(right, forward));
    const glm::dmat4 viewMatrix = glm::lookAt(eye, eye + forward, up);
    const glm::dmat4 projection =
        glm::perspective(glm::radians(kVerticalFovDegrees), double(viewport.width) / double(viewport.height),
                         double(kNearPlane), double(kFarPlane));
    return {projection * viewMatrix, eye, viewport};
}

template <typename Real>
RayWalker<Real>::RayWalker(const BakedCity& city, const RayWalkView<Real>& view) : city_(city), view_(view) {
    requireConsistent(city);
    // As the renderer decides: a terrain with any sample off groundHeight switches the terrain path on.
    const Texture& t = city.terrain;
    const bool valid =
        t.width >= 1 && t.height >= 1 && t.channels == 1 && t.texels.size() == size_t(t.width) * t.height;
    float top = city.manifest.groundHeight;
    if (valid) {
        for (uint32_t bits : t.texels) {
            const float height = bitsFloat(bits);
            hasTerrain_ = hasTerrain_ || height != city.manifest.groundHeight;
            top = std::max(top, height);
        }
    }
    tallestWall_ = Real(std::max(city.manifest.tallestWall, top));
}

template <typename Real> RayWalkResult RayWalker<Real>::walk(glm::vec<2, Real> direction) const {
    RayWalkResult result;
    Walk<Real> w{city_, view_, hasTerrain_, tallestWall_, result};
    w.traceRay(direction);
    return result;
}

template <typename Real>
glm::vec<2, Real> RayWalker<Real>::columnRay(const CameraPose& pose, int column) const {
    // The renderer's uniforms (column_renderer.cpp render()), in float as it computes them.
    const CameraPose clamped = clampedPose(pose);
    const LocalCamera camera = makeLocalCamera(clamped, city_.manifest.origin, view_.viewport);
    const Viewport& v = view_.viewport;
    const float tanY = tanHalfFovY();
    const float tanX = tanY * float(v.width) / float(v.height);
    const double yaw = glm::radians(clamped.yawDegrees);
    const float horizontal =
        std::max(std::sqrt(camera.forward.x * camera.forward.x + camera.forward.z * camera.forward.z), 1e-3f);
    const glm::vec2 base = horizontal * glm::vec2(float(std::cos(yaw)), float(std::sin(yaw)));
    const glm::vec2 step = tanX * glm::vec2(camera.right.x, camera.right.z);
    const float ndcX = (2.0f * (float(column) + 0.5f)) / float(v.width) - 1.0f;
    return glm::vec<2, Real>(base + step * ndcX);
}

template class RayWalker<float>;
template class RayWalker<double>;

ImageRGBA8 rayWalkClassImage(const BakedCity& city, const CameraPose& pose, const Viewport& viewport,
                             bool exactProjection, RayWalkCounters* counters, double wedgeWidth) {
    return rayWalkClassImage(city, pose, rayWalkView(pose, city.manifest.origin, viewport), exactProjection,
                             counters, wedgeWidth);
}

ImageRGBA8 rayWalkClassImage(const BakedCity& city, const CameraPose& pose, const RayWalkView<float>& view,
                             bool exactProjection, RayWalkCounters* counters, double wedgeWidth) {
    const Viewport& viewport = view.viewport;
    ImageRGBA8 image;
    image.width = viewport.width;
    image.height = viewport.height;
    image.pixels.assign(size_t(viewport.width) * size_t(viewport.height) * 4, 0);
    const auto put = [&](int x, int row, uint32_t cls) {
        const uint32_t rgb = kClassColors[std::min<size_t>(cls, kClassColors.size() - 1)];
        uint8_t* p = image.pixels.data() +
                     (size_t(viewport.height - 1 - row) * size_t(viewport.width) + size_t(x)) * 4;
        p[0] = uint8_t(rgb >> 16);
        p[1] = uint8_t(rgb >> 8);
        p[2] = uint8_t(rgb);
        p[3] = 255;
    };
    const auto add = [&](const RayWalkCounters& c) {
        if (counters) {
            counters->cellsVisited += c.cellsVisited;
            counters->segmentTests += c.segmentTests;
            counters->hitsAccepted += c.hitsAccepted;
        }
    };
    const RayWalker<float> walker(city, view);
    const WedgeFan fan =
        exactProjection ? makeWedgeFan(pose, viewport, wedgeWidth) : WedgeFan{};
    if (fan.wedges == 0) {
        for (int column = 0; column < viewport.width; ++column) {
            const RayWalkResult r = walker.walk(walker.columnRay(pose, column));
            add(r.counters);
            for (const RaySpan& s : r.spans) {
                for (int row = s.bottom; row < s.top; ++row) {
                    put(column, row, s.cls);
                }
            }
        }
        return image;
    }
    for (int wedge = 0; wedge < fan.wedges; ++wedge) {
        const auto [rowLo, rowHi] = fan.drawnRows(wedge, viewport);
        if (rowLo >= rowHi) {
            continue;
        }
        const RayWalkResult r = walker.walk(fan.ray(wedge));
        add(r.counters);
        for (const RaySpan& s : r.spans) {
            for (int row = std::max(s.bottom, rowLo); row < std::min(s.top, rowHi); ++row) {
                const auto [x0, x1] = fan.ownedPixels(wedge, row, viewport.width);
                for (int x = x0; x < x1; ++x) {
                    put(x, row, s.cls);
                }
            }
        }
    }
    return image;
}

} // namespace city
