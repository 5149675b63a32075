#include "calibration.h"
#include "city/gl_program.h"
#include "city/render_target.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>

namespace city {

namespace {

GLuint program(const std::string& vs, const std::string& gs, const std::string& fs) {
    std::vector<ShaderSource> stages{{GL_VERTEX_SHADER, "calibration vertex shader", vs},
                                     {GL_FRAGMENT_SHADER, "calibration fragment shader", fs}};
    if (!gs.empty())
        stages.push_back({GL_GEOMETRY_SHADER, "calibration geometry shader", gs});
    return linkProgram(stages);
}

// Pixel coordinates in, clip space out.
const char* kVertexBuffer = R"(#version 450 core
layout(location = 0) in vec2 pixel;
uniform vec2 uViewport;
void main() { gl_Position = vec4(pixel / uViewport * 2.0 - 1.0, 0.0, 1.0); }
)";

const char* kPointPerColumn = R"(#version 450 core
flat out int vColumn;
void main() { vColumn = gl_VertexID; gl_Position = vec4(0.0); }
)";

std::string geometryShader(int maxVertices) {
    return "#version 450 core\nlayout(points) in;\nlayout(triangle_strip, max_vertices = " + std::to_string(maxVertices) +
           R"() out;
flat in int vColumn[];
flat out uint gInfo;
uniform vec2 uViewport;
uniform int uSpans;
void main() {
    float x0 = float(vColumn[0]) / uViewport.x * 2.0 - 1.0, x1 = float(vColumn[0] + 1) / uViewport.x * 2.0 - 1.0;
    for (int k = 0; k <= uSpans; ++k) {
        float row = floor(float(k) * uViewport.y / float(uSpans));
        float y = row / uViewport.y * 2.0 - 1.0;
        gInfo = uint(k);
        gl_Position = vec4(x0, y, 0.0, 1.0);
        EmitVertex();
        gl_Position = vec4(x1, y, 0.0, 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
)";
}

// untakenTextures: texture lookups like the column renderer's textured path, behind a uniform that is 0
// (its class view): what an untaken branch costs on this GL.
std::string fragmentShader(bool fragDepth, bool fromGs, bool untakenTextures = false) {
    std::string s = "#version 450 core\n";
    if (fromGs)
        s += "flat in uint gInfo;\n";
    if (untakenTextures)
        s += "layout(binding = 3) uniform sampler2DArray uA;\nlayout(binding = 4) uniform sampler2DArray uB;\n"
             "layout(binding = 5) uniform sampler2D uC;\nuniform int uTextured;\n";
    s += "layout(location = 0) out vec4 color;\nlayout(location = 1) out float count;\nvoid main() {\n";
    s += fromGs ? "    color = vec4(float(gInfo & 1u), 1.0, 0.0, 1.0);\n" : "    color = vec4(1.0, 1.0, 0.0, 1.0);\n";
    if (untakenTextures)
        s += "    if (uTextured != 0) {\n        vec2 uv = gl_FragCoord.xy / 97.0;\n"
             "        color = texture(uA, vec3(uv, 1.0)) * texture(uB, vec3(uv.yx, 2.0)) + texture(uC, uv * "
             "3.0);\n"
             "        color.rgb *= atan(uv.y, uv.x) + asin(clamp(uv.x, -1.0, 1.0));\n    }\n";
    if (fragDepth)
        s += "    gl_FragDepth = 0.5 + 0.25 * gl_FragCoord.y / 1e4;\n";
    s += "    count = 1.0;\n}\n";
    return s;
}

} // namespace

namespace {

const char* kFullScreenTriangle = R"(#version 450 core
void main() { gl_Position = vec4(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1), 0.0, 1.0); }
)";

// A facade-like density: about one texel per pixel at 1 m from a 1.7 m eye, minified farther off by the
// screen derivatives (uv varies non-linearly across the screen, as on a receding wall).
const char* kFloorFragment = R"(#version 450 core
layout(binding = 0) uniform sampler2D uTexture;
uniform vec2 uViewport;
layout(location = 0) out vec4 color;
layout(location = 1) out float count;
void main() {
    vec2 p = gl_FragCoord.xy / uViewport;
    vec2 uv = vec2(p.x / (0.05 + p.y), 8.0 * p.y * p.y);
    color = texture(uTexture, uv);
    count = 1.0;
}
)";

} // namespace

TexturedFloor::TexturedFloor() {
    program_ = program(kFullScreenTriangle, "", kFloorFragment);
    constexpr int kSide = 1024;
    std::vector<uint32_t> texels(size_t(kSide) * kSide);
    for (int y = 0; y < kSide; ++y)
        for (int x = 0; x < kSide; ++x) // bricks: rows of 64 x 32 texels, mortar lines, a little noise
            texels[size_t(y) * kSide + size_t(x)] =
                ((y % 32 == 0) || ((x + (y / 32 % 2) * 32) % 64 == 0))
                    ? 0xFFC0C0C0u
                    : 0xFF203080u + uint32_t((x * 7919 + y * 104729) % 32);
    GLuint t = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &t);
    texture_ = t;
    glTextureStorage2D(texture_, 11, GL_RGBA8, kSide, kSide);
    glTextureSubImage2D(texture_, 0, 0, 0, kSide, kSide, GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
    glGenerateTextureMipmap(texture_);
    glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTextureParameteri(texture_, GL_TEXTURE_WRAP_T, GL_REPEAT);
    GLuint v = 0;
    glCreateVertexArrays(1, &v);
    vao_ = v;
}

TexturedFloor::~TexturedFloor() {
    GLuint p = program_, t = texture_, v = vao_;
    glDeleteProgram(p);
    glDeleteTextures(1, &t);
    glDeleteVertexArrays(1, &v);
}

double TexturedFloor::time(const Viewport& viewport) {
    GLint oldDepthFunc = GL_LESS;
    glGetIntegerv(GL_DEPTH_FUNC, &oldDepthFunc);
    const GLboolean oldDepthTest = glIsEnabled(GL_DEPTH_TEST);
    glViewport(0, 0, viewport.width, viewport.height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glProgramUniform2f(program_, glGetUniformLocation(program_, "uViewport"), float(viewport.width),
                       float(viewport.height));
    glUseProgram(program_);
    glBindTextureUnit(0, texture_);
    glBindVertexArray(vao_);
    glFinish();
    const auto t = std::chrono::steady_clock::now();
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glFinish();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    glBindVertexArray(0);
    glBindTextureUnit(0, 0);
    glUseProgram(0);
    glDepthFunc(GLenum(oldDepthFunc));
    if (!oldDepthTest)
        glDisable(GL_DEPTH_TEST);
    return ms;
}

std::vector<CalibrationRow> runCalibration(const Viewport& viewport, int spansPerColumn, int maxVerticesLarge,
                                           int repeats) {
    const int w = viewport.width, h = viewport.height;
    const int spans = std::max(1, spansPerColumn);
    RenderTarget target(w, h);
    // Vertex buffers: the full screen, and w * spans one-pixel-wide quads on pixel boundaries.
    std::vector<float> full = {0, 0, float(w), 0, float(w), float(h), 0, 0, float(w), float(h), 0, float(h)};
    std::vector<float> columns;
    columns.reserve(size_t(w) * size_t(spans) * 12);
    for (int x = 0; x < w; ++x)
        for (int k = 0; k < spans; ++k) {
            const float y0 = float(k * h / spans), y1 = float((k + 1) * h / spans);
            const float x0 = float(x), x1 = float(x + 1);
            columns.insert(columns.end(), {x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1});
        }
    GLuint buffers[2], vaos[3];
    glCreateBuffers(2, buffers);
    glNamedBufferStorage(buffers[0], GLsizeiptr(full.size() * sizeof(float)), full.data(), 0);
    glNamedBufferStorage(buffers[1], GLsizeiptr(columns.size() * sizeof(float)), columns.data(), 0);
    glCreateVertexArrays(3, vaos);
    for (int k = 0; k < 2; ++k) {
        glVertexArrayVertexBuffer(vaos[k], 0, buffers[k], 0, 2 * sizeof(float));
        glEnableVertexArrayAttrib(vaos[k], 0);
        glVertexArrayAttribFormat(vaos[k], 0, 2, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(vaos[k], 0, 0);
    }
    struct Variant {
        std::string name;
        GLuint program;
        GLuint vao;
        GLenum mode;
        GLsizei count;
    };
    const GLsizei fullCount = 6, columnCount = GLsizei(columns.size() / 2);
    const std::string spanText = std::to_string(spans) + " spans";
    std::vector<Variant> variants = {
        {"full screen, 2 triangles", program(kVertexBuffer, "", fragmentShader(false, false)), vaos[0], GL_TRIANGLES, fullCount},
        {"full screen, 2 triangles, gl_FragDepth", program(kVertexBuffer, "", fragmentShader(true, false)), vaos[0], GL_TRIANGLES,
         fullCount},
        {"1-px columns x " + spanText + ", vertex buffer", program(kVertexBuffer, "", fragmentShader(false, false)), vaos[1],
         GL_TRIANGLES, columnCount},
        {"1-px columns x " + spanText + ", vertex buffer, gl_FragDepth", program(kVertexBuffer, "", fragmentShader(true, false)),
         vaos[1], GL_TRIANGLES, columnCount},
        {"1-px columns x " + spanText + ", trivial GS, max_vertices " + std::to_string(2 * spans + 2),
         program(kPointPerColumn, geometryShader(2 * spans + 2), fragmentShader(false, true)), vaos[2], GL_POINTS, GLsizei(w)},
        {"1-px columns x " + spanText + ", trivial GS, max_vertices " + std::to_string(maxVerticesLarge),
         program(kPointPerColumn, geometryShader(std::max(maxVerticesLarge, 2 * spans + 2)), fragmentShader(false, true)), vaos[2],
         GL_POINTS, GLsizei(w)},
        {"1-px columns x " + spanText + ", trivial GS, max_vertices " + std::to_string(maxVerticesLarge) + ", gl_FragDepth",
         program(kPointPerColumn, geometryShader(std::max(maxVerticesLarge, 2 * spans + 2)), fragmentShader(true, true)), vaos[2],
         GL_POINTS, GLsizei(w)},
        {"1-px columns x " + spanText + ", trivial GS, max_vertices " + std::to_string(maxVerticesLarge) +
             ", gl_FragDepth, untaken uniform branch with 3 texture lookups",
         program(kPointPerColumn, geometryShader(std::max(maxVerticesLarge, 2 * spans + 2)), fragmentShader(true, true, true)),
         vaos[2], GL_POINTS, GLsizei(w)},
    };
    std::vector<CalibrationRow> rows;
    GLint oldDepthFunc = GL_LESS;
    glGetIntegerv(GL_DEPTH_FUNC, &oldDepthFunc);
    const GLboolean oldDepthTest = glIsEnabled(GL_DEPTH_TEST);
    for (const Variant& v : variants) {
        glProgramUniform2f(v.program, glGetUniformLocation(v.program, "uViewport"), float(w), float(h));
        const GLint spansLocation = glGetUniformLocation(v.program, "uSpans");
        if (spansLocation >= 0)
            glProgramUniform1i(v.program, spansLocation, spans);
        std::vector<double> times;
        double fpp = 0;
        for (int r = 0; r <= repeats; ++r) { // the first run is a warm-up
            target.bind();
            glEnable(GL_DEPTH_TEST);
            glDepthFunc(GL_LEQUAL);
            glUseProgram(v.program);
            glBindVertexArray(v.vao);
            glFinish();
            const auto t = std::chrono::steady_clock::now();
            glDrawArrays(v.mode, 0, v.count);
            glFinish();
            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
            if (r > 0)
                times.push_back(ms);
            fpp = double(target.countFragments()) / (double(w) * double(h));
        }
        glBindVertexArray(0);
        glUseProgram(0);
        std::sort(times.begin(), times.end());
        rows.push_back({v.name, times[times.size() / 2], fpp});
        glDeleteProgram(v.program);
    }
    glDepthFunc(GLenum(oldDepthFunc));
    if (!oldDepthTest)
        glDisable(GL_DEPTH_TEST);
    glDeleteVertexArrays(3, vaos);
    glDeleteBuffers(2, buffers);
    TexturedFloor floor;
    std::vector<double> times;
    for (int r = 0; r <= repeats; ++r) {
        target.bind();
        const double ms = floor.time(viewport);
        if (r > 0)
            times.push_back(ms);
    }
    std::sort(times.begin(), times.end());
    rows.push_back({"full screen, 1 triangle, one mipmapped texture (the floor)", times[times.size() / 2],
                    double(target.countFragments()) / (double(w) * double(h))});
    return rows;
}

} // namespace city
