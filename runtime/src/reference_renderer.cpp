#include "city/reference_renderer.h"
#include "city/error.h"
#include "city/gl_program.h"
#include "city/image_compare.h"

#include <epoxy/gl.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace city {

ReferenceScene referenceSceneFromBaked(const BakedCity& city) {
    ReferenceScene scene;
    scene.origin = city.manifest.origin;
    scene.groundHeight = city.manifest.groundHeight;
    scene.walls.reserve(size_t(city.manifest.segmentCount));
    for (uint64_t id = 0; id < city.manifest.segmentCount; ++id)
        scene.walls.push_back(readSegment(city.segments, uint32_t(id)));
    // The roof triangles (format v3), as stored.
    for (uint64_t id = 0; id < city.manifest.roofCount; ++id) {
        const RoofTriangle r = readRoof(city.roofs, uint32_t(id));
        scene.roofs.push_back({{r.ax, r.ay, r.az}, {r.bx, r.by, r.bz}, {r.cx, r.cy, r.cz}});
    }
    // The terrain, unless it is the plane at groundHeight (or not a usable texture: the column renderer
    // then draws that plane too).
    const TerrainSpec& spec = city.manifest.terrain;
    const Texture& t = city.terrain;
    const bool usable = spec.samplesX >= 1 && spec.samplesZ >= 1 && spec.cellSize > 0 && t.channels == 1 &&
                        t.width == spec.samplesX && t.height == spec.samplesZ &&
                        t.texels.size() == size_t(t.width) * size_t(t.height);
    if (usable && std::any_of(t.texels.begin(), t.texels.end(),
                              [&](uint32_t bits) { return bitsFloat(bits) != city.manifest.groundHeight; })) {
        scene.terrain = spec;
        scene.terrainHeights.reserve(t.texels.size());
        for (uint32_t bits : t.texels)
            scene.terrainHeights.push_back(bitsFloat(bits)); // row-major: texel (i, j) at j * width + i
    }
    return scene;
}

namespace {

double cross2(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// Inside or on the border of the counter-clockwise triangle abc.
bool inTriangle(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
    return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

} // namespace

bool triangulatePolygonXZ(const std::vector<glm::vec3>& polygon, std::vector<glm::vec3>& out) {
    // Drop repeated corners (and a closing corner equal to the first).
    std::vector<glm::vec3> p;
    for (const glm::vec3& v : polygon)
        if (p.empty() || v != p.back())
            p.push_back(v);
    while (p.size() > 1 && p.front() == p.back())
        p.pop_back();
    if (p.size() < 3)
        return false;
    double area = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        const glm::vec3 &a = p[i], &b = p[(i + 1) % p.size()];
        area += double(a.x) * double(b.z) - double(b.x) * double(a.z);
    }
    if (area == 0)
        return false;
    // Work counter-clockwise in (x, z).
    std::vector<size_t> idx(p.size());
    for (size_t i = 0; i < idx.size(); ++i)
        idx[i] = area > 0 ? i : p.size() - 1 - i;
    auto xz = [&](size_t i) { return glm::dvec2(p[idx[i]].x, p[idx[i]].z); };
    size_t guard = 0;
    while (idx.size() > 3 && guard < 4 * p.size() * p.size()) {
        ++guard;
        bool clipped = false;
        for (size_t i = 0; i < idx.size(); ++i) {
            const size_t ip = (i + idx.size() - 1) % idx.size(), in = (i + 1) % idx.size();
            const glm::dvec2 a = xz(ip), b = xz(i), c = xz(in);
            const double turn = cross2(a, b, c);
            if (turn < 0)
                continue; // reflex corner
            if (turn == 0) {
                idx.erase(idx.begin() + std::ptrdiff_t(i)); // collinear corner: no area to lose
                clipped = true;
                break;
            }
            bool empty = true;
            for (size_t k = 0; k < idx.size() && empty; ++k) {
                if (k == ip || k == i || k == in)
                    continue;
                const glm::dvec2 q = xz(k);
                if (q == a || q == b || q == c)
                    continue; // a repeated corner (a bridge to a hole) touches but does not block
                empty = !inTriangle(q, a, b, c);
            }
            if (!empty)
                continue;
            out.push_back(p[idx[ip]]);
            out.push_back(p[idx[i]]);
            out.push_back(p[idx[in]]);
            idx.erase(idx.begin() + std::ptrdiff_t(i));
            clipped = true;
            break;
        }
        if (!clipped)
            return false;
    }
    if (idx.size() == 3) {
        const glm::dvec2 a = xz(0), b = xz(1), c = xz(2);
        if (cross2(a, b, c) > 0) {
            out.push_back(p[idx[0]]);
            out.push_back(p[idx[1]]);
            out.push_back(p[idx[2]]);
        }
        return true;
    }
    return false;
}

namespace {

// triangulateTerrain's blocks. Positions are in sample units (i along x, j along z) until emitted.
constexpr uint32_t kTerrainBlock = 32; // cells per block side
constexpr int kBlockLevels = 6;        // level 0: every sample line (cells subdivided as needed); L: step 2^L
constexpr uint32_t kMaxCellSubdivision = 16; // as the exact mesh: within 5 mm for twists up to 5 m a cell

struct TerrainBlocks {
    const TerrainSpec& spec;
    const std::vector<float>& heights;
    uint32_t cellsX = 0, cellsZ = 0, blocksX = 0, blocksZ = 0;
    // Per block: an upper bound of the distance to the bilinear field at each level (level 0 unsubdivided).
    std::vector<std::array<float, kBlockLevels>> error{};
    // Per block, kTerrainBlock each: the largest |twist| over the cells of each column (x) and row (z).
    std::vector<float> columnTwist{}, rowTwist{};

    double h(uint32_t i, uint32_t j) const { return double(heights[size_t(j) * spec.samplesX + i]); }
    // The bilinear field at (u, v) in sample units, inside the rectangle.
    double field(double u, double v) const {
        const uint32_t i = std::min(uint32_t(u), cellsX - 1), j = std::min(uint32_t(v), cellsZ - 1);
        // Exact at samples (t = 0 or 1): blocks meeting at a sample line get bit-identical corners.
        const auto lerp = [](double a, double b, double t) { return t == 1.0 ? b : a + t * (b - a); };
        const double fu = u - double(i), fv = v - double(j);
        return lerp(lerp(h(i, j), h(i + 1, j), fu), lerp(h(i, j + 1), h(i + 1, j + 1), fu), fv);
    }
    uint32_t begin(uint32_t block) const { return block * kTerrainBlock; }
    uint32_t endX(uint32_t bx) const { return std::min(begin(bx) + kTerrainBlock, cellsX); }
    uint32_t endZ(uint32_t bz) const { return std::min(begin(bz) + kTerrainBlock, cellsZ); }
};

// The interval [a, b] of lines first, first + step, ..., last (always a line) that holds sample k.
std::pair<uint32_t, uint32_t> interval(uint32_t k, uint32_t first, uint32_t last, uint32_t step) {
    uint32_t a = first + (k - first) / step * step;
    if (a == last && last > first)
        a = first + (last - first - 1) / step * step;
    return {a, std::min(a + step, last)};
}

TerrainBlocks measureBlocks(const TerrainSpec& spec, const std::vector<float>& heights) {
    TerrainBlocks b{spec, heights};
    b.cellsX = spec.samplesX - 1;
    b.cellsZ = spec.samplesZ - 1;
    b.blocksX = (b.cellsX + kTerrainBlock - 1) / kTerrainBlock;
    b.blocksZ = (b.cellsZ + kTerrainBlock - 1) / kTerrainBlock;
    const size_t blocks = size_t(b.blocksX) * b.blocksZ;
    b.error.assign(blocks, {});
    b.columnTwist.assign(blocks * kTerrainBlock, 0.0f);
    b.rowTwist.assign(blocks * kTerrainBlock, 0.0f);
    for (uint32_t bz = 0; bz < b.blocksZ; ++bz)
        for (uint32_t bx = 0; bx < b.blocksX; ++bx) {
            const size_t id = size_t(bz) * b.blocksX + bx;
            const uint32_t i0 = b.begin(bx), i1 = b.endX(bx), j0 = b.begin(bz), j1 = b.endZ(bz);
            double maxTwist = 0;
            for (uint32_t j = j0; j < j1; ++j)
                for (uint32_t i = i0; i < i1; ++i) {
                    const double twist =
                        std::abs(b.h(i, j) - b.h(i + 1, j) - b.h(i, j + 1) + b.h(i + 1, j + 1));
                    float& column = b.columnTwist[id * kTerrainBlock + (i - i0)];
                    float& row = b.rowTwist[id * kTerrainBlock + (j - j0)];
                    column = std::max(column, float(twist));
                    row = std::max(row, float(twist));
                    maxTwist = std::max(maxTwist, twist);
                }
            // A bilinear patch is farthest from its two triangles by |twist| / 4 (on the diagonal). At a
            // coarser step the difference between the field and a coarse triangle is harmonic on each cell
            // piece, so it peaks at samples or on the diagonal, where it exceeds the chord of its ends by at
            // most |twist| / 4 of a cell it crosses: the samples' distance plus that bounds it.
            b.error[id][0] = float(maxTwist / 4.0);
            for (int level = 1; level < kBlockLevels; ++level) {
                const uint32_t step = 1u << level;
                double worst = 0;
                for (uint32_t j = j0; j <= j1; ++j) {
                    const auto [za, zb] = interval(j, j0, j1, step);
                    const double v = zb > za ? double(j - za) / double(zb - za) : 0.0;
                    for (uint32_t i = i0; i <= i1; ++i) {
                        const auto [xa, xb] = interval(i, i0, i1, step);
                        const double u = xb > xa ? double(i - xa) / double(xb - xa) : 0.0;
                        const double hp = b.h(xa, za), hq = b.h(xb, za), hr = b.h(xb, zb), hs = b.h(xa, zb);
                        // The triangles p q r and p r s of the rectangle, split along p-r (u = v).
                        const double coarse =
                            u >= v ? hp + u * (hq - hp) + v * (hr - hq) : hp + v * (hs - hp) + u * (hr - hs);
                        worst = std::max(worst, std::abs(b.h(i, j) - coarse));
                    }
                }
                // The twist term only where a coarse diagonal crosses the cell: in a square quad the cells on
                // its diagonal; in a clipped (non-square) one at the block's far edge, every cell.
                double diagonalTwist = 0;
                for (uint32_t j = j0; j < j1; ++j) {
                    const auto [za, zb] = interval(j, j0, j1, step);
                    for (uint32_t i = i0; i < i1; ++i) {
                        const auto [xa, xb] = interval(i, i0, i1, step);
                        if (xb - xa == zb - za && i - xa != j - za)
                            continue;
                        diagonalTwist = std::max(
                            diagonalTwist, std::abs(b.h(i, j) - b.h(i + 1, j) - b.h(i, j + 1) + b.h(i + 1, j + 1)));
                    }
                }
                b.error[id][size_t(level)] = float(worst + diagonalTwist / 4.0);
            }
        }
    return b;
}

uint32_t subdivisions(float twist, double tolerance) {
    const double n = std::ceil(std::sqrt(double(twist) / (4.0 * tolerance)));
    return uint32_t(std::clamp(n, 1.0, double(kMaxCellSubdivision)));
}

int blockLevel(const TerrainBlocks& b, size_t id, double tolerance) {
    for (int level = kBlockLevels - 1; level >= 1; --level)
        if (double(b.error[id][size_t(level)]) <= tolerance)
            return level;
    return 0;
}

// A block's lines along x (alongX) or z, in sample units.
std::vector<double> blockLines(const TerrainBlocks& b, uint32_t bx, uint32_t bz, bool alongX,
                               double tolerance) {
    const size_t id = size_t(bz) * b.blocksX + bx;
    const uint32_t first = alongX ? b.begin(bx) : b.begin(bz), last = alongX ? b.endX(bx) : b.endZ(bz);
    const int level = blockLevel(b, id, tolerance);
    std::vector<double> lines;
    if (level > 0) {
        for (uint32_t k = first; k < last; k += 1u << level)
            lines.push_back(double(k));
    } else {
        const float* twist = (alongX ? b.columnTwist.data() : b.rowTwist.data()) + id * kTerrainBlock;
        for (uint32_t k = first; k < last; ++k) {
            const uint32_t n = subdivisions(twist[k - first], tolerance);
            for (uint32_t s = 0; s < n; ++s)
                lines.push_back(double(k) + double(s) / double(n));
        }
    }
    lines.push_back(double(last));
    return lines;
}

// Visits every block at `tolerance` with its lines and, per edge (-x, +x, -z, +z), whether it needs a skirt.
template <class Visit> void forEachBlock(const TerrainBlocks& b, double tolerance, Visit visit) {
    for (uint32_t bz = 0; bz < b.blocksZ; ++bz)
        for (uint32_t bx = 0; bx < b.blocksX; ++bx) {
            const std::vector<double> xs = blockLines(b, bx, bz, true, tolerance),
                                      zs = blockLines(b, bx, bz, false, tolerance);
            const std::array<bool, 4> skirt = {
                bx == 0 || blockLines(b, bx - 1, bz, false, tolerance) != zs,
                bx + 1 == b.blocksX || blockLines(b, bx + 1, bz, false, tolerance) != zs,
                bz == 0 || blockLines(b, bx, bz - 1, true, tolerance) != xs,
                bz + 1 == b.blocksZ || blockLines(b, bx, bz + 1, true, tolerance) != xs};
            visit(xs, zs, skirt);
        }
}

uint64_t blockTriangles(const std::vector<double>& xs, const std::vector<double>& zs,
                        const std::array<bool, 4>& skirt) {
    uint64_t n = 2 * uint64_t(xs.size() - 1) * uint64_t(zs.size() - 1);
    n += 2 * uint64_t(zs.size() - 1) * (uint64_t(skirt[0]) + uint64_t(skirt[1]));
    n += 2 * uint64_t(xs.size() - 1) * (uint64_t(skirt[2]) + uint64_t(skirt[3]));
    return n;
}

} // namespace

TerrainTriangles triangulateTerrain(const TerrainSpec& spec, const std::vector<float>& heights,
                                    double tolerance, uint64_t maxTriangles) {
    if (heights.size() != size_t(spec.samplesX) * size_t(spec.samplesZ) || !(spec.cellSize > 0) ||
        !(tolerance > 0))
        throw Error(ExitCode::Runtime, "triangulateTerrain: " + std::to_string(heights.size()) +
                                           " heights for a " + std::to_string(spec.samplesX) + "x" +
                                           std::to_string(spec.samplesZ) + " terrain");
    TerrainTriangles out;
    out.tolerance = tolerance;
    if (spec.samplesX < 2 || spec.samplesZ < 2)
        return out;
    const TerrainBlocks b = measureBlocks(spec, heights);
    for (;;) {
        uint64_t count = 0;
        forEachBlock(b, out.tolerance, [&](const auto& xs, const auto& zs, const auto& skirt) {
            count += blockTriangles(xs, zs, skirt);
        });
        if (maxTriangles == 0 || count <= maxTriangles || out.tolerance > 1e6)
            break;
        out.tolerance *= 2.0;
    }
    const double cell = double(spec.cellSize), depth = 2.0 * out.tolerance;
    const auto corner = [&](double u, double v, double drop = 0.0) {
        return glm::vec3(float(double(spec.originX) + u * cell), float(b.field(u, v) - drop),
                         float(double(spec.originZ) + v * cell));
    };
    const auto quad = [&](glm::vec3 p, glm::vec3 q, glm::vec3 r, glm::vec3 s) {
        out.corners.insert(out.corners.end(), {p, q, r, p, r, s});
    };
    forEachBlock(
        b, out.tolerance,
        [&](const std::vector<double>& xs, const std::vector<double>& zs, const std::array<bool, 4>& skirt) {
            std::vector<glm::vec3> row0, row1;
            for (size_t a = 0; a < xs.size(); ++a)
                row0.push_back(corner(xs[a], zs[0]));
            for (size_t c = 0; c + 1 < zs.size(); ++c) {
                row1.clear();
                for (size_t a = 0; a < xs.size(); ++a)
                    row1.push_back(corner(xs[a], zs[c + 1]));
                for (size_t a = 0; a + 1 < xs.size(); ++a)
                    quad(row0[a], row0[a + 1], row1[a + 1], row1[a]);
                row0.swap(row1);
            }
            // Skirts: each edge's vertices and the same 2 * tolerance lower.
            const auto edge = [&](bool alongX, double fixed, const std::vector<double>& lines) {
                for (size_t k = 0; k + 1 < lines.size(); ++k) {
                    const double a = lines[k], c = lines[k + 1];
                    const glm::vec3 p = alongX ? corner(a, fixed) : corner(fixed, a),
                                    q = alongX ? corner(c, fixed) : corner(fixed, c);
                    quad(p, q, q - glm::vec3(0, float(depth), 0), p - glm::vec3(0, float(depth), 0));
                }
            };
            if (skirt[0])
                edge(false, xs.front(), zs);
            if (skirt[1])
                edge(false, xs.back(), zs);
            if (skirt[2])
                edge(true, zs.front(), xs);
            if (skirt[3])
                edge(true, zs.back(), xs);
        });
    return out;
}

namespace {

constexpr const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in uint surfaceClass;
uniform mat4 viewProjection;
flat out uint vClass;
void main() {
    vClass = surfaceClass;
    gl_Position = viewProjection * vec4(position, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 450 core
flat in uint vClass;
uniform vec3 classColors[5];
layout(location = 0) out vec4 color;
layout(location = 1) out float fragmentCount;
void main() {
    color = vec4(classColors[vClass], 1.0);
    fragmentCount = 1.0;
}
)";

struct Vertex {
    float x, y, z;
    uint32_t cls;
};

// View-projection for the DESIGN camera convention, computed here from the pose rather than taken from
// makeLocalCamera, so that the oracle does not share the camera code under test. Column-major.
// Depth is reversed (near -> 1, far -> 0) for use with glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE).
std::array<float, 16> viewProjection(const CameraPose& pose, const std::array<double, 3>& origin,
                                     const Viewport& viewport, const ReferenceOptions& options) {
    const double deg = std::numbers::pi / 180.0;
    const double yaw = pose.yawDegrees * deg, pitch = pose.pitchDegrees * deg;
    const glm::dvec3 eye = pose.position - glm::dvec3(origin[0], origin[1], origin[2]);
    const glm::dvec3 f(std::cos(pitch) * std::cos(yaw), std::sin(pitch), std::cos(pitch) * std::sin(yaw));
    const glm::dvec3 r = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0)));
    const glm::dvec3 u = glm::cross(r, f);
    const double focal = 1.0 / std::tan(0.5 * kVerticalFovDegrees * deg);
    const double aspect = double(viewport.width) / double(viewport.height);
    const double n = options.nearPlane, fa = options.farPlane;
    const double a = n / (fa - n), b = n * fa / (fa - n);
    // Rows of the view matrix: r, u, -f, translation -dot(axis, eye).
    const glm::dvec4 rowR(r, -glm::dot(r, eye)), rowU(u, -glm::dot(u, eye)), rowB(-f, glm::dot(f, eye));
    const glm::dvec4 clipW = -rowB;                             // w = -z_view
    // The image shifted by pixelShift pixels: NDC moves by 2 * shift / size, i.e. clip by that times w.
    const glm::dvec4 clipX = rowR * (focal / aspect) + clipW * (2.0 * double(options.pixelShift[0]) / double(viewport.width));
    const glm::dvec4 clipY = rowU * focal + clipW * (2.0 * double(options.pixelShift[1]) / double(viewport.height));
    const glm::dvec4 clipZ = rowB * a + glm::dvec4(0, 0, 0, b); // a * z_view + b
    std::array<float, 16> m{};
    for (int col = 0; col < 4; ++col) {
        m[size_t(4 * col + 0)] = float(clipX[col]);
        m[size_t(4 * col + 1)] = float(clipY[col]);
        m[size_t(4 * col + 2)] = float(clipZ[col]);
        m[size_t(4 * col + 3)] = float(clipW[col]);
    }
    return m;
}

// The ground plane as square rings around the eye, each 10 times wider than the one inside, out to
// twice `farPlane` (which clips it). One huge quad would do in exact arithmetic, but clipping a
// triangle with corners kilometres away against a near plane millimetres from the eye loses the
// ground under the eye on llvmpipe (a wedge of sky appeared below the horizon).
constexpr int kGroundRings = 8;
constexpr GLsizei kGroundVertices = 6 + kGroundRings * 4 * 6;

std::vector<Vertex> groundRings(const glm::dvec3& eye, float y, float farPlane) {
    std::vector<Vertex> v;
    v.reserve(size_t(kGroundVertices));
    const uint32_t g = CITY_CLASS_GROUND;
    auto at = [&](double dx, double dz) { return Vertex{float(eye.x + dx), y, float(eye.z + dz), g}; };
    auto quad = [&](const Vertex& a, const Vertex& b, const Vertex& c, const Vertex& d) {
        v.insert(v.end(), {a, b, c, a, c, d});
    };
    const double outer = 2.0 * double(farPlane);
    double r = outer / std::pow(10.0, kGroundRings); // the innermost square's half side
    quad(at(-r, -r), at(r, -r), at(r, r), at(-r, r));
    for (int k = 0; k < kGroundRings; ++k) {
        const double R = r * 10.0;
        quad(at(-R, -R), at(R, -R), at(r, -r), at(-r, -r)); // the four trapezoids between r and R
        quad(at(R, -R), at(R, R), at(r, r), at(r, -r));
        quad(at(R, R), at(-R, R), at(-r, r), at(r, r));
        quad(at(-R, R), at(-R, -R), at(-r, -r), at(-r, r));
        r = R;
    }
    return v;
}

// The terrain's ground as a static mesh. Its breakpoints along each axis are the sample lines, each
// terrain cell subdivided n times (n from the cell's twist, so that the two triangles of a sub-quad lie
// within kTerrainTolerance of the bilinear surface), and outside the sampled rectangle lines at 1, 10,
// 100, ... cell sizes from its edge out to 2 * farPlane beyond it: like the plane's rings, no triangle near
// the eye is huge. Every rectangle of that tensor grid becomes two triangles whose corner heights are the
// format's own terrainHeightAt. Outside the rectangle the clamped function is planar on every such
// rectangle (constant across the edge, linear along it between samples), so the skirt is exact; and
// with one subdivision per column and per row of cells there are no T-junctions to crack.
constexpr double kTerrainTolerance = 5e-3; // metres: 0.1 pixel at 10 m in a 181-row view
constexpr uint32_t kMaxTerrainSubdivision = 16; // so within tolerance for twists up to 5 m a cell

std::vector<Vertex> terrainMesh(const TerrainSpec& spec, const std::vector<float>& heights, float farPlane,
                                uint64_t maxTriangles, double& tolerance) {
    if (spec.samplesX < 1 || spec.samplesZ < 1 || !(spec.cellSize > 0) ||
        heights.size() != size_t(spec.samplesX) * size_t(spec.samplesZ))
        throw Error(ExitCode::Runtime, "ReferenceScene: terrainHeights holds " + std::to_string(heights.size()) +
                                           " heights for a " + std::to_string(spec.samplesX) + "x" +
                                           std::to_string(spec.samplesZ) + " terrain of cell size " +
                                           std::to_string(spec.cellSize));
    Texture texture{spec.samplesX, spec.samplesZ, 1, {}};
    texture.texels.reserve(heights.size());
    for (float h : heights)
        texture.texels.push_back(floatBits(h));
    const auto sample = [&](uint32_t i, uint32_t j) { return double(heights[size_t(j) * spec.samplesX + i]); };

    // Subdivisions per column (x) and row (z) of cells: a bilinear patch with twist a = h00 - h10 - h01 +
    // h11 is farthest from its two triangles by |a| / 4, so n x m sub-quads are within |a| / (4 n m).
    std::vector<uint32_t> nx(spec.samplesX > 1 ? spec.samplesX - 1 : 0, 1), nz(spec.samplesZ > 1 ? spec.samplesZ - 1 : 0, 1);
    for (uint32_t j = 0; j < nz.size(); ++j)
        for (uint32_t i = 0; i < nx.size(); ++i) {
            const double twist = std::abs(sample(i, j) - sample(i + 1, j) - sample(i, j + 1) + sample(i + 1, j + 1));
            const double n = std::ceil(std::sqrt(twist / (4.0 * kTerrainTolerance)));
            const uint32_t k = uint32_t(std::clamp(n, 1.0, double(kMaxTerrainSubdivision)));
            nx[i] = std::max(nx[i], k);
            nz[j] = std::max(nz[j], k);
        }

    const double cell = double(spec.cellSize), reach = 2.0 * double(farPlane);
    const auto lines = [&](double origin, const std::vector<uint32_t>& n, uint32_t samples) {
        const double first = origin, last = origin + double(samples - 1) * cell;
        std::vector<double> skirt; // distances from the edge
        for (double d = cell; d < reach; d *= 10.0)
            skirt.push_back(d);
        skirt.push_back(reach);
        std::vector<double> v;
        for (size_t k = skirt.size(); k-- > 0;)
            v.push_back(first - skirt[k]);
        for (uint32_t k = 0; k + 1 < samples; ++k)
            for (uint32_t s = 0; s < n[k]; ++s)
                v.push_back(origin + (double(k) + double(s) / double(n[k])) * cell);
        v.push_back(last);
        for (double d : skirt)
            v.push_back(last + d);
        return v;
    };
    std::vector<double> xs = lines(double(spec.originX), nx, spec.samplesX);
    std::vector<double> zs = lines(double(spec.originZ), nz, spec.samplesZ);
    tolerance = kTerrainTolerance;
    // Too many for the exact mesh: triangulateTerrain's blocks inside the rectangle, and the skirt beyond
    // it from the tensor grid of sample lines alone (outside, the clamped field is planar on each of its
    // rectangles; the blocks' border skirts close the T-junctions where they meet).
    TerrainTriangles inside;
    const bool adaptive = maxTriangles > 0 &&
                          double(xs.size() - 1) * double(zs.size() - 1) * 2.0 > double(maxTriangles) &&
                          spec.samplesX > 1 && spec.samplesZ > 1;
    size_t skirtLines = 0;
    if (adaptive) {
        std::fill(nx.begin(), nx.end(), 1u);
        std::fill(nz.begin(), nz.end(), 1u);
        xs = lines(double(spec.originX), nx, spec.samplesX);
        zs = lines(double(spec.originZ), nz, spec.samplesZ);
        skirtLines = (xs.size() - spec.samplesX) / 2;
        const uint64_t outside =
            2 * (uint64_t(xs.size() - 1) * (zs.size() - 1) - uint64_t(nx.size()) * nz.size());
        inside = triangulateTerrain(spec, heights, kTerrainTolerance,
                                    maxTriangles > outside ? maxTriangles - outside : 1);
        tolerance = inside.tolerance;
    }

    std::vector<float> y(xs.size() * zs.size());
    for (size_t b = 0; b < zs.size(); ++b)
        for (size_t a = 0; a < xs.size(); ++a)
            y[b * xs.size() + a] = terrainHeightAt(spec, texture, xs[a], zs[b]);
    std::vector<Vertex> v;
    const uint32_t g = CITY_CLASS_GROUND;
    v.reserve(adaptive ? inside.corners.size() + 12 * (xs.size() + zs.size()) * skirtLines
                       : (xs.size() - 1) * (zs.size() - 1) * 6);
    for (const glm::vec3& c : inside.corners)
        v.push_back({c.x, c.y, c.z, g});
    const auto inRectangle = [&](size_t a, size_t samples) {
        return a >= skirtLines && a + 1 < skirtLines + samples;
    };
    const auto at = [&](size_t a, size_t b) {
        return Vertex{float(xs[a]), y[b * xs.size() + a], float(zs[b]), g};
    };
    for (size_t b = 0; b + 1 < zs.size(); ++b)
        for (size_t a = 0; a + 1 < xs.size(); ++a) {
            if (adaptive && inRectangle(a, spec.samplesX) && inRectangle(b, spec.samplesZ))
                continue; // the blocks'
            const Vertex p = at(a, b), q = at(a + 1, b), r = at(a + 1, b + 1), s = at(a, b + 1);
            v.insert(v.end(), {p, q, r, p, r, s});
        }
    return v;
}

} // namespace

struct ReferenceRenderer::Impl {
    std::array<double, 3> origin{0, 0,
                                 0}; // the scene's (its walls and terrain live in the vertex buffer only)
    double terrainTolerance = 0;
    ReferenceOptions options;
    GLuint program = 0, vao = 0, buffer = 0;
    GLsizei sceneVertices = 0;
    GLsizei groundVertices = 0;
    bool groundRings = true; // the plane, rewritten around the eye every frame; else the static terrain mesh
    float ringHeight = 0;
    uint32_t badRoofs = 0;
    GLint locViewProjection = -1;
};

ReferenceRenderer::ReferenceRenderer(const ReferenceScene& scene, const ReferenceOptions& options)
    : impl_(std::make_unique<Impl>()) {
    impl_->origin = scene.origin;
    impl_->options = options;
    std::vector<Vertex> v;
    v.reserve(scene.walls.size() * 6);
    for (const Segment& s : scene.walls) {
        const uint32_t cls = (s.flags & CITY_FLAG_SHOP) ? CITY_CLASS_SHOP : CITY_CLASS_WALL;
        const Vertex a{s.x0, s.ymin, s.z0, cls}, b{s.x1, s.ymin, s.z1, cls}, c{s.x1, segmentTopAt(s, 1.0f), s.z1, cls},
            d{s.x0, segmentTopAt(s, 0.0f), s.z0, cls};
        v.insert(v.end(), {a, b, c, a, c, d});
    }
    std::vector<glm::vec3> tris;
    for (const std::vector<glm::vec3>& roof : scene.roofs) {
        tris.clear();
        if (!triangulatePolygonXZ(roof, tris))
            ++impl_->badRoofs;
        for (const glm::vec3& p : tris)
            v.push_back({p.x, p.y, p.z, CITY_CLASS_CEILING});
    }
    impl_->sceneVertices = GLsizei(v.size());
    // A one-sample terrain is the plane at its height, drawn as the plane.
    const bool oneSample = scene.terrainHeights.size() == 1 && scene.terrain.samplesX == 1 && scene.terrain.samplesZ == 1;
    impl_->ringHeight = oneSample ? scene.terrainHeights[0] : scene.groundHeight;
    if (!scene.terrainHeights.empty() && !oneSample) {
        const std::vector<Vertex> ground = terrainMesh(scene.terrain, scene.terrainHeights, options.farPlane,
                                                       options.maxTerrainTriangles, impl_->terrainTolerance);
        impl_->groundRings = false;
        impl_->groundVertices = GLsizei(ground.size());
        v.insert(v.end(), ground.begin(), ground.end());
    }
    if (impl_->groundRings) {
        // The plane is rewritten around the eye every frame, after the scene.
        impl_->groundVertices = kGroundVertices;
        v.resize(v.size() + kGroundVertices, Vertex{0, 0, 0, CITY_CLASS_GROUND});
    }

    impl_->program = linkProgram({{GL_VERTEX_SHADER, "reference renderer vertex shader", kVertexShader},
                                  {GL_FRAGMENT_SHADER, "reference renderer fragment shader", kFragmentShader}});
    impl_->locViewProjection = glGetUniformLocation(impl_->program, "viewProjection");
    float colors[15];
    for (size_t k = 0; k < 5; ++k)
        for (size_t c = 0; c < 3; ++c)
            colors[3 * k + c] = float((kClassColors[k] >> (16 - 8 * c)) & 0xFFu) / 255.0f;
    glProgramUniform3fv(impl_->program, glGetUniformLocation(impl_->program, "classColors"), 5, colors);

    glCreateBuffers(1, &impl_->buffer);
    glNamedBufferStorage(impl_->buffer, GLsizeiptr(v.size() * sizeof(Vertex)), v.data(), GL_DYNAMIC_STORAGE_BIT);
    glCreateVertexArrays(1, &impl_->vao);
    glVertexArrayVertexBuffer(impl_->vao, 0, impl_->buffer, 0, sizeof(Vertex));
    glEnableVertexArrayAttrib(impl_->vao, 0);
    glVertexArrayAttribFormat(impl_->vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(impl_->vao, 0, 0);
    glEnableVertexArrayAttrib(impl_->vao, 1);
    glVertexArrayAttribIFormat(impl_->vao, 1, 1, GL_UNSIGNED_INT, offsetof(Vertex, cls));
    glVertexArrayAttribBinding(impl_->vao, 1, 0);
}

ReferenceRenderer::~ReferenceRenderer() {
    glDeleteVertexArrays(1, &impl_->vao);
    glDeleteBuffers(1, &impl_->buffer);
    glDeleteProgram(impl_->program);
}

uint64_t ReferenceRenderer::triangleCount() const {
    return (uint64_t(impl_->sceneVertices) + uint64_t(impl_->groundVertices)) / 3;
}
uint32_t ReferenceRenderer::badRoofPolygons() const {
    return impl_->badRoofs;
}
double ReferenceRenderer::terrainTolerance() const {
    return impl_->terrainTolerance;
}

void ReferenceRenderer::render(const CameraPose& pose, const Viewport& viewport) {
    const std::array<double, 3>& origin = impl_->origin;
    if (impl_->groundRings) {
        const glm::dvec3 eye = pose.position - glm::dvec3(origin[0], origin[1], origin[2]);
        const std::vector<Vertex> ground = groundRings(eye, impl_->ringHeight, impl_->options.farPlane);
        glNamedBufferSubData(impl_->buffer, GLintptr(size_t(impl_->sceneVertices) * sizeof(Vertex)),
                             GLsizeiptr(ground.size() * sizeof(Vertex)), ground.data());
    }
    const std::array<float, 16> vp = viewProjection(pose, origin, viewport, impl_->options);

    GLint oldDepthFunc = GL_LESS, oldClipOrigin = GL_LOWER_LEFT, oldClipDepth = GL_NEGATIVE_ONE_TO_ONE;
    glGetIntegerv(GL_DEPTH_FUNC, &oldDepthFunc);
    glGetIntegerv(GL_CLIP_ORIGIN, &oldClipOrigin);
    glGetIntegerv(GL_CLIP_DEPTH_MODE, &oldClipDepth);
    const GLboolean oldDepthTest = glIsEnabled(GL_DEPTH_TEST), oldCull = glIsEnabled(GL_CULL_FACE);
    const GLboolean oldBlend0 = glIsEnabledi(GL_BLEND, 0);

    glViewport(0, 0, viewport.width, viewport.height);
    const float sky[4] = {0.0f, 1.0f, 1.0f, 1.0f}, farDepth = 0.0f;
    glClearBufferfv(GL_COLOR, 0, sky);
    glClearBufferfv(GL_DEPTH, 0, &farDepth);
    glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GREATER);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    glDisablei(GL_BLEND, 0);
    glUseProgram(impl_->program);
    glProgramUniformMatrix4fv(impl_->program, impl_->locViewProjection, 1, GL_FALSE, vp.data());
    glBindVertexArray(impl_->vao);
    glDrawArrays(GL_TRIANGLES, 0, impl_->sceneVertices + impl_->groundVertices);
    glBindVertexArray(0);
    glUseProgram(0);

    glDepthFunc(GLenum(oldDepthFunc));
    glClipControl(GLenum(oldClipOrigin), GLenum(oldClipDepth));
    if (!oldDepthTest)
        glDisable(GL_DEPTH_TEST);
    if (oldCull)
        glEnable(GL_CULL_FACE);
    if (oldBlend0)
        glEnablei(GL_BLEND, 0);
}

} // namespace city
