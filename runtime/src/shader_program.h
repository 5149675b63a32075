// Compiling and linking the embedded shaders with clear errors.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace city {

struct ShaderStage {
    unsigned type;    // GL_VERTEX_SHADER, ...
    std::string file; // embedded shader name, e.g. "column.geom.glsl"
    std::vector<std::string> prefix = {}; // embedded shaders compiled in front of `file` (shared code)
};

// Compiles each stage as "#version 450 core", `defines`, the stage's prefix sources, then the embedded
// source, and links them.
// Throws city::Error(ExitCode::Runtime) naming the shader file and quoting the driver's log.
unsigned buildProgram(const std::vector<ShaderStage>& stages, const std::string& defines);

} // namespace city
