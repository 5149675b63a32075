// Hidden-wall removal without a GPU: hand-built party walls with counts worked out by hand, and a
// brute-force check on a generated city that every removed piece of wall had an opposite-facing wall on
// the same line with the same top (so both faces look into the other building), and that every kept
// piece is a piece of an input wall.
#include "city/hidden_walls.h"
#include "city/scene_generator.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <vector>

namespace {

using city::Wall;
using glm::dvec2;

// Four outward walls of the box [x0, x1] x [z0, z1] from y0 to y1 (outward normal of p0 -> p1 is
// (-(z1 - z0), x1 - x0)).
void addBox(std::vector<Wall>& walls, double x0, double z0, double x1, double z1, double y0, double y1, uint32_t building) {
    const dvec2 c[4][2] = {{{x1, z0}, {x0, z0}}, {{x0, z1}, {x1, z1}}, {{x0, z0}, {x0, z1}}, {{x1, z1}, {x1, z0}}};
    for (const auto& e : c) {
        Wall w;
        w.p0 = e[0];
        w.p1 = e[1];
        w.ymin = y0;
        w.ymax = y1;
        w.building = building;
        w.sRepeat = glm::length(w.p1 - w.p0) / 3.0;
        walls.push_back(w);
    }
}

double area(const std::vector<Wall>& walls) {
    double a = 0;
    for (const Wall& w : walls) a += glm::length(w.p1 - w.p0) * (w.ymax - w.ymin);
    return a;
}

dvec2 dir(const Wall& w) { return glm::normalize(w.p1 - w.p0); }

// Is point p (on the ground) on wall w's segment, within tol of its line?
bool onWall(const Wall& w, dvec2 p, double tol) {
    const dvec2 t = dir(w), q = p - w.p0;
    const double along = glm::dot(q, t), across = std::abs(q.x * t.y - q.y * t.x);
    return across <= tol && along >= -tol && along <= glm::length(w.p1 - w.p0) + tol;
}

// Samples every input wall every `step` metres (midpoints of the pieces): a sample kept by an output wall of the
// same facing and heights is kept; otherwise it was removed and must have an opposite-facing input wall
// through it with the same top. Every output wall's samples lie on an input wall with the same facing.
void checkRemoval(const std::vector<Wall>& in, const std::vector<Wall>& out, double tol, double& removedArea,
                  double step = 0.05) {
    removedArea = 0;
    size_t bad = 0;
    for (const Wall& w : in) {
        const double len = glm::length(w.p1 - w.p0);
        const int n = std::max(1, int(len / step));
        for (int k = 0; k < n; ++k) {
            const dvec2 p = w.p0 + (w.p1 - w.p0) * ((k + 0.5) / n);
            bool kept = false;
            for (const Wall& o : out)
                kept |= glm::dot(dir(o), dir(w)) > 0.9999 && o.ymin == w.ymin && o.ymax == w.ymax && onWall(o, p, 1e-6);
            if (kept) continue;
            removedArea += len / n * (w.ymax - w.ymin);
            bool covered = false;
            for (const Wall& o : in)
                covered |= glm::dot(dir(o), dir(w)) < -0.999 && std::abs(o.ymax - w.ymax) <= tol &&
                           std::min(o.ymax, w.ymax) > std::max(o.ymin, w.ymin) && onWall(o, p, tol);
            bad += !covered;
        }
    }
    EXPECT_EQ(bad, 0u) << "removed samples without an opposite wall of the same top";
    size_t stray = 0;
    for (const Wall& o : out) {
        const dvec2 mid = 0.5 * (o.p0 + o.p1);
        bool from = false;
        for (const Wall& w : in)
            from |= glm::dot(dir(o), dir(w)) > 0.9999 && o.ymin == w.ymin && o.ymax == w.ymax && onWall(w, o.p0, 1e-9) &&
                    onWall(w, o.p1, 1e-9) && onWall(w, mid, 1e-9);
        stray += !from;
    }
    EXPECT_EQ(stray, 0u) << "output walls that are not pieces of input walls";
}

} // namespace

TEST(HiddenWalls, PartyWallOfEqualHeightIsRemovedOnBothSides) {
    std::vector<Wall> walls;
    addBox(walls, 0, 0, 10, 10, 0, 10, 0);
    addBox(walls, 10, 0, 20, 10, 0, 10, 1); // shares x = 10 from z = 0 to 10
    const std::vector<Wall> in = walls;
    const city::HiddenWallStats s = city::removeHiddenWalls(walls);
    EXPECT_EQ(s.wallsBefore, 8u);
    EXPECT_EQ(s.wallsAfter, 6u);
    EXPECT_EQ(s.wallsRemoved, 2u);
    EXPECT_EQ(s.wallsSplit, 0u);
    EXPECT_NEAR(s.areaRemoved, 200.0, 1e-9); // two 10 x 10 walls
    EXPECT_NEAR(area(in) - area(walls), s.areaRemoved, 1e-9);
    for (const Wall& w : walls) EXPECT_FALSE(w.p0.x == 10 && w.p1.x == 10);
    double removed = 0;
    checkRemoval(in, walls, 0.02, removed);
    EXPECT_NEAR(removed, 200.0, 1e-6);
}

TEST(HiddenWalls, DifferentTopsStay) {
    // The lower neighbour's back face draws its roof edge seen from across it: both stay.
    std::vector<Wall> walls;
    addBox(walls, 0, 0, 10, 10, 0, 10, 0);
    addBox(walls, 10, 0, 20, 10, 0, 6, 1);
    const city::HiddenWallStats s = city::removeHiddenWalls(walls);
    EXPECT_EQ(s.wallsAfter, 8u);
    EXPECT_EQ(s.areaRemoved, 0.0);
    // Tops 1 cm apart are the same top at the default 2 cm, not at 5 mm.
    std::vector<Wall> close;
    addBox(close, 0, 0, 10, 10, 0, 10, 0);
    addBox(close, 10, 0, 20, 10, 0, 10.01, 1);
    std::vector<Wall> strict = close;
    EXPECT_EQ(city::removeHiddenWalls(close).wallsAfter, 6u);
    city::HiddenWallOptions o;
    o.tolerance = 0.005;
    EXPECT_EQ(city::removeHiddenWalls(strict, o).wallsAfter, 8u);
}

TEST(HiddenWalls, DifferentBasesSameTopAreRemoved) {
    // The neighbour stands 2 m higher (sloping street): its wall is hidden down to its base, and the part
    // below faces the ground under it.
    std::vector<Wall> walls;
    addBox(walls, 0, 0, 10, 10, 0, 10, 0);
    addBox(walls, 10, 0, 20, 10, 2, 10, 1);
    const std::vector<Wall> in = walls;
    const city::HiddenWallStats s = city::removeHiddenWalls(walls);
    EXPECT_EQ(s.wallsAfter, 6u);
    EXPECT_NEAR(s.areaRemoved, 100.0 + 80.0, 1e-9);
    double removed = 0;
    checkRemoval(in, walls, 0.02, removed);
}

TEST(HiddenWalls, PartialOverlapKeepsTheExposedPieces) {
    // B is shifted 5 m along the party line: A's wall keeps z 0..5, B's keeps z 10..15.
    std::vector<Wall> walls;
    addBox(walls, 0, 0, 10, 10, 0, 10, 0);
    addBox(walls, 10, 5, 20, 15, 0, 10, 1);
    const std::vector<Wall> in = walls;
    const city::HiddenWallStats s = city::removeHiddenWalls(walls);
    EXPECT_EQ(s.wallsAfter, 8u);
    EXPECT_EQ(s.wallsSplit, 2u);
    EXPECT_EQ(s.piecesKept, 2u);
    EXPECT_NEAR(s.areaRemoved, 100.0, 1e-9); // 5 m x 10 m on each side
    // A's +X wall runs from (10, 10) to (10, 0): its exposed piece is (10, 5)-(10, 0), ending exactly at (10, 0).
    bool foundA = false, foundB = false;
    for (const Wall& w : walls) {
        foundA |= w.p0 == dvec2(10, 5) && w.p1 == dvec2(10, 0);
        foundB |= w.p0 == dvec2(10, 10) && w.p1 == dvec2(10, 15);
    }
    EXPECT_TRUE(foundA);
    EXPECT_TRUE(foundB);
    double removed = 0;
    checkRemoval(in, walls, 0.02, removed);
    EXPECT_NEAR(removed, 100.0, 1e-6);
}

TEST(HiddenWalls, OneWallAgainstTwoNeighbours) {
    // A's +X wall (z 0..10) faces B (z 0..5) and C (z 5..10), all 10 m high: all three go.
    std::vector<Wall> walls;
    addBox(walls, 0, 0, 10, 10, 0, 10, 0);
    addBox(walls, 10, 0, 20, 5, 0, 10, 1);
    addBox(walls, 10, 5, 20, 10, 0, 10, 2);
    const std::vector<Wall> in = walls;
    const city::HiddenWallStats s = city::removeHiddenWalls(walls);
    // B and C also share z = 5 (B's +Z wall and C's -Z wall), with the same top: those two go too.
    EXPECT_EQ(s.wallsBefore, 12u);
    EXPECT_EQ(s.wallsAfter, 7u);
    EXPECT_EQ(s.wallsRemoved, 5u);
    EXPECT_NEAR(s.areaRemoved, 100.0 + 50.0 + 50.0 + 100.0 + 100.0, 1e-9);
    double removed = 0;
    checkRemoval(in, walls, 0.02, removed);
}

TEST(HiddenWalls, StackedStoreysAndGableEnds) {
    // Two buildings each a shop storey (0..4) and an upper part (4..10) stacked on the same footprint:
    // all four party walls go (the uppers as facade tops of equal height, the shops as stacked below).
    std::vector<Wall> walls;
    addBox(walls, 0, 0, 10, 10, 0, 4, 0);
    addBox(walls, 0, 0, 10, 10, 4, 10, 0);
    addBox(walls, 10, 0, 20, 10, 0, 4, 1);
    addBox(walls, 10, 0, 20, 10, 4, 10, 1);
    const std::vector<Wall> in = walls;
    city::HiddenWallStats s = city::removeHiddenWalls(walls);
    EXPECT_EQ(s.wallsRemoved, 4u);
    EXPECT_NEAR(s.areaRemoved, 2 * 10.0 * 10.0, 1e-9);
    double removed = 0;
    checkRemoval(in, walls, 0.02, removed);
    // Uppers of different heights (10 and 16): the shops still go, the uppers stay.
    std::vector<Wall> diff;
    addBox(diff, 0, 0, 10, 10, 0, 4, 0);
    addBox(diff, 0, 0, 10, 10, 4, 10, 0);
    addBox(diff, 10, 0, 20, 10, 0, 4, 1);
    addBox(diff, 10, 0, 20, 10, 4, 16, 1);
    s = city::removeHiddenWalls(diff);
    EXPECT_EQ(s.wallsRemoved, 2u);
    for (const Wall& w : diff) EXPECT_FALSE(w.p0.x == 10 && w.p1.x == 10 && w.ymax == 4.0);
    // A neighbour only a shop storey high: the first building's shop wall goes (its upper part stands
    // above it), the neighbour's stays: from above the low neighbour its back face is its roof's edge.
    std::vector<Wall> low;
    addBox(low, 0, 0, 10, 10, 0, 4, 0);
    addBox(low, 0, 0, 10, 10, 4, 10, 0);
    addBox(low, 10, 0, 20, 10, 0, 4, 1);
    s = city::removeHiddenWalls(low);
    EXPECT_EQ(s.wallsRemoved, 1u);
    bool neighbourKept = false;
    for (const Wall& w : low) neighbourKept |= w.building == 1 && w.p0.x == 10 && w.p1.x == 10;
    EXPECT_TRUE(neighbourKept);
    // Party walls above the building's lowest facade (a gable strip over 6 m eaves) stay.
    std::vector<Wall> gable;
    addBox(gable, 0, 0, 10, 10, 0, 6, 0);
    addBox(gable, 10, 0, 20, 10, 0, 6, 1);
    for (Wall& w : gable)
        if (w.p0.x == 10 && w.p1.x == 10) w.ymax = 8; // the gable strips on the party line
    EXPECT_EQ(city::removeHiddenWalls(gable).wallsRemoved, 0u);
}

TEST(HiddenWalls, DisabledAndSameFacingCopiesStay) {
    std::vector<Wall> walls;
    addBox(walls, 0, 0, 10, 10, 0, 10, 0);
    addBox(walls, 10, 0, 20, 10, 0, 10, 1);
    city::HiddenWallOptions off;
    off.enabled = false;
    EXPECT_EQ(city::removeHiddenWalls(walls, off).wallsAfter, 8u);
    // Two walls on one line facing the same way are not back to back.
    std::vector<Wall> same;
    addBox(same, 0, 0, 10, 10, 0, 10, 0);
    same.push_back(same[3]);
    EXPECT_EQ(city::removeHiddenWalls(same).wallsAfter, 5u);
}

TEST(HiddenWalls, ManyWallsOnOneLineStayLinear) {
    // Overlapping walls on one line, alternating facing (junk): at most 64 open walls of a facing are paired
    // with each new one, so the work grows linearly. Counted in pairs tested, not seconds: a clock fails on
    // a loaded machine, the count only on quadratic behaviour (all pairs: n^2 / 4, 2.5 10^7 at 10000 walls).
    const auto pairsFor = [](int n) {
        std::vector<Wall> walls;
        for (int k = 0; k < n; ++k) {
            Wall w;
            w.p0 = k % 2 ? dvec2(100 + k * 1e-3, 0) : dvec2(k * 1e-3, 0);
            w.p1 = k % 2 ? dvec2(k * 1e-3, 0) : dvec2(100 + k * 1e-3, 0);
            w.ymax = 10;
            w.building = uint32_t(k);
            walls.push_back(w);
        }
        const city::HiddenWallStats s = city::removeHiddenWalls(walls);
        EXPECT_EQ(s.wallsBefore, uint64_t(n));
        return s.pairsTested;
    };
    const uint64_t pairs = pairsFor(10000), doubled = pairsFor(20000);
    EXPECT_GT(pairs, 0u);
    EXPECT_LE(pairs, 64u * 10000u);
    EXPECT_LE(doubled, 2 * pairs + 64u * 64u); // twice the walls: twice the work (plus the sweep's start)
}

TEST(HiddenWalls, GeneratedCityRemovesOnlyHiddenParts) {
    city::SceneSpec spec;
    spec.kind = city::SceneKind::City;
    spec.blocks = 2;
    spec.seed = 3;
    const city::InputScene scene = city::generateScene(spec);
    city::ExtractResult r = city::extractWalls(scene);
    const std::vector<Wall> in = r.walls;
    const city::HiddenWallStats s = city::removeHiddenWalls(r.walls);
    std::printf("[city] %llu walls -> %llu (%llu removed, %llu split), %.0f m2, %llu segment bytes saved\n",
                (unsigned long long)s.wallsBefore, (unsigned long long)s.wallsAfter, (unsigned long long)s.wallsRemoved,
                (unsigned long long)s.wallsSplit, s.areaRemoved, (unsigned long long)s.segmentBytesSaved);
    EXPECT_LT(s.wallsAfter, s.wallsBefore); // Eixample lots share party walls
    EXPECT_NEAR(area(in) - area(r.walls), s.areaRemoved, 1e-6 * area(in));
    double removed = 0;
    checkRemoval(in, r.walls, 0.02, removed, 0.5);
    EXPECT_NEAR(removed, s.areaRemoved, 1e-2 * s.areaRemoved + 1.0); // sampled every 0.5 m
}
