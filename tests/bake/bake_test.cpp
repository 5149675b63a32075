// The bake pipeline end to end: scenes built by hand in double, checked against values worked out by hand.
#include "city/bake.h"
#include "city/baked_io.h"
#include "city/batch_bake.h"
#include "city/error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace city;
namespace fs = std::filesystem;

namespace {

// Adds a closed box (4 walls as quads wound counter-clockwise seen from outside, a roof and a floor).
void addBox(InputScene& scene, double x0, double z0, double x1, double z1, double y0, double y1) {
    const uint32_t base = uint32_t(scene.vertices.size());
    const glm::dvec3 v[8] = {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1},
                             {x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}};
    scene.vertices.insert(scene.vertices.end(), v, v + 8);
    // Outward normals: -Z, +X, +Z, -X walls, then roof (+Y) and floor (-Y).
    const uint32_t faces[6][4] = {{0, 4, 5, 1}, {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 4, 0}, {4, 7, 6, 5}, {0, 1, 2, 3}};
    for (const auto& f : faces) {
        InputFace face;
        face.firstCorner = uint32_t(scene.cornerVertex.size());
        face.cornerCount = 4;
        face.building = scene.buildingCount;
        face.sourceLine = uint32_t(scene.faces.size() + 1);
        for (uint32_t k : f)
            scene.cornerVertex.push_back(base + k);
        scene.faces.push_back(face);
    }
    ++scene.buildingCount;
}

InputScene twoBoxes(double ox = 0, double oz = 0) {
    InputScene s;
    s.sourceName = "two_boxes";
    addBox(s, ox + 0, oz + 0, ox + 10, oz + 10, 0, 20);
    addBox(s, ox + 20, oz + 0, ox + 30, oz + 5, 0, 8);
    return s;
}

fs::path freshDir(const std::string& name) {
    const fs::path dir = fs::path(CITY_BINARY_DIR) / "test-output" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string slurp(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

TEST(Bake, TwoBoxesGiveEightOrientedWallsAndDiscardRoofsAndFloors) {
    BakeReport report;
    BakeOptions options;
    options.cellSize = 2.5;
    const BakedCity city = bakeScene(twoBoxes(), options, report);
    EXPECT_EQ(report.inputFaces, 12u);
    EXPECT_EQ(report.wallsKept, 8u);
    EXPECT_EQ(report.discarded[size_t(DiscardReason::NotVertical)], 4u);
    EXPECT_EQ(city.manifest.segmentCount, 8u);
    EXPECT_EQ(city.manifest.grid.cellsX, 13u); // 30 m / 2.5 m = 12 cells, plus the cell holding x = 30
    EXPECT_EQ(city.manifest.grid.cellsZ, 5u);  // 10 m / 2.5 m = 4, plus one
    EXPECT_FLOAT_EQ(city.manifest.tallestWall, 20.0f);
    EXPECT_FLOAT_EQ(city.manifest.groundHeight, 0.0f);
    // Every wall's outward normal (-(z1 - z0), x1 - x0) points away from its box's centre.
    for (uint32_t id = 0; id < 8; ++id) {
        const Segment s = readSegment(city.segments, id);
        const float cx = id < 4 ? 5.0f : 25.0f, cz = id < 4 ? 5.0f : 2.5f;
        const float nx = -(s.z1 - s.z0), nz = s.x1 - s.x0;
        const float mx = 0.5f * (s.x0 + s.x1) - cx, mz = 0.5f * (s.z0 + s.z1) - cz;
        EXPECT_GT(nx * mx + nz * mz, 0.0f) << "segment " << id;
        EXPECT_FLOAT_EQ(s.ymax, id < 4 ? 20.0f : 8.0f);
    }
    EXPECT_NO_THROW(validateBakedCity(city, "two_boxes"));
}

TEST(Bake, UtmCoordinatesSurviveAsExactLocalOffsets) {
    const double ox = 444119.693, oz = 5350680.628;
    BakeReport report;
    const BakedCity city = bakeScene(twoBoxes(ox, oz), BakeOptions{}, report);
    EXPECT_DOUBLE_EQ(city.manifest.origin[0], 444119.0);
    EXPECT_DOUBLE_EQ(city.manifest.origin[2], 5350680.0);
    float minX = 1e9f, minZ = 1e9f, maxX = -1e9f;
    for (uint32_t id = 0; id < 8; ++id) {
        const Segment s = readSegment(city.segments, id);
        minX = std::min({minX, s.x0, s.x1});
        maxX = std::max({maxX, s.x0, s.x1});
        minZ = std::min({minZ, s.z0, s.z1});
    }
    // In float at world scale these would be off by up to 0.25 m; as local offsets they are exact to float
    // precision at ~30 m.
    EXPECT_NEAR(minX, 0.693f, 1e-5f);
    EXPECT_NEAR(maxX, 30.693f, 1e-5f);
    EXPECT_NEAR(minZ, 0.628f, 1e-5f);
}

TEST(Bake, ShopFlagFollowsTheShopHeightAboveTheGround) {
    InputScene s;
    s.sourceName = "split";
    addBox(s, 0, 0, 10, 10, 100, 104); // shop storey on ground at y = 100
    addBox(s, 0, 0, 10, 10, 104, 130); // upper part
    BakeReport report;
    BakeOptions options;
    options.shopHeight = 3.5;
    const BakedCity city = bakeScene(s, options, report);
    ASSERT_EQ(city.manifest.segmentCount, 8u);
    for (uint32_t id = 0; id < 8; ++id) {
        const Segment seg = readSegment(city.segments, id);
        EXPECT_EQ(seg.flags & CITY_FLAG_SHOP, seg.ymin < 101.0f ? CITY_FLAG_SHOP : 0u) << id;
        EXPECT_LT(seg.textureLayer, 20u);
    }
}

TEST(Bake, SameInputAndSeedGiveIdenticalTextures) {
    BakeReport r1, r2, r3;
    BakeOptions options;
    const BakedCity a = bakeScene(twoBoxes(), options, r1), b = bakeScene(twoBoxes(), options, r2);
    EXPECT_EQ(a.grid.texels, b.grid.texels);
    EXPECT_EQ(a.lists.texels, b.lists.texels);
    EXPECT_EQ(a.segments.texels, b.segments.texels);
    InputScene many;
    for (int k = 0; k < 40; ++k)
        addBox(many, k * 20.0, 0, k * 20.0 + 10, 10, 0, 10);
    options.seed = 1;
    const BakedCity s1 = bakeScene(many, options, r1);
    options.seed = 2;
    const BakedCity s2 = bakeScene(many, options, r3);
    EXPECT_NE(s1.segments.texels, s2.segments.texels); // 40 buildings: a different seed changes some layer
}

TEST(Bake, CellOverflowIsAnErrorNamingTheCellForAGivenCellSize) {
    InputScene s;
    s.sourceName = "crowded";
    for (int k = 0; k < 300; ++k) // 300 thin boxes in a 1 m square: each adds walls to the same cell
        addBox(s, 0.001 * k, 0, 0.001 * k + 0.0005, 0.5, 0, 10 + k);
    BakeOptions options;
    options.cellSize = 4;
    BakeReport report;
    try {
        bakeScene(s, options, report);
        FAIL() << "expected an overflow error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::Input);
        EXPECT_NE(std::string(e.what()).find("cell (0, 0)"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("more than 255"), std::string::npos) << e.what();
    }
}

TEST(Bake, CellOverflowRefinesAnAutomaticGridAndSaysSo) {
    InputScene s;
    s.sourceName = "crowded";
    for (int k = 0; k < 100; ++k) // 400 walls spread over 10 m: too many for one cell, fine for 1 m cells
        addBox(s, 0.1 * k, 0, 0.1 * k + 0.05, 0.3, 0, 10);
    addBox(s, 0, 400, 400, 410, 0, 10); // makes the density-based size large
    BakeReport report;
    const BakedCity city = bakeScene(s, BakeOptions{}, report);
    EXPECT_LE(city.manifest.maxSegmentsPerCell, 255u);
    ASSERT_FALSE(report.notes.empty());
    EXPECT_NE(report.notes[0].find("halved"), std::string::npos);
}

TEST(Bake, EmptySceneIsAnError) {
    InputScene s;
    s.sourceName = "roofs_only";
    addBox(s, 0, 0, 10, 10, 0, 0); // zero height: walls degenerate, roof/floor horizontal
    BakeReport report;
    try {
        bakeScene(s, BakeOptions{}, report);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::Input);
        EXPECT_NE(std::string(e.what()).find("empty scene"), std::string::npos) << e.what();
    }
}

TEST(BatchBake, LinzTileBakesAndRebakesByteIdentically) {
    const fs::path linz = fs::path(CITY_SHARED_DIR) / "data/linz/linz_a_00_10.obj";
    ASSERT_TRUE(fs::exists(linz)) << linz;
    const fs::path dir = freshDir("linz");
    BatchOptions o;
    o.inputs = {linz};
    o.output = dir / "a";
    o.quiet = true;
    o.reportFile = dir / "report.json";
    std::ostringstream out, err;
    ASSERT_EQ(runBatch(o, out, err), 0) << err.str();
    EXPECT_NE(out.str().find("walls kept"), std::string::npos);
    const BakedCity city = readBakedCity(o.output);
    EXPECT_GT(city.manifest.segmentCount, 100u);
    EXPECT_NEAR(city.manifest.origin[0], 444118.0, 1.0);
    EXPECT_NEAR(city.manifest.origin[2], 5350680.0, 1.0);
    EXPECT_TRUE(fs::exists(dir / "report.json"));
    o.output = dir / "b";
    o.reportFile.reset();
    ASSERT_EQ(runBatch(o, out, err), 0) << err.str();
    size_t compared = 0;
    for (const auto& entry : fs::directory_iterator(dir / "a")) {
        EXPECT_EQ(slurp(entry.path()), slurp(dir / "b" / entry.path().filename())) << entry.path();
        ++compared;
    }
    EXPECT_GE(compared, 4u); // manifest and at least the three textures
}

TEST(BatchBake, MalformedInputExitsNonZeroAndLeavesNothingBehind) {
    const fs::path dir = freshDir("malformed");
    {
        std::ofstream bad(dir / "bad.obj");
        bad << "v 0 0 0\nv 1 0 0\nv 1 nan 0\nf 1 2 3\n";
    }
    {
        std::ofstream good(dir / "good.obj");
        good << "v 0 0 0\nv 4 0 0\nv 4 3 0\nv 0 3 0\nf 1 4 3 2\n";
    }
    BatchOptions o;
    o.inputs = {dir / "bad.obj", dir / "good.obj"};
    o.output = dir / "out";
    o.quiet = true;
    std::ostringstream out, err;
    EXPECT_EQ(runBatch(o, out, err), int(ExitCode::Input));
    EXPECT_NE(err.str().find("bad.obj:3"), std::string::npos) << err.str();
    EXPECT_FALSE(fs::exists(dir / "out" / "bad"));
    EXPECT_TRUE(fs::exists(dir / "out" / "good" / "manifest.json")); // the good input still baked
    for (const auto& entry : fs::directory_iterator(dir / "out"))
        EXPECT_TRUE(entry.path().filename() == "good") << "left behind: " << entry.path();
}

TEST(BatchBake, MissingInputAndUnwritableOutputHaveTheirExitCodes) {
    const fs::path dir = freshDir("codes");
    BatchOptions o;
    o.inputs = {dir / "nope.obj"};
    o.output = dir / "out";
    o.quiet = true;
    std::ostringstream out, err;
    EXPECT_EQ(runBatch(o, out, err), int(ExitCode::NoInput));
    EXPECT_FALSE(fs::exists(dir / "out"));
    o.inputs = {fs::path(CITY_SHARED_DIR) / "data/linz/linz_a_00_10.obj"};
    o.output = dir / "missing-parent" / "out";
    EXPECT_EQ(runBatch(o, out, err), int(ExitCode::Output));
    EXPECT_FALSE(fs::exists(dir / "missing-parent"));
}
