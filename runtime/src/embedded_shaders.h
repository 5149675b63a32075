// The GLSL sources of shaders/*.glsl, embedded at build time (runtime/cmake/embed_shaders.cmake).
#pragma once

#include <string_view>

namespace city {

struct EmbeddedShader {
    const char* name;   // file name, e.g. "column.geom.glsl"
    const char* source; // gpu_layout.h, "#line 1", then the file; no #version line
};

// The shader called `name`, or nullptr.
const EmbeddedShader* findEmbeddedShader(std::string_view name);

} // namespace city
