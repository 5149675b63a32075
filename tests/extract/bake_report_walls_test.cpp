// The bake report carries what issue 5 asks for: represented wall area and the outside bound, flipped
// buildings, slivers and duplicates by reason, hidden-wall savings, and the tolerance sweep.
#include "city/bake.h"
#include "city/batch_bake.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

// A closed box of quads, wound inwards when insideOut, as a new building.
void addBox(city::InputScene& s, double x0, double x1, double h, bool insideOut) {
    const uint32_t base = uint32_t(s.vertices.size());
    const glm::dvec3 v[8] = {{x0, 0, 0}, {x1, 0, 0}, {x1, 0, 10}, {x0, 0, 10}, {x0, h, 0}, {x1, h, 0}, {x1, h, 10}, {x0, h, 10}};
    s.vertices.insert(s.vertices.end(), v, v + 8);
    const uint32_t faces[6][4] = {{0, 4, 5, 1}, {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 4, 0}, {4, 7, 6, 5}, {0, 1, 2, 3}};
    for (const auto& f : faces) {
        city::InputFace face;
        face.firstCorner = uint32_t(s.cornerVertex.size());
        face.cornerCount = 4;
        face.building = s.buildingCount;
        for (int k = 0; k < 4; ++k) s.cornerVertex.push_back(base + f[insideOut ? 3 - k : k]);
        s.faces.push_back(face);
    }
    ++s.buildingCount;
}

} // namespace

TEST(BakeReportWalls, CoverageFlipsHiddenWallsAndSweepInTheJson) {
    city::InputScene s;
    s.sourceName = "report";
    addBox(s, 0, 10, 8, false);
    addBox(s, 10, 20, 8, true); // inside out, and back to back with the first at x = 10
    // A sliver along the first box's floor edge, and the first box's -Z wall again (a duplicate).
    auto face = [&](std::initializer_list<glm::dvec3> ps) {
        city::InputFace f;
        f.firstCorner = uint32_t(s.cornerVertex.size());
        f.cornerCount = uint32_t(ps.size());
        f.building = 0;
        for (const glm::dvec3& p : ps) {
            s.cornerVertex.push_back(uint32_t(s.vertices.size()));
            s.vertices.push_back(p);
        }
        s.faces.push_back(f);
    };
    face({{0, 0, 0}, {4, 0, 0}, {10, 0, 0}});
    face({{0, 0, 0}, {0, 8, 0}, {10, 8, 0}, {10, 0, 0}});
    city::BakeOptions options;
    options.cellSize = 2.0;
    city::BakeReport report;
    const city::BakedCity city = city::bakeScene(s, options, report);
    // 8 walls; the party wall pair at x = 10 (both 8 m, the whole facades) goes: 6 segments.
    EXPECT_EQ(report.wallsKept, 8u);
    EXPECT_EQ(city.manifest.segmentCount, 6u);
    EXPECT_EQ(report.flippedBuildings, 1u);
    EXPECT_EQ(report.hidden.wallsBefore - report.hidden.wallsAfter, 2u);
    EXPECT_NEAR(report.hidden.areaRemoved, 2 * 10.0 * 8.0, 1e-9);
    EXPECT_NEAR(report.coverage.inputWallArea, 8 * 80.0 + 80.0, 1e-9); // the duplicate counts as input
    EXPECT_NEAR(report.coverage.coveredArea, 8 * 80.0, 1e-9);
    EXPECT_EQ(report.coverage.maxOutside, 0.0);
    report.toleranceSweep = city::sweepWallTolerance(s, options.extract);
    const nlohmann::json j = nlohmann::json::parse(city::reportJson(report));
    EXPECT_EQ(j["flipped_buildings"], 1);
    EXPECT_EQ(j["discarded"]["sliver"], 1);
    EXPECT_EQ(j["discarded"]["duplicate"], 1);
    EXPECT_EQ(j["hidden_walls"]["segments_saved"], 2);
    EXPECT_GT(j["hidden_walls"]["segment_bytes_saved"].get<uint64_t>(), 0u);
    EXPECT_NEAR(j["walls"]["share"].get<double>(), 640.0 / 720.0, 1e-9);
    EXPECT_EQ(j["walls"]["max_outside"], 0.0);
    ASSERT_EQ(j["tolerance_sweep"].size(), 6u);
    EXPECT_EQ(j["tolerance_sweep"][2]["tolerance"], 0.25);
    EXPECT_EQ(j["tolerance_sweep"][2]["walls"], 8);
    const std::string summary = city::formatSummary(report, "out");
    EXPECT_NE(summary.find("inside-out buildings flipped"), std::string::npos) << summary;
    EXPECT_NE(summary.find("hidden walls: 2 segments saved"), std::string::npos) << summary;
    EXPECT_NE(summary.find("tolerance sweep"), std::string::npos) << summary;
}
