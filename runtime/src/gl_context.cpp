// Offscreen GL 4.5 core contexts through EGL with no surface and no config: Mesa's surfaceless platform
// first (llvmpipe here), then the device platform (headless NVIDIA), then the default display.
#include "city/gl_context.h"

#include "city/error.h"
#include "gl_debug.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstring>
#include <string>
#include <vector>

namespace city {
namespace {

[[noreturn]] void fail(const std::string& what)
{
    throw Error(ExitCode::Runtime, "offscreen OpenGL: " + what);
}

bool hasExtension(const char* list, const char* name)
{
    if (list == nullptr) {
        return false;
    }
    const size_t length = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += length) {
        const bool startOk = p == list || p[-1] == ' ';
        const bool endOk = p[length] == ' ' || p[length] == '\0';
        if (startOk && endOk) {
            return true;
        }
    }
    return false;
}

std::string eglErrorName(EGLint error)
{
    switch (error) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error " + std::to_string(error);
    }
}

// Returns an initialized display, trying the platforms in order; the name of the one used in `platform`.
EGLDisplay openDisplay(std::string& platform)
{
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const bool platformBase = hasExtension(clientExtensions, "EGL_EXT_platform_base");

    auto tryInitialize = [](EGLDisplay display) {
        if (display == EGL_NO_DISPLAY) {
            return false;
        }
        EGLint major = 0, minor = 0;
        if (eglInitialize(display, &major, &minor) == EGL_TRUE) {
            return true;
        }
        return false;
    };

    if (platformBase && hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
        EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (tryInitialize(display)) {
            platform = "surfaceless";
            return display;
        }
    }
    if (platformBase && hasExtension(clientExtensions, "EGL_EXT_platform_device") &&
        hasExtension(clientExtensions, "EGL_EXT_device_enumeration")) {
        EGLint count = 0;
        if (eglQueryDevicesEXT(0, nullptr, &count) == EGL_TRUE && count > 0) {
            std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
            eglQueryDevicesEXT(count, devices.data(), &count);
            for (EGLint i = 0; i < count; ++i) {
                EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[size_t(i)], nullptr);
                if (tryInitialize(display)) {
                    platform = "device " + std::to_string(i);
                    return display;
                }
            }
        }
    }
    EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (tryInitialize(display)) {
        platform = "default display";
        return display;
    }
    fail("no EGL display (tried the Mesa surfaceless platform, the EGL device platform and the default "
         "display; is libEGL with Mesa or the NVIDIA driver installed?)");
}

} // namespace

struct OffscreenContext::Impl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string platform;
};

OffscreenContext::OffscreenContext() : impl_(std::make_unique<Impl>())
{
    Impl& s = *impl_;
    s.display = openDisplay(s.platform);
    try {
        const char* extensions = eglQueryString(s.display, EGL_EXTENSIONS);
        for (const char* needed : {"EGL_KHR_no_config_context", "EGL_KHR_surfaceless_context",
                                   "EGL_KHR_create_context"}) {
            if (!hasExtension(extensions, needed)) {
                fail(std::string("the EGL display (") + s.platform + ") lacks " + needed);
            }
        }
        if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
            fail("eglBindAPI(EGL_OPENGL_API) failed: desktop OpenGL is not available through EGL");
        }
        std::vector<EGLint> attributes = {
            EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
        };
#ifndef NDEBUG
        attributes.insert(attributes.end(), {EGL_CONTEXT_OPENGL_DEBUG, EGL_TRUE});
#endif
        attributes.push_back(EGL_NONE);
        s.context = eglCreateContext(s.display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes.data());
        if (s.context == EGL_NO_CONTEXT) {
            fail("cannot create an OpenGL 4.5 core context (" + eglErrorName(eglGetError()) + " on " +
                 s.platform + ")");
        }
        if (eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, s.context) != EGL_TRUE) {
            fail("eglMakeCurrent without a surface failed (" + eglErrorName(eglGetError()) + ")");
        }
        if (epoxy_gl_version() < 45) {
            const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
            fail(std::string("OpenGL 4.5 is needed, the driver gives ") + (version ? version : "unknown"));
        }
        installGlDebugOutput();
    } catch (...) {
        if (s.context != EGL_NO_CONTEXT) {
            eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            eglDestroyContext(s.display, s.context);
        }
        eglTerminate(s.display);
        throw;
    }
}

OffscreenContext::~OffscreenContext()
{
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(impl_->display, impl_->context);
    eglTerminate(impl_->display);
}

std::string OffscreenContext::renderer() const
{
    const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return name ? name : "";
}

} // namespace city
