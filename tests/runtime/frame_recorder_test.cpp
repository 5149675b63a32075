// The folder of --record (FrameRecorder): numbered frames, checked before rendering, and nothing left
// behind by a recording that fails before its first frame.
#include "city/error.h"
#include "city/frame_recorder.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace city {
namespace {

namespace fs = std::filesystem;

fs::path freshFolder(const std::string& name) {
    const fs::path dir = fs::path(CITY_BINARY_DIR) / "frame_recorder_test" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

ImageRGBA8 tinyImage(uint8_t red) {
    ImageRGBA8 image;
    image.width = 2;
    image.height = 1;
    image.pixels = {red, 0, 0, 255, 0, red, 0, 255};
    return image;
}

ExitCode errorCode(const fs::path& folder) {
    try {
        FrameRecorder recorder(folder);
    } catch (const Error& error) {
        return error.code();
    }
    return ExitCode::Ok;
}

TEST(FrameRecorder, FrameNamesSortAndMatchFfmpegPattern) {
    EXPECT_EQ(frameFileName(0), "frame_000000.png");
    EXPECT_EQ(frameFileName(42), "frame_000042.png");
    EXPECT_EQ(frameFileName(999999), "frame_999999.png");
}

TEST(FrameRecorder, CreatesTheFolderAndWritesNumberedFrames) {
    const fs::path folder = freshFolder("writes") / "frames";
    {
        FrameRecorder recorder(folder);
        EXPECT_TRUE(fs::is_directory(folder));
        EXPECT_EQ(recorder.write(tinyImage(10)), folder / "frame_000000.png");
        EXPECT_EQ(recorder.write(tinyImage(20)), folder / "frame_000001.png");
        EXPECT_EQ(recorder.framesWritten(), 2);
    }
    EXPECT_EQ(readPng(folder / "frame_000000.png").pixels, tinyImage(10).pixels);
    EXPECT_EQ(readPng(folder / "frame_000001.png").pixels, tinyImage(20).pixels);
    size_t files = 0;
    for (const auto& entry : fs::directory_iterator(folder)) {
        ++files;
        EXPECT_EQ(entry.path().extension(), ".png") << entry.path(); // no probe or temporary left
    }
    EXPECT_EQ(files, 2u);
}

TEST(FrameRecorder, AFolderWithATrailingSlashIsThatFolder) {
    const fs::path parent = freshFolder("slash");
    FrameRecorder recorder((parent / "frames").string() + "/");
    recorder.write(tinyImage(1));
    EXPECT_TRUE(fs::exists(parent / "frames" / "frame_000000.png"));
}

TEST(FrameRecorder, RemovesTheFolderItCreatedWhenNoFrameWasWritten) {
    const fs::path folder = freshFolder("unused") / "frames";
    { FrameRecorder recorder(folder); }
    EXPECT_FALSE(fs::exists(folder));
}

TEST(FrameRecorder, KeepsAnExistingFolderAndTheUsersFiles) {
    const fs::path folder = freshFolder("existing");
    std::ofstream(folder / "notes.txt") << "mine\n";
    { FrameRecorder recorder(folder); }
    EXPECT_TRUE(fs::exists(folder / "notes.txt"));
}

TEST(FrameRecorder, RefusesAFolderHoldingAnEarlierRecording) {
    const fs::path folder = freshFolder("earlier");
    { FrameRecorder(folder).write(tinyImage(1)); }
    try {
        FrameRecorder again(folder);
        FAIL() << "a second recording into the same folder was accepted";
    } catch (const Error& error) {
        EXPECT_EQ(error.code(), ExitCode::Output);
        EXPECT_NE(std::string(error.what()).find("already holds frame_000000.png"), std::string::npos)
            << error.what();
    }
}

// A frame that cannot be written (a full disk: here a file size limit, which fails writes with EFBIG as a
// full disk fails them with ENOSPC) stops the recording with the complete frames kept and no partial file.
TEST(FrameRecorder, AFailedFrameLeavesTheCompleteFramesAndNoPartialFile) {
    const fs::path folder = freshFolder("full") / "frames";
    ImageRGBA8 noise;
    noise.width = noise.height = 64;
    noise.pixels.resize(64 * 64 * 4);
    uint32_t state = 1;
    for (uint8_t& byte : noise.pixels) {
        state = state * 1664525u + 1013904223u;
        byte = uint8_t(state >> 24); // incompressible: well over the limit below as a PNG
    }
    FrameRecorder recorder(folder);
    recorder.write(tinyImage(1));

    rlimit saved{};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    const auto previous = ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, saved.rlim_max};
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
    ExitCode code = ExitCode::Ok;
    std::string message;
    try {
        recorder.write(noise);
    } catch (const Error& error) {
        code = error.code();
        message = error.what();
    }
    ::setrlimit(RLIMIT_FSIZE, &saved);
    ::signal(SIGXFSZ, previous);

    EXPECT_EQ(code, ExitCode::Output);
    EXPECT_NE(message.find("frame_000001.png"), std::string::npos) << message;
    EXPECT_EQ(recorder.framesWritten(), 1);
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder))
        names.push_back(entry.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{"frame_000000.png"});
}

TEST(FrameRecorder, MissingParentFileInTheWayAndUnwritableFolderAreOutputErrors) {
    const fs::path base = freshFolder("errors");
    EXPECT_EQ(errorCode(base / "no" / "such" / "frames"), ExitCode::Output);
    EXPECT_FALSE(fs::exists(base / "no"));
    std::ofstream(base / "file") << "x";
    EXPECT_EQ(errorCode(base / "file"), ExitCode::Output);
    // As root only a pseudo file system refuses files; otherwise a folder without write permission.
    fs::path unwritable = "/sys";
    if (::geteuid() != 0) {
        unwritable = base / "read-only";
        fs::create_directory(unwritable);
        fs::permissions(unwritable, fs::perms::owner_read | fs::perms::owner_exec);
    }
    EXPECT_EQ(errorCode(unwritable), ExitCode::Output);
    EXPECT_EQ(errorCode(unwritable / "frames"), ExitCode::Output);
    EXPECT_FALSE(fs::exists(unwritable / "frames"));
    if (::geteuid() != 0) {
        fs::permissions(unwritable, fs::perms::owner_all);
    }
}

} // namespace
} // namespace city
