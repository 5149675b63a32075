// The Linz tile (real LoD2 export: triangle soup, UTM coordinates, slivers, kinked walls, gables).
#include "city/wall_extractor.h"
#if CITY_HAVE_READ_OBJ
#include "city/input_readers.h"
#endif

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>
#include <string>
#include <vector>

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
    const city::WallCoverage& v = r.coverage;
    std::printf("  coverage %.1f of %.1f m2 = %.1f%% (leaning %.1f m2), outside %.1f m2, max outside %.3f m, %llu faces "
                "covered by %llu rectangles, %llu buildings flipped\n",
                v.coveredArea, v.inputWallArea, 100.0 * v.share(), v.inputLeaningArea, v.outsideArea, v.maxOutside,
                (unsigned long long)v.coveredFaces, (unsigned long long)v.coverRectangles, (unsigned long long)r.flippedBuildings);
    for (size_t i = 0; i < size_t(city::DiscardReason::Count); ++i)
        std::printf("  %s: %llu\n", city::discardReasonName(city::DiscardReason(i)), (unsigned long long)r.discarded[i]);
}

void expectLinzCoverage(const Coverage& c) {
    const city::ExtractResult& r = c.result;
    EXPECT_EQ(r.inputFaces, 1179u); // README: 1179 triangles
    EXPECT_EQ(r.keptFaces + r.discardedTotal(), r.inputFaces);
    EXPECT_NEAR(c.verticalArea, 6263.0, 1.0); // README: 6263 m2 of vertical triangles
    EXPECT_NEAR(r.coverage.inputWallArea, c.verticalArea, 1e-6);
    // Issue 5: the segments represent at least 95% of the wall area at the default tolerance (README: only
    // 62.8% of it is rectangular; the rest are gables and sloped tops, which the cover must reach).
    EXPECT_GE(r.coverage.share(), 0.95);
    EXPECT_LE(r.coverage.coveredArea, r.coverage.inputWallArea + r.coverage.inputLeaningArea + 1e-6);
    EXPECT_LE(r.coverage.maxOutside, city::ExtractOptions{}.wallTolerance + 1e-9);
    EXPECT_EQ(r.flippedBuildings, 0u); // README: every building has a positive signed volume
    EXPECT_GE(r.mergedTrianglePairs, 80u);
    EXPECT_EQ(r.discarded[size_t(city::DiscardReason::InvalidNumbers)], 0u);
    // Roughly half the triangles are roofs and ground.
    EXPECT_GE(r.discarded[size_t(city::DiscardReason::NotVertical)], 500u);
    for (const city::Wall& w : r.walls) {
        EXPECT_GT(w.p0.x, 444118.0);
        EXPECT_LT(w.p0.x, 444336.0);
        EXPECT_GT(w.p0.y, 5350680.0);
        EXPECT_LT(w.p0.y, 5350834.0);
        EXPECT_GT(w.ymax - w.ymin, 0.0);
    }
}

// Closest distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
double pointTriangleDistance(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return glm::length(p - a);
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return glm::length(p - b);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return glm::length(p - c);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
    const double denom = 1.0 / (va + vb + vc);
    return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

// The farthest any point of any wall rectangle (sampled on a 9 x 9 grid, corners included) lies from the
// near-vertical faces of its building: the walls' "outside the true outline" distance, measured on the
// input geometry itself rather than trusted from the extractor.
double farthestOutside(const city::InputScene& scene, const city::ExtractResult& r, double sinLean) {
    std::vector<std::vector<std::array<glm::dvec3, 3>>> byBuilding(scene.buildingCount);
    for (const city::InputFace& f : scene.faces) {
        for (uint32_t k = 1; k + 1 < f.cornerCount; ++k) {
            const glm::dvec3 a = scene.corner(f, 0), b = scene.corner(f, k), c = scene.corner(f, k + 1);
            const glm::dvec3 n = glm::cross(b - a, c - a);
            const double len = glm::length(n);
            if (len > 0 && std::abs(n.y) <= sinLean * len) byBuilding[f.building].push_back({a, b, c});
        }
    }
    double worst = 0;
    for (const city::Wall& w : r.walls) {
        for (int i = 0; i <= 8; ++i)
            for (int j = 0; j <= 8; ++j) {
                const double s = i / 8.0, t = j / 8.0;
                const glm::dvec2 q = w.p0 + (w.p1 - w.p0) * s;
                const glm::dvec3 p(q.x, w.ymin + (city::wallTopAt(w, s) - w.ymin) * t, q.y); // a sloped top (v5)
                double best = std::numeric_limits<double>::infinity();
                for (const auto& tri : byBuilding[w.building]) best = std::min(best, pointTriangleDistance(p, tri[0], tri[1], tri[2]));
                worst = std::max(worst, best);
            }
    }
    return worst;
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

// The represented share measured on the input: points spread evenly over every vertical input triangle
// (a 40 x 40 barycentric grid, weighted by area) count as represented when a wall of the same building
// holds them: within its extent along the segment and its heights, within 0.25 m of its line. This does
// not use the extractor's own area bookkeeping.
double sampledShare(const city::InputScene& scene, const city::ExtractResult& r) {
    std::vector<std::vector<const city::Wall*>> byBuilding(scene.buildingCount);
    for (const city::Wall& w : r.walls) byBuilding[w.building].push_back(&w);
    double total = 0, held = 0;
    const int n = 40;
    for (const city::InputFace& f : scene.faces) {
        for (uint32_t k = 1; k + 1 < f.cornerCount; ++k) {
            const glm::dvec3 a = scene.corner(f, 0), b = scene.corner(f, k), c = scene.corner(f, k + 1);
            const glm::dvec3 nrm = glm::cross(b - a, c - a);
            const double len = glm::length(nrm);
            if (!(len > 0) || std::abs(nrm.y) >= 0.02 * len) continue;
            const double weight = 0.5 * len / (n * n);
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n - i; ++j) {
                    // Centres of the small triangles of the grid (both orientations).
                    for (int up = 0; up < 2 && (up == 0 || i + j < n - 1); ++up) {
                        const double u = (i + (up ? 2.0 : 1.0) / 3.0) / n, v = (j + (up ? 2.0 : 1.0) / 3.0) / n;
                        const glm::dvec3 p = a + (b - a) * u + (c - a) * v;
                        total += weight;
                        for (const city::Wall* w : byBuilding[f.building]) {
                            const glm::dvec2 d = w->p1 - w->p0, q = glm::dvec2(p.x, p.z) - w->p0;
                            const double l2 = glm::dot(d, d), t = glm::dot(q, d) / l2;
                            const double across = std::abs(q.x * d.y - q.y * d.x) / std::sqrt(l2);
                            if (t >= 0 && t <= 1 && across <= 0.25 && p.y >= w->ymin &&
                                p.y <= city::wallTopAt(*w, std::clamp(t, 0.0, 1.0))) {
                                held += weight;
                                break;
                            }
                        }
                    }
                }
        }
    }
    return held / total;
}

TEST(ExtractLinz, SampledShareAgreesWithTheReport) {
    if (!std::filesystem::exists(kLinz)) GTEST_SKIP() << "no " << kLinz;
    const city::InputScene scene = readLinzForTest(kLinz);
    const city::ExtractResult r = city::extractWalls(scene);
    const double sampled = sampledShare(scene, r);
    std::printf("  represented: reported %.2f%%, sampled %.2f%%\n", 100 * r.coverage.share(), 100 * sampled);
    EXPECT_GE(sampled, 0.95);
    EXPECT_NEAR(sampled, r.coverage.share(), 0.01);
}

TEST(ExtractLinz, ToleranceSweep) {
    if (!std::filesystem::exists(kLinz)) GTEST_SKIP() << "no " << kLinz;
    const city::InputScene scene = readLinzForTest(kLinz);
    const std::vector<city::ToleranceSweepRow> rows = city::sweepWallTolerance(scene, {});
    ASSERT_EQ(rows.size(), 6u);
    const double sinLean = std::sin(city::ExtractOptions{}.angleTolerance * 3.14159265358979323846 / 180.0);
    std::printf("  tolerance  walls  covered m2  share   outside m2  max outside m  measured outside m  ms\n");
    for (size_t k = 0; k < rows.size(); ++k) {
        const city::ToleranceSweepRow& row = rows[k];
        city::ExtractOptions o;
        o.wallTolerance = row.tolerance;
        const city::ExtractResult r = city::extractWalls(scene, o);
        const double measured = farthestOutside(scene, r, sinLean);
        std::printf("  %8.2f  %6llu  %10.1f  %5.1f%%  %10.1f  %13.3f  %18.3f  %.2f\n", row.tolerance,
                    (unsigned long long)row.walls, row.coverage.coveredArea, 100.0 * row.coverage.share(),
                    row.coverage.outsideArea, row.coverage.maxOutside, measured, row.seconds * 1e3);
        EXPECT_EQ(r.walls.size(), row.walls);
        EXPECT_EQ(r.keptFaces + r.discardedTotal(), r.inputFaces);
        // No rectangle point lies farther than the tolerance from the true wall faces.
        EXPECT_LE(measured, row.tolerance + 1e-6) << "tolerance " << row.tolerance;
        EXPECT_LE(row.coverage.maxOutside, row.tolerance + 1e-9);
        if (k > 0) {
            // A looser tolerance never needs more rectangles for the faces it covers.
            EXPECT_LE(row.coverage.coverRectangles, rows[k - 1].coverage.coverRectangles) << row.tolerance;
        }
    }
    EXPECT_EQ(rows[2].tolerance, 0.25);
    EXPECT_GE(rows[2].coverage.share(), 0.95);
}
