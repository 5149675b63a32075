// The bake pipeline end to end: scenes built by hand in double, checked against values worked out by hand.
#include "city/bake.h"
#include "city/baked_io.h"
#include "city/batch_bake.h"
#include "city/error.h"
#include "city/input_readers.h"
#include "city/scene_generator.h"

#include <glm/geometric.hpp>

#include "../common/box_scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace city;
using city::test::addBox;
namespace fs = std::filesystem;

namespace {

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

TEST(Terrain, FlatSceneGetsOneSampleAtTheGround) {
    BakeReport report;
    const BakedCity city = bakeScene(twoBoxes(), BakeOptions{}, report);
    EXPECT_EQ(city.manifest.terrain.samplesX, 1u);
    EXPECT_EQ(city.manifest.terrain.samplesZ, 1u);
    ASSERT_EQ(city.terrain.texels.size(), 1u);
    EXPECT_EQ(city.terrain.texels[0], floatBits(0.0f));
    EXPECT_EQ(report.terrainMaxGap, 0.0);
}

// Boxes on a slope y = 0.08 x + 0.03 z, 8 x 6 of them, 12 m apart: the terrain follows the bases.
InputScene slopedBoxes(double ox, double oz, double baseY) {
    InputScene s;
    s.sourceName = "sloped";
    for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 8; ++i) {
            const double x = 12.0 * i, z = 12.0 * j, y = baseY + 0.08 * x + 0.03 * z;
            addBox(s, ox + x, oz + z, ox + x + 8, oz + z + 8, y, y + 10 + i);
        }
    return s;
}

// The feet of the walls the bake keeps (extraction and hidden-wall removal, the terrain's input; a hidden
// party wall has no foot anyone sees): points every metre along the bottom of each wall standing at its
// building's lowest wall bottom, at that height.
struct Foot {
    double x, y, z;
    uint32_t building;
};
std::vector<Foot> wallFeet(const InputScene& scene) {
    std::vector<Wall> walls = extractWalls(scene).walls;
    removeHiddenWalls(walls);
    std::vector<double> lowest(scene.buildingCount, 1e300);
    for (const Wall& w : walls)
        lowest[w.building] = std::min(lowest[w.building], w.ymin);
    std::vector<Foot> feet;
    for (const Wall& w : walls) {
        if (w.ymin > lowest[w.building] + 1e-6)
            continue;
        const int n = std::max(1, int(std::ceil(glm::length(w.p1 - w.p0))));
        for (int t = 0; t <= n; ++t)
            feet.push_back({w.p0.x + (w.p1.x - w.p0.x) * t / n, w.ymin, w.p0.y + (w.p1.y - w.p0.y) * t / n, w.building});
    }
    return feet;
}

// What the terrain promises at the feet: none floats (the ground under no wall foot lies lower than the
// foot), and a foot with no other building's foot more than 0.1 m higher within three terrain steps has
// the ground within 0.1 m above it. Returns how many feet were near such a higher neighbour.
size_t expectTerrainFitsTheFeet(const InputScene& scene, const BakedCity& city) {
    const Manifest& m = city.manifest;
    const std::vector<Foot> feet = wallFeet(scene);
    EXPECT_FALSE(feet.empty());
    const double radius = 3.0 * m.terrain.cellSize;
    size_t nearHigher = 0;
    for (const Foot& f : feet) {
        const double ground = terrainHeightAt(m.terrain, city.terrain, f.x - m.origin[0], f.z - m.origin[2]) + m.origin[1];
        EXPECT_LE(f.y - ground, 0.1 + 1e-3) << "a foot floats at " << f.x << ", " << f.z; // 0 at the bake's samples
        bool higherNear = false;
        for (const Foot& g : feet)
            higherNear = higherNear || (g.building != f.building && g.y > f.y + 0.1 && std::hypot(g.x - f.x, g.z - f.z) <= radius);
        nearHigher += higherNear;
        if (!higherNear) {
            EXPECT_LE(ground - f.y, 0.1 + 1e-3) << "a foot buried at " << f.x << ", " << f.z;
        }
    }
    return nearHigher;
}

// Beyond the fitted field the ground relaxes to one plain level: the outermost ring of samples is one value,
// within the range of the bases, and far away the ground is that value.
void expectPlainBeyondTheBorder(const BakedCity& city, double lo, double hi) {
    const Manifest& m = city.manifest;
    const Texture& t = city.terrain;
    const float plain = bitsFloat(t.at(0, 0, 0));
    for (uint32_t j = 0; j < t.height; ++j)
        for (uint32_t i = 0; i < t.width; ++i)
            if (i == 0 || j == 0 || i + 1 == t.width || j + 1 == t.height) {
                ASSERT_EQ(bitsFloat(t.at(i, j, 0)), plain) << i << "," << j;
            }
    EXPECT_GE(plain + m.origin[1], lo - 1e-3);
    EXPECT_LE(plain + m.origin[1], hi + 1e-3);
    for (double far : {-1e5, 1e5})
        EXPECT_EQ(terrainHeightAt(m.terrain, t, far, -far), plain);
}

TEST(Terrain, SlopedSceneNoFootFloatsAndFeetAwayFromHigherNeighboursFit) {
    BakeReport report;
    BakeOptions options;
    const InputScene scene = slopedBoxes(0, 0, 200);
    const BakedCity city = bakeScene(scene, options, report);
    const Manifest& m = city.manifest;
    EXPECT_GT(m.terrain.samplesX * m.terrain.samplesZ, 1u);
    EXPECT_FLOAT_EQ(m.groundHeight, 200.0f); // still the lowest ground
    expectTerrainFitsTheFeet(scene, city);
    EXPECT_LE(report.terrainMaxGap, 1e-3);
    EXPECT_LE(report.terrainMaxBurialOffStep, options.terrain.footTolerance + 1e-3);
    EXPECT_GT(report.terrainFeet, 0u);
    // Between and beyond the buildings the ground stays within the bases' range.
    for (uint32_t t : city.terrain.texels) {
        const float h = bitsFloat(t);
        EXPECT_GE(h, 200.0f - 1e-3f);
        EXPECT_LE(h, 200.0f + 0.08f * 92 + 0.03f * 68 + 1e-3f);
    }
    expectPlainBeyondTheBorder(city, 200, 200 + 0.08 * 84 + 0.03 * 60);
    EXPECT_NO_THROW(validateBakedCity(city, "sloped"));
}

// citygen --terrain-slope: Eixample blocks and boxes on hilly ground, lots side by side at their own base.
TEST(Terrain, GeneratedSlopedCityNoFootFloatsAndFeetAwayFromHigherNeighboursFit) {
    SceneSpec spec;
    spec.kind = SceneKind::City;
    spec.blocks = 4;
    spec.terrainSlope = 0.06;
    spec.floors = true;
    spec.offsetX = 447000;
    spec.offsetZ = 5350000;
    const InputScene scene = generateScene(spec);
    BakeReport report;
    const BakedCity city = bakeScene(scene, BakeOptions{}, report);
    ASSERT_GT(city.manifest.terrain.samplesX * city.manifest.terrain.samplesZ, 1u);
    const size_t nearHigher = expectTerrainFitsTheFeet(scene, city);
    EXPECT_LT(nearHigher, wallFeet(scene).size()); // the check is not empty
    EXPECT_LE(report.terrainMaxGap, 1e-3);
    EXPECT_GT(report.terrainFeetWithin, report.terrainFeet / 2);
}

// The step is the coarsest whose field stays within the tolerance of the finest estimate: a larger
// tolerance never refines, and the coarser field lies within it of the finest one at that one's samples.
TEST(Terrain, TheStepIsTheCoarsestWithinTheToleranceOfTheFinestEstimate) {
    const InputScene scene = slopedBoxes(0, 0, 200);
    BakeOptions options;
    options.terrain.borderSlope = 0; // compare the fitted fields alone
    BakeReport fineReport;
    const BakedCity fine = bakeScene(scene, options, fineReport);
    ASSERT_FLOAT_EQ(fine.manifest.terrain.cellSize, float(fineReport.terrainFinestStep)); // the estimate itself
    double previousStep = fine.manifest.terrain.cellSize;
    for (double tolerance : {0.5, 2.0, 5.0}) {
        options.terrain.tolerance = tolerance;
        BakeReport report;
        const BakedCity coarse = bakeScene(scene, options, report);
        EXPECT_GE(coarse.manifest.terrain.cellSize, previousStep) << tolerance;
        previousStep = coarse.manifest.terrain.cellSize;
        const TerrainSpec& f = fine.manifest.terrain;
        for (uint32_t j = 0; j < f.samplesZ; ++j)
            for (uint32_t i = 0; i < f.samplesX; ++i) {
                const double x = f.originX + double(i) * f.cellSize, z = f.originZ + double(j) * f.cellSize;
                EXPECT_NEAR(terrainHeightAt(coarse.manifest.terrain, coarse.terrain, x, z), bitsFloat(fine.terrain.at(i, j, 0)),
                            tolerance + 1e-3)
                    << tolerance << ": " << i << "," << j;
            }
    }
    EXPECT_GT(previousStep, fine.manifest.terrain.cellSize); // 5 m lets the field coarsen
}

TEST(Terrain, TheFieldStaysWithinTheSampleBudget) {
    BakeOptions options;
    options.terrain.maxSamples = 60;
    BakeReport report;
    const BakedCity city = bakeScene(slopedBoxes(0, 0, 200), options, report);
    const uint64_t b = report.terrainBorderSamples;
    EXPECT_LE((city.manifest.terrain.samplesX - 2 * b) * (city.manifest.terrain.samplesZ - 2 * b), 60u);
    EXPECT_LE(report.terrainMaxGap, 1e-3); // coarse, but still no foot floats
}

TEST(Terrain, TheSameAtUtmCoordinates) {
    BakeReport a, b;
    const BakedCity near = bakeScene(slopedBoxes(0, 0, 200), BakeOptions{}, a);
    const BakedCity far = bakeScene(slopedBoxes(444000, 5350000, 200), BakeOptions{}, b);
    EXPECT_EQ(near.terrain.texels, far.terrain.texels);
    EXPECT_EQ(near.manifest.terrain.samplesX, far.manifest.terrain.samplesX);
}

TEST(Terrain, ShopsAreMeasuredFromTheLocalGround) {
    InputScene s;
    s.sourceName = "hill";
    addBox(s, 0, 0, 10, 10, 0, 3);     // shop storey in the valley
    addBox(s, 0, 0, 10, 10, 3, 20);    // upper part, a building of its own standing on it
    addBox(s, 60, 0, 70, 10, 30, 33);  // shop storey up the hill, 30 m higher
    addBox(s, 60, 0, 70, 10, 33, 50);
    BakeOptions options;
    options.shopHeight = 2.5;
    BakeReport report;
    const BakedCity city = bakeScene(s, options, report);
    ASSERT_EQ(city.manifest.segmentCount, 16u);
    for (uint32_t id = 0; id < 16; ++id) {
        const Segment seg = readSegment(city.segments, id);
        const bool lower = seg.ymin == 0.0f || seg.ymin == 30.0f;
        EXPECT_EQ(seg.flags & CITY_FLAG_SHOP, lower ? CITY_FLAG_SHOP : 0u) << id << " ymin " << seg.ymin;
    }
    EXPECT_FLOAT_EQ(city.manifest.groundHeight, 0.0f);
}

// Under each building the ground reaches its lowest wall base within 1 m (where the building meets the
// ground, at its downhill side) and nowhere drops more than 1 m below that base (no gap under a wall).
// Uphill, the real ground rises above the base and buries the walls' feet: that is allowed.
TEST(Terrain, LinzTileGroundLiesUnderEveryBuildingsLowestWall) {
    const fs::path linz = fs::path(CITY_SHARED_DIR) / "data/linz/linz_a_00_10.obj";
    ASSERT_TRUE(fs::exists(linz)) << linz;
    const InputScene scene = readInput(linz);
    BakeReport report;
    const BakedCity city = bakeScene(scene, BakeOptions{}, report);
    const Manifest& m = city.manifest;
    EXPECT_GT(m.terrain.samplesX * m.terrain.samplesZ, 1u); // bases range over 256-310 m
    // Independently of the baker: each building's lowest vertical-triangle corner, and its footprint
    // (the corners of its vertical triangles at that height).
    std::vector<double> lowest(scene.buildingCount, 1e300);
    auto vertical = [&](const InputFace& f) {
        const glm::dvec3 n = glm::cross(scene.corner(f, 1) - scene.corner(f, 0), scene.corner(f, 2) - scene.corner(f, 0));
        const double len = glm::length(n);
        return len > 1e-9 && std::fabs(n.y) / len < 0.02;
    };
    for (const InputFace& f : scene.faces)
        if (vertical(f))
            for (uint32_t k = 0; k < f.cornerCount; ++k)
                lowest[f.building] = std::min(lowest[f.building], scene.corner(f, k).y);
    std::vector<double> closest(scene.buildingCount, 1e300), deepestGap(scene.buildingCount, 0);
    double lo = 1e300, hi = -1e300;
    for (const InputFace& f : scene.faces) {
        if (!vertical(f))
            continue;
        for (uint32_t k = 0; k < f.cornerCount; ++k) {
            const glm::dvec3& p = scene.corner(f, k);
            if (p.y > lowest[f.building] + 1e-6)
                continue;
            const double ground = terrainHeightAt(m.terrain, city.terrain, p.x - m.origin[0], p.z - m.origin[2]) + m.origin[1];
            closest[f.building] = std::min(closest[f.building], std::fabs(ground - p.y));
            deepestGap[f.building] = std::max(deepestGap[f.building], p.y - ground);
            lo = std::min(lo, p.y);
            hi = std::max(hi, p.y);
        }
    }
    EXPECT_GT(hi - lo, 40.0); // the tile really slopes
    for (uint32_t b = 0; b < scene.buildingCount; ++b) {
        if (lowest[b] > 1e299)
            continue;
        EXPECT_LE(closest[b], 1.0) << "building " << b << " base " << lowest[b] << "; terrain " << m.terrain.samplesX
                                   << "x" << m.terrain.samplesZ << " every " << m.terrain.cellSize << " m";
        EXPECT_LE(deepestGap[b], 1.0) << "building " << b << " base " << lowest[b] << "; fit error " << report.terrainMaxGap
                                      << ", terrain " << m.terrain.samplesX << "x" << m.terrain.samplesZ << " every " << m.terrain.cellSize << " m, grid cell " << m.grid.cellSize;
    }
    EXPECT_NEAR(m.groundHeight + m.origin[1], lo, 1e-3);
}

TEST(Bake, EveryTextureIsCheckedAgainstTheTextureLimit) {
    // 8 segments: a segment texture 24 texels wide. A limit of 16 fits the grid (automatic cells) but not it.
    // Walls only (the counts below); the roof texture's own limit is checked in RoofTextureIsChecked....
    BakeOptions options;
    options.roofs = false;
    options.maxTextureSize = 16;
    BakeReport report;
    try {
        (void)bakeScene(twoBoxes(), options, report);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::Input);
        EXPECT_NE(std::string(e.what()).find("the segment texture would be 24 x 1 texels, more than the texture limit of 16"),
                  std::string::npos)
            << e.what();
    }
    options.maxTextureSize = 24; // the segments fit now; the list texture (32 entries in a row) does not
    try {
        (void)bakeScene(twoBoxes(), options, report);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("the list texture would be 32 x 1 texels"), std::string::npos) << e.what();
    }
    options.maxTextureSize = 64;
    EXPECT_NO_THROW((void)bakeScene(twoBoxes(), options, report));
    options.cellSize = 0.25; // 121 x 41 cells: the grid itself is over the limit; with a given cell size an error
    try {
        (void)bakeScene(twoBoxes(), options, report);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("exceeds the texture limit of 64"), std::string::npos) << e.what();
    }
}

TEST(Bake, RoofTextureIsCheckedAgainstTheTextureLimit) {
    // One box (4 segments: 12 texels) with 40 more up-facing triangles over its roof: 42 roof triangles,
    // a roof texture 126 texels wide (3 a triangle), over a limit of 100 that everything else fits.
    InputScene many;
    many.sourceName = "roofy";
    addBox(many, 0, 0, 10, 10, 0, 10);
    for (int k = 0; k < 40; ++k) {
        const uint32_t base = uint32_t(many.vertices.size());
        const double x = 0.25 * k;
        many.vertices.insert(many.vertices.end(), {{x, 10, 0}, {x + 0.2, 10, 10}, {x + 0.2, 10, 0}});
        InputFace f;
        f.firstCorner = uint32_t(many.cornerVertex.size());
        f.cornerCount = 3;
        f.building = 0;
        many.cornerVertex.insert(many.cornerVertex.end(), {base, base + 1, base + 2});
        many.faces.push_back(f);
    }
    BakeOptions options;
    options.maxTextureSize = 100;
    options.cellSize = 20;
    BakeReport report;
    try {
        (void)bakeScene(many, options, report);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("roofy: the roof texture would be 126 x 1 texels"), std::string::npos)
            << e.what();
    }
    options.roofs = false;
    EXPECT_NO_THROW((void)bakeScene(many, options, report));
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

// A cell listing 255 entries or more stores its count in the list (gpu_layout.h "grid"): neither a given
// nor an automatic cell size changes for it.
TEST(Bake, ALongCellListKeepsTheCellSize) {
    InputScene s;
    s.sourceName = "crowded";
    for (int k = 0; k < 100; ++k) // 100 thin boxes in a 1 m square: ~400 walls in the same cell
        addBox(s, 0.001 * k, 0, 0.001 * k + 0.0005, 0.5, 0, 10 + k);
    addBox(s, 0, 400, 400, 410, 0, 10); // makes the density-based size large
    for (const double cellSize : {4.0, 0.0}) {
        BakeOptions options;
        options.roofs = false;
        options.cellSize = cellSize;
        BakeReport report;
        const BakedCity city = bakeScene(s, options, report);
        EXPECT_TRUE(report.notes.empty()) << report.notes[0];
        if (cellSize > 0) {
            EXPECT_EQ(city.manifest.grid.cellSize, 4.0f);
        }
        EXPECT_GE(city.manifest.maxSegmentsPerCell, 300u); // 392: where boxes touch, walls merge
        const uint32_t packed = city.grid.at(0, 0, 0);
        ASSERT_EQ(cellCount(packed), CITY_CELL_COUNT_IN_LIST);
        const CellList list = cellList(packed, city.lists);
        EXPECT_EQ(list.count, city.manifest.maxSegmentsPerCell);
        EXPECT_EQ(list.first, cellOffset(packed) + 1u);
        EXPECT_NO_THROW(validateBakedCity(city, "crowded"));
    }
}

TEST(Bake, AVeryLongCellListRefinesAnAutomaticGridAndSaysSo) {
    InputScene s;
    s.sourceName = "crowded";
    for (int k = 0; k < 400; ++k) // 1600 walls and 400 lids within 3 m: too many for one automatic cell
        addBox(s, 0.0075 * k, 0, 0.0075 * k + 0.004, 0.3, 0, 10);
    addBox(s, 0, 400, 400, 410, 0, 10);
    BakeReport report;
    const BakedCity city = bakeScene(s, BakeOptions{}, report);
    EXPECT_LE(city.manifest.maxSegmentsPerCell, 1024u);
    ASSERT_FALSE(report.notes.empty());
    EXPECT_NE(report.notes[0].find("halved"), std::string::npos);
    EXPECT_NE(report.notes[0].find("more than 1024"), std::string::npos) << report.notes[0];
}

// An automatic grid whose lists outgrow the format's entries (the 10,000-block city with its roofs: 17.0M
// of 16.8M) takes larger cells until they fit, and says so; an explicit --cell-size stays an error.
TEST(Bake, AnAutomaticGridGrowsItsCellsUntilItsListsFitTheFormat) {
    InputScene s;
    s.sourceName = "street";
    for (int k = 0; k < 40; ++k) // 40 houses of 6 x 6 m along a street, 4 m apart
        addBox(s, 10.0 * k, 0, 10.0 * k + 6, 6, 0, 8 + k % 5);
    BakeOptions options;
    BakeReport free;
    const BakedCity unlimited = bakeScene(s, options, free);
    ASSERT_TRUE(free.notes.empty()) << free.notes[0];
    const uint64_t entries = free.listEntries;
    ASSERT_GT(entries, 200u);

    options.maxListEntries = entries * 3 / 4;
    BakeReport report;
    const BakedCity city = bakeScene(s, options, report);
    EXPECT_GT(city.manifest.grid.cellSize, unlimited.manifest.grid.cellSize);
    EXPECT_LE(report.listEntries, options.maxListEntries);
    EXPECT_EQ(city.manifest.segmentCount, unlimited.manifest.segmentCount);
    ASSERT_FALSE(report.notes.empty());
    EXPECT_NE(report.notes[0].find("doubled"), std::string::npos) << report.notes[0];
    EXPECT_NO_THROW(validateBakedCity(city, "street"));

    options.cellSize = unlimited.manifest.grid.cellSize;
    EXPECT_THROW(bakeScene(s, options, report), Error);
}

// The 2^24 limits of the segment and list textures, checked at lowered limits: three separate boxes
// have 12 walls (12 list entries in one cell of 100 m).
TEST(Bake, MoreWallsOrListEntriesThanTheFormatHoldsIsAnError) {
    InputScene s;
    s.sourceName = "three_boxes";
    for (int k = 0; k < 3; ++k)
        addBox(s, 10.0 * k, 0, 10.0 * k + 5, 5, 0, 10);
    const auto bakeWith = [&](uint64_t maxSegments, uint64_t maxListEntries) {
        BakeOptions options;
        options.roofs = false; // walls only: the counts below
        options.cellSize = 100;
        options.maxSegments = maxSegments;
        options.maxListEntries = maxListEntries;
        BakeReport report;
        return bakeScene(s, options, report);
    };
    EXPECT_EQ(bakeWith(12, 12).manifest.segmentCount, 12u); // at the limits: fine
    try {
        bakeWith(11, 12);
        FAIL() << "accepted 12 walls with room for 11";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::Input);
        EXPECT_NE(std::string(e.what()).find("three_boxes: 12 walls, more than the format's 11 segments"), std::string::npos)
            << e.what();
    }
    try {
        bakeWith(12, 11);
        FAIL() << "accepted 12 list entries with room for 11";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::Input);
        EXPECT_NE(std::string(e.what()).find("12 list entries, more than the format's 11"), std::string::npos) << e.what();
    }
    BakeOptions defaults;
    EXPECT_EQ(defaults.maxSegments, uint64_t(1) << 24);
    EXPECT_EQ(defaults.maxListEntries, uint64_t(1) << 24);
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
    EXPECT_GE(compared, 5u); // manifest and at least the four textures
}

// One input on two threads: OpenMesh's cross-check reads the file beside the bake; one thread: in line.
// Same files either way, and the cross-check's findings reach the summary and the report.
TEST(BatchBake, OpenMeshCheckBesideTheBakeGivesTheSameFolderAndReportsIt) {
    const fs::path linz = fs::path(CITY_SHARED_DIR) / "data/linz/linz_a_00_10.obj";
    const fs::path dir = freshDir("openmesh");
    std::string summaries[2];
    for (unsigned jobs : {1u, 2u}) {
        BatchOptions o;
        o.inputs = {linz};
        o.output = dir / ("jobs" + std::to_string(jobs));
        o.reportFile = dir / ("report" + std::to_string(jobs) + ".json");
        o.jobs = jobs;
        o.quiet = true;
        std::ostringstream out, err;
        ASSERT_EQ(runBatch(o, out, err), 0) << err.str();
        summaries[jobs - 1] = out.str();
        EXPECT_NE(out.str().find("OpenMesh cross-check: "), std::string::npos) << out.str();
        EXPECT_EQ(out.str().find("beside the bake") != std::string::npos, jobs == 2) << out.str();
        const std::string report = slurp(*o.reportFile);
        EXPECT_NE(report.find("\"openmesh_check\""), std::string::npos) << report;
        EXPECT_NE(report.find("\"faces\": 1179"), std::string::npos) << report; // OpenMesh read every triangle
    }
    for (const auto& entry : fs::directory_iterator(dir / "jobs1"))
        EXPECT_EQ(slurp(entry.path()), slurp(dir / "jobs2" / entry.path().filename())) << entry.path();
    BatchOptions off;
    off.inputs = {linz};
    off.output = dir / "off";
    off.jobs = 2;
    off.quiet = true;
    off.openMeshCheck = false;
    std::ostringstream out, err;
    ASSERT_EQ(runBatch(off, out, err), 0) << err.str();
    EXPECT_EQ(out.str().find("OpenMesh cross-check"), std::string::npos);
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
