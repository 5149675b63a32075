// Damaged, truncated, swapped, newer or foreign files: every one must be refused with a clear error.
#include "exr_texture_file.h"
#include "test_city.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfTiledOutputFile.h>
#include <gtest/gtest.h>

namespace fs = std::filesystem;
using namespace city;
using namespace city::test;

namespace {

fs::path bakedSmallCity(TextureFileFormat format) {
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(smallCity(), folder, format);
    return folder;
}

void expectReadFails(const fs::path& folder, TextureFileFormat prefer, const std::string& substring) {
    expectError([&] { readBakedCity(folder, prefer); }, ExitCode::Input, substring);
}

std::string flipBit(std::string bytes, size_t at, int bit = 0) {
    bytes[at] = char(bytes[at] ^ (1 << bit));
    return bytes;
}

// A hand-made EXR texture for the grid of smallCity() (3x2), with whatever a test changes.
struct ExrSpec {
    std::vector<std::string> channels{"R", "G"};
    Imf::PixelType type = Imf::UINT;
    Imf::Compression compression = Imf::ZIP_COMPRESSION;
    int version = CITY_FORMAT_VERSION;
    bool tiled = false;
    int width = 3, height = 2;
};

void writeHandMadeGridExr(const fs::path& path, const std::string& bakeId, const ExrSpec& spec) {
    Imf::Header header(spec.width, spec.height);
    header.compression() = spec.compression;
    for (const auto& name : spec.channels)
        header.channels().insert(name, Imf::Channel(spec.type));
    header.insert("cityFormatVersion", Imf::IntAttribute(spec.version));
    header.insert("cityBakeId", Imf::StringAttribute(bakeId));
    header.insert("cityTexture", Imf::StringAttribute("grid"));
    std::vector<uint32_t> pixels(size_t(spec.width) * spec.height * spec.channels.size(), 0);
    Imf::FrameBuffer fb;
    const size_t xs = spec.channels.size() * 4;
    for (size_t c = 0; c < spec.channels.size(); ++c)
        fb.insert(spec.channels[c], Imf::Slice(spec.type, reinterpret_cast<char*>(pixels.data()) + 4 * c, xs,
                                               xs * size_t(spec.width)));
    fs::remove(path);
    if (spec.tiled) {
        header.setTileDescription(Imf::TileDescription(2, 2));
        Imf::TiledOutputFile out(path.c_str(), header);
        out.setFrameBuffer(fb);
        out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
    } else {
        Imf::OutputFile out(path.c_str(), header);
        out.setFrameBuffer(fb);
        out.writePixels(spec.height);
    }
}

} // namespace

// meshoptimizer's habit: every truncation length must be refused, each read from a fresh file.
TEST(FormatsTruncation, EveryLengthOfEachBinaryFileRejected) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Binary);
    for (const char* name : {"grid.bin", "lists.bin", "segments.bin", "terrain.bin"}) {
        const std::string good = readBytes(folder / name);
        for (size_t length = 0; length < good.size(); ++length) {
            writeBytes(folder / name, good.substr(0, length));
            SCOPED_TRACE(std::string(name) + " cut to " + std::to_string(length));
            expectReadFails(folder, TextureFileFormat::Binary, name);
        }
        writeBytes(folder / name, good + std::string(1, '\0'));
        expectReadFails(folder, TextureFileFormat::Binary, "extra bytes");
        writeBytes(folder / name, good);
    }
    EXPECT_NO_THROW(readBakedCity(folder));
}

TEST(FormatsTruncation, EveryLengthOfTheManifestRejected) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Binary);
    const std::string good = readBytes(folder / "manifest.json");
    ASSERT_GT(good.size(), 500u);
    for (size_t length = 0; length < good.size(); ++length) {
        writeBytes(folder / "manifest.json", good.substr(0, length));
        SCOPED_TRACE("manifest cut to " + std::to_string(length));
        expectReadFails(folder, TextureFileFormat::Binary, "manifest.json");
    }
}

TEST(FormatsTruncation, EveryLengthOfAnExrRejected) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Exr);
    const std::string good = readBytes(folder / "segments.exr");
    for (size_t length = 0; length < good.size(); ++length) {
        writeBytes(folder / "segments.exr", good.substr(0, length));
        SCOPED_TRACE("segments.exr cut to " + std::to_string(length));
        expectReadFails(folder, TextureFileFormat::Exr, "segments.exr");
    }
}

TEST(FormatsBitFlip, AnyBitOfABinaryPayloadRejected) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Binary);
    for (const char* name : {"segments.bin", "terrain.bin"}) {
        const std::string good = readBytes(folder / name);
        for (size_t at = 56; at < good.size(); ++at)
            for (int bit = 0; bit < 8; ++bit) {
                writeBytes(folder / name, flipBit(good, at, bit));
                expectReadFails(folder, TextureFileFormat::Binary, name);
            }
        writeBytes(folder / name, good);
    }
    EXPECT_NO_THROW(readBakedCity(folder));
}

TEST(FormatsTruncation, EveryLengthOfTheTerrainExrRejected) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Exr);
    const std::string good = readBytes(folder / "terrain.exr");
    for (size_t length = 0; length < good.size(); ++length) {
        writeBytes(folder / "terrain.exr", good.substr(0, length));
        SCOPED_TRACE("terrain.exr cut to " + std::to_string(length));
        expectReadFails(folder, TextureFileFormat::Exr, "terrain.exr");
    }
    writeBytes(folder / "terrain.exr", good);
    EXPECT_NO_THROW(readBakedCity(folder, TextureFileFormat::Exr));
}

TEST(FormatsSwap, TerrainOfAnotherBakeRejected) {
    // Same sizes, other heights: only the bake id (and the CRC) tell the files apart.
    BakedCity other = smallCity();
    other.terrain.texels[4] = floatBits(3.75f);
    const fs::path folder = bakedSmallCity(TextureFileFormat::Both);
    const fs::path otherFolder = freshFolder("-other") / "baked";
    writeBakedCity(other, otherFolder, TextureFileFormat::Both);
    for (TextureFileFormat format : {TextureFileFormat::Binary, TextureFileFormat::Exr}) {
        const std::string name = textureFileName(TextureKind::Terrain, format);
        const std::string good = readBytes(folder / name);
        writeBytes(folder / name, readBytes(otherFolder / name));
        expectReadFails(folder, format, name);
        writeBytes(folder / name, good);
    }
}

TEST(FormatsBitFlip, BinaryHeaderFieldsChecked) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Binary);
    const std::string good = readBytes(folder / "grid.bin");
    // Every header byte except the minor version (10, 11): a newer minor version is compatible.
    for (size_t at = 0; at < 56; ++at) {
        if (at == 10 || at == 11)
            continue;
        writeBytes(folder / "grid.bin", flipBit(good, at, 2));
        SCOPED_TRACE("header byte " + std::to_string(at));
        expectReadFails(folder, TextureFileFormat::Binary, "grid.bin");
    }
    writeBytes(folder / "grid.bin", flipBit(good, 10, 0)); // v1.1 with a 56-byte header: accepted
    EXPECT_NO_THROW(readBakedCity(folder));
}

TEST(FormatsBitFlip, UncompressedExrPixelFlipCaughtByCrc) {
    const BakedCity city = smallCity();
    const fs::path folder = bakedSmallCity(TextureFileFormat::Exr);
    // Replace grid.exr by an uncompressed one with the same content: it is accepted...
    const Texture& grid = city.grid;
    uint64_t bakeId = 0;
    ASSERT_TRUE(detail::parseHex64(computeBakeId(city), bakeId));
    const detail::TextureFileInfo info{TextureKind::Grid, {3, 2, 2}, detail::texelCrc32(grid), bakeId};
    fs::remove(folder / "grid.exr");
    detail::writeExrTexture(folder / "grid.exr", grid, info, detail::ExrCompression::None);
    EXPECT_NO_THROW(readBakedCity(folder, TextureFileFormat::Exr));
    // ...and a flipped bit in any pixel byte (the file ends with the pixels) is caught by the CRC,
    // although OpenEXR itself reads the file without complaint.
    const std::string good = readBytes(folder / "grid.exr");
    for (size_t back = 1; back <= 3 * 2 * 2 * 4; ++back) {
        writeBytes(folder / "grid.exr", flipBit(good, good.size() - back, 5));
        expectReadFails(folder, TextureFileFormat::Exr, "grid.exr");
    }
}

TEST(FormatsBitFlip, CompressedExrFlipRejected) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Exr);
    const std::string good = readBytes(folder / "segments.exr");
    for (size_t back = 1; back <= 24; ++back) {
        writeBytes(folder / "segments.exr", flipBit(good, good.size() - back, 3));
        SCOPED_TRACE("byte " + std::to_string(good.size() - back));
        // A bit of the deflate stream's last byte may be padding after the end-of-block code: the texels
        // decode unchanged, and reading them is right. Any other flip must be refused.
        try {
            const BakedCity read = readBakedCity(folder, TextureFileFormat::Exr);
            EXPECT_EQ(read.segments.texels, smallCity().segments.texels) << "a flip changed the texels unnoticed";
        } catch (const Error& e) {
            EXPECT_EQ(int(e.code()), int(ExitCode::Input)) << e.what();
            EXPECT_NE(std::string(e.what()).find("segments.exr"), std::string::npos) << e.what();
        }
    }
}

TEST(FormatsSwap, TextureFromAnotherBakeRejected) {
    BakedCity other = smallCity();
    Segment s = readSegment(other.segments, 0);
    s.textureLayer = 5;
    writeSegment(other.segments, 0, s);
    for (auto format : {TextureFileFormat::Binary, TextureFileFormat::Exr}) {
        const fs::path folder = freshFolder("-mine") / "baked";
        const fs::path otherFolder = freshFolder("-other") / "baked";
        writeBakedCity(smallCity(), folder, format);
        writeBakedCity(other, otherFolder, format);
        const std::string name = textureFileName(TextureKind::Segments, format);
        fs::copy_file(otherFolder / name, folder / name, fs::copy_options::overwrite_existing);
        expectReadFails(folder, format, "another bake");
    }
}

TEST(FormatsSwap, EditedManifestRejected) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Binary);
    std::string text = readBytes(folder / "manifest.json");
    const std::string from = "\"cellSize\": 3.0";
    ASSERT_NE(text.find(from), std::string::npos) << text;
    text.replace(text.find(from), from.size(), "\"cellSize\": 2.0");
    writeBytes(folder / "manifest.json", text);
    expectReadFails(folder, TextureFileFormat::Binary, "bake id");
}

namespace {
// A baked small city whose manifest says `version` (and, for a newer one, a key this reader does not know).
fs::path folderOfManifestVersion(const std::string& version) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Binary);
    std::string text = readBytes(folder / "manifest.json");
    const std::string from = "\"formatVersion\": " + std::to_string(CITY_FORMAT_VERSION) + ",";
    EXPECT_NE(text.find(from), std::string::npos) << text;
    text.replace(text.find(from), from.size(), "\"formatVersion\": " + version + ",");
    writeBytes(folder / "manifest.json", text);
    return folder;
}
} // namespace

TEST(FormatsVersion, NewerManifestAsksForReBake) {
    expectReadFails(folderOfManifestVersion("7, \"somethingNew\": {}"), TextureFileFormat::Binary,
                    "file v7, this program supports v6: re-bake");
}

TEST(FormatsVersion, OlderFoldersAskForReBake) {
    // v1 had no terrain, v2 no roofs, v3 kept a count of 255 in the grid (v4 reads 255 as "the count is
    // in the list"), v4 stored terrain and roofs as the GPU holds them, v5 had no roof polygons: each is
    // refused before any missing key or texture is reported.
    for (const char* version : {"1", "2", "3", "4", "5"})
        expectReadFails(folderOfManifestVersion(version), TextureFileFormat::Binary,
                        std::string("file v") + version + ", this program supports v6: re-bake");
}

TEST(FormatsVersion, NewerBinaryMajorAsksForReBake) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Binary);
    std::string bytes = readBytes(folder / "lists.bin");
    bytes[8] = char(CITY_FORMAT_VERSION + 1);
    writeBytes(folder / "lists.bin", bytes);
    expectReadFails(folder, TextureFileFormat::Binary, "lists.bin: file v7, this program supports v6: re-bake");
}

TEST(FormatsVersion, NewerExrAsksForReBake) {
    const BakedCity city = smallCity();
    const fs::path folder = bakedSmallCity(TextureFileFormat::Exr);
    ExrSpec spec;
    spec.version = CITY_FORMAT_VERSION + 1;
    writeHandMadeGridExr(folder / "grid.exr", computeBakeId(city), spec);
    expectReadFails(folder, TextureFileFormat::Exr, "file v7, this program supports v6: re-bake");
}

TEST(FormatsExr, HandMadeFileLikeOursIsReadThenCrcChecked) {
    // The control for the tests below: the same hand-made file differs from ours only in its
    // (zero) pixels, which the CRC catches. Without this, a test could pass for the wrong reason.
    const fs::path folder = bakedSmallCity(TextureFileFormat::Exr);
    writeHandMadeGridExr(folder / "grid.exr", computeBakeId(smallCity()), ExrSpec{});
    expectReadFails(folder, TextureFileFormat::Exr, "grid.exr: pixels are corrupt");
}

TEST(FormatsExr, ForeignLayoutsRejectedBeforeReadingPixels) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Exr);
    const std::string id = computeBakeId(smallCity());
    struct Case {
        std::string what;
        ExrSpec spec;
        std::string message;
    };
    std::vector<Case> cases;
    cases.push_back({"missing G channel", {}, "has 1 channels, manifest says 2"});
    cases.back().spec.channels = {"R"};
    cases.push_back({"extra B channel", {}, "unexpected channel 'B'"});
    cases.back().spec.channels = {"R", "G", "B"};
    cases.push_back({"renamed channel", {}, "unexpected channel 'Y'"});
    cases.back().spec.channels = {"R", "Y"};
    cases.push_back({"float channels", {}, "not full-resolution UINT"});
    cases.back().spec.type = Imf::FLOAT;
    cases.push_back({"PIZ", {}, "unsupported compression PIZ"});
    cases.back().spec.compression = Imf::PIZ_COMPRESSION;
    cases.push_back({"PXR24", {}, "unsupported compression PXR24"});
    cases.back().spec.compression = Imf::PXR24_COMPRESSION;
    cases.push_back({"tiled", {}, "tiled"});
    cases.back().spec.tiled = true;
    cases.push_back({"wider", {}, "data window"});
    cases.back().spec.width = 4;
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        writeHandMadeGridExr(folder / "grid.exr", id, c.spec);
        expectReadFails(folder, TextureFileFormat::Exr, c.message);
    }
    writeBytes(folder / "grid.exr", "not an exr at all");
    expectReadFails(folder, TextureFileFormat::Exr, "not an OpenEXR file");
}

TEST(FormatsChannels, WrongChannelCountInBinaryRejected) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Binary);
    std::string bytes = readBytes(folder / "grid.bin");
    bytes[24] = 4;
    writeBytes(folder / "grid.bin", bytes);
    expectReadFails(folder, TextureFileFormat::Binary, "texture is 3x2x4");
}

TEST(FormatsManifest, HostileValuesRejectedWithTheirKey) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Binary);
    const std::string good = readBytes(folder / "manifest.json");
    auto withReplaced = [&](const std::string& from, const std::string& to) {
        std::string text = good;
        EXPECT_NE(text.find(from), std::string::npos) << from;
        if (text.find(from) != std::string::npos)
            text.replace(text.find(from), from.size(), to);
        writeBytes(folder / "manifest.json", text);
    };
    withReplaced("\"cellsX\": 3", "\"cellsX\": 4000000000");
    expectReadFails(folder, TextureFileFormat::Binary, "grid.cellsX: too large");
    withReplaced("\"cellsX\": 3", "\"cellsX\": -3");
    expectReadFails(folder, TextureFileFormat::Binary, "grid.cellsX");
    withReplaced("\"cellsX\": 3", "\"cellsX\": 3.5");
    expectReadFails(folder, TextureFileFormat::Binary, "grid.cellsX");
    withReplaced("\"segments\": 4", "\"segments\": 99999999999");
    expectReadFails(folder, TextureFileFormat::Binary, "counts.segments: too large");
    withReplaced("\"segments\": 4", "\"segments\": 5");
    expectReadFails(folder, TextureFileFormat::Binary, "textures.segments: size 12x1x4");
    withReplaced("\"grid.bin\"", "\"../grid.bin\"");
    expectReadFails(folder, TextureFileFormat::Binary, "textures.grid.files.binary");
    withReplaced("\"cellSize\": 3.0", "\"cellSize\": 1e300");
    expectReadFails(folder, TextureFileFormat::Binary, "grid.cellSize: out of float range");
    withReplaced("\"tallestWall\"", "\"tallestWal\"");
    expectReadFails(folder, TextureFileFormat::Binary, "tallestWall: missing");
    withReplaced("\"terrain\": {", "\"terrai\": {");
    expectReadFails(folder, TextureFileFormat::Binary, "terrain: missing");
    withReplaced("\"cellSize\": 4.5", "\"cellSize\": 0");
    expectReadFails(folder, TextureFileFormat::Binary, "terrain.cellSize: must be positive");
    withReplaced("\"cellSize\": 4.5", "\"cellSize\": -4.5");
    expectReadFails(folder, TextureFileFormat::Binary, "terrain.cellSize: must be positive");
    withReplaced("\"samplesX\": 3", "\"samplesX\": 0");
    expectReadFails(folder, TextureFileFormat::Binary, "terrain");
    withReplaced("\"samplesX\": 3", "\"samplesX\": 16385");
    expectReadFails(folder, TextureFileFormat::Binary, "terrain.samplesX: too large");
    withReplaced("\"samplesZ\": 2", "\"samplesZ\": 3");
    expectReadFails(folder, TextureFileFormat::Binary, "textures.terrain: size 2x2x1 does not match the counts, which need 2x3x1");
    writeBytes(folder / "manifest.json", std::string(200000, '[') + std::string(200000, ']'));
    expectReadFails(folder, TextureFileFormat::Binary, "must be a JSON object");
    writeBytes(folder / "manifest.json", "{\"format\": \"something else\"}");
    expectReadFails(folder, TextureFileFormat::Binary, "format");
}

TEST(FormatsMissing, FolderOrFileIsNoInput) {
    const fs::path folder = bakedSmallCity(TextureFileFormat::Binary);
    expectError([&] { readBakedCity(folder / "nope"); }, ExitCode::NoInput, "nope");
    expectError([&] { readBakedCity(folder / "grid.bin"); }, ExitCode::NoInput, "not a folder");
    fs::remove(folder / "segments.bin");
    expectError([&] { readBakedCity(folder); }, ExitCode::NoInput, "segments.bin: No such file");
    fs::remove(folder / "manifest.json");
    expectError([&] { readBakedCity(folder); }, ExitCode::NoInput, "manifest.json: No such file");
    const fs::path exrFolder = freshFolder("-exr") / "baked";
    writeBakedCity(smallCity(), exrFolder, TextureFileFormat::Exr);
    fs::remove(exrFolder / "lists.exr");
    expectError([&] { readBakedCity(exrFolder); }, ExitCode::NoInput, "lists.exr: No such file");
}
