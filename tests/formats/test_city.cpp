#include "test_city.h"
#include "../common/building_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace city::test {

BakedCity buildCity(uint32_t cellsX, uint32_t cellsZ, const std::vector<Segment>& segments,
                    const std::vector<std::vector<uint32_t>>& cellLists, std::vector<RoofTriangle> roofs) {
    setRoofPolygonTops(roofs);
    BakedCity city;
    Manifest& m = city.manifest;
    m.origin = {412345.678901234567, 12.5, 5312345.987654321};
    m.grid = {-1.5f, -2.25f, 3.0f, cellsX, cellsZ};
    m.segmentCount = segments.size();
    m.inputName = "hand-built.obj";
    m.inputHash = "0123456789abcdef";
    m.bakeOptions = R"({"cellSize":3.0,"tolerance":0.01})";
    m.bakerVersion = "test 0.0";

    city.grid = {cellsX, cellsZ, 2, std::vector<uint32_t>(size_t(cellsX) * cellsZ * 2, 0)};
    uint64_t entries = 0;
    for (const auto& list : cellLists)
        entries += list.size() + (list.size() >= 255 ? 1 : 0);
    m.listEntryCount = entries;
    const uint32_t listWidth = uint32_t(std::min<uint64_t>(std::max<uint64_t>(entries, 1), 4096));
    const uint32_t listHeight = uint32_t((std::max<uint64_t>(entries, 1) + listWidth - 1) / listWidth);
    city.lists = {listWidth, listHeight, 1, std::vector<uint32_t>(size_t(listWidth) * listHeight, 0)};
    const uint32_t perRow = uint32_t(std::min<size_t>(std::max<size_t>(segments.size(), 1), 4096));
    const uint32_t segHeight = uint32_t((std::max<size_t>(segments.size(), 1) + perRow - 1) / perRow);
    city.segments = {perRow * 3, segHeight, 4, std::vector<uint32_t>(size_t(perRow) * 3 * segHeight * 4, 0)};

    // v3: one building per index the segments use, named after it.
    addBuildingTable(city, segments, "hand-built.obj");

    float tallest = 0;
    for (uint32_t s = 0; s < segments.size(); ++s) {
        writeSegment(city.segments, s, segments[s]);
        tallest = std::max(tallest, segments[s].ymax);
    }
    m.roofCount = roofs.size();
    const auto roofSize = roofTextureSize(roofs.size());
    city.roofs = {roofSize[0], roofSize[1], 4, std::vector<uint32_t>(size_t(roofSize[0]) * roofSize[1] * 4, 0)};
    for (uint32_t r = 0; r < roofs.size(); ++r) {
        writeRoof(city.roofs, r, roofs[r]);
        tallest = std::max({tallest, roofs[r].ay, roofs[r].by, roofs[r].cy});
    }
    m.tallestWall = tallest;
    m.sceneMax[0] = 10;
    m.sceneMax[1] = tallest;
    m.sceneMax[2] = 10;

    std::vector<uint32_t> stored;
    for (size_t cell = 0; cell < cellLists.size(); ++cell) {
        const auto& list = cellLists[cell];
        float top = 0;
        for (const uint32_t id : list) {
            if (id < segments.size())
                top = std::max(top, segments[id].ymax);
            else if ((id & CITY_LIST_ROOF_BIT) && (id & ~CITY_LIST_ROOF_BIT) < roofs.size()) {
                const size_t first = id & ~CITY_LIST_ROOF_BIT;
                top = std::max(top, roofPolygonTopInCell(&roofs[first], std::min<size_t>(roofs[first].fan + 1, roofs.size() - first),
                                                         m.grid, uint32_t(cell % cellsX), uint32_t(cell / cellsX)));
            }
        }
        // gpu_layout.h "grid": count << 24 | first entry; 255 and up: 255, and the count as the first entry.
        // Empty cells point at entry 0: a running offset would reach 2^24 in a full list texture.
        const auto count = uint32_t(list.size());
        city.grid.texels[cell * 2] = count == 0 ? 0u : std::min(count, 255u) << 24 | uint32_t(stored.size());
        if (count >= 255)
            stored.push_back(count);
        stored.insert(stored.end(), list.begin(), list.end());
        city.grid.texels[cell * 2 + 1] = floatBits(top);
        m.maxSegmentsPerCell = std::max(m.maxSegmentsPerCell, uint32_t(list.size()));
    }
    std::copy(stored.begin(), stored.end(), city.lists.texels.begin());
    return city;
}

namespace {
std::vector<Segment> smallCitySegments() {
    std::vector<Segment> segments(4);
    segments[0] = {0, 0, 3, 0, 0, 10, 1, 3, 0, 0};
    segments[1] = {3, 0, 3, 4.5f, 0, 12.25f, 1.5f, 3.75f, 19, 0};
    segments[2] = {3, 4.5f, 0.1f, 4.5f, -0.5f, 7, 0.333f, 2, 19, CITY_FLAG_SHOP};
    segments[3] = {0.1f, 4.5f, 0, 0, 0, 3, 2, 1, 7, 0};
    segments[1].building = 2;
    segments[2].building = 1;
    segments[3].building = 2;
    return segments;
}

// Every optional attribute present on some building, none on another; ids that need JSON escapes.
void addBuildingAttributes(BakedCity& city) {
    city.buildingFiles.push_back("zweite \"Datei\".city.json");
    city.buildings[1] = {"gml_\u00e9\\1", 1, 12.75, "1130", 1932};
    city.buildings[2].height = 0.1;
}

void addTerrain(BakedCity& city) {
    city.manifest.terrain = {-1.5f, -2.25f, 4.5f, 3, 2};
    city.terrain = {3, 2, 1, {}};
    for (float h : {0.0f, 0.5f, 1.25f, 2.0f, 3.5f, 6.125f})
        city.terrain.texels.push_back(floatBits(h));
}

// The small city's walls, building table and terrain, with these cell lists and roofs.
BakedCity smallCityWith(const std::vector<std::vector<uint32_t>>& cellLists, std::vector<RoofTriangle> roofs = {}) {
    BakedCity city = buildCity(3, 2, smallCitySegments(), cellLists, std::move(roofs));
    addBuildingAttributes(city);
    addTerrain(city);
    return city;
}
} // namespace

BakedCity smallCity() { return smallCityWith({{0, 3}, {0, 1}, {1}, {3, 2}, {}, {1, 2}}); }

BakedCity roofedCity() {
    // Two roof triangles over the walls' rectangle (0..3 x 0..4.5): a shed from 7 m at x = 0 up to 12 m at
    // x = 1.5, and one down again to 7 m at x = 3, listed in the cells they cover.
    std::vector<RoofTriangle> roofs(2);
    roofs[0] = {0, 7, 0, 1.5f, 12, 4.5f, 1.5f, 12, 0, 1, 0};
    roofs[1] = {1.5f, 12, 0, 3, 7, 4.5f, 3, 7, 0, 2, 0};
    for (RoofTriangle& r : roofs)
        if (roofWinding(r) < 0) {
            std::swap(r.bx, r.cx);
            std::swap(r.by, r.cy);
            std::swap(r.bz, r.cz);
        }
    const uint32_t r0 = CITY_LIST_ROOF_BIT | 0u, r1 = CITY_LIST_ROOF_BIT | 1u;
    return smallCityWith({{0, 3, r0}, {0, 1, r1}, {1}, {3, 2, r0}, {r1}, {1, 2}}, roofs);
}

BakedCity polygonRoofCity() {
    // One convex roof polygon (v6) over the walls' rectangle: a fan of two triangles around (0, 0), the
    // plane rising from 7 m at z = 0 to 9.25 m at z = 4.5, listed by its first triangle in every cell it covers.
    std::vector<RoofTriangle> roofs(2);
    roofs[0] = {0, 7, 0, 3, 7, 0, 3, 9.25f, 4.5f, 1, 1};
    roofs[1] = {0, 7, 0, 3, 9.25f, 4.5f, 0, 9.25f, 4.5f, 1, 0};
    const uint32_t r0 = CITY_LIST_ROOF_BIT | 0u;
    return smallCityWith({{0, 3, r0}, {0, 1, r0}, {1}, {3, 2, r0}, {r0}, {1, 2}}, roofs);
}

std::filesystem::path freshFolder(const std::string& suffix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::filesystem::path folder = std::filesystem::path(CITY_BINARY_DIR) / "formats_test_output" /
                                         (std::string(info->test_suite_name()) + "." + info->name() + suffix);
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    return folder;
}

std::string readBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    EXPECT_TRUE(in.good()) << path;
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeBytes(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    ASSERT_TRUE(out.good()) << path;
}

void expectError(const std::function<void()>& f, ExitCode code, const std::string& substring) {
    try {
        f();
        ADD_FAILURE() << "no error thrown (expected one containing '" << substring << "')";
    } catch (const Error& e) {
        EXPECT_EQ(int(e.code()), int(code)) << e.what();
        EXPECT_NE(std::string(e.what()).find(substring), std::string::npos)
            << "message '" << e.what() << "' lacks '" << substring << "'";
    }
}

void expectSameCity(const BakedCity& a, const BakedCity& b) {
    const Manifest& x = a.manifest;
    const Manifest& y = b.manifest;
    EXPECT_EQ(x.formatVersion, y.formatVersion);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(x.origin[i], y.origin[i]) << i;
        EXPECT_EQ(floatBits(x.sceneMin[i]), floatBits(y.sceneMin[i]));
        EXPECT_EQ(floatBits(x.sceneMax[i]), floatBits(y.sceneMax[i]));
    }
    EXPECT_EQ(floatBits(x.grid.originX), floatBits(y.grid.originX));
    EXPECT_EQ(floatBits(x.grid.originZ), floatBits(y.grid.originZ));
    EXPECT_EQ(floatBits(x.grid.cellSize), floatBits(y.grid.cellSize));
    EXPECT_EQ(x.grid.cellsX, y.grid.cellsX);
    EXPECT_EQ(x.grid.cellsZ, y.grid.cellsZ);
    EXPECT_EQ(floatBits(x.groundHeight), floatBits(y.groundHeight));
    EXPECT_EQ(floatBits(x.terrain.originX), floatBits(y.terrain.originX));
    EXPECT_EQ(floatBits(x.terrain.originZ), floatBits(y.terrain.originZ));
    EXPECT_EQ(floatBits(x.terrain.cellSize), floatBits(y.terrain.cellSize));
    EXPECT_EQ(x.terrain.samplesX, y.terrain.samplesX);
    EXPECT_EQ(x.terrain.samplesZ, y.terrain.samplesZ);
    EXPECT_EQ(floatBits(x.tallestWall), floatBits(y.tallestWall));
    EXPECT_EQ(x.segmentCount, y.segmentCount);
    EXPECT_EQ(x.roofCount, y.roofCount);
    EXPECT_EQ(x.listEntryCount, y.listEntryCount);
    EXPECT_EQ(x.maxSegmentsPerCell, y.maxSegmentsPerCell);
    EXPECT_EQ(x.inputName, y.inputName);
    EXPECT_EQ(x.inputHash, y.inputHash);
    EXPECT_EQ(x.bakerVersion, y.bakerVersion);
    EXPECT_EQ(a.buildingFiles, b.buildingFiles);
    ASSERT_EQ(a.buildings.size(), b.buildings.size());
    for (size_t i = 0; i < a.buildings.size(); ++i) {
        EXPECT_EQ(a.buildings[i].id, b.buildings[i].id) << i;
        EXPECT_EQ(a.buildings[i].file, b.buildings[i].file) << i;
        EXPECT_EQ(a.buildings[i].height, b.buildings[i].height) << i;
        EXPECT_EQ(a.buildings[i].roofType, b.buildings[i].roofType) << i;
        EXPECT_EQ(a.buildings[i].year, b.buildings[i].year) << i;
    }
    for (const auto* pair : {&a.grid, &a.lists, &a.segments, &a.terrain, &a.roofs}) {
        const Texture& t = *pair;
        const Texture& u = pair == &a.grid      ? b.grid
                           : pair == &a.lists    ? b.lists
                           : pair == &a.segments ? b.segments
                           : pair == &a.terrain  ? b.terrain
                                                 : b.roofs;
        EXPECT_EQ(t.width, u.width);
        EXPECT_EQ(t.height, u.height);
        EXPECT_EQ(t.channels, u.channels);
        EXPECT_TRUE(t.texels == u.texels);
    }
}

} // namespace city::test
