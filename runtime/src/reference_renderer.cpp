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

std::vector<Vertex> terrainMesh(const TerrainSpec& spec, const std::vector<float>& heights, float farPlane) {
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
    const std::vector<double> xs = lines(double(spec.originX), nx, spec.samplesX);
    const std::vector<double> zs = lines(double(spec.originZ), nz, spec.samplesZ);

    std::vector<float> y(xs.size() * zs.size());
    for (size_t b = 0; b < zs.size(); ++b)
        for (size_t a = 0; a < xs.size(); ++a)
            y[b * xs.size() + a] = terrainHeightAt(spec, texture, xs[a], zs[b]);
    std::vector<Vertex> v;
    v.reserve((xs.size() - 1) * (zs.size() - 1) * 6);
    const uint32_t g = CITY_CLASS_GROUND;
    const auto at = [&](size_t a, size_t b) { return Vertex{float(xs[a]), y[b * xs.size() + a], float(zs[b]), g}; };
    for (size_t b = 0; b + 1 < zs.size(); ++b)
        for (size_t a = 0; a + 1 < xs.size(); ++a) {
            const Vertex p = at(a, b), q = at(a + 1, b), r = at(a + 1, b + 1), s = at(a, b + 1);
            v.insert(v.end(), {p, q, r, p, r, s});
        }
    return v;
}

} // namespace

struct ReferenceRenderer::Impl {
    ReferenceScene scene;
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
    impl_->scene = scene;
    impl_->options = options;
    std::vector<Vertex> v;
    v.reserve(scene.walls.size() * 6);
    for (const Segment& s : scene.walls) {
        const uint32_t cls = (s.flags & CITY_FLAG_SHOP) ? CITY_CLASS_SHOP : CITY_CLASS_WALL;
        const Vertex a{s.x0, s.ymin, s.z0, cls}, b{s.x1, s.ymin, s.z1, cls}, c{s.x1, s.ymax, s.z1, cls},
            d{s.x0, s.ymax, s.z0, cls};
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
        const std::vector<Vertex> ground = terrainMesh(scene.terrain, scene.terrainHeights, options.farPlane);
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

uint64_t ReferenceRenderer::triangleCount() const { return (uint64_t(impl_->sceneVertices) + uint64_t(impl_->groundVertices)) / 3; }
uint32_t ReferenceRenderer::badRoofPolygons() const { return impl_->badRoofs; }

void ReferenceRenderer::render(const CameraPose& pose, const Viewport& viewport) {
    const ReferenceScene& scene = impl_->scene;
    if (impl_->groundRings) {
        const glm::dvec3 eye = pose.position - glm::dvec3(scene.origin[0], scene.origin[1], scene.origin[2]);
        const std::vector<Vertex> ground = groundRings(eye, impl_->ringHeight, impl_->options.farPlane);
        glNamedBufferSubData(impl_->buffer, GLintptr(size_t(impl_->sceneVertices) * sizeof(Vertex)),
                             GLsizeiptr(ground.size() * sizeof(Vertex)), ground.data());
    }
    const std::array<float, 16> vp = viewProjection(pose, scene.origin, viewport, impl_->options);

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
