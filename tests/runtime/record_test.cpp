// Recorded paths (issue 12), end to end through the player library that cityplay calls: a 3-pose path
// recorded at a tiny size gives three numbered PNGs, frames of different poses differ, frames of the same
// pose are equal, and each frame is exactly what a single screenshot of its pose shows.
#include "city/baked_io.h"
#include "city/error.h"
#include "city/frame_recorder.h"
#include "city/image.h"
#include "city/player.h"
#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

namespace city {
namespace {

namespace fs = std::filesystem;
using test::Box;

struct Pose {
    double x, y, z, yaw, pitch;
};

// Two rows of boxes along a street on the X axis; origin 0, so world and local coordinates agree.
fs::path bakeStreet(const fs::path& folder) {
    std::vector<Box> boxes;
    for (int i = 0; i < 4; ++i) {
        const float x = 10.0f + 14.0f * float(i);
        boxes.push_back({x, 5, x + 10, 15, 8.0f + 4.0f * float(i), i % 2 == 0});
        boxes.push_back({x, -15, x + 10, -5, 20.0f - 3.0f * float(i)});
    }
    writeBakedCity(test::makeCity(test::boxWalls(boxes), 2.0f), folder, TextureFileFormat::Binary);
    return folder;
}

PlayerSettings tinyOffscreen(const fs::path& baked) {
    PlayerSettings settings;
    settings.baked = baked;
    settings.offscreen = true;
    settings.size = {48, 32};
    return settings;
}

TEST(Record, ThreePosePathGivesNumberedFramesEqualToSingleScreenshots) {
    const fs::path work = fs::path(CITY_BINARY_DIR) / "record_test";
    fs::remove_all(work);
    fs::create_directories(work);
    const fs::path baked = bakeStreet(work / "baked");
    // Street level, from above, and street level again: frames 0 and 2 must agree, 0 and 1 must not.
    const std::vector<Pose> poses = {{-5, 1.7, 0, 0, 0}, {-20, 40, -30, 30, -35}, {-5, 1.7, 0, 0, 0}};
    {
        std::ofstream path(work / "walk.path");
        path << "# x y z yaw pitch\n";
        for (const Pose& p : poses)
            path << p.x << " " << p.y << " " << p.z << " " << p.yaw << " " << p.pitch << "\n";
    }

    PlayerSettings record = tinyOffscreen(baked);
    record.path = work / "walk.path";
    record.record = work / "frames";
    std::vector<int> progress;
    record.onFrameRecorded = [&](int written, int frames, const fs::path& file) {
        EXPECT_EQ(frames, 3);
        EXPECT_EQ(file, record.record / frameFileName(written - 1));
        EXPECT_TRUE(fs::exists(file)) << "reported before it was complete: " << file;
        progress.push_back(written);
    };
    const OffscreenReport report = runOffscreen(record);
    EXPECT_EQ(report.frames, 3);
    EXPECT_EQ(progress, (std::vector<int>{1, 2, 3}));

    std::vector<ImageRGBA8> frames;
    for (int k = 0; k < 3; ++k) {
        const fs::path file = record.record / frameFileName(k);
        ASSERT_TRUE(fs::exists(file)) << file;
        frames.push_back(readPng(file));
        EXPECT_EQ(frames[k].width, 48);
        EXPECT_EQ(frames[k].height, 32);
    }
    EXPECT_FALSE(fs::exists(record.record / frameFileName(3)));
    EXPECT_NE(frames[0].pixels, frames[1].pixels) << "different poses gave the same frame";
    EXPECT_EQ(frames[0].pixels, frames[2].pixels) << "the same pose gave different frames";

    for (int k = 0; k < 3; ++k) {
        PlayerSettings single = tinyOffscreen(baked);
        single.camera = glm::dvec3(poses[k].x, poses[k].y, poses[k].z);
        single.yawDegrees = poses[k].yaw;
        single.pitchDegrees = poses[k].pitch;
        single.screenshot = work / ("screenshot_" + std::to_string(k) + ".png");
        runOffscreen(single);
        EXPECT_EQ(readPng(single.screenshot).pixels, frames[k].pixels)
            << "frame " << k << " is not its pose's screenshot";
    }
}

TEST(Record, AnUnwritableFolderFailsBeforeAnythingIsRendered) {
    const fs::path work = fs::path(CITY_BINARY_DIR) / "record_test_unwritable";
    fs::remove_all(work);
    fs::create_directories(work);
    PlayerSettings record = tinyOffscreen(bakeStreet(work / "baked"));
    record.record = work / "no" / "such" / "frames";
    try {
        runOffscreen(record);
        FAIL() << "recorded into a folder whose parent does not exist";
    } catch (const Error& error) {
        EXPECT_EQ(error.code(), ExitCode::Output) << error.what();
    }
    EXPECT_FALSE(fs::exists(work / "no"));
}

} // namespace
} // namespace city
