// OpenGL 4.5 core contexts: offscreen through EGL (Mesa surfaceless, or the device platform on an
// NVIDIA machine), or a GLFW window. Both throw city::Error(ExitCode::Runtime) with a clear message
// when no suitable context can be created.
#pragma once

#include <memory>
#include <string>

namespace city {

class OffscreenContext {
public:
    OffscreenContext(); // creates and makes current a GL 4.5 core context with no surface
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;
    std::string renderer() const; // GL_RENDERER string

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace city
