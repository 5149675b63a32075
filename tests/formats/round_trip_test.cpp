// Round trips through both file formats: exact values, boundary values, determinism.
#include "binary_texture_file.h"
#include "exr_texture_file.h"
#include "test_city.h"

#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <zlib.h>

namespace fs = std::filesystem;
using namespace city;
using namespace city::test;

TEST(FormatsRoundTrip, Binary) {
    const BakedCity city = smallCity();
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(city, folder, TextureFileFormat::Binary);
    EXPECT_TRUE(fs::exists(folder / "grid.bin"));
    EXPECT_FALSE(fs::exists(folder / "grid.exr"));
    const BakedCity back = readBakedCity(folder);
    expectSameCity(city, back);
    EXPECT_EQ(back.manifest.bakeId, computeBakeId(city));
    EXPECT_EQ(back.manifest.bakeId.size(), 16u);
    // Spot checks by hand, not through the code under test.
    const Segment s = readSegment(back.segments, 2);
    EXPECT_EQ(s.x1, 0.1f);
    EXPECT_EQ(s.sRepeat, 0.333f);
    EXPECT_EQ(s.textureLayer, 19u);
    EXPECT_EQ(s.flags, CITY_FLAG_SHOP);
    EXPECT_EQ(cellCount(back.grid.at(0, 1, 0)), 2u); // cell 3 = (0,1): {3, 2}
    EXPECT_EQ(cellOffset(back.grid.at(0, 1, 0)), 5u);
    EXPECT_EQ(bitsFloat(back.grid.at(1, 0, 1)), 12.25f);
}

TEST(FormatsRoundTrip, Exr) {
    const BakedCity city = smallCity();
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(city, folder, TextureFileFormat::Exr);
    EXPECT_TRUE(fs::exists(folder / "segments.exr"));
    EXPECT_FALSE(fs::exists(folder / "segments.bin"));
    // Only EXR present: prefer Binary falls back to it.
    expectSameCity(city, readBakedCity(folder, TextureFileFormat::Binary));
    expectSameCity(city, readBakedCity(folder, TextureFileFormat::Exr));
}

TEST(FormatsRoundTrip, BothFormatsReadEitherWay) {
    const BakedCity city = smallCity();
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(city, folder, TextureFileFormat::Both);
    for (auto prefer : {TextureFileFormat::Exr, TextureFileFormat::Binary, TextureFileFormat::Both})
        expectSameCity(city, readBakedCity(folder, prefer));
    // prefer Exr really reads the EXR: break the .bin and it still reads.
    writeBytes(folder / "lists.bin", "junk");
    expectSameCity(city, readBakedCity(folder, TextureFileFormat::Exr));
    expectError([&] { readBakedCity(folder, TextureFileFormat::Binary); }, ExitCode::Input, "lists.bin");
    expectError([&] { readBakedCity(folder, TextureFileFormat::Both); }, ExitCode::Input, "lists.bin");
}

TEST(FormatsRoundTrip, TrailingSlashAndRelativeNames) {
    const BakedCity city = smallCity();
    const fs::path folder = freshFolder();
    writeBakedCity(city, folder.string() + "/baked/", TextureFileFormat::Binary);
    expectSameCity(city, readBakedCity(folder / "baked"));
}

TEST(FormatsManifest, UtmOriginDoublesSurviveExactly) {
    BakedCity city = smallCity();
    // Values whose shortest decimal form needs all 17 significant digits, and neighbours one ulp apart.
    const double x = std::nextafter(412345.678901234567, 1e9);
    const double z = std::nextafter(5312345.987654321, 0.0);
    city.manifest.origin = {x, -0.1, z};
    city.manifest.grid.cellSize = 0.1f; // not a short decimal as a double
    city.manifest.groundHeight = -1.0f / 3.0f;
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(city, folder, TextureFileFormat::Binary);
    const BakedCity back = readBakedCity(folder);
    EXPECT_EQ(back.manifest.origin[0], x);
    EXPECT_EQ(back.manifest.origin[1], -0.1);
    EXPECT_EQ(back.manifest.origin[2], z);
    EXPECT_NE(back.manifest.origin[0], 412345.678901234567);
    EXPECT_EQ(floatBits(back.manifest.grid.cellSize), floatBits(0.1f));
    EXPECT_EQ(floatBits(back.manifest.groundHeight), floatBits(-1.0f / 3.0f));
}

TEST(FormatsManifest, ProvenanceAndOptionsObject) {
    const BakedCity city = smallCity();
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(city, folder, TextureFileFormat::Binary);
    const std::string text = readBytes(folder / "manifest.json");
    EXPECT_NE(text.find("\"bakeOptions\": {"), std::string::npos) << text; // an object, not a string
    EXPECT_NE(text.find("\"tolerance\": 0.01"), std::string::npos) << text;
    EXPECT_NE(text.find("\"channelType\": \"uint32\""), std::string::npos);
    const BakedCity back = readBakedCity(folder);
    EXPECT_EQ(back.manifest.bakeOptions, R"({"cellSize":3.0,"tolerance":0.01})");
    EXPECT_EQ(back.manifest.inputName, "hand-built.obj");
}

TEST(FormatsDeterminism, SameCitySameBytes) {
    const BakedCity city = smallCity();
    const fs::path a = freshFolder() / "a";
    const fs::path b = freshFolder("-b") / "b";
    const fs::path c = freshFolder("-c") / "c";
    writeBakedCity(city, a, TextureFileFormat::Both);
    writeBakedCity(city, b, TextureFileFormat::Both, 1);         // one thread
    writeBakedCity(readBakedCity(a), c, TextureFileFormat::Both, 8); // rewrite what was read, on 8 threads
    size_t files = 0;
    for (const auto& entry : fs::directory_iterator(a)) {
        const std::string name = entry.path().filename().string();
        EXPECT_EQ(readBytes(a / name), readBytes(b / name)) << name;
        EXPECT_EQ(readBytes(a / name), readBytes(c / name)) << name;
        ++files;
    }
    EXPECT_EQ(files, 12u); // manifest + buildings.json + 5 textures x 2 formats
}

TEST(FormatsDeterminism, ExrCarriesOnlyKnownAttributes) {
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(smallCity(), folder, TextureFileFormat::Exr);
    Imf::InputFile in((folder / "grid.exr").c_str());
    std::vector<std::string> names;
    for (auto it = in.header().begin(); it != in.header().end(); ++it)
        names.push_back(it.name());
    const std::vector<std::string> expected = {"channels", "cityBakeId", "cityFormatVersion", "cityTexture",
                                               "compression", "dataWindow", "displayWindow", "lineOrder",
                                               "pixelAspectRatio", "screenWindowCenter", "screenWindowWidth"};
    EXPECT_EQ(names, expected); // in particular no capDate or utcOffset
    EXPECT_EQ(in.header().compression(), Imf::ZIP_COMPRESSION);
}

// DESIGN "Input you cannot trust": 0, 255, 2^24-1 and float bit patterns a float path would change
// must survive both file formats bit for bit.
TEST(FormatsBoundaries, TexelValuesSurviveBothFileFormats) {
    const fs::path folder = freshFolder();
    const std::vector<uint32_t> values = {0u,          255u,        0xFFFFFFu,  255u << 24 | 0xFFFFFFu,
                                          0xFFFFFFFFu, 0x7FC00001u, 0x7F800001u, 0x00000001u,
                                          0x80000000u, 0x7F800000u, 1u << 24,    0xFF000000u};
    Texture t{3, 1, 4, values};
    detail::TextureFileInfo info{TextureKind::Segments, {3, 1, 4}, detail::texelCrc32(t), 42};
    detail::writeBinaryTexture(folder / "t.bin", t, info);
    detail::writeExrTexture(folder / "t.exr", t, info);
    detail::writeExrTexture(folder / "u.exr", t, info, detail::ExrCompression::None);
    EXPECT_EQ(detail::readBinaryTexture(folder / "t.bin", info).texels, values);
    EXPECT_EQ(detail::readExrTexture(folder / "t.exr", info).texels, values);
    EXPECT_EQ(detail::readExrTexture(folder / "u.exr", info).texels, values);
}

TEST(FormatsBoundaries, LongCellAndLargestOffset) {
    // A cell holding 300 entries (a long list: 255 in the grid, the count as its first entry), the
    // longest short lists (254), and a cell whose list starts at entry 2^24 - 1 (the last one).
    std::vector<Segment> segments(300);
    for (uint32_t s = 0; s < 300; ++s)
        segments[s] = {float(s), 0, float(s) + 1, 0, 0, 4, 1, 1, s % 20, 0};
    const auto ids = [](uint32_t n) {
        std::vector<uint32_t> list(n);
        for (uint32_t s = 0; s < n; ++s)
            list[s] = s;
        return list;
    };
    // 301 + 66050 * 254 + 214 = 2^24 - 1 entries before the last non-empty cell.
    std::vector<std::vector<uint32_t>> cells(258 * 258);
    cells[0] = ids(300);
    for (size_t c = 1; c <= 66050; ++c)
        cells[c] = ids(254);
    cells[66051] = ids(214);
    cells[66052] = {299};
    BakedCity city = buildCity(258, 258, segments, cells);
    ASSERT_EQ(city.manifest.listEntryCount, uint64_t(CITY_MAX_LIST_ENTRIES));
    ASSERT_EQ(cellOffset(city.grid.at(66052 % 258, 66052 / 258, 0)), 0xFFFFFFu);
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(city, folder, TextureFileFormat::Both);
    for (auto prefer : {TextureFileFormat::Exr, TextureFileFormat::Binary}) {
        const BakedCity back = readBakedCity(folder, prefer);
        EXPECT_EQ(cellCount(back.grid.at(0, 0, 0)), CITY_CELL_COUNT_IN_LIST);
        EXPECT_EQ(cellOffset(back.grid.at(0, 0, 0)), 0u);
        EXPECT_EQ(listEntry(back.lists, 0), 300u);
        const CellList longList = cellList(back.grid.at(0, 0, 0), back.lists);
        EXPECT_EQ(longList.first, 1u);
        EXPECT_EQ(longList.count, 300u);
        EXPECT_EQ(listEntry(back.lists, 300), 299u);
        EXPECT_EQ(cellCount(back.grid.at(1, 0, 0)), 254u);
        EXPECT_EQ(cellOffset(back.grid.at(1, 0, 0)), 301u);
        EXPECT_EQ(cellCount(back.grid.at(66052 % 258, 66052 / 258, 0)), 1u);
        EXPECT_EQ(cellOffset(back.grid.at(66052 % 258, 66052 / 258, 0)), 0xFFFFFFu);
        EXPECT_EQ(cellCount(back.grid.at(66051 % 258, 66051 / 258, 0)), 214u);
        EXPECT_EQ(cellOffset(back.grid.at(66051 % 258, 66051 / 258, 0)), 0xFFFFFFu - 214);
        EXPECT_EQ(listEntry(back.lists, 0xFFFFFF), 299u);
        EXPECT_EQ(back.manifest.maxSegmentsPerCell, 300u);
        EXPECT_EQ(back.lists.width, 4096u);
        EXPECT_EQ(back.lists.height, 4096u);
    }
}

// The binary header, field by field at the offsets FORMAT.md documents.
TEST(FormatsBinaryFile, HeaderLayoutIsPinned) {
    const BakedCity city = smallCity();
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(city, folder, TextureFileFormat::Binary);
    const std::string bytes = readBytes(folder / "grid.bin");
    ASSERT_EQ(bytes.size(), 56u + 3 * 2 * 2 * 4);
    auto u32 = [&](size_t at) {
        uint32_t v = 0;
        for (size_t i = 0; i < 4; ++i)
            v |= uint32_t(uint8_t(bytes[at + i])) << (8 * i);
        return v;
    };
    EXPECT_EQ(bytes.substr(0, 8), std::string("CITYTEX\0", 8));
    EXPECT_EQ(u32(8), 6u); // major 6, minor 0
    EXPECT_EQ(u32(12), 56u);
    EXPECT_EQ(u32(16), 3u);
    EXPECT_EQ(u32(20), 2u);
    EXPECT_EQ(u32(24), 2u);
    EXPECT_EQ(u32(28), 4u);
    EXPECT_EQ(u32(32), 48u);
    EXPECT_EQ(u32(36), 0u);
    const uint32_t crc = uint32_t(crc32(0, reinterpret_cast<const Bytef*>(bytes.data() + 56), 48));
    EXPECT_EQ(u32(40), crc);
    EXPECT_EQ(u32(44), 0u); // kind: grid
    char id[17];
    std::snprintf(id, sizeof id, "%08x%08x", u32(52), u32(48));
    EXPECT_EQ(std::string(id), computeBakeId(city));
    // The payload: cell (0,0) = {0, 3}: count 2, offset 0; its height 10.
    EXPECT_EQ(u32(56), 2u << 24);
    EXPECT_EQ(u32(60), floatBits(10.0f));
    EXPECT_EQ(u32(64), 2u << 24 | 2u); // cell (1,0) = {0, 1} at offset 2
}

// Format v3: roof triangles and roof entries in the lists survive both file formats exactly.
TEST(FormatsRoundTrip, RoofsBothFormats) {
    const BakedCity city = roofedCity();
    for (auto format : {TextureFileFormat::Binary, TextureFileFormat::Exr}) {
        const fs::path folder = freshFolder(format == TextureFileFormat::Exr ? "-exr" : "-bin") / "baked";
        writeBakedCity(city, folder, format);
        const BakedCity back = readBakedCity(folder);
        expectSameCity(city, back);
        // By hand: the second triangle's apex and building; cell (1,0) (x 1.5..4.5, z -2.25..0.75) = {0, 1, r1}.
        const RoofTriangle r = readRoof(back.roofs, 1);
        EXPECT_EQ(r.building, 2u);
        EXPECT_EQ(std::max({r.ay, r.by, r.cy}), 12.0f);
        EXPECT_EQ(back.manifest.roofCount, 2u);
        const uint32_t offset = cellOffset(back.grid.at(1, 0, 0));
        EXPECT_EQ(cellCount(back.grid.at(1, 0, 0)), 3u);
        EXPECT_EQ(listEntry(back.lists, offset + 2), CITY_LIST_ROOF_BIT | 1u);
        // Cell heights by hand. (0,1) = {3, 2, r0}: r0 reaches its 12 m ridge (x = 1.5) inside the cell.
        EXPECT_EQ(bitsFloat(back.grid.at(0, 1, 1)), 12.0f);
        // (1,1) = {r1}, z 0.75..3.75: r1 falls from 12 m at x = 1.5 to 7 m at x = 3 and starts at
        // x = 1.5 + z / 3, so its highest point in the cell is at z = 0.75: 12 - 0.25 * 5 / 1.5.
        EXPECT_NEAR(bitsFloat(back.grid.at(1, 1, 1)), 12.0 - 0.25 * 5 / 1.5, 1e-5);
    }
}
