// The column renderer against the reference on baked scenes with terrain (format v2): both draw the
// baked height field as the ground, the reference as triangles (ReferenceScene::terrain, filled by
// referenceSceneFromBaked), the column renderer as its ray walks the grid. The walls are those baked,
// extended down to the lowest ground: the column renderer continues a facade whose foot floats above
// the terrain (within the bake's terrain tolerance) down to the terrain, and the terrain in front hides
// what reaches below it. (Boxes stack no walls, so nothing overlaps.) The roofs are the input's up-facing
// faces. Pitch 0, where the column renderer is exact.
//
// Set CITY_TEST_ARTIFACTS=folder to save every compared pair as <test>.png (column, reference, diff).
#include "city/bake.h"
#include "city/column_renderer.h"
#include "city/image_compare.h"
#include "city/input_readers.h"
#include "city/reference_renderer.h"
#include "city/render_target.h"

#include "gl_fixture.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

namespace city::test {
namespace {

constexpr Viewport kView{321, 181};

struct Scenario {
    InputScene input;
    BakeReport report;
    BakedCity baked;
    ReferenceScene reference;
};

Scenario bakeWithTerrain(InputScene input) {
    Scenario s;
    s.input = std::move(input);
    s.baked = bakeScene(s.input, BakeOptions{}, s.report);
    s.reference = referenceSceneFromBaked(s.baked);
    for (Segment& w : s.reference.walls)
        w.ymin = std::min(w.ymin, s.baked.manifest.groundHeight);
    s.reference.roofs = upFacingPolygons(s.input, s.baked.manifest.origin);
    return s;
}

ImageComparison renderBoth(const Scenario& s, const CameraPose& pose, const std::string& name) {
    RenderTarget target(kView.width, kView.height);
    ImageRGBA8 column, reference;
    uint64_t fragments = 0;
    {
        ColumnRenderer renderer(s.baked);
        target.bind();
        renderer.render(pose, kView, Shading::Classes, true);
        column = target.readColor();
        fragments = target.countFragments();
    }
    {
        ReferenceRenderer renderer(s.reference);
        target.bind();
        renderer.render(pose, kView);
        reference = target.readColor();
    }
    const ImageComparison c = compareClassImages(column, reference);
    if (const auto dir = artifactDir())
        writeComparisonPng(column, reference, *dir / ("TerrainRender." + name + ".png"));
    std::printf("[ terrain  ] %s: %s\n", name.c_str(), describe(c).c_str());
    EXPECT_EQ(fragments, uint64_t(kView.width) * uint64_t(kView.height)) << "fragments per pixel is not 1";
    EXPECT_EQ(c.unclassifiedTest, 0u) << describe(c);
    EXPECT_EQ(c.unclassifiedReference, 0u) << describe(c);
    return c;
}

double slope(double x) { return 0.08 * x; } // 8% uphill along +X

// Two rows of boxes along a street (z in [-6, 6]) climbing +X, each standing on the slope at its
// downhill face (its uphill walls' feet are buried up to 1 m, as on a real hillside).
const Scenario& slopingStreet() {
    static const Scenario s = [] {
        std::vector<Box> boxes;
        for (int i = 0; i < 8; ++i) {
            const double x = 20.0 * i, y = slope(x), h = 8.0 + 3.0 * double(i % 4);
            boxes.push_back({x, 6, x + 12, 18, y, y + h});
            boxes.push_back({x, -18, x + 12, -6, y, y + h + 4});
        }
        return bakeWithTerrain(boxScene(boxes));
    }();
    return s;
}

TEST_F(GlTest, TerrainSlopingStreetMatchesReference) {
    const Scenario& s = slopingStreet();
    ASSERT_GT(s.baked.manifest.terrain.samplesX * s.baked.manifest.terrain.samplesZ, 1u) << "the bake fitted no terrain";
    ASSERT_FALSE(s.reference.terrainHeights.empty());
    // The street climbs 12.8 m over the scene. With the reference's ground a flat plane at the lowest
    // wall bottom these views differ on 1.4-26 % of the pixels, mostly see-through; with the terrain,
    // measured 0.005-0.55 %, all 1-pixel edges (the horizon row of a 181-row view lies exactly on a pixel
    // centre: a tie the two renderers break differently). Before the column renderer marched the terrain
    // beyond the grid, "across" had 49 interior pixels where the street climbs past the grid's end.
    const struct {
        const char* name;
        CameraPose pose;
    } cameras[] = {
        {"uphill", {{-10, slope(0) + 1.7, 0}, 0, 0}},
        {"downhill", {{160, slope(160) + 1.7, 0}, 180, 0}},
        {"across", {{70, slope(70) + 1.7, 0}, 60, 0}},
        {"above", {{-30, 40, -40}, 35, 0}},
    };
    for (const auto& camera : cameras) {
        SCOPED_TRACE(camera.name);
        const ImageComparison c = renderBoth(s, camera.pose, camera.name);
        EXPECT_LE(c.interiorFraction(), 0.0002) << describe(c);
        EXPECT_LE(double(c.differing) / double(c.pixels), 0.01) << describe(c);
        EXPECT_EQ(c.seeThrough, 0u) << describe(c);
    }
}

// The Linz tile (its ground slopes ~25 m across), baked with its fitted terrain: what citybench's
// "mismatch vs modelled" measures. Walls as baked, floating where the input puts them (a facade
// stacked on a shop must not be extended down into it), roofs the baked roof triangles (sloped ones too). Beyond the
// grid the column renderer marches the terrain (clamped beyond its samples, as the format defines);
// before it did, it showed sky above the grid's last ground: 2.6 and 4.0 % interior on linz_2 and
// linz_3, now 0.20-0.26 % on every view (roof and wall details that are not terrain).
TEST_F(GlTest, TerrainLinzTileMatchesReference) {
    static const Scenario s = [] {
        Scenario l = bakeWithTerrain(readObj(std::filesystem::path(CITY_SHARED_DIR) / "data/linz/linz_a_00_10.obj"));
        l.reference = referenceSceneFromBaked(l.baked); // its roofs: the baked roof triangles (format v3)
        return l;
    }();
    ASSERT_FALSE(s.reference.terrainHeights.empty()) << "the Linz tile baked without terrain";
    std::printf("[ terrain  ] Linz terrain %ux%u samples of %.1f m; reference %llu triangles\n", s.baked.manifest.terrain.samplesX,
                s.baked.manifest.terrain.samplesZ, double(s.baked.manifest.terrain.cellSize),
                static_cast<unsigned long long>(ReferenceRenderer(s.reference).triangleCount()));
    // render_test's Linz cameras, at heights above the terrain under them (they stand 6 m above the
    // lowest wall bottom there, which is below the terrain west of the tile).
    const Manifest& m = s.baked.manifest;
    const auto above = [&](double x, double z, double height, double yaw) {
        const double ground = terrainHeightAt(m.terrain, s.baked.terrain, x - m.origin[0], z - m.origin[2]);
        return CameraPose{{x, m.origin[1] + ground + height, z}, yaw, 0};
    };
    const CameraPose cameras[] = {
        above(444100, 5350760, 6, 0),   // west of the tile, looking east into it
        above(444090, 5350650, 44, 35), // above the roofs, south-west, looking in
        above(444227, 5350900, 6, 270), // north of the tile looking south
        above(444227, 5350900, 1.7, 300),
        // citybench's street pose looking into the hillside, level and looking up: the terrain's 2 m
        // samples lie under 5.5 m cells, and with the ground sampled at each cell's end only the crests
        // between were cut off (1.37 % and 4.87 % differing against this reference; 0.02 % once the
        // march crosses every line of samples in the cell).
        above(444258.943, 5350765.878, 1.7, 202.5),
        [&] {
            CameraPose p = above(444258.943, 5350765.878, 1.7, 202.5);
            p.pitchDegrees = 30;
            return p;
        }(),
    };
    int k = 0;
    for (const CameraPose& pose : cameras) {
        std::printf("[ terrain  ] linz_%d: eye %.1f m above the terrain, %.1f m above the lowest ground\n", k,
                    pose.position.y - m.origin[1] -
                        terrainHeightAt(m.terrain, s.baked.terrain, pose.position.x - m.origin[0], pose.position.z - m.origin[2]),
                    pose.position.y - m.origin[1] - m.groundHeight);
        const ImageComparison c = renderBoth(s, pose, "linz_" + std::to_string(k++));
        EXPECT_LE(c.interiorFraction(), 0.005) << describe(c);
        EXPECT_LE(double(c.seeThrough), 0.001 * double(c.pixels)) << describe(c);
    }
}

} // namespace
} // namespace city::test
