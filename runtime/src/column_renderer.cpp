// ColumnRenderer: uploads the baked city, traces one ray per screen column (or wedge) in the geometry
// shader or a compute shader, and repeats the trace pass while some ray paused (loop budget, or a full
// GS window with SpanOutput::Quads); then the resolve pass shades every pixel from the recorded spans.
#include "city/column_renderer.h"

#include "city/error.h"
#include "city/frame_uniforms.h"
#include "city/gpu_layout.h"
#include "city/ground_layout.h"
#include "city/height_pyramid.h"
#include "city/list_order.h"
#include "city/wedge_fan.h"
#include "gl_debug.h"
#include "shader_program.h"
#include "texture_upload.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace city {
namespace {

// The shared code in front of every trace stage (geometry or compute shader).
const std::vector<std::string> kTraceShaders = {"column.common.glsl", "column.wedge.glsl", "column.trace.glsl"};

// Per emitted vertex: gl_Position (4) + gInfo (1) + gHit (2), rounded up to 8 for drivers that pad.
constexpr int kComponentsPerVertex = 8;

constexpr float kGroundTileMetres = 8.0f;
// Metres of air at the ground over which haze takes 63 % of the view: a clear day (a visibility of about
// 3.9 times this, 23 km); it thins with height (column.shade.glsl). 2.5 km hid the city from 700 m up.
constexpr float kHazeMetres = 6000.0f;

constexpr size_t kRayStateBytes = CITY_RAY_STATE_WORDS * sizeof(uint32_t); // column.trace.glsl RayState (std430)
constexpr int kInitialSpanCapacity = 32; // texels per ray (column.spans.glsl): the count and 31 spans

// Mesa llvmpipe ends every loop of a shader invocation after 65535 loop iterations in all, counted per
// SIMD vector (LP_MAX_TGSI_LOOP_ITERATIONS). A vector spends far more than one lane counts: measured, a
// lone long walk was cut after 13,000-20,000 of its own iterations, divergent fly-over walks after ~3,900
// (2,000 passed, 3,000 did not). A quarter of the lowest, checked between cells.
constexpr int kLlvmpipeIterationBudget = 1024;
constexpr int kMaxPasses = 100000;

} // namespace

std::vector<uint16_t> emptyCellDistance(const Texture& grid)
{
    const size_t width = grid.width, height = grid.height;
    static constexpr uint32_t kCap = 65535;
    std::vector<uint32_t> d(width * height, kCap);
    for (size_t j = 0; j < height; ++j) {
        for (size_t i = 0; i < width; ++i) {
            if (cellCount(grid.at(uint32_t(i), uint32_t(j), 0)) != 0) {
                d[j * width + i] = 0;
            }
        }
    }
    // Chamfer passes with unit weights on all 8 neighbours: exact for the Chebyshev (L-infinity) metric.
    auto relax = [&](size_t i, size_t j, long di, long dj) {
        const long ni = long(i) + di, nj = long(j) + dj;
        if (ni < 0 || nj < 0 || ni >= long(width) || nj >= long(height)) {
            return;
        }
        uint32_t& here = d[j * width + i];
        here = std::min(here, d[size_t(nj) * width + size_t(ni)] + 1);
    };
    for (size_t j = 0; j < height; ++j) {
        for (size_t i = 0; i < width; ++i) {
            relax(i, j, -1, 0);
            relax(i, j, -1, -1);
            relax(i, j, 0, -1);
            relax(i, j, 1, -1);
        }
    }
    for (size_t j = height; j-- > 0;) {
        for (size_t i = width; i-- > 0;) {
            relax(i, j, 1, 0);
            relax(i, j, 1, 1);
            relax(i, j, 0, 1);
            relax(i, j, -1, 1);
        }
    }
    std::vector<uint16_t> out(d.size());
    std::transform(d.begin(), d.end(), out.begin(), [](uint32_t v) { return uint16_t(std::min(v, kCap)); });
    return out;
}

struct ColumnRenderer::Impl {
    Manifest manifest;
    bool listsOneRow = true, segmentsOneRow = true, roofsOneRow = true; // else CITY_ROW_TEXELS / _SEGMENTS / _ROOFS a row
    int spansPerPass = 0;
    ColumnRendererOptions options;
    GLuint program = 0, vao = 0, passBuffer = 0, counterBuffer = 0;
    GLuint rayStateBuffer = 0;
    size_t rayStateBytes = 0;
    GLuint spanTexture = 0, fixedTexture = 0; // column.spans.glsl; wedge boundaries' fixed vertices
    int spanRows = 0, fixedRows = 0;
    int spanCapacity = kInitialSpanCapacity; // texels per ray in spanTexture; grows when a ray needs more
    GLint maxTextureSize = 0;
    GLuint grid = 0, lists = 0, segments = 0, roofs = 0, emptyDistance = 0, terrain = 0, heightPyramid = 0;
    bool hasRoofs = false;
    bool hasTerrain = false;
    float terrainTop = 0;
    GLuint surfaces = 0, ground = 0, sky = 0; // surfaces: the facades, the shop fronts, the materials (CITY_TEX_SURFACES)
    GLuint groundLayout = 0;                  // Look::Natural
    GroundLayout layout;                          // its placement (texels dropped after upload)
    GLuint timerQuery = 0, statsQuery = 0;
    bool hasStatistics = false;
    GLuint wedgeBuffer = 0;
    GLuint resolveProgram = 0; // 0 with SpanOutput::Quads
    // The programs that shade, one per Shading, built on first use (selectShading): the resolve pass, or
    // with SpanOutput::Quads the whole quad-emitting program. `program` (quads) or `resolveProgram` is the
    // frame's. The shading is a compile-time constant in the shaders (column.shade.glsl says why).
    bool quads = false;
    std::string shadeDefines;
    GLuint shadingPrograms[2] = {0, 0};
    GLuint pickBuffer = 0;     // CITY_SSBO_PICK: what the resolve pass shaded at uPickPixel
    size_t wedgeBufferBytes = 0;
    int subpixelBits = 8;

    FrameUniforms uniforms;   // the Frame block's contents, in uniformBuffer (CITY_UBO_FRAME): set where known
    GLuint uniformBuffer = 0;

    // Sets one member of the Frame block and uploads it alone (between passes of a frame).
    template <class T>
    void setUniform(T& member, const T& value)
    {
        member = value;
        const auto offset = reinterpret_cast<const char*>(&member) - reinterpret_cast<const char*>(&uniforms);
        glNamedBufferSubData(uniformBuffer, GLintptr(offset), sizeof(T), &member);
    }

    void selectShading(Shading shading)
    {
        GLuint& built = shadingPrograms[shading == Shading::Classes ? 1 : 0];
        if (built == 0) {
            const std::string defines = shadeDefines + (shading == Shading::Classes ? "#define CITY_SHADE_CLASSES\n" : "");
            if (quads) {
                built = buildProgram({{GL_VERTEX_SHADER, "column.vert.glsl"},
                                      {GL_GEOMETRY_SHADER, "column.geom.glsl", kTraceShaders},
                                      {GL_FRAGMENT_SHADER, "column.frag.glsl", {"column.common.glsl", "column.shade.glsl"}}},
                                     defines);
            } else {
                built = buildProgram({{GL_VERTEX_SHADER, "column.fullscreen.vert.glsl"},
                                      {GL_FRAGMENT_SHADER, "column.resolve.frag.glsl",
                                       {"column.common.glsl", "column.wedge.glsl", "column.spans.glsl", "column.shade.glsl"}}},
                                     defines);
            }
            checkFrameBlock(built);
        }
        (quads ? program : resolveProgram) = built;
    }
};

ColumnRenderer::ColumnRenderer(const BakedCity& city, ColumnRendererOptions options) : impl_(std::make_unique<Impl>())
{
    Impl& s = *impl_;
    s.manifest = city.manifest;
    const GridSpec& grid = city.manifest.grid;
    if (city.grid.width != grid.cellsX || city.grid.height != grid.cellsZ || city.grid.channels != 2 ||
        (city.lists.channels != 1 && !city.lists.texels.empty()) ||
        (city.segments.channels != 4 && !city.segments.texels.empty()) ||
        city.segments.width % CITY_SEGMENT_TEXELS != 0 || (city.roofs.channels != 4 && !city.roofs.texels.empty()) ||
        city.roofs.width % CITY_ROOF_TEXELS != 0) {
        throw Error(ExitCode::Input, "baked city textures do not match the manifest's grid or the layouts of gpu_layout.h");
    }
    GLint maxTexture = 0, maxComponents = 0, maxVertices = 0, gsBuffers = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
    glGetIntegerv(GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS, &maxComponents);
    glGetIntegerv(GL_MAX_GEOMETRY_OUTPUT_VERTICES, &maxVertices);
    glGetIntegerv(GL_MAX_GEOMETRY_SHADER_STORAGE_BLOCKS, &gsBuffers);
    if (gsBuffers < 1) {
        throw Error(ExitCode::Runtime, "this GPU has no shader storage blocks in geometry shaders "
                                       "(GL_MAX_GEOMETRY_SHADER_STORAGE_BLOCKS = 0)");
    }
    const int vertexLimit = std::min(maxVertices, maxComponents / kComponentsPerVertex);
    const int spanLimit = (vertexLimit - 2) / 2; // a strip: 2 vertices to start, 2 per span
    if (spanLimit < 1) {
        throw Error(ExitCode::Runtime, "geometry shader output limit too small (" + std::to_string(maxComponents) +
                                           " components, " + std::to_string(maxVertices) + " vertices)");
    }
    s.spansPerPass = options.spansPerPass > 0 ? std::min(options.spansPerPass, spanLimit) : spanLimit;

    s.grid = uploadIntegerTexture(city.grid, GL_RG32UI, GL_RG_INTEGER, "grid", maxTexture);
    // Each cell in the order the trace reads it: its loops stop at the first entry too low to draw.
    s.lists = uploadIntegerTexture(listsInTraceOrder(city), GL_R32UI, GL_RED_INTEGER, "lists", maxTexture);
    s.segments = uploadIntegerTexture(city.segments, GL_RGBA32UI, GL_RGBA_INTEGER, "segments", maxTexture);
    s.roofs = uploadIntegerTexture(city.roofs, GL_RGBA32UI, GL_RGBA_INTEGER, "roofs", maxTexture);
    s.hasRoofs = city.manifest.roofCount > 0 && options.roofs;
    {
        const uint32_t width = std::max(city.grid.width, 1u), height = std::max(city.grid.height, 1u);
        std::vector<uint16_t> distance = city.grid.width == 0 ? std::vector<uint16_t>{65535} : emptyCellDistance(city.grid);
        s.emptyDistance = uploadDistance(distance, width, height);
    }
    {
        // The ground height field (format v2). A flat one (one sample at groundHeight) draws the ground
        // plane exactly as before; anything else compiles the terrain path.
        const Texture& t = city.terrain;
        const bool valid = t.width >= 1 && t.height >= 1 && t.channels == 1 && t.texels.size() == size_t(t.width) * t.height;
        s.terrain = valid ? uploadIntegerTexture(t, GL_R32UI, GL_RED_INTEGER, "terrain", maxTexture)
                          : uploadIntegerTexture(Texture{1, 1, 1, {floatBits(city.manifest.groundHeight)}}, GL_R32UI,
                                                 GL_RED_INTEGER, "terrain", maxTexture);
        s.terrainTop = city.manifest.groundHeight;
        if (valid) {
            for (uint32_t bits : t.texels) {
                const float height = bitsFloat(bits);
                s.hasTerrain = s.hasTerrain || height != city.manifest.groundHeight;
                s.terrainTop = std::max(s.terrainTop, height);
            }
        }
    }
    if (options.heightPyramid) {
        const HeightPyramid pyramid = makeHeightPyramid(city, s.hasTerrain, 9, uint32_t(maxTexture));
        if (pyramid.levels > 1) {
            glCreateTextures(GL_TEXTURE_2D, 1, &s.heightPyramid);
            glTextureStorage2D(s.heightPyramid, pyramid.levels, GL_R32F, GLsizei(pyramid.width), GLsizei(pyramid.height));
            glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
            for (int l = 0; l < pyramid.levels; ++l) {
                glTextureSubImage2D(s.heightPyramid, l, 0, 0, GLsizei(pyramid.width >> l), GLsizei(pyramid.height >> l), GL_RED,
                                    GL_FLOAT, pyramid.level[size_t(l)].data());
            }
            glTextureParameteri(s.heightPyramid, GL_TEXTURE_MIN_FILTER, GL_NEAREST_MIPMAP_NEAREST);
            glTextureParameteri(s.heightPyramid, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
            s.uniforms.uPyramidTop = pyramid.levels - 1;
        }
    }
    // The shaders address lists and segments with shifts: one row, or rows of exactly the format's width.
    s.listsOneRow = city.lists.height <= 1;
    s.segmentsOneRow = city.segments.height <= 1;
    s.roofsOneRow = city.roofs.height <= 1;
    if ((!s.listsOneRow && city.lists.width != CITY_ROW_TEXELS) ||
        (!s.segmentsOneRow && city.segments.width != CITY_SEGMENT_TEXELS * CITY_ROW_SEGMENTS) ||
        (!s.roofsOneRow && city.roofs.width != CITY_ROOF_TEXELS * CITY_ROW_ROOFS)) {
        throw Error(ExitCode::Input, "baked city: list, segment or roof texture rows are not the format's width (gpu_layout.h)");
    }

    const auto* rendererName = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const bool llvmpipe = rendererName != nullptr && std::string(rendererName).find("llvmpipe") != std::string::npos;
    const TextureSet textures = options.textures ? std::move(*options.textures) : makeProceduralTextures();
    options.textures.reset();
    s.options = options;
    // The natural look shades in linear light: its colour textures are sRGB, decoded by the sampler.
    const bool natural = options.look == Look::Natural;
    const GLenum colorFormat = natural ? GL_SRGB8_ALPHA8 : GL_RGBA8;
    std::vector<ImageRGBA8> surfaces = textures.facades;
    for (const ImageRGBA8& shop : textures.shops) {
        if (shop.width != surfaces.front().width || shop.height != surfaces.front().height) {
            throw Error(ExitCode::Usage, "shop textures must have the facade textures' size (one texture array holds both)");
        }
        surfaces.push_back(shop);
    }
    if (natural) {
        // The materials join the walls' array (column.shade.glsl says why), all layers at the largest size.
        s.uniforms.uMaterialBase = int(surfaces.size());
        const std::vector<ImageRGBA8> materials =
            textures.groundMaterials.empty() ? makeProceduralTextures().groundMaterials : textures.groundMaterials;
        surfaces.insert(surfaces.end(), materials.begin(), materials.end());
        surfaces = resampledToLargest(std::move(surfaces));
    }
    s.surfaces = uploadColorArray(surfaces, colorFormat);
    s.ground = uploadColor(textures.ground, true, colorFormat);
    s.sky = uploadColor(textures.sky, false, colorFormat);
    if (natural) {
        // Automatic: 8 samples, none on llvmpipe, whose anisotropic sampling code takes its shader
        // compiler 15-20 s per shader variant here (the first frame of every program; measured).
        const float anisotropy = options.anisotropy > 0 ? float(options.anisotropy) : llvmpipe ? 1.0f : 8.0f;
        for (const GLuint t : {s.surfaces, s.ground}) {
            setAnisotropy(t, anisotropy);
        }
        s.layout = makeGroundLayout(city);
        glCreateTextures(GL_TEXTURE_2D, 1, &s.groundLayout);
        glTextureStorage2D(s.groundLayout, 1, GL_RGBA8UI, GLsizei(s.layout.width), GLsizei(s.layout.height));
        glTextureParameteri(s.groundLayout, GL_TEXTURE_MIN_FILTER, GL_NEAREST); // an integer texture: else incomplete
        glTextureParameteri(s.groundLayout, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTextureSubImage2D(s.groundLayout, 0, 0, 0, GLsizei(s.layout.width), GLsizei(s.layout.height), GL_RGBA_INTEGER,
                            GL_UNSIGNED_BYTE, s.layout.rgba.data());
        s.layout.rgba = {};
    }
    s.uniforms.uFacadeLayers = int(textures.facades.size());
    s.uniforms.uShopLayers = int(textures.shops.size());

    std::string defines = "#define CITY_GS_MAX_VERTICES " + std::to_string(2 * s.spansPerPass + 2) + "\n";
    const std::pair<bool, const char*> flags[] = {
        {options.gpuCounters, "CITY_COUNTERS"},      {options.skipLowCells, "CITY_SKIP_CELLS"},
        {options.skipLowSegments, "CITY_SKIP_SEGMENTS"}, {options.earlyExit, "CITY_EARLY_EXIT"},
        // Over terrain a jump over empty cells would sample the ground at its end only, which changes the
        // ground's silhouette; the height pyramid skips there exactly (only where the ground cannot rise).
        {options.emptySpaceSkipping && !s.hasTerrain, "CITY_EMPTY_SPACE"}, {s.hasTerrain, "CITY_TERRAIN"},
        {s.heightPyramid != 0, "CITY_HEIGHT_PYRAMID"}, {s.hasRoofs, "CITY_ROOFS"},
    };
    for (const auto& [on, name] : flags) {
        if (on) {
            defines += std::string("#define ") + name + "\n";
        }
    }
    if (options.spanOutput == SpanOutput::Quads && options.pipeline != Pipeline::Geometry) {
        throw Error(ExitCode::Usage, "quads span output needs the geometry-shader pipeline");
    }
    s.quads = options.spanOutput == SpanOutput::Quads;
    s.shadeDefines = defines + (s.groundLayout != 0 ? "#define CITY_LOOK_NATURAL\n" : "");
    if (!s.quads) {
        std::vector<std::string> record = kTraceShaders;
        record.insert(record.end(), {"column.spans.glsl", "column.record.glsl"});
        if (options.pipeline == Pipeline::Compute) {
            s.program = buildProgram({{GL_COMPUTE_SHADER, "column.comp.glsl", record}}, defines);
        } else {
            s.program = buildProgram({{GL_VERTEX_SHADER, "column.vert.glsl"}, {GL_GEOMETRY_SHADER, "column.record.geom.glsl", record}},
                                     defines);
        }
    }
    if (s.program != 0) {
        checkFrameBlock(s.program);
    }
    s.selectShading(Shading::Textured);
    glCreateVertexArrays(1, &s.vao);
    glCreateBuffers(1, &s.passBuffer); // column.trace.glsl Passes: pending rays, most output of a ray
    glNamedBufferStorage(s.passBuffer, CITY_PASS_WORDS * sizeof(uint32_t), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glCreateBuffers(1, &s.rayStateBuffer);
    glCreateBuffers(1, &s.pickBuffer);
    glNamedBufferStorage(s.pickBuffer, CITY_PICK_WORDS * sizeof(uint32_t), nullptr, GL_DYNAMIC_STORAGE_BIT);
    s.maxTextureSize = maxTexture;
    if (options.iterationBudget > 0) {
        s.uniforms.uIterationBudget = options.iterationBudget;
    } else if (options.iterationBudget == 0) {
        s.uniforms.uIterationBudget = llvmpipe ? kLlvmpipeIterationBudget : 0;
    }
    if (options.gpuCounters) {
        glCreateBuffers(1, &s.counterBuffer);
        glNamedBufferStorage(s.counterBuffer, CITY_COUNTER_WORDS * sizeof(uint32_t), nullptr, GL_DYNAMIC_STORAGE_BIT);
    }
    glCreateQueries(GL_TIME_ELAPSED, 1, &s.timerQuery);
    s.hasStatistics = epoxy_has_gl_extension("GL_ARB_pipeline_statistics_query");
    glGetIntegerv(GL_SUBPIXEL_BITS, &s.subpixelBits);
    s.subpixelBits = std::clamp(s.subpixelBits, 2, 8); // points on a 2^-8 grid are on any finer grid too
    glCreateBuffers(1, &s.wedgeBuffer);
    if (s.hasStatistics) {
        glGenQueries(1, &s.statsQuery); // Mesa rejects this target in glCreateQueries
    }
    // The rest of the city's part of the Frame block; render() sets the camera's.
    FrameUniforms& u = s.uniforms;
    u.uGridOrigin = {grid.originX, grid.originZ};
    u.uCellSize = grid.cellSize;
    u.uCells = {GLint(grid.cellsX), GLint(grid.cellsZ)};
    u.uListsOneRow = s.listsOneRow ? 1 : 0;
    u.uSegmentsOneRow = s.segmentsOneRow ? 1 : 0;
    u.uRoofsOneRow = s.roofsOneRow ? 1 : 0;
    u.uGroundHeight = s.manifest.groundHeight;
    u.uTallestWall = std::max(s.manifest.tallestWall, s.terrainTop);
    if (s.hasTerrain) {
        const TerrainSpec& t = s.manifest.terrain;
        u.uTerrainOrigin = {t.originX, t.originZ};
        u.uTerrainCell = t.cellSize;
        u.uTerrainSamples = {GLint(t.samplesX), GLint(t.samplesZ)};
    }
    u.uGroundTile = kGroundTileMetres;
    u.uFarDistance = kFarPlane * 0.99f;
    u.uSpansPerPass = s.spansPerPass;
    u.uLayoutOrigin = {s.layout.originX, s.layout.originZ};
    u.uLayoutTexel = s.layout.texel;
    u.uLayoutSize = {GLint(s.layout.width), GLint(s.layout.height)};
    u.uHazeDistance = kHazeMetres;
    u.uOffscreenMargin = kWedgeOffscreenMargin;
    glCreateBuffers(1, &s.uniformBuffer);
    glNamedBufferStorage(s.uniformBuffer, sizeof(FrameUniforms), &s.uniforms, GL_DYNAMIC_STORAGE_BIT);
    checkGl("column renderer set-up");
}

ColumnRenderer::~ColumnRenderer()
{
    Impl& s = *impl_;
    const GLuint textures[] = {s.grid,    s.lists,         s.segments, s.roofs,         s.surfaces,
                               s.ground,  s.sky,           s.emptyDistance, s.terrain, s.heightPyramid,
                               s.groundLayout};
    glDeleteTextures(GLsizei(std::size(textures)), textures);
    glDeleteBuffers(1, &s.passBuffer);
    glDeleteBuffers(1, &s.rayStateBuffer);
    glDeleteBuffers(1, &s.pickBuffer);
    glDeleteTextures(1, &s.spanTexture);
    glDeleteTextures(1, &s.fixedTexture);
    if (s.counterBuffer != 0) {
        glDeleteBuffers(1, &s.counterBuffer);
    }
    glDeleteBuffers(1, &s.wedgeBuffer);
    glDeleteBuffers(1, &s.uniformBuffer);
    glDeleteVertexArrays(1, &s.vao);
    if (!s.quads) {
        glDeleteProgram(s.program);
    }
    for (const GLuint q : s.shadingPrograms) {
        if (q != 0) {
            glDeleteProgram(q);
        }
    }
    glDeleteQueries(1, &s.timerQuery);
    if (s.statsQuery != 0) {
        glDeleteQueries(1, &s.statsQuery);
    }
}

int ColumnRenderer::spansPerPass() const { return impl_->spansPerPass; }

std::string ColumnRenderer::glRenderer() const
{
    const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return name ? name : "";
}

FrameStats ColumnRenderer::render(const CameraPose& pose, const Viewport& viewport, Shading shading, bool countFragments,
                                  std::optional<std::array<int, 2>> pickPixel)
{
    Impl& s = *impl_;
    if (viewport.width <= 0 || viewport.height <= 0) {
        throw Error(ExitCode::Usage, "viewport must be at least 1x1");
    }
    s.selectShading(shading);
    if (pickPixel) {
        const auto [px, py] = *pickPixel;
        if (s.resolveProgram == 0) {
            throw Error(ExitCode::Usage, "picking needs the resolve pass (not --spans quads)");
        }
        if (px < 0 || py < 0 || px >= viewport.width || py >= viewport.height) {
            throw Error(ExitCode::Usage, "pick pixel (" + std::to_string(px) + ", " + std::to_string(py) + ") outside the " +
                                             std::to_string(viewport.width) + "x" + std::to_string(viewport.height) + " image");
        }
        const uint32_t zeros[CITY_PICK_WORDS] = {};
        glNamedBufferSubData(s.pickBuffer, 0, sizeof zeros, zeros);
    }
    FrameUniforms& u = s.uniforms;
    u.uPickPixel = pickPixel ? glm::ivec2((*pickPixel)[0], (*pickPixel)[1]) : glm::ivec2(-1, -1);
    CameraPose clamped = pose;
    clamped.pitchDegrees = std::clamp(pose.pitchDegrees, -89.0, 89.0);
    const LocalCamera camera = makeLocalCamera(clamped, s.manifest.origin, viewport);
    const float tanY = float(std::tan(glm::radians(kVerticalFovDegrees) / 2.0));
    const float tanX = tanY * float(viewport.width) / float(viewport.height);
    // The centre column's horizontal ray: forward's XZ, kept non-zero near pitch +-90 degrees.
    const double yaw = glm::radians(clamped.yawDegrees);
    const float horizontal = std::max(std::sqrt(camera.forward.x * camera.forward.x + camera.forward.z * camera.forward.z), 1e-3f);
    const glm::vec2 columnBase = horizontal * glm::vec2(float(std::cos(yaw)), float(std::sin(yaw)));
    const glm::vec2 columnStep = tanX * glm::vec2(camera.right.x, camera.right.z);

    const GLuint p = s.program;
    // The camera's part of the Frame block (the city's was set at load).
    u.uViewProj = camera.viewProjection;
    u.uEye = glm::vec4(camera.eye, 1.0f);
    u.uForward = glm::vec4(camera.forward, 0.0f);
    u.uRight = glm::vec4(camera.right, 0.0f);
    u.uUp = glm::vec4(camera.up, 0.0f);
    u.uTanHalf = {tanX, tanY};
    u.uViewport = {viewport.width, viewport.height};
    u.uColumnBase = columnBase;
    u.uColumnStep = columnStep;

    // Exact projection (hard case 8): wedges between screen lines through the vertical vanishing point.
    const WedgeFan fan = s.options.projection == Projection::Exact ? makeWedgeFan(clamped, viewport, s.options.wedgeWidth, s.subpixelBits) : WedgeFan{};
    const int rays = fan.wedges > 0 ? fan.wedges : viewport.width;
    if (fan.wedges > 0) {
        const std::vector<float> table = fan.shaderTable();
        const size_t bytes = table.size() * sizeof(float);
        if (bytes > s.wedgeBufferBytes) {
            glNamedBufferData(s.wedgeBuffer, GLsizeiptr(bytes), nullptr, GL_DYNAMIC_DRAW);
            s.wedgeBufferBytes = bytes;
        }
        glNamedBufferSubData(s.wedgeBuffer, 0, GLsizeiptr(bytes), table.data());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, CITY_SSBO_WEDGES, s.wedgeBuffer);
        std::vector<float> fixed = fan.fixed; // whole rows of the linear texture
        const int rows = int((fixed.size() + CITY_LINEAR_ROW_TEXELS - 1) / CITY_LINEAR_ROW_TEXELS);
        fixed.resize(size_t(rows) * CITY_LINEAR_ROW_TEXELS, 0.0f);
        ensureLinearTexture(s.fixedTexture, s.fixedRows, fixed.size(), GL_R32F, s.maxTextureSize);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTextureSubImage2D(s.fixedTexture, 0, 0, 0, CITY_LINEAR_ROW_TEXELS, rows, GL_RED, GL_FLOAT, fixed.data());
    }
    // The wedge geometry: the trace stage casts the wedges' rays, the resolve pass finds each pixel's wedge.
    u.uWedgeMode = fan.wedges > 0 ? 1 : 0;
    u.uRayCount = rays;
    u.uSpanCapacity = s.spanCapacity;
    if (fan.wedges > 0) {
        u.uFixedCount = fan.fixedCount;
        u.uVanish = {fan.vanishX, fan.vanishY, fan.side, 0.0f};
        u.uWedgeBase = fan.rayBase;
        u.uWedgeStep = fan.rayStep;
        u.uFixedRows = fan.fixedRows;
        u.uFixedAnchor = fan.fixedAnchor;
        u.uVertexBias = fan.vertexBias;
        u.uWedgeAngles = {float(fan.phiMax), float(fan.dPhi)};
    }
    // Wedges reach beyond the screen's sides. Triangles crossing the clip volume would be clipped, and
    // clipping moves their vertices off the boundary lines (llvmpipe): so the viewport is widened by a
    // margin (the framebuffer's edges still bound the pixels drawn) and the shader maps pixels into it.
    GLint savedViewport[4] = {0, 0, viewport.width, viewport.height};
    glGetIntegerv(GL_VIEWPORT, savedViewport);
    const bool quads = s.quads;
    if (fan.wedges > 0 && quads) {
        GLint maxViewport[2] = {16384, 16384};
        glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
        const int padX = std::clamp((maxViewport[0] - viewport.width) / 2, 0, 4096);
        const int padY = std::clamp((maxViewport[1] - viewport.height) / 2, 0, 64);
        glViewport(savedViewport[0] - padX, savedViewport[1] - padY, viewport.width + 2 * padX, viewport.height + 2 * padY);
        u.uPadding = {float(padX), float(padY), float(viewport.width + 2 * padX), float(viewport.height + 2 * padY)};
    }
    glNamedBufferSubData(s.uniformBuffer, 0, sizeof(FrameUniforms), &u);
    glBindBufferBase(GL_UNIFORM_BUFFER, CITY_UBO_FRAME, s.uniformBuffer);

    glUseProgram(p);
    glBindVertexArray(s.vao);
    GLuint units[CITY_TEX_UNITS] = {};
    units[CITY_TEX_GRID] = s.grid;
    units[CITY_TEX_LISTS] = s.lists;
    units[CITY_TEX_SEGMENTS] = s.segments;
    units[CITY_TEX_ROOFS] = s.roofs;
    units[CITY_TEX_SURFACES] = s.surfaces;
    units[CITY_TEX_GROUND] = s.ground;
    units[CITY_TEX_SKY] = s.sky;
    units[CITY_TEX_EMPTY_DISTANCE] = s.emptyDistance;
    units[CITY_TEX_TERRAIN] = s.terrain;
    units[CITY_TEX_WEDGE_FIXED] = s.fixedTexture;
    units[CITY_TEX_HEIGHT_PYRAMID] = s.heightPyramid;
    units[CITY_TEX_GROUND_LAYOUT] = s.groundLayout;
    glBindTextures(0, CITY_TEX_UNITS, units);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, CITY_SSBO_PASSES, s.passBuffer);
    if (size_t(rays) * kRayStateBytes > s.rayStateBytes) {
        s.rayStateBytes = size_t(rays) * kRayStateBytes;
        glNamedBufferData(s.rayStateBuffer, GLsizeiptr(s.rayStateBytes), nullptr, GL_DYNAMIC_COPY);
    }
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, CITY_SSBO_RAY_STATES, s.rayStateBuffer);
    if (s.counterBuffer != 0) {
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, CITY_SSBO_COUNTERS, s.counterBuffer);
    }
    // Passes: every ray starts in pass 0; a ray that paused (GS window full, or its loop budget spent)
    // saved its state and counted itself pending, and the next pass resumes it.
    const auto runPasses = [&](const auto& drawPass) {
        const uint32_t zeros[CITY_PASS_WORDS] = {};
        glNamedBufferSubData(s.passBuffer, 0, sizeof zeros, zeros);
        if (s.counterBuffer != 0) {
            const uint32_t counterZeros[CITY_COUNTER_WORDS] = {};
            glNamedBufferSubData(s.counterBuffer, 0, sizeof counterZeros, counterZeros);
        }
        for (int pass = 0;; ++pass) {
            if (pass == kMaxPasses) {
                throw Error(ExitCode::Runtime, "column renderer: rays still pending after " + std::to_string(kMaxPasses) + " passes");
            }
            s.setUniform(u.uPass, pass);
            glNamedBufferSubData(s.passBuffer, 0, sizeof(uint32_t), zeros);
            drawPass();
            glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
            uint32_t pending = 0;
            glGetNamedBufferSubData(s.passBuffer, 0, sizeof pending, &pending);
            if (pending == 0) {
                return uint32_t(pass + 1);
            }
        }
    };
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_CULL_FACE);

    FrameStats stats;
    glBeginQuery(GL_TIME_ELAPSED, s.timerQuery);
    // Counted around the draws that shade pixels only (llvmpipe crashes counting a draw of the
    // recording program, which has no fragment stage, with rasterization discarded).
    const bool statistics = countFragments && s.hasStatistics;
    uint32_t needed = 0;
    if (quads) {
        if (statistics) {
            glBeginQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB, s.statsQuery);
        }
        stats.passes = runPasses([&] { glDrawArrays(GL_POINTS, 0, rays); });
        glGetNamedBufferSubData(s.passBuffer, sizeof(uint32_t), sizeof needed, &needed);
        stats.maxColumnSpans = needed > 0 ? needed - 1 : 0; // strip pairs: quads + 1
        stats.traces = 1;
    } else {
        // Trace (recording spans), and again with room for them if some ray recorded more than fit.
        for (;;) {
            ensureLinearTexture(s.spanTexture, s.spanRows, size_t(rays) * size_t(s.spanCapacity), GL_RGBA32UI, s.maxTextureSize);
            glBindImageTexture(CITY_IMAGE_SPANS, s.spanTexture, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32UI);
            ++stats.traces;
            if (s.options.pipeline == Pipeline::Compute) {
                stats.passes += runPasses([&] { glDispatchCompute(GLuint((rays + 63) / 64), 1, 1); });
            } else {
                glEnable(GL_RASTERIZER_DISCARD);
                stats.passes += runPasses([&] { glDrawArrays(GL_POINTS, 0, rays); });
                glDisable(GL_RASTERIZER_DISCARD);
            }
            glGetNamedBufferSubData(s.passBuffer, sizeof(uint32_t), sizeof needed, &needed);
            if (needed < uint32_t(s.spanCapacity)) {
                break;
            }
            while (uint32_t(s.spanCapacity) <= needed) {
                s.spanCapacity *= 2;
            }
            s.setUniform(u.uSpanCapacity, s.spanCapacity);
        }
        stats.maxColumnSpans = needed;
        glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
        glUseProgram(s.resolveProgram);
        glBindTextureUnit(CITY_TEX_SPANS, s.spanTexture);
        if (statistics) {
            glBeginQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB, s.statsQuery);
        }
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, CITY_SSBO_PICK, s.pickBuffer);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        if (pickPixel) {
            glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
            uint32_t words[CITY_PICK_WORDS] = {};
            glGetNamedBufferSubData(s.pickBuffer, 0, sizeof words, words);
            if (words[0] == 0) {
                throw Error(ExitCode::Runtime, "column renderer: the resolve pass did not shade the pick pixel");
            }
            stats.picked = PickedSpan{words[1], words[0] == 2};
        }
    }
    glViewport(savedViewport[0], savedViewport[1], savedViewport[2], savedViewport[3]);
    if (s.counterBuffer != 0) {
        uint32_t counts[CITY_COUNTER_WORDS] = {};
        glGetNamedBufferSubData(s.counterBuffer, 0, sizeof counts, counts);
        stats.counters.valid = true;
        stats.counters.cellsVisited = counts[0];
        stats.counters.segmentTests = counts[1];
        stats.counters.hitsAccepted = counts[2];
        stats.counters.spansEmitted = counts[3];
        stats.counters.rays = counts[4];
    }
    if (statistics) {
        glEndQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB);
    }
    glEndQuery(GL_TIME_ELAPSED);
    GLuint64 elapsed = 0;
    glGetQueryObjectui64v(s.timerQuery, GL_QUERY_RESULT, &elapsed);
    stats.gpuMilliseconds = double(elapsed) / 1e6;
    if (statistics) {
        GLuint64 invocations = 0;
        glGetQueryObjectui64v(s.statsQuery, GL_QUERY_RESULT, &invocations);
        stats.fragments = invocations;
    }
    glBindVertexArray(0);
    glUseProgram(0);
    checkGl("column rendering");
    return stats;
}

} // namespace city
