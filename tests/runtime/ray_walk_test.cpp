// The CPU mirror of one ray's walk (city/ray_walk.h), without GL: its grid walk against a brute-force
// oracle that intersects every segment of the scene (zero direction components, eyes on grid lines and
// corners, eyes outside the grid), its spans against projections computed here, its counters against
// the cells a ray must cross.
#include "city/ray_walk.h"

#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>

namespace city {
namespace {

using test::Box;
using test::pose;

// Low boxes on a 2 m grid whose edges lie on grid lines (x, z multiples of 2), some off them; the eye
// stays far above every wall so that no column fills and every hit along a ray reaches span generation.
BakedCity lowBlocks() {
    std::vector<Box> boxes;
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            const float x = float(i) * 8.0f, z = float(j) * 8.0f;
            const float inset = (i + j) % 2 == 0 ? 0.0f : 0.7f; // edges on grid lines, or between them
            boxes.push_back(
                {x + inset, z + inset, x + 4.0f + inset, z + 4.0f, 1.0f + float((i + 2 * j) % 3)});
        }
    }
    GridSpec grid{-2.0f, -2.0f, 2.0f, 26, 26}; // [-2, 50] on both axes
    return test::makeCity(test::boxWalls(boxes), 2.0f, grid);
}

struct OracleHit {
    double t;
    uint32_t id;
};

// Every segment against the 2D ray in double, inside the grid box; a hit is what the renderer calls
// one (the segment's ends grown by the 1 mm hit slack, parallel segments never hit).
std::vector<OracleHit> bruteForceHits(const BakedCity& city, glm::dvec2 eye, glm::dvec2 dir) {
    dir /= glm::length(dir);
    const GridSpec& g = city.manifest.grid;
    const glm::dvec2 lo(g.originX, g.originZ), hi = lo + glm::dvec2(g.cellsX, g.cellsZ) * double(g.cellSize);
    double t0 = 0, t1 = 1e30;
    for (int axis = 0; axis < 2; ++axis) {
        if (dir[axis] == 0) {
            if (eye[axis] < lo[axis] || eye[axis] > hi[axis]) {
                return {};
            }
        } else {
            const double a = (lo[axis] - eye[axis]) / dir[axis], b = (hi[axis] - eye[axis]) / dir[axis];
            t0 = std::max(t0, std::min(a, b));
            t1 = std::min(t1, std::max(a, b));
        }
    }
    std::vector<OracleHit> hits;
    if (t0 > t1) {
        return hits;
    }
    for (uint32_t id = 0; id < city.manifest.segmentCount; ++id) {
        const Segment s = readSegment(city.segments, id);
        const glm::dvec2 a(s.x0, s.z0), d = glm::dvec2(s.x1, s.z1) - a;
        const double len = glm::length(d);
        const double denom = dir.x * d.y - dir.y * d.x;
        if (std::abs(denom) <= 1e-9 * len) {
            continue;
        }
        const glm::dvec2 ae = a - eye;
        const double t = (ae.x * d.y - ae.y * d.x) / denom, u = (ae.x * dir.y - ae.y * dir.x) / denom;
        const double uSlack = 1e-3 / len;
        if (u >= -uSlack && u <= 1 + uSlack && t >= t0 - 1e-3 && t <= t1 + 1e-3) {
            hits.push_back({t, id});
        }
    }
    std::sort(hits.begin(), hits.end(), [](const OracleHit& x, const OracleHit& y) { return x.t < y.t; });
    return hits;
}

// The walk meets exactly the oracle's segments, each at the oracle's distance, near to far. A segment
// listed in two cells may be accepted in both when its hit is within the slack of their common line:
// repeats of one segment at one distance count once.
void expectWalkMatchesOracle(const BakedCity& city, const CameraPose& p, glm::dvec2 direction,
                             const std::string& what) {
    const Viewport view{64, 48};
    const RayWalker<float> walker(city, rayWalkView(p, city.manifest.origin, view));
    const RayWalkResult walk = walker.walk(glm::vec2(direction));
    const glm::dvec2 eye(float(p.position.x), float(p.position.z));
    const std::vector<OracleHit> oracle = bruteForceHits(city, eye, glm::dvec2(glm::vec2(direction)));

    std::map<uint32_t, double> walked;
    double previous = -1e30;
    for (const RayHit& h : walk.hits) {
        EXPECT_GE(h.t, previous - 2e-3) << what << ": hits out of order at segment " << h.segment;
        previous = h.t;
        const auto [it, fresh] = walked.emplace(h.segment, h.t);
        if (!fresh) {
            EXPECT_NEAR(it->second, h.t, 3e-3)
                << what << ": segment " << h.segment << " met twice at different distances";
        }
    }
    std::set<uint32_t> expected;
    for (const OracleHit& h : oracle) {
        expected.insert(h.id);
        const auto it = walked.find(h.id);
        if (it == walked.end()) {
            ADD_FAILURE() << what << ": the walk missed segment " << h.id << " at t = " << h.t;
        } else {
            EXPECT_NEAR(it->second, h.t, 1e-3 + 1e-5 * h.t) << what << ": segment " << h.id;
        }
    }
    for (const auto& [id, t] : walked) {
        EXPECT_TRUE(expected.count(id))
            << what << ": the walk met segment " << id << " at t = " << t << ", the oracle did not";
    }
    // Spans are contiguous from the bottom row to the top.
    ASSERT_FALSE(walk.spans.empty()) << what;
    EXPECT_EQ(walk.spans.front().bottom, 0) << what;
    EXPECT_EQ(walk.spans.back().top, view.height) << what;
    for (size_t k = 1; k < walk.spans.size(); ++k) {
        EXPECT_EQ(walk.spans[k].bottom, walk.spans[k - 1].top) << what;
    }
}

TEST(RayWalkTest, ZeroDirectionComponentsOnAndOffGridLines) {
    const BakedCity city = lowBlocks();
    // Along each axis both ways, from eyes between grid lines, on a grid line (z = 8, x = 16: box edges
    // lie there too) and on a grid corner.
    const glm::dvec2 eyes[] = {{1.3, 9.1},   {1.3, 8.0},   {16.0, 9.1}, {16.0, 8.0},
                               {-2.0, -2.0}, {50.0, 50.0}, {24.0, 24.7}};
    const glm::dvec2 dirs[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const glm::dvec2& e : eyes) {
        for (const glm::dvec2& d : dirs) {
            expectWalkMatchesOracle(city, pose(e.x, 40, e.y, 0), d,
                                    "eye (" + std::to_string(e.x) + ", " + std::to_string(e.y) + ") dir (" +
                                        std::to_string(d.x) + ", " + std::to_string(d.y) + ")");
        }
    }
}

TEST(RayWalkTest, DiagonalsThroughGridCorners) {
    // 45 degrees from a grid corner: every crossing is a corner (tx == tz), stepped x first, then z.
    const BakedCity city = lowBlocks();
    for (const glm::dvec2& e : {glm::dvec2(0, 0), glm::dvec2(8, 0), glm::dvec2(4, 4), glm::dvec2(-2, 10)}) {
        for (const glm::dvec2& d :
             {glm::dvec2(1, 1), glm::dvec2(-1, 1), glm::dvec2(1, -1), glm::dvec2(-1, -1), glm::dvec2(1, 2)}) {
            expectWalkMatchesOracle(city, pose(e.x, 40, e.y, 0), d,
                                    "eye (" + std::to_string(e.x) + ", " + std::to_string(e.y) + ") dir (" +
                                        std::to_string(d.x) + ", " + std::to_string(d.y) + ")");
        }
    }
}

TEST(RayWalkTest, EyesOutsideTheGrid) {
    const BakedCity city = lowBlocks();
    std::mt19937 random(7);
    std::uniform_real_distribution<double> angle(0, 2 * M_PI);
    // West, east, south, north of the grid, beyond a corner, and on the extension of a grid line.
    for (const glm::dvec2& e : {glm::dvec2(-30, 20), glm::dvec2(80, 20), glm::dvec2(20, -30),
                                glm::dvec2(20, 90), glm::dvec2(-20, -20), glm::dvec2(-40, 8)}) {
        for (int k = 0; k < 24; ++k) {
            const double a = angle(random);
            expectWalkMatchesOracle(city, pose(e.x, 40, e.y, 0), {std::cos(a), std::sin(a)},
                                    "eye (" + std::to_string(e.x) + ", " + std::to_string(e.y) + ") angle " +
                                        std::to_string(a));
        }
        // Straight at the grid's centre, and straight away from it (no hit at all).
        const glm::dvec2 toCentre = glm::dvec2(24, 24) - e;
        expectWalkMatchesOracle(city, pose(e.x, 40, e.y, 0), toCentre, "towards the centre");
        expectWalkMatchesOracle(city, pose(e.x, 40, e.y, 0), -toCentre, "away from the centre");
        EXPECT_TRUE(RayWalker<float>(city, rayWalkView(pose(e.x, 40, e.y, 0), city.manifest.origin, {64, 48}))
                        .walk(glm::vec2(-toCentre))
                        .hits.empty());
    }
    // Along the grid's own edge lines, from outside.
    expectWalkMatchesOracle(city, pose(-10, 40, -2, 0), {1, 0}, "along the bottom edge");
    expectWalkMatchesOracle(city, pose(50, 40, 60, 0), {0, -1}, "along the right edge");
}

TEST(RayWalkTest, RandomRaysInsideTheGrid) {
    const BakedCity city = lowBlocks();
    std::mt19937 random(11);
    std::uniform_real_distribution<double> coordinate(-2, 50), angle(0, 2 * M_PI);
    std::uniform_int_distribution<int> line(-1, 25);
    for (int k = 0; k < 300; ++k) {
        glm::dvec2 e(coordinate(random), coordinate(random));
        if (k % 3 == 1) {
            e.x = 2.0 * line(random); // on a grid line
        }
        if (k % 3 == 2) {
            e = 2.0 * glm::dvec2(line(random), line(random)); // on a grid corner
        }
        const double a = angle(random);
        expectWalkMatchesOracle(city, pose(e.x, 40, e.y, 0), {std::cos(a), std::sin(a)},
                                "random ray " + std::to_string(k));
    }
}

TEST(RayWalkTest, CountsTheCellsARayCrosses) {
    const BakedCity city = lowBlocks(); // 26 x 26 cells of 2 m from (-2, -2)
    const Viewport view{64, 48};
    const auto cells = [&](glm::dvec2 eye, glm::dvec2 dir) {
        const RayWalker<float> walker(city,
                                      rayWalkView(pose(eye.x, 40, eye.y, 0), city.manifest.origin, view));
        return walker.walk(glm::vec2(dir)).counters.cellsVisited;
    };
    EXPECT_EQ(cells({-1, 9.1}, {1, 0}), 26u);  // one whole row
    EXPECT_EQ(cells({-1, 8.0}, {1, 0}), 26u);  // along a grid line: one row, not two
    EXPECT_EQ(cells({49, 8.0}, {-1, 0}), 26u); // backwards along it
    EXPECT_EQ(cells({48, 9.1}, {-1, 0}), 25u); // from a grid line backwards: starts behind the line
    EXPECT_EQ(cells({9.1, -1}, {0, 1}), 26u);
    EXPECT_EQ(cells({-2, -2}, {1, 1}), 51u);   // corner to corner: 26 diagonal cells and 25 zero-length ones
    EXPECT_EQ(cells({-10, 9.1}, {1, 0}), 26u); // from outside
    EXPECT_EQ(cells({-10, 9.1}, {-1, 0}), 0u); // looking away
}

TEST(RayWalkTest, SpansOfOneWallAreItsProjection) {
    // One wall 10 m ahead of the eye, 0..6 m high, with nothing behind it: ground up to its foot, wall up
    // to its top, sky above; the rows from the pinhole projection, computed here in double.
    const std::vector<Box> boxes = {{10, -5, 12, 5, 6.0f}, {10, -5, 12, 5, 6.0f, true}};
    for (const bool shop : {false, true}) {
        const BakedCity city = test::makeCity(test::boxWalls({boxes[shop ? 1 : 0]}), 2.0f);
        const Viewport view{90, 120};
        const double eyeY = 1.7;
        const RayWalker<float> walker(city, rayWalkView(pose(0, eyeY, 0.3, 0), city.manifest.origin, view));
        const RayWalkResult r = walker.walk(walker.columnRay(pose(0, eyeY, 0.3, 0), view.width / 2));
        const double tanHalf = std::tan(M_PI / 6);
        const double distance = 10.0; // along the view axis (pitch 0): the wall plane's distance
        const auto row = [&](double y) {
            return int(std::floor(0.5 * view.height * (1 + (y - eyeY) / distance / tanHalf) + 0.5));
        };
        ASSERT_EQ(r.spans.size(), 3u);
        EXPECT_EQ(r.spans[0].cls, uint32_t(CITY_CLASS_GROUND));
        EXPECT_EQ(r.spans[0].top, row(0.0));
        EXPECT_EQ(r.spans[1].cls, uint32_t(shop ? CITY_CLASS_SHOP : CITY_CLASS_WALL));
        EXPECT_EQ(r.spans[1].top, row(6.0));
        EXPECT_EQ(r.spans[2].cls, uint32_t(CITY_CLASS_SKY));
        EXPECT_EQ(r.horizonRow, view.height / 2);
    }
}

TEST(RayWalkTest, RoofSeenFromAboveBetweenFrontAndBackWalls) {
    // From 30 m up, the box's near wall top and far wall top bound its roof (the ceiling span).
    const BakedCity city = test::makeCity(test::boxWalls({{40, -5, 50, 5, 10.0f}}), 2.0f);
    const Viewport view{60, 200};
    const CameraPose p = pose(0, 30, 0, 0, -20);
    const RayWalker<double> walker(city, rayWalkViewDouble(p, city.manifest.origin, view));
    const RayWalkResult r = walker.walk({1.0, 0.0});
    ASSERT_EQ(r.spans.size(), 5u);
    const uint32_t classes[] = {CITY_CLASS_GROUND, CITY_CLASS_WALL, CITY_CLASS_CEILING, CITY_CLASS_GROUND,
                                CITY_CLASS_SKY};
    for (size_t k = 0; k < 5; ++k) {
        EXPECT_EQ(r.spans[k].cls, classes[k]) << k;
    }
    // Rows of points on the centre line through the pinhole camera, in double here.
    const double p0 = -20 * M_PI / 180, tanHalf = std::tan(M_PI / 6);
    const auto row = [&](double x, double y) {
        const double dx = x, dy = y - 30;
        const double forward = dx * std::cos(p0) + dy * std::sin(p0),
                     up = -dx * std::sin(p0) + dy * std::cos(p0);
        return int(std::floor(0.5 * view.height * (1 + up / forward / tanHalf) + 0.5));
    };
    EXPECT_EQ(r.spans[0].top, row(40, 0));
    EXPECT_EQ(r.spans[1].top, row(40, 10));
    EXPECT_EQ(r.spans[2].top, row(50, 10));
    EXPECT_EQ(r.spans[3].top, r.horizonRow);
}

TEST(RayWalkTest, FloatAndDoubleWalksAgreeOnASmallScene) {
    const BakedCity city = lowBlocks();
    const Viewport view{80, 60};
    const CameraPose p = pose(-5, 12, 3, 40, -20);
    const RayWalker<float> f(city, rayWalkView(p, city.manifest.origin, view));
    const RayWalker<double> d(city, rayWalkViewDouble(p, city.manifest.origin, view));
    int differing = 0;
    for (int column = 0; column < view.width; ++column) {
        const glm::vec2 ray = f.columnRay(p, column);
        const RayWalkResult a = f.walk(ray), b = d.walk(glm::dvec2(ray));
        differing += a.spans.size() != b.spans.size() ? 1 : 0;
        for (size_t k = 0; k < std::min(a.spans.size(), b.spans.size()); ++k) {
            differing += a.spans[k].top != b.spans[k].top || a.spans[k].cls != b.spans[k].cls ? 1 : 0;
        }
    }
    EXPECT_LE(differing, 1) << "metre-sized scenes leave float no room to differ";
}

} // namespace
} // namespace city
