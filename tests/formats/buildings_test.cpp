// buildings.json (format v3): the building table round trip, what the manifest records of it, and a
// malformed or inconsistent table refused with one line naming the file.
#include "test_city.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <zlib.h>

#include <cstdio>

namespace fs = std::filesystem;
using namespace city;
using namespace city::test;

namespace {

std::string hex(uint32_t v) {
    char text[16];
    std::snprintf(text, sizeof text, "%08x", v);
    return text;
}

uint32_t crcOf(const std::string& bytes) {
    return uint32_t(
        crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), uInt(bytes.size())));
}

// Replaces buildings.json by `text` and makes the manifest's CRC agree, so that the reader gets past the
// checksum to the table's own checks.
void replaceTable(const fs::path& folder, const std::string& text) {
    const std::string old = hex(crcOf(readBytes(folder / "buildings.json")));
    std::string manifest = readBytes(folder / "manifest.json");
    const size_t at = manifest.find("\"crc32\": \"" + old + "\"");
    ASSERT_NE(at, std::string::npos);
    manifest.replace(at + 10, 8, hex(crcOf(text)));
    writeBytes(folder / "manifest.json", manifest);
    writeBytes(folder / "buildings.json", text);
}

void expectRefused(const fs::path& folder, const std::string& substring) {
    try {
        (void)readBakedCity(folder);
        ADD_FAILURE() << "accepted; expected an error containing '" << substring << "'";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(int(e.code()), int(ExitCode::Input)) << what;
        EXPECT_NE(what.find((folder / "buildings.json").string()), std::string::npos) << what;
        EXPECT_NE(what.find(substring), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << "not one line: " << what;
    }
}

} // namespace

TEST(FormatsBuildings, RoundTripKeepsIdsFilesAndAttributes) {
    const BakedCity city = smallCity();
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(city, folder, TextureFileFormat::Binary);
    const BakedCity read = readBakedCity(folder);
    ASSERT_EQ(read.buildings.size(), 3u);
    EXPECT_EQ(read.buildingFiles, (std::vector<std::string>{"hand-built.obj", "zweite \"Datei\".city.json"}));
    EXPECT_EQ(read.buildings[1].id, "gml_\u00e9\\1");
    EXPECT_EQ(read.buildings[1].file, 1u);
    EXPECT_EQ(read.buildings[1].height, 12.75);
    EXPECT_EQ(read.buildings[1].roofType, "1130");
    EXPECT_EQ(read.buildings[1].year, 1932);
    EXPECT_EQ(read.buildings[0].id, "b0");
    EXPECT_FALSE(read.buildings[0].height);
    EXPECT_FALSE(read.buildings[0].year);
    EXPECT_EQ(read.buildings[2].height, 0.1);
    // Each segment keeps its building (segment texel 2, channel B).
    EXPECT_EQ(readSegment(read.segments, 0).building, 0u);
    EXPECT_EQ(readSegment(read.segments, 1).building, 2u);
    EXPECT_EQ(readSegment(read.segments, 2).building, 1u);
    EXPECT_EQ(read.segments.texels[1 * 12 + 10], 2u);
    expectSameCity(city, read);
    // Rewriting what was read gives the same bytes.
    const fs::path again = freshFolder("-again") / "baked";
    writeBakedCity(read, again, TextureFileFormat::Binary);
    EXPECT_EQ(readBytes(folder / "buildings.json"), readBytes(again / "buildings.json"));
}

TEST(FormatsBuildings, ManifestRecordsCountAndCrc) {
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(smallCity(), folder, TextureFileFormat::Binary);
    const auto manifest = nlohmann::json::parse(readBytes(folder / "manifest.json"));
    EXPECT_EQ(manifest["buildings"]["file"], "buildings.json");
    EXPECT_EQ(manifest["buildings"]["count"], 3);
    EXPECT_EQ(manifest["buildings"]["crc32"], hex(crcOf(readBytes(folder / "buildings.json"))));
    const auto table = nlohmann::json::parse(readBytes(folder / "buildings.json"));
    EXPECT_EQ(table["format"], "citycolumns buildings");
    EXPECT_EQ(table["formatVersion"], CITY_FORMAT_VERSION);
    EXPECT_EQ(table["count"], 3);
    EXPECT_EQ(table["buildings"][1]["id"], "gml_\u00e9\\1");
    EXPECT_FALSE(table["buildings"][0].contains("height")); // attributes only where given
}

TEST(FormatsBuildings, BakeIdCoversTheTable) {
    BakedCity a = smallCity(), b = smallCity();
    b.buildings[0].id = "other";
    EXPECT_NE(computeBakeId(a), computeBakeId(b));
}

TEST(FormatsBuildings, MalformedOrInconsistentTableRefused) {
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(smallCity(), folder, TextureFileFormat::Binary);
    const std::string good = readBytes(folder / "buildings.json");
    const std::string manifest = readBytes(folder / "manifest.json");
    const auto restore = [&] {
        writeBytes(folder / "buildings.json", good);
        writeBytes(folder / "manifest.json", manifest);
    };
    // Edited without the manifest: the checksum.
    writeBytes(folder / "buildings.json", good + " ");
    expectRefused(folder, "CRC32");
    restore();
    // Every truncation is invalid JSON (no trailing newline).
    for (size_t length : {size_t(0), size_t(1), good.size() / 2, good.size() - 1}) {
        SCOPED_TRACE(length);
        replaceTable(folder, good.substr(0, length));
        expectRefused(folder, "not valid JSON");
        restore();
    }
    const auto edited = [&](const std::string& from, const std::string& to) {
        std::string text = good;
        const size_t at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? text : text.replace(at, from.size(), to);
    };
    const std::pair<std::string, std::pair<std::string, std::string>> cases[] = {
        {"format: is not", {"citycolumns buildings", "citycolumns houses"}},
        {"supports v", {"\"formatVersion\":" + std::to_string(CITY_FORMAT_VERSION), "\"formatVersion\":99"}},
        {"count: 4 buildings, the manifest records 3", {"\"count\":3", "\"count\":4"}},
        {"buildings[1].file: 2 is not below the number of files (2)", {"\"file\":1", "\"file\":2"}},
        {"buildings[0].id: must be a string", {"\"id\":\"b0\"", "\"id\":7"}},
        {"buildings[0].id: missing", {"\"id\":\"b0\",", ""}},
        {"buildings[1].height: must be a finite number", {"\"height\":12.75", "\"height\":\"tall\""}},
        {"buildings[1].year: must be an integer", {"\"year\":1932", "\"year\":1932.5"}},
        {"files[0]: must be a string", {"\"hand-built.obj\"", "null"}},
    };
    for (const auto& [message, change] : cases) {
        SCOPED_TRACE(message);
        replaceTable(folder, edited(change.first, change.second));
        expectRefused(folder, message);
        restore();
    }
    // (A segment naming a building past the table is validateBakedCity's: validate_test.) A missing table:
    EXPECT_NO_THROW(readBakedCity(folder));
    fs::remove(folder / "buildings.json");
    expectError([&] { (void)readBakedCity(folder); }, ExitCode::NoInput, "buildings.json");
}
