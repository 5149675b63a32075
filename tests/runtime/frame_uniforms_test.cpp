// The Frame uniform block's contract (city/frame_uniforms.h): the renderer's programs are checked when
// they are built (every GL test that builds a ColumnRenderer passes through checkFrameBlock); here, that
// the check refuses programs whose block differs.
#include "city/error.h"
#include "city/frame_uniforms.h"
#include "city/gl_context.h"
#include "city/gl_program.h"

#include <gtest/gtest.h>

#include <string>

namespace city {
namespace {

constexpr unsigned kComputeShader = 0x91B9; // GL_COMPUTE_SHADER (the tests do not include GL headers)

unsigned computeProgram(const std::string& declarations, const std::string& use)
{
    return linkProgram({{kComputeShader, "frame_test.comp",
                         "#version 450 core\nlayout(local_size_x = 1) in;\n" + declarations +
                             "layout(std430, binding = 0) buffer Out { float result; };\nvoid main() { result = " + use + "; }\n"}});
}

std::string messageOf(unsigned program)
{
    try {
        checkFrameBlock(program);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(FrameUniforms, TheCheckNamesAMissingBlockAMissingMemberAMovedOneAndAnotherType)
{
    OffscreenContext context;
    EXPECT_NE(messageOf(computeProgram("uniform float uEyeHeight;\n", "uEyeHeight")).find("missing"), std::string::npos);
    // The block as the C++ struct has it passes; without one member the count differs.
    std::string members, withoutPass, swapped;
    for (const FrameUniformField& field : kFrameUniformFields) {
        const std::string name = field.name;
        const std::string type = field.glType == 0x1406 ? "float" : field.glType == 0x1404 ? "int" : field.glType == 0x8B50 ? "vec2"
                                 : field.glType == 0x8B52 ? "vec4" : field.glType == 0x8B53 ? "ivec2" : "mat4";
        members += "    " + type + " " + name + ";\n";
        if (name != "uPass") {
            withoutPass += "    " + type + " " + name + ";\n";
        }
    }
    const auto block = [](const std::string& body) { return "layout(std140, binding = 0) uniform Frame {\n" + body + "};\n"; };
    EXPECT_EQ(messageOf(computeProgram(block(members), "uEye.y")), "") << "the block as the struct has it";
    EXPECT_NE(messageOf(computeProgram(block(withoutPass), "uEye.y")).find("members"), std::string::npos);
    // Two floats of one size swapped: every member is there, one at the other's offset.
    swapped = members;
    const size_t a = swapped.find("float uGroundHeight;"), b = swapped.find("float uTallestWall;");
    ASSERT_NE(a, std::string::npos);
    ASSERT_NE(b, std::string::npos);
    swapped.replace(b, std::string("float uTallestWall;").size(), "float uGroundHeight;");
    swapped.replace(a, std::string("float uGroundHeight;").size(), "float uTallestWall;");
    const std::string moved = messageOf(computeProgram(block(swapped), "uEye.y"));
    EXPECT_NE(moved.find("uGroundHeight is at offset 276"), std::string::npos) << moved;
    // An int where the struct has a float, at the same offset.
    std::string retyped = members;
    retyped.replace(retyped.find("float uCellSize;"), std::string("float uCellSize;").size(), "int uCellSize;");
    EXPECT_NE(messageOf(computeProgram(block(retyped), "uEye.y")).find("uCellSize has another type"), std::string::npos);
}

} // namespace
} // namespace city
