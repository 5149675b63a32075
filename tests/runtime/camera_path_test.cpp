// The camera path file of --path (readCameraPath): what it accepts and the one-line errors it gives,
// and the example path shipped for the sample city.
#include "city/error.h"
#include "city/player.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace city {
namespace {

namespace fs = std::filesystem;

fs::path writeFile(const std::string& name, const std::string& text) {
    const fs::path dir = fs::path(CITY_BINARY_DIR) / "camera_path_test";
    fs::create_directories(dir);
    const fs::path file = dir / name;
    std::ofstream(file) << text;
    return file;
}

// Runs f, expects a city::Error with `code` whose message contains `text`.
template <typename F> void expectError(F f, ExitCode code, const std::string& text) {
    try {
        f();
        ADD_FAILURE() << "no error, expected: " << text;
    } catch (const Error& error) {
        EXPECT_EQ(error.code(), code) << error.what();
        EXPECT_NE(std::string(error.what()).find(text), std::string::npos) << error.what();
    }
}

TEST(CameraPath, ReadsPosesSkippingCommentsAndBlankLines) {
    const fs::path file =
        writeFile("good.path", "# x y z yaw pitch\n\n1 2 3 45 -10\n  4\t5 6 90 0  # a comment\n");
    const std::vector<CameraPose> poses = readCameraPath(file);
    ASSERT_EQ(poses.size(), 2u);
    EXPECT_EQ(poses[0].position, glm::dvec3(1, 2, 3));
    EXPECT_EQ(poses[0].yawDegrees, 45);
    EXPECT_EQ(poses[0].pitchDegrees, -10);
    EXPECT_EQ(poses[1].position, glm::dvec3(4, 5, 6));
    EXPECT_EQ(poses[1].yawDegrees, 90);
}

TEST(CameraPath, PitchIsClampedLikeThePitchOption)
{
    const fs::path file = writeFile("steep.path", "0 10 0 0 120\n0 10 0 0 -95\n0 10 0 0 -89\n");
    const std::vector<CameraPose> poses = readCameraPath(file);
    ASSERT_EQ(poses.size(), 3u);
    EXPECT_EQ(poses[0].pitchDegrees, 89);
    EXPECT_EQ(poses[1].pitchDegrees, -89);
    EXPECT_EQ(poses[2].pitchDegrees, -89);
}

TEST(CameraPath, MissingFileIsNoInput) {
    expectError([] { readCameraPath(fs::path(CITY_BINARY_DIR) / "camera_path_test" / "missing.path"); },
                ExitCode::NoInput, "missing.path");
}

TEST(CameraPath, MalformedLinesNameFileAndLine) {
    const fs::path few = writeFile("few.path", "1 2 3 4 5\n# ok so far\n1 2 3 4\n");
    expectError([&] { readCameraPath(few); }, ExitCode::Input, "few.path:3: expected 5 numbers");
    const fs::path word = writeFile("word.path", "1 2 north 4 5\n");
    expectError([&] { readCameraPath(word); }, ExitCode::Input,
                "word.path:1: 'north' is not a finite number");
    const fs::path nan = writeFile("nan.path", "\n1 2 3 nan 5\n");
    expectError([&] { readCameraPath(nan); }, ExitCode::Input, "nan.path:2:");
    const fs::path many = writeFile("many.path", "1 2 3 4 5 6\n");
    expectError([&] { readCameraPath(many); }, ExitCode::Input, "many.path:1: more than 5 numbers");
    const fs::path empty = writeFile("empty.path", "# nothing\n\n");
    expectError([&] { readCameraPath(empty); }, ExitCode::Input, "holds no pose");
}

// The window's K key prints cameraPathLine: a file of such lines reads back as the same poses (to a
// millimetre and a hundredth of a degree), UTM-sized coordinates included.
TEST(CameraPath, PrintedPoseLinesReadBack) {
    CameraPose a;
    a.position = {444060.1234, 340.5678, 5350700.9876};
    a.yawDegrees = 30.125;
    a.pitchDegrees = -29.994;
    CameraPose b;
    b.position = {-1.5, 1.7, 0};
    b.yawDegrees = -90;
    const fs::path file = writeFile("printed.path", cameraPathLine(a) + "\n" + cameraPathLine(b) + "\n");
    const std::vector<CameraPose> poses = readCameraPath(file);
    ASSERT_EQ(poses.size(), 2u);
    for (int k = 0; k < 2; ++k) {
        const CameraPose& expected = k == 0 ? a : b;
        for (int axis = 0; axis < 3; ++axis) {
            EXPECT_NEAR(poses[k].position[axis], expected.position[axis], 0.0005)
                << "pose " << k << " axis " << axis;
        }
        EXPECT_NEAR(poses[k].yawDegrees, expected.yawDegrees, 0.005);
        EXPECT_NEAR(poses[k].pitchDegrees, expected.pitchDegrees, 0.005);
    }
}

TEST(CameraPath, SampleCityExampleIsAWalkOfManyPoses) {
    const std::vector<CameraPose> poses =
        readCameraPath(fs::path(CITY_SOURCE_DIR) / "data" / "sample_city.path");
    EXPECT_GE(poses.size(), 60u);               // two seconds or more at 30 fps
    for (size_t k = 1; k < poses.size(); ++k) { // a smooth path: no jump cuts between frames
        EXPECT_LT(glm::length(poses[k].position - poses[k - 1].position), 2.0) << "pose " << k;
    }
}

} // namespace
} // namespace city
