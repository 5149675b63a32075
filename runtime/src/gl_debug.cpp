#include "gl_debug.h"

#include "city/error.h"

#include <epoxy/gl.h>

#include <string>

namespace city {
namespace {

// The first error the debug callback saw since the last checkGl(); the callback cannot throw through
// the driver, so it records and checkGl() throws.
thread_local std::string tFirstError;

#ifndef NDEBUG
void GLAPIENTRY onDebugMessage(GLenum /*source*/, GLenum type, GLuint /*id*/, GLenum /*severity*/, GLsizei /*length*/,
                               const GLchar* message, const void* /*user*/)
{
    if (type == GL_DEBUG_TYPE_ERROR && tFirstError.empty()) {
        tFirstError = message ? message : "(no message)";
    }
}
#endif

} // namespace

void installGlDebugOutput()
{
#ifndef NDEBUG
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(onDebugMessage, nullptr);
#endif
}

void checkGl(const char* what)
{
    std::string message;
    message.swap(tFirstError);
    const GLenum error = glGetError();
    if (message.empty() && error != GL_NO_ERROR) {
        message = "glGetError() = 0x" + [](unsigned value) {
            static const char* digits = "0123456789abcdef";
            std::string hex;
            for (int shift = 12; shift >= 0; shift -= 4) {
                hex += digits[(value >> shift) & 0xFu];
            }
            return hex;
        }(error);
    }
    while (glGetError() != GL_NO_ERROR) {
    }
    if (!message.empty()) {
        throw Error(ExitCode::Runtime, std::string("GL error during ") + what + ": " + message);
    }
}

} // namespace city
