// The GL error path of the player: in debug builds the debug-output callback records the first GL
// error and checkGl() fails with the callback's message; in release builds checkGl() falls back to
// glGetError(). Provokes a real error (GL_INVALID_ENUM) on an offscreen context.
#include "city/error.h"
#include "city/gl_context.h"
#include "gl_debug.h" // runtime/src: installGlDebugOutput, checkGl

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <string>

namespace {

std::string failureOf(const char* what) {
    try {
        city::checkGl(what);
    } catch (const city::Error& e) {
        EXPECT_EQ(e.code(), city::ExitCode::Runtime);
        return e.what();
    }
    return "";
}

TEST(GlDebug, ProvokedErrorFailsWithTheCallbacksMessage) {
    city::OffscreenContext context; // installs the debug output in debug builds
    ASSERT_EQ(failureOf("a clean start"), "");

    glBindTexture(GLenum(0xDEAD), 1); // not a texture target: GL_INVALID_ENUM
    const std::string message = failureOf("the provoked error");
    ASSERT_NE(message, "") << "checkGl() did not report GL_INVALID_ENUM";
    EXPECT_EQ(message.rfind("GL error during the provoked error: ", 0), 0u) << message;
#ifndef NDEBUG
    EXPECT_TRUE(glIsEnabled(GL_DEBUG_OUTPUT));
    GLint flags = 0;
    glGetIntegerv(GL_CONTEXT_FLAGS, &flags);
    EXPECT_TRUE(flags & GL_CONTEXT_FLAG_DEBUG_BIT) << "debug builds ask for a debug context";
    // The driver's own text, not the glGetError() fallback.
    EXPECT_EQ(message.find("glGetError()"), std::string::npos) << message;
#else
    EXPECT_NE(message.find("glGetError() = 0x0500"), std::string::npos) << message;
#endif
    // Reported once: the next check starts clean.
    EXPECT_EQ(failureOf("the next frame"), "");
}

} // namespace
