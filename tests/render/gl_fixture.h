// One offscreen GL context for a whole test executable. A test that needs GL fails (never skips)
// when no context can be created: a headless CI machine without EGL must show up red.
#pragma once

#include "city/gl_context.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace city::test {

class GlTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        if (context())
            return;
        try {
            context() = std::make_unique<OffscreenContext>();
        } catch (const std::exception& e) {
            error() = e.what();
        }
    }
    void SetUp() override { ASSERT_TRUE(context()) << "cannot create an offscreen GL 4.5 context: " << error(); }

    static std::unique_ptr<OffscreenContext>& context() {
        static std::unique_ptr<OffscreenContext> c;
        return c;
    }
    static std::string& error() {
        static std::string e;
        return e;
    }
};

// The folder named by CITY_TEST_ARTIFACTS (created if missing), where tests save the images they compare.
inline std::optional<std::filesystem::path> artifactDir() {
    const char* dir = std::getenv("CITY_TEST_ARTIFACTS");
    if (!dir || !*dir)
        return std::nullopt;
    std::filesystem::create_directories(dir);
    return std::filesystem::path(dir);
}

} // namespace city::test
