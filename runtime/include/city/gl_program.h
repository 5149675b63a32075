// Compiling and linking GLSL source texts with clear errors: the one place every renderer (column,
// reference, mesh, benchmark calibration) turns shader text into a program.
#pragma once

#include <string>
#include <vector>

namespace city {

struct ShaderSource {
    unsigned type;    // GL_VERTEX_SHADER, ...
    std::string name; // used in messages, e.g. "column.geom.glsl"
    std::string text; // complete source, #version line included
};

// Needs a current GL context. Throws city::Error(ExitCode::Runtime) "shader NAME failed to compile: LOG"
// or "shader program (NAMES) failed to link: LOG", quoting the driver's log; nothing is leaked.
unsigned linkProgram(const std::vector<ShaderSource>& stages);

} // namespace city
