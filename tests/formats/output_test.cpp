// Atomic output: failures leave nothing behind, an earlier bake survives a failed one, and write
// errors (full disk, size limits) are errors.
#include "file_io.h"
#include "test_city.h"

#include <gtest/gtest.h>

#include <csignal>
#include <sys/resource.h>

namespace fs = std::filesystem;
using namespace city;
using namespace city::test;

namespace {

std::vector<std::string> namesIn(const fs::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// A city whose segment texture is large enough to cross a small file size limit.
BakedCity biggerCity() {
    std::vector<Segment> segments(2000);
    std::vector<uint32_t> all(2000);
    for (uint32_t s = 0; s < 2000; ++s) {
        segments[s] = {float(s), 0, float(s) + 1, 0.5f, 0, 3, 1, 1, s % 20, 0};
        all[s] = s;
    }
    return buildCity(1, 1, segments, {std::vector<uint32_t>(all.begin(), all.begin() + 255)});
}

} // namespace

TEST(FormatsOutput, MissingParentIsOutputErrorAndCreatesNothing) {
    const fs::path base = freshFolder();
    expectError([&] { writeBakedCity(smallCity(), base / "no" / "such" / "baked", TextureFileFormat::Both); },
                ExitCode::Output, "No such file or directory");
    EXPECT_TRUE(fs::is_empty(base));
}

TEST(FormatsOutput, ParentIsAFileIsOutputError) {
    const fs::path base = freshFolder();
    writeBytes(base / "file", "x");
    expectError([&] { writeBakedCity(smallCity(), base / "file" / "baked", TextureFileFormat::Both); },
                ExitCode::Output, "Not a directory");
    EXPECT_EQ(namesIn(base), std::vector<std::string>{"file"});
}

TEST(FormatsOutput, RefusesToReplaceAFolderThatIsNotABake) {
    const fs::path base = freshFolder();
    fs::create_directories(base / "home");
    writeBytes(base / "home" / "notes.txt", "precious");
    expectError([&] { writeBakedCity(smallCity(), base / "home", TextureFileFormat::Both); }, ExitCode::Output,
                "holds 'notes.txt', which is not part of a baked city; refusing to replace it");
    EXPECT_EQ(readBytes(base / "home" / "notes.txt"), "precious");
    EXPECT_EQ(namesIn(base), std::vector<std::string>{"home"});
    writeBytes(base / "plainfile", "x");
    expectError([&] { writeBakedCity(smallCity(), base / "plainfile", TextureFileFormat::Both); },
                ExitCode::Output, "is not a folder");
    expectError([&] { writeBakedCity(smallCity(), "/", TextureFileFormat::Both); }, ExitCode::Output, "");
}

TEST(FormatsOutput, ReplacesAnEarlierBakeCompletely) {
    const fs::path base = freshFolder();
    writeBakedCity(smallCity(), base / "baked", TextureFileFormat::Both);
    EXPECT_EQ(namesIn(base / "baked").size(), 12u);
    const BakedCity city = biggerCity();
    writeBakedCity(city, base / "baked", TextureFileFormat::Binary);
    EXPECT_EQ(namesIn(base / "baked"), (std::vector<std::string>{"buildings.json", "grid.bin", "lists.bin", "manifest.json",
                                                                 "roofs.bin", "segments.bin", "terrain.bin"}));
    expectSameCity(city, readBakedCity(base / "baked"));
    EXPECT_EQ(namesIn(base), std::vector<std::string>{"baked"}); // no temporary or old folder left
    fs::create_directories(base / "empty");
    writeBakedCity(city, base / "empty", TextureFileFormat::Exr); // an empty folder may be filled
    expectSameCity(city, readBakedCity(base / "empty"));
}

// A write that fails half way (here: the file size limit, EFBIG; works even as root, unlike a
// read-only folder) must leave the earlier bake untouched and no temporary folder behind.
TEST(FormatsOutput, FailedWriteLeavesEarlierBakeAndNoTemporary) {
    const fs::path base = freshFolder();
    const BakedCity small = smallCity();
    writeBakedCity(small, base / "baked", TextureFileFormat::Binary);

    std::signal(SIGXFSZ, SIG_IGN);
    rlimit old{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
    for (auto format : {TextureFileFormat::Binary, TextureFileFormat::Exr}) {
        rlimit limited = old;
        limited.rlim_cur = 4096; // biggerCity's segment texture needs 4096 * 3 * 16 bytes
        ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limited), 0);
        try {
            writeBakedCity(biggerCity(), base / "baked", format);
            ADD_FAILURE() << "write beyond RLIMIT_FSIZE succeeded";
        } catch (const Error& e) {
            EXPECT_EQ(int(e.code()), int(ExitCode::Output)) << e.what();
            EXPECT_NE(std::string(e.what()).find("File too large"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("segments."), std::string::npos) << e.what();
        }
        ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
        EXPECT_EQ(namesIn(base), std::vector<std::string>{"baked"});
        expectSameCity(small, readBakedCity(base / "baked"));
    }
    std::signal(SIGXFSZ, SIG_DFL);
}

TEST(FormatsOutput, FullDiskIsAnError) {
    if (!fs::exists("/dev/full"))
        GTEST_SKIP() << "no /dev/full";
    auto file = detail::OutputFile::openExisting("/dev/full");
    const std::string block(65536, 'x');
    expectError([&] { file.write(block.data(), block.size()); }, ExitCode::Output,
                "/dev/full: No space left on device");
}
