// Format v5: the terrain in 16-bit steps and the roofs as indexed triangles in the files (FORMAT.md
// "Compact storage"), read back to exactly the texels the city had.
#include "compact_storage.h"
#include "test_city.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace city;
using namespace city::test;
namespace fs = std::filesystem;

namespace {

fs::path written(const BakedCity& city, TextureFileFormat format = TextureFileFormat::Binary) {
    const fs::path folder = freshFolder() / "baked";
    writeBakedCity(city, folder, format);
    return folder;
}

constexpr size_t kBinaryHeader = 56;

} // namespace

TEST(FormatsCompactStorage, TerrainOnTheLatticeIsStoredInHalfTheBytes) {
    // smallCity's heights 0, 0.5, 1.25, 2, 3.5, 6.125: a range that 65535 steps of 2^-13 m span (8 m) and
    // steps of 2^-14 (4 m) do not, so step q = h * 2^13, two a texel.
    const BakedCity city = smallCity();
    const fs::path folder = written(city);
    const std::string manifest = readBytes(folder / "manifest.json");
    EXPECT_NE(manifest.find("\"encoding\": \"steps16\""), std::string::npos) << manifest;
    EXPECT_NE(manifest.find("\"stepLog2\": -13"), std::string::npos) << manifest;
    const std::string bytes = readBytes(folder / "terrain.bin");
    ASSERT_EQ(bytes.size(), kBinaryHeader + 2 * 2 * 4); // 3 x 2 samples in 2 x 2 texels
    const auto word = [&](size_t k) {
        uint32_t v = 0;
        for (size_t i = 0; i < 4; ++i)
            v |= uint32_t(uint8_t(bytes[kBinaryHeader + 4 * k + i])) << (8 * i);
        return v;
    };
    EXPECT_EQ(word(0), 0u | 4096u << 16);  // 0 m, 0.5 m
    EXPECT_EQ(word(1), 10240u);            // 1.25 m, then padding
    EXPECT_EQ(word(2), 16384u | 28672u << 16); // 2 m, 3.5 m
    EXPECT_EQ(word(3), 50176u);            // 6.125 m
    expectSameCity(city, readBakedCity(folder));
    expectSameCity(city, readBakedCity(written(city, TextureFileFormat::Exr), TextureFileFormat::Exr));
    const StoredSizes sizes = storedSizes(city);
    EXPECT_TRUE(sizes.terrainInSteps);
    EXPECT_EQ(sizes.terrainStep, std::ldexp(1.0, -13));
    EXPECT_EQ(sizes.terrain, 16u);
}

TEST(FormatsCompactStorage, TerrainOffTheLatticeStaysFloatBits) {
    // pi is not a multiple of 2^-13: the terrain keeps its float bits, and reads back exactly.
    BakedCity city = smallCity();
    city.terrain.texels[4] = floatBits(3.14159274f);
    const fs::path folder = written(city);
    EXPECT_NE(readBytes(folder / "manifest.json").find("\"encoding\": \"float32\""), std::string::npos);
    EXPECT_EQ(readBytes(folder / "terrain.bin").size(), kBinaryHeader + 3 * 2 * 4);
    expectSameCity(city, readBakedCity(folder));
    EXPECT_FALSE(storedSizes(city).terrainInSteps);
}

TEST(FormatsCompactStorage, SnappingMovesHalfAStepAtMostAndThenStoresInSteps) {
    // A hillside from 250 m to 540 m (Linz's range): 290 m needs steps of 2^-7 m (65535 of 2^-8 span only
    // 256 m), so no sample moves more than 2^-8 m.
    Texture terrain{40, 30, 1, {}};
    for (uint32_t j = 0; j < 30; ++j)
        for (uint32_t i = 0; i < 40; ++i)
            terrain.texels.push_back(floatBits(float(395 + 145 * std::sin(0.37 * i + 0.11 * j * j))));
    terrain.texels[0] = floatBits(250.0f);
    terrain.texels[1] = floatBits(540.0f);
    const Texture before = terrain;
    const double moved = snapTerrainToStorageSteps(terrain);
    EXPECT_GT(moved, 0.0);
    EXPECT_LE(moved, std::ldexp(1.0, -8));
    for (size_t k = 0; k < before.texels.size(); ++k)
        ASSERT_LE(std::fabs(bitsFloat(terrain.texels[k]) - bitsFloat(before.texels[k])), std::ldexp(1.0, -8)) << k;
    EXPECT_EQ(terrain.texels[0], floatBits(250.0f)); // the lowest sample is step 0 itself
    Texture again = terrain;
    EXPECT_EQ(snapTerrainToStorageSteps(again), 0.0);
    EXPECT_EQ(again.texels, terrain.texels);

    BakedCity city = smallCity();
    city.manifest.terrain = {-1.5f, -2.25f, 0.5f, 40, 30};
    city.terrain = terrain;
    const StoredSizes sizes = storedSizes(city);
    EXPECT_TRUE(sizes.terrainInSteps);
    EXPECT_EQ(sizes.terrainStep, std::ldexp(1.0, -7));
    EXPECT_EQ(sizes.terrain, 20u * 30 * 4);
    expectSameCity(city, readBakedCity(written(city)));
}

TEST(FormatsCompactStorage, RoofCornersAreStoredOnce) {
    // roofedCity's two triangles share their corner (1.5, 12, 0): 5 distinct corners; they belong to
    // buildings 1 and 2: 2 building runs; each is a polygon of its own (v6). Words: 1 + 3 a polygon, 2 a
    // run, 3 a corner = 27, in 7 RGBA texels.
    const BakedCity city = roofedCity();
    const fs::path folder = written(city);
    const std::string manifest = readBytes(folder / "manifest.json");
    EXPECT_NE(manifest.find("\"roofVertices\": 5"), std::string::npos);
    EXPECT_NE(manifest.find("\"roofBuildingRuns\": 2"), std::string::npos);
    EXPECT_NE(manifest.find("\"roofPolygons\": 2"), std::string::npos);
    EXPECT_EQ(readBytes(folder / "roofs.bin").size(), kBinaryHeader + 7 * 16);
    EXPECT_EQ(storedSizes(city).roofVertices, 5u);
    expectSameCity(city, readBakedCity(folder));
    expectSameCity(city, readBakedCity(written(city, TextureFileFormat::Exr), TextureFileFormat::Exr));
}

TEST(FormatsCompactStorage, ARoofPolygonIsStoredAsItsCorners) {
    // polygonRoofCity: one polygon of 4 corners (a fan of 2 triangles) of one building: 1 + 4 words, one
    // run (2 words), 4 corners (12 words) = 19 words in 5 texels; fan and top come back as they were.
    const BakedCity city = polygonRoofCity();
    const detail::StoredTextures stored = detail::storeTextures(city);
    EXPECT_EQ(stored.storage.roofPolygons, 1u);
    EXPECT_EQ(stored.storage.roofVertices, 4u);
    ASSERT_GE(stored.roofs.texels.size(), 5u);
    EXPECT_EQ(std::vector<uint32_t>(stored.roofs.texels.begin(), stored.roofs.texels.begin() + 5),
              (std::vector<uint32_t>{4, 0, 1, 2, 3}));
    EXPECT_EQ(stored.roofs.texels.size(), 5u * 4u);
    const fs::path folder = written(city);
    const BakedCity back = readBakedCity(folder);
    expectSameCity(city, back);
    EXPECT_EQ(readRoof(back.roofs, 0).fan, 1u);
    EXPECT_EQ(readRoof(back.roofs, 1).fan, 0u);
    EXPECT_EQ(readRoof(back.roofs, 1).top, 9.25f);
}

TEST(FormatsCompactStorage, StoredRoofsNoWriterMakesAreRefused) {
    const BakedCity city = roofedCity();
    detail::StoredTextures stored = detail::storeTextures(city);
    ASSERT_EQ(stored.storage.roofVertices, 5u);
    ASSERT_EQ(stored.storage.roofRuns, 2u);
    ASSERT_EQ(stored.storage.roofPolygons, 2u);
    // Words 0..7: the polygons (corner count, corners); 8..11 the runs; 12..26 the vertex table.
    EXPECT_EQ(stored.roofs.texels[0], 3u);
    EXPECT_EQ(stored.roofs.texels[4], 3u);
    // One stored word changed at a time.
    const auto refusedWith = [&](size_t word, uint32_t value, const std::string& message) {
        Texture bad = stored.roofs;
        bad.texels[word] = value;
        expectError([&] { (void)detail::roofsFromStorage(bad, city.manifest, stored.storage, "roofs.bin"); },
                    ExitCode::Input, message);
    };
    refusedWith(4 + 2, 5u, "roofs.bin: roof triangle 1 names vertex 5, the table has 5"); // triangle 1, corner b
    // The padding after 27 words.
    refusedWith(27, 1u, "roofs.bin: word 27 is past the 2 roof triangles, 2 building runs, 2 polygons and 5 vertices "
                        "but is not zero");
    refusedWith(0, 2u, "roofs.bin: roof polygon 0 has 2 corners (3 to 8), 2 of 2 triangles are left");
    refusedWith(0, 4u, "roofs.bin: roof polygon 1 has"); // two triangles: none left for polygon 1
    refusedWith(0, 9u, "roofs.bin: roof polygon 0 has 9 corners (3 to 8)");
    // The runs (building, triangles) at words 8..11 must cover the triangles exactly.
    refusedWith(9, 0u, "roofs.bin: building run 0 holds 0 triangles, 2 are left of 2");
    refusedWith(9, 2u, "roofs.bin: building run 1 holds 1 triangles, 0 are left of 2");
    refusedWith(11, 0u, "roofs.bin: building run 1 holds 0 triangles");
    EXPECT_EQ(stored.roofs.texels[8], 1u); // building 1, then building 2
    EXPECT_EQ(stored.roofs.texels[10], 2u);
    expectSameCity(city, [&] {
        BakedCity back = city;
        back.roofs = detail::roofsFromStorage(stored.roofs, city.manifest, stored.storage, "roofs.bin");
        return back;
    }());
}

TEST(FormatsCompactStorage, StoredTerrainPaddingMustBeZero) {
    const BakedCity city = smallCity();
    detail::StoredTextures stored = detail::storeTextures(city);
    ASSERT_EQ(stored.storage.terrainEncoding, detail::TerrainEncoding::Steps16);
    stored.terrain.texels[3] |= 1u << 16; // row 1's last texel holds one sample (3 a row)
    expectError([&] { (void)detail::terrainFromStorage(stored.terrain, city.manifest, stored.storage, "terrain.bin"); },
                ExitCode::Input, "terrain.bin: terrain row 1 has a step past its last sample");
}

TEST(FormatsCompactStorage, ManifestStorageValuesRejectedWithTheirKey) {
    const fs::path folder = written(roofedCity());
    const std::string good = readBytes(folder / "manifest.json");
    const auto refusedWith = [&](const std::string& from, const std::string& to, const std::string& message) {
        std::string text = good;
        ASSERT_NE(text.find(from), std::string::npos) << from;
        text.replace(text.find(from), from.size(), to);
        writeBytes(folder / "manifest.json", text);
        expectError([&] { (void)readBakedCity(folder); }, ExitCode::Input, message);
    };
    refusedWith("\"steps16\"", "\"steps8\"", "terrain.storage.encoding: must be \"float32\" or \"steps16\"");
    refusedWith("\"stepLog2\": -13", "\"stepLog2\": 101", "terrain.storage.stepLog2: must be an integer in [-24, 100]");
    refusedWith("\"stepLog2\": -13", "\"stepLog2\": -13.5", "terrain.storage.stepLog2");
    refusedWith("\"roofVertices\": 5", "\"roofVertices\": 7", "counts.roofVertices: too large");
    refusedWith("\"roofBuildingRuns\": 2", "\"roofBuildingRuns\": 3", "counts.roofBuildingRuns: too large");
    // A base edited by hand would move the whole terrain: the bake id covers it.
    refusedWith("\"base\": 0.0", "\"base\": 1.0", "bake id");
    // One vertex fewer than the triangles name: the roof texture no longer has the size the counts need.
    refusedWith("\"roofVertices\": 5", "\"roofVertices\": 4", "textures.roofs: size 7x1x4 does not match the counts, which need 6x1x4");
}
