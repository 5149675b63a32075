// The Frame uniform block's contract, checked against a linked program (city/frame_uniforms.h).
#include "city/frame_uniforms.h"

#include "city/error.h"

#include <epoxy/gl.h>

#include <string>

namespace city {

void checkFrameBlock(unsigned program)
{
    const auto fail = [](const std::string& what) { throw Error(ExitCode::Runtime, "column renderer: uniform block Frame " + what + " (city/frame_uniforms.h)"); };
    const GLuint block = glGetProgramResourceIndex(program, GL_UNIFORM_BLOCK, "Frame");
    if (block == GL_INVALID_INDEX) {
        fail("is missing from a shader program");
    }
    const GLenum blockProperties[] = {GL_BUFFER_DATA_SIZE, GL_NUM_ACTIVE_VARIABLES};
    GLint blockValues[2] = {};
    glGetProgramResourceiv(program, GL_UNIFORM_BLOCK, block, 2, blockProperties, 2, nullptr, blockValues);
    if (size_t(blockValues[0]) > sizeof(FrameUniforms)) {
        fail("takes " + std::to_string(blockValues[0]) + " bytes, the C++ struct " + std::to_string(sizeof(FrameUniforms)));
    }
    if (size_t(blockValues[1]) != std::size(kFrameUniformFields)) {
        fail("has " + std::to_string(blockValues[1]) + " members, the C++ struct " + std::to_string(std::size(kFrameUniformFields)));
    }
    for (const FrameUniformField& field : kFrameUniformFields) {
        const GLuint index = glGetProgramResourceIndex(program, GL_UNIFORM, field.name);
        if (index == GL_INVALID_INDEX) {
            fail(std::string("has no member ") + field.name);
        }
        const GLenum properties[] = {GL_BLOCK_INDEX, GL_OFFSET, GL_TYPE};
        GLint values[3] = {};
        glGetProgramResourceiv(program, GL_UNIFORM, index, 3, properties, 3, nullptr, values);
        if (GLuint(values[2]) != field.glType) {
            fail(std::string("member ") + field.name + " has another type than the C++ struct's");
        }
        if (GLuint(values[0]) != block || size_t(values[1]) != field.offset) {
            fail(std::string("member ") + field.name + " is at offset " + std::to_string(values[1]) + ", the C++ struct's at " +
                 std::to_string(field.offset));
        }
    }
}

} // namespace city
