#include "city/mesh_renderer.h"
#include "city/error.h"
#include "city/gl_program.h"
#include "city/gpu_layout.h"

#include <epoxy/gl.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace city {

namespace {

struct Vertex {
    float x, y, z;
    uint32_t cls;
};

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

// Class colours as in the DESIGN conventions, indexed by CITY_CLASS_*.
constexpr const char* kFragmentShader = R"(#version 450 core
flat in uint vClass;
layout(location = 0) out vec4 color;
layout(location = 1) out float fragmentCount;
const vec3 kColors[5] = vec3[5](vec3(0, 1, 0), vec3(1, 1, 0), vec3(1, 128.0 / 255.0, 0), vec3(0, 0, 1), vec3(0, 1, 1));
void main() {
    color = vec4(kColors[min(vClass, 4u)], 1.0);
    fragmentCount = 1.0;
}
)";

double cross2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool insideTriangle(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

// The ground plane as square rings around the eye, each ring ten times wider than the one inside, out
// to twice the far plane. One huge quad clipped against a near plane millimetres from the eye loses
// precision in the clipper; small triangles near the eye do not.
constexpr int kGroundRings = 8;
constexpr GLsizei kGroundVertices = 6 + kGroundRings * 4 * 6;

void groundRings(const glm::dvec3& eye, float y, float farPlane, Vertex* out) {
    size_t n = 0;
    auto at = [&](double dx, double dz) { return Vertex{float(eye.x + dx), y, float(eye.z + dz), uint32_t(CITY_CLASS_GROUND)}; };
    auto quad = [&](const Vertex& a, const Vertex& b, const Vertex& c, const Vertex& d) {
        out[n++] = a;
        out[n++] = b;
        out[n++] = c;
        out[n++] = a;
        out[n++] = c;
        out[n++] = d;
    };
    double r = 2.0 * double(farPlane) / std::pow(10.0, kGroundRings);
    quad(at(-r, -r), at(r, -r), at(r, r), at(-r, r));
    for (int k = 0; k < kGroundRings; ++k) {
        const double R = r * 10.0;
        quad(at(-R, -R), at(R, -R), at(r, -r), at(-r, -r));
        quad(at(R, -R), at(R, R), at(r, r), at(r, -r));
        quad(at(R, R), at(-R, R), at(-r, r), at(r, r));
        quad(at(-R, R), at(-R, -R), at(-r, -r), at(-r, r));
        r = R;
    }
}

// Reversed-Z view-projection (near -> 1, far -> 0, glClipControl ZERO_TO_ONE) for the DESIGN camera,
// computed in double from the pose, column-major.
std::array<float, 16> viewProjection(const CameraPose& pose, const std::array<double, 3>& origin, const Viewport& viewport,
                                     double n, double fa) {
    const double deg = std::numbers::pi / 180.0;
    const glm::dvec3 eye = pose.position - glm::dvec3(origin[0], origin[1], origin[2]);
    const glm::dvec3 f = forwardFromYawPitch(pose.yawDegrees, pose.pitchDegrees);
    glm::dvec3 r = glm::cross(f, glm::dvec3(0, 1, 0));
    r = glm::length(r) > 1e-12 ? glm::normalize(r) : glm::dvec3(-std::sin(pose.yawDegrees * deg), 0, std::cos(pose.yawDegrees * deg));
    const glm::dvec3 u = glm::cross(r, f);
    const double focal = 1.0 / std::tan(0.5 * kVerticalFovDegrees * deg);
    const double aspect = double(viewport.width) / double(viewport.height);
    const double a = n / (fa - n), b = n * fa / (fa - n);
    const glm::dvec4 rowR(r, -glm::dot(r, eye)), rowU(u, -glm::dot(u, eye)), rowB(-f, glm::dot(f, eye));
    const glm::dvec4 clip[4] = {rowR * (focal / aspect), rowU * focal, rowB * a + glm::dvec4(0, 0, 0, b), -rowB};
    std::array<float, 16> m{};
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row)
            m[size_t(4 * col + row)] = float(clip[row][col]);
    return m;
}

} // namespace

struct MeshRenderer::Impl {
    MeshRendererOptions options;
    std::vector<Vertex> vertices; // scene triangles, then room for the ground rings
    uint64_t wallVertices = 0, skipped = 0, bad = 0;
    GLsizei sceneVertices = 0;
    bool uploaded = false;
    GLuint program = 0, vao = 0, buffer = 0, query = 0;
    GLint locViewProjection = -1;
};

MeshRenderer::MeshRenderer(const MeshRendererOptions& options) : impl_(std::make_unique<Impl>()) { impl_->options = options; }

MeshRenderer::~MeshRenderer() {
    if (impl_->uploaded) {
        glDeleteQueries(1, &impl_->query);
        glDeleteVertexArrays(1, &impl_->vao);
        glDeleteBuffers(1, &impl_->buffer);
        glDeleteProgram(impl_->program);
    }
}

bool MeshRenderer::addPolygon(std::span<const glm::dvec3> corners) { return add(corners, false); }
bool MeshRenderer::addGroundPolygon(std::span<const glm::dvec3> corners) { return add(corners, true); }

bool MeshRenderer::add(std::span<const glm::dvec3> corners, bool ground) {
    Impl& s = *impl_;
    if (s.uploaded)
        throw Error(ExitCode::Runtime, "mesh renderer: addPolygon after the first render");
    const glm::dvec3 origin(s.options.origin[0], s.options.origin[1], s.options.origin[2]);
    // Local coordinates in double, repeated corners (and a closing repeat of the first) dropped.
    std::vector<glm::dvec3> p;
    p.reserve(corners.size());
    for (const glm::dvec3& c : corners) {
        const glm::dvec3 local = c - origin;
        if (p.empty() || local != p.back())
            p.push_back(local);
    }
    while (p.size() > 1 && p.front() == p.back())
        p.pop_back();
    if (p.size() < 3) {
        ++s.skipped;
        return false;
    }
    // Newell normal, relative to the first corner.
    glm::dvec3 normal(0.0);
    for (size_t i = 0; i < p.size(); ++i) {
        const glm::dvec3 a = p[i] - p[0], b = p[(i + 1) % p.size()] - p[0];
        normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    const double length = glm::length(normal);
    if (!(length > 0)) {
        ++s.skipped;
        return false;
    }
    double ymin = p[0].y;
    for (const glm::dvec3& c : p)
        ymin = std::min(ymin, c.y);
    uint32_t cls = ground ? uint32_t(CITY_CLASS_GROUND) : uint32_t(CITY_CLASS_CEILING);
    if (!ground && std::abs(normal.y) / length <= s.options.verticalTolerance)
        cls = ymin - double(s.options.groundHeight) < s.options.shopHeight ? CITY_CLASS_SHOP : CITY_CLASS_WALL;

    // Project onto the plane of the two axes other than the normal's dominant one, counter-clockwise.
    const glm::dvec3 an = glm::abs(normal);
    const int drop = an.x >= an.y && an.x >= an.z ? 0 : (an.y >= an.z ? 1 : 2);
    const int ua = drop == 0 ? 1 : 0, va = drop == 2 ? 1 : 2;
    std::vector<glm::dvec2> q(p.size());
    double area = 0;
    for (size_t i = 0; i < p.size(); ++i)
        q[i] = glm::dvec2(p[i][ua] - p[0][ua], p[i][va] - p[0][va]);
    for (size_t i = 0; i < q.size(); ++i)
        area += q[i].x * q[(i + 1) % q.size()].y - q[(i + 1) % q.size()].x * q[i].y;
    std::vector<size_t> idx(p.size());
    for (size_t i = 0; i < idx.size(); ++i)
        idx[i] = area > 0 ? i : p.size() - 1 - i;

    const size_t before = s.vertices.size();
    auto emit = [&](size_t a, size_t b, size_t c) {
        for (size_t k : {a, b, c})
            s.vertices.push_back({float(p[k].x), float(p[k].y), float(p[k].z), cls});
    };
    bool convex = true;
    for (size_t i = 0; i < idx.size() && convex; ++i)
        convex = cross2(q[idx[i]], q[idx[(i + 1) % idx.size()]], q[idx[(i + 2) % idx.size()]]) >= 0;
    if (convex) {
        for (size_t i = 1; i + 1 < idx.size(); ++i)
            emit(idx[0], idx[i], idx[i + 1]);
    } else {
        // Ear clipping, O(n^2) per polygon (input polygons are small).
        bool complete = true;
        while (idx.size() > 3) {
            bool clipped = false;
            for (size_t i = 0; i < idx.size(); ++i) {
                const size_t ip = (i + idx.size() - 1) % idx.size(), in = (i + 1) % idx.size();
                const glm::dvec2 a = q[idx[ip]], b = q[idx[i]], c = q[idx[in]];
                const double turn = cross2(a, b, c);
                if (turn < 0)
                    continue;
                bool empty = true;
                if (turn > 0)
                    for (size_t k = 0; k < idx.size() && empty; ++k)
                        if (k != ip && k != i && k != in && q[idx[k]] != a && q[idx[k]] != b && q[idx[k]] != c)
                            empty = !insideTriangle(q[idx[k]], a, b, c);
                if (!empty)
                    continue;
                if (turn > 0)
                    emit(idx[ip], idx[i], idx[in]);
                idx.erase(idx.begin() + std::ptrdiff_t(i));
                clipped = true;
                break;
            }
            if (!clipped) {
                complete = false;
                break;
            }
        }
        if (complete && idx.size() == 3 && cross2(q[idx[0]], q[idx[1]], q[idx[2]]) > 0)
            emit(idx[0], idx[1], idx[2]);
        if (!complete)
            ++s.bad;
    }
    if (cls == CITY_CLASS_WALL || cls == CITY_CLASS_SHOP)
        s.wallVertices += s.vertices.size() - before;
    return true;
}

uint64_t MeshRenderer::triangleCount() const {
    return (impl_->uploaded ? uint64_t(impl_->sceneVertices) : uint64_t(impl_->vertices.size())) / 3;
}
uint64_t MeshRenderer::wallTriangles() const { return impl_->wallVertices / 3; }
uint64_t MeshRenderer::skippedPolygons() const { return impl_->skipped; }
uint64_t MeshRenderer::badPolygons() const { return impl_->bad; }

MeshFrameStats MeshRenderer::render(const CameraPose& pose, const Viewport& viewport) {
    Impl& s = *impl_;
    if (!s.uploaded) {
        s.sceneVertices = GLsizei(s.vertices.size());
        s.vertices.resize(s.vertices.size() + size_t(kGroundVertices), Vertex{0, 0, 0, uint32_t(CITY_CLASS_GROUND)});
        s.program = linkProgram({{GL_VERTEX_SHADER, "mesh renderer vertex shader", kVertexShader},
                                 {GL_FRAGMENT_SHADER, "mesh renderer fragment shader", kFragmentShader}});
        s.locViewProjection = glGetUniformLocation(s.program, "viewProjection");
        glCreateBuffers(1, &s.buffer);
        glNamedBufferStorage(s.buffer, GLsizeiptr(s.vertices.size() * sizeof(Vertex)), s.vertices.data(), GL_DYNAMIC_STORAGE_BIT);
        glCreateVertexArrays(1, &s.vao);
        glVertexArrayVertexBuffer(s.vao, 0, s.buffer, 0, sizeof(Vertex));
        glEnableVertexArrayAttrib(s.vao, 0);
        glVertexArrayAttribFormat(s.vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(s.vao, 0, 0);
        glEnableVertexArrayAttrib(s.vao, 1);
        glVertexArrayAttribIFormat(s.vao, 1, 1, GL_UNSIGNED_INT, offsetof(Vertex, cls));
        glVertexArrayAttribBinding(s.vao, 1, 0);
        glCreateQueries(GL_TIME_ELAPSED, 1, &s.query);
        s.vertices.clear();
        s.vertices.shrink_to_fit();
        s.uploaded = true;
        if (glGetError() != GL_NO_ERROR)
            throw Error(ExitCode::Runtime, "mesh renderer: uploading " + std::to_string(s.sceneVertices / 3) +
                                               " triangles failed (out of GPU memory?)");
    }
    {
        const glm::dvec3 eye = pose.position - glm::dvec3(s.options.origin[0], s.options.origin[1], s.options.origin[2]);
        Vertex ground[kGroundVertices];
        groundRings(eye, s.options.groundHeight, s.options.farPlane, ground);
        glNamedBufferSubData(s.buffer, GLintptr(size_t(s.sceneVertices) * sizeof(Vertex)), GLsizeiptr(sizeof ground), ground);
    }
    const std::array<float, 16> vp =
        viewProjection(pose, s.options.origin, viewport, double(s.options.nearPlane), double(s.options.farPlane));

    GLint oldDepthFunc = GL_LESS, oldClipOrigin = GL_LOWER_LEFT, oldClipDepth = GL_NEGATIVE_ONE_TO_ONE;
    glGetIntegerv(GL_DEPTH_FUNC, &oldDepthFunc);
    glGetIntegerv(GL_CLIP_ORIGIN, &oldClipOrigin);
    glGetIntegerv(GL_CLIP_DEPTH_MODE, &oldClipDepth);
    const GLboolean oldDepthTest = glIsEnabled(GL_DEPTH_TEST), oldCull = glIsEnabled(GL_CULL_FACE);

    glBeginQuery(GL_TIME_ELAPSED, s.query);
    glViewport(0, 0, viewport.width, viewport.height);
    const float sky[4] = {0.0f, 1.0f, 1.0f, 1.0f}, farDepth = 0.0f;
    glClearBufferfv(GL_COLOR, 0, sky);
    glClearBufferfv(GL_DEPTH, 0, &farDepth);
    glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GREATER);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    glUseProgram(s.program);
    glProgramUniformMatrix4fv(s.program, s.locViewProjection, 1, GL_FALSE, vp.data());
    glBindVertexArray(s.vao);
    glDrawArrays(GL_TRIANGLES, 0, s.sceneVertices + kGroundVertices);
    glBindVertexArray(0);
    glUseProgram(0);
    glEndQuery(GL_TIME_ELAPSED);

    glDepthFunc(GLenum(oldDepthFunc));
    glClipControl(GLenum(oldClipOrigin), GLenum(oldClipDepth));
    if (!oldDepthTest)
        glDisable(GL_DEPTH_TEST);
    if (oldCull)
        glEnable(GL_CULL_FACE);

    GLuint64 nanoseconds = 0;
    glGetQueryObjectui64v(s.query, GL_QUERY_RESULT, &nanoseconds);
    MeshFrameStats stats;
    stats.gpuMilliseconds = double(nanoseconds) * 1e-6;
    return stats;
}

} // namespace city
