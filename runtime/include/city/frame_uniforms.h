// The column renderer's uniforms: one std140 block, `Frame` (shaders/column.common.glsl, binding
// CITY_UBO_FRAME), shared by every stage and program, mirrored here member by member. The offsets are
// written once, in CITY_FRAME_UNIFORMS: the struct's layout is checked against them at compile time and
// every linked program's block against them when it is built (checkFrameBlock).
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <type_traits>

// X(C++ type, member name as in GLSL, std140 offset in bytes). No vec3 (column.common.glsl says why).
#define CITY_FRAME_UNIFORMS(X)                                                                                  \
    X(glm::mat4, uViewProj, 0)                                                                                  \
    X(glm::vec4, uEye, 64) X(glm::vec4, uForward, 80) X(glm::vec4, uRight, 96) X(glm::vec4, uUp, 112)          \
    X(glm::vec4, uVanish, 128) X(glm::vec4, uPadding, 144)                                                      \
    X(glm::vec2, uTanHalf, 160) X(glm::vec2, uGridOrigin, 168)                                                  \
    X(glm::vec2, uColumnBase, 176) X(glm::vec2, uColumnStep, 184)                                               \
    X(glm::vec2, uWedgeBase, 192) X(glm::vec2, uWedgeStep, 200)                                                 \
    X(glm::vec2, uWedgeAngles, 208) X(glm::vec2, uTerrainOrigin, 216)                                           \
    X(glm::vec2, uLayoutOrigin, 224) X(glm::ivec2, uViewport, 232)                                              \
    X(glm::ivec2, uCells, 240) X(glm::ivec2, uTerrainSamples, 248)                                              \
    X(glm::ivec2, uLayoutSize, 256) X(glm::ivec2, uPickPixel, 264)                                              \
    X(float, uGroundHeight, 272) X(float, uTallestWall, 276) X(float, uCellSize, 280)                           \
    X(float, uFarDistance, 284) X(float, uTerrainCell, 288) X(float, uGroundTile, 292)                          \
    X(float, uLayoutTexel, 296) X(float, uHazeDistance, 300) X(float, uVertexBias, 304)                         \
    X(float, uOffscreenMargin, 308) X(int32_t, uSegmentsOneRow, 312) X(int32_t, uRoofsOneRow, 316)              \
    X(int32_t, uListsOneRow, 320) X(int32_t, uRayCount, 324) X(int32_t, uSpansPerPass, 328)                     \
    X(int32_t, uFacadeLayers, 332) X(int32_t, uShopLayers, 336) X(int32_t, uMaterialBase, 340)                  \
    X(int32_t, uSpanCapacity, 344) X(int32_t, uWedgeMode, 348) X(int32_t, uFixedRows, 352)                      \
    X(int32_t, uFixedAnchor, 356) X(int32_t, uFixedCount, 360) X(int32_t, uPass, 364)                           \
    X(int32_t, uIterationBudget, 368) X(int32_t, uPyramidTop, 372)

namespace city {

struct FrameUniforms {
#define CITY_FRAME_MEMBER(type, name, offset) type name{};
    CITY_FRAME_UNIFORMS(CITY_FRAME_MEMBER)
#undef CITY_FRAME_MEMBER
    int32_t tail[2] = {}; // std140 rounds the block up to 16 bytes
};

#define CITY_FRAME_OFFSET(type, name, offset) static_assert(offsetof(FrameUniforms, name) == (offset), #name);
CITY_FRAME_UNIFORMS(CITY_FRAME_OFFSET)
#undef CITY_FRAME_OFFSET
static_assert(sizeof(FrameUniforms) == 384 && sizeof(FrameUniforms) % 16 == 0);

// The GL type (GL_FLOAT, GL_INT_VEC2, ...: glGetProgramResourceiv's GL_TYPE) of a member of C++ type T.
template <class T>
constexpr unsigned glTypeOf()
{
    if constexpr (std::is_same_v<T, float>) return 0x1406;            // GL_FLOAT
    else if constexpr (std::is_same_v<T, int32_t>) return 0x1404;     // GL_INT
    else if constexpr (std::is_same_v<T, glm::vec2>) return 0x8B50;   // GL_FLOAT_VEC2
    else if constexpr (std::is_same_v<T, glm::vec4>) return 0x8B52;   // GL_FLOAT_VEC4
    else if constexpr (std::is_same_v<T, glm::ivec2>) return 0x8B53;  // GL_INT_VEC2
    else if constexpr (std::is_same_v<T, glm::mat4>) return 0x8B5C;   // GL_FLOAT_MAT4
    else static_assert(sizeof(T) == 0, "a type the Frame block does not use");
}

struct FrameUniformField {
    const char* name;
    size_t offset;
    unsigned glType;
};

#define CITY_FRAME_FIELD(type, name, offset) FrameUniformField{#name, offset, glTypeOf<type>()},
inline constexpr FrameUniformField kFrameUniformFields[] = {CITY_FRAME_UNIFORMS(CITY_FRAME_FIELD)};
#undef CITY_FRAME_FIELD

// Checks that linked `program` has the Frame block with exactly these members, types and offsets, in at
// most sizeof(FrameUniforms) bytes. Throws city::Error(ExitCode::Runtime) naming the first member that
// differs (a shader edited without this header, or the other way round).
void checkFrameBlock(unsigned program);

} // namespace city
