// The Linz tile (real LoD2 export: triangle soup, UTM coordinates, slivers, kinked walls, gables).
#include "city/wall_extractor.h"
#if CITY_HAVE_READ_OBJ
#include "city/input_readers.h"
#endif

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

const std::filesystem::path kLinz = std::filesystem::path(CITY_SHARED_DIR) / "data/linz/linz_a_00_10.obj";

// A minimal reader for this one well-formed file (v, f with plain 1-based indices, o), so that the test
// does not depend on the production readers.
city::InputScene readLinzForTest(const std::filesystem::path& file) {
    city::InputScene scene;
    scene.sourceName = file.string();
    std::ifstream in(file);
    std::string line;
    uint32_t lineNo = 0;
    int building = -1;
    while (std::getline(in, line)) {
        ++lineNo;
        std::istringstream ls(line);
        std::string tag;
        ls >> tag;
        if (tag == "o") {
            ++building;
        } else if (tag == "v") {
            glm::dvec3 p;
            ls >> p.x >> p.y >> p.z;
            scene.vertices.push_back(p);
        } else if (tag == "f") {
            city::InputFace f;
            f.firstCorner = uint32_t(scene.cornerVertex.size());
            f.building = uint32_t(std::max(building, 0));
            f.sourceLine = lineNo;
            uint32_t idx;
            while (ls >> idx) scene.cornerVertex.push_back(idx - 1);
            f.cornerCount = uint32_t(scene.cornerVertex.size()) - f.firstCorner;
            scene.faces.push_back(f);
        }
    }
    scene.buildingCount = uint32_t(building + 1);
    return scene;
}

double faceVerticalArea(const city::InputScene& s, const city::InputFace& f) {
    glm::dvec3 n(0);
    const glm::dvec3 o = s.corner(f, 0);
    for (uint32_t k = 1; k + 1 < f.cornerCount; ++k) n += glm::cross(s.corner(f, k) - o, s.corner(f, k + 1) - o);
    const double len = glm::length(n);
    return (len > 0 && std::abs(n.y) < 0.02 * len) ? 0.5 * len : 0.0;
}

double wallArea(const city::Wall& w) { return glm::length(w.p1 - w.p0) * (w.ymax - w.ymin); }

struct Coverage {
    double verticalArea = 0, keptArea = 0;
    city::ExtractResult result;
};

Coverage measure(const city::InputScene& scene, const city::ExtractOptions& options = {}) {
    Coverage c;
    for (const city::InputFace& f : scene.faces) c.verticalArea += faceVerticalArea(scene, f);
    c.result = city::extractWalls(scene, options);
    for (const city::Wall& w : c.result.walls) c.keptArea += wallArea(w);
    return c;
}

void report(const char* label, const Coverage& c) {
    const city::ExtractResult& r = c.result;
    std::printf("[%s] faces %llu kept %llu walls %zu (pairs %llu, groups %llu, slivers absorbed %llu); wall area %.1f of "
                "%.1f m2 = %.1f%%\n",
                label, (unsigned long long)r.inputFaces, (unsigned long long)r.keptFaces, r.walls.size(),
                (unsigned long long)r.mergedTrianglePairs, (unsigned long long)r.mergedGroups,
                (unsigned long long)r.absorbedSlivers, c.keptArea, c.verticalArea, 100.0 * c.keptArea / c.verticalArea);
    for (size_t i = 0; i < size_t(city::DiscardReason::Count); ++i)
        std::printf("  %s: %llu\n", city::discardReasonName(city::DiscardReason(i)), (unsigned long long)r.discarded[i]);
}

void expectLinzCoverage(const Coverage& c) {
    const city::ExtractResult& r = c.result;
    EXPECT_EQ(r.inputFaces, 1179u); // README: 1179 triangles
    EXPECT_EQ(r.keptFaces + r.discardedTotal(), r.inputFaces);
    EXPECT_NEAR(c.verticalArea, 6263.0, 1.0); // README: 6263 m2 of vertical triangles
    // README: exact 2-triangle quads are 37.1% of the wall area, rectangular faces of any number of
    // triangles 62.8%. Grouping must get well beyond the pairs and must not exceed what is rectangular.
    const double share = c.keptArea / c.verticalArea;
    EXPECT_GT(share, 0.55);
    EXPECT_LT(share, 0.64);
    EXPECT_GE(r.mergedTrianglePairs, 80u);
    EXPECT_EQ(r.discarded[size_t(city::DiscardReason::InvalidNumbers)], 0u);
    // Roughly half the triangles are roofs and ground.
    EXPECT_GE(r.discarded[size_t(city::DiscardReason::NotVertical)], 500u);
    for (const city::Wall& w : r.walls) {
        EXPECT_GT(w.p0.x, 444118.0);
        EXPECT_LT(w.p0.x, 444336.0);
        EXPECT_GT(w.p0.y, 5350680.0);
        EXPECT_LT(w.p0.y, 5350834.0);
        EXPECT_GT(w.ymax - w.ymin, 0.1);
    }
}

} // namespace

TEST(ExtractLinz, CoverageWithTestReader) {
    if (!std::filesystem::exists(kLinz)) GTEST_SKIP() << "no " << kLinz;
    const city::InputScene scene = readLinzForTest(kLinz);
    ASSERT_EQ(scene.faces.size(), 1179u);
    ASSERT_EQ(scene.vertices.size(), 650u);
    const auto t0 = std::chrono::steady_clock::now();
    const Coverage c = measure(scene);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    report("linz", c);
    std::printf("  extraction %.3f ms\n", ms);
    expectLinzCoverage(c);
}

#if CITY_HAVE_READ_OBJ
TEST(ExtractLinz, CoverageWithReadObj) {
    if (!std::filesystem::exists(kLinz)) GTEST_SKIP() << "no " << kLinz;
    const Coverage c = measure(city::readObj(kLinz));
    report("linz readObj", c);
    expectLinzCoverage(c);
}
#endif

TEST(ExtractLinz, ToleranceSweep) {
    if (!std::filesystem::exists(kLinz)) GTEST_SKIP() << "no " << kLinz;
    const city::InputScene scene = readLinzForTest(kLinz);
    for (double tol : {1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 5e-2, 1e-1}) {
        city::ExtractOptions o;
        o.groupTolerance = tol;
        const Coverage c = measure(scene, o);
        char label[32];
        std::snprintf(label, sizeof label, "tol %.3f", tol);
        report(label, c);
        EXPECT_EQ(c.result.keptFaces + c.result.discardedTotal(), c.result.inputFaces);
    }
}
