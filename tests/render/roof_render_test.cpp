// Roofs as the input has them (format v3): the column renderer's class view against a depth-buffered
// rasterization of the ORIGINAL input mesh (MeshRenderer: every face, gables and sloped roofs included),
// not against our own model of it. A generated block of gabled houses on flat ground, seen from the
// street and from above. The same frames with the thesis' flat lids (ColumnRendererOptions::roofs off)
// must be clearly worse, so the comparison can fail where roofs are missing.
//
// Set CITY_TEST_ARTIFACTS=folder to save every compared pair as <test>.png (column, mesh, diff).
#include "city/bake.h"
#include "city/column_renderer.h"
#include "city/image_compare.h"
#include "city/mesh_renderer.h"
#include "city/render_target.h"
#include "city/scene_generator.h"

#include "../common/box_scene.h"
#include "gl_fixture.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace city::test {
namespace {

constexpr Viewport kView{320, 180};

struct BakedInput { // an input scene and its bake
    InputScene input;
    BakeReport report;
    BakedCity baked;
};

// 4 x 4 houses of 20 m with 10 m streets, every one gabled (ridge 2-5 m above 8-20 m eaves), with
// floors facing down (which must not become roofs).
const BakedInput& gabledBlock() {
    static const BakedInput s = [] {
        SceneSpec spec;
        spec.kind = SceneKind::Boxes;
        spec.boxesX = spec.boxesZ = 4;
        spec.boxSize = 20;
        spec.streetWidth = 10;
        spec.minHeight = 8;
        spec.maxHeight = 20;
        spec.gableShare = 1.0;
        spec.floors = true;
        BakedInput b;
        b.input = generateScene(spec);
        b.baked = bakeScene(b.input, BakeOptions{}, b.report);
        return b;
    }();
    return s;
}

ImageRGBA8 renderColumn(const BakedCity& baked, const CameraPose& pose, bool roofs) {
    ColumnRendererOptions options;
    options.roofs = roofs;
    ColumnRenderer renderer(baked, options);
    RenderTarget target(kView.width, kView.height);
    target.bind();
    renderer.render(pose, kView, Shading::Classes, true);
    EXPECT_EQ(target.countFragments(), uint64_t(kView.width) * uint64_t(kView.height)) << "fragments per pixel is not 1";
    return target.readColor();
}

ImageRGBA8 renderMesh(const BakedInput& s, const CameraPose& pose) {
    MeshRendererOptions o;
    o.origin = s.baked.manifest.origin;
    o.groundHeight = s.baked.manifest.groundHeight;
    MeshRenderer mesh(o);
    std::vector<glm::dvec3> corners;
    for (const InputFace& f : s.input.faces) {
        corners.clear();
        for (uint32_t k = 0; k < f.cornerCount; ++k)
            corners.push_back(s.input.corner(f, k));
        mesh.addPolygon(corners);
    }
    RenderTarget target(kView.width, kView.height);
    target.bind();
    mesh.render(pose, kView);
    return target.readColor();
}

struct Pair {
    ImageComparison roofs, flat;
};

Pair compare(const BakedInput& s, const CameraPose& pose, const std::string& name) {
    const ImageRGBA8 mesh = renderMesh(s, pose);
    const ImageRGBA8 withRoofs = renderColumn(s.baked, pose, true);
    const ImageRGBA8 flat = renderColumn(s.baked, pose, false);
    Pair p{compareClassImages(withRoofs, mesh), compareClassImages(flat, mesh)};
    if (const auto dir = artifactDir()) {
        writeComparisonPng(withRoofs, mesh, *dir / ("RoofRender." + name + ".png"));
        writeComparisonPng(flat, mesh, *dir / ("RoofRender." + name + ".flat.png"));
    }
    std::printf("[ roofs    ] %s: roofs %s\n[ roofs    ] %s: flat  %s\n", name.c_str(), describe(p.roofs).c_str(),
                name.c_str(), describe(p.flat).c_str());
    return p;
}

TEST_F(GlTest, RoofBakeKeepsSlopesAndDropsFloors) {
    const BakedInput& s = gabledBlock();
    // 16 houses: two slopes each, as the generator writes them (triangles), and 16 floors facing down.
    EXPECT_EQ(s.report.roofFaces[size_t(RoofFaceFate::Downward)], 16u);
    EXPECT_GE(s.report.roofFaces[size_t(RoofFaceFate::Roof)], 32u);
    EXPECT_EQ(s.baked.manifest.roofCount, s.report.roofTriangles);
    // Seen from above the roofs cover the footprints: 16 x 20 x 20 m.
    EXPECT_NEAR(s.report.roofPlanArea, 16 * 400.0, 1.0);
    EXPECT_GT(s.baked.manifest.tallestWall, 20.0f); // a ridge above the highest eave
}

TEST_F(GlTest, RoofsMatchTheOriginalMeshFromTheStreetAndFromAbove) {
    // Boxes start at (0, 0) in x and z: streets run along x = 25, 55, 85 and z = 25, 55, 85.
    const struct {
        const char* name;
        CameraPose pose;
        bool fromAbove; // the flat lids must be clearly wrong here (the gables are seen from above)
    } cameras[] = {
        {"street", {{-15, 1.7, 25}, 0, 5}, false},
        {"street_up", {{25, 1.7, -10}, 90, 15}, false},
        {"fly_25", {{-15, 40, 55}, 0, -25}, true},
        // Steeper from above, the gable walls' sloped tops (format v5) already trace each roof's outline and
        // the flat lids differ from the mesh little more than the roofs do (measured 0.39 / 0.33 %, 0.74 /
        // 0.74 %; 1.1-2.2 % with stepped gables): the lids are clearly wrong only at -25.
        {"fly_45", {{10, 60, 40}, 20, -45}, false},
        {"down_60", {{40, 70, 40}, 45, -60}, false},
    };
    for (const auto& c : cameras) {
        const Pair p = compare(gabledBlock(), c.pose, c.name);
        EXPECT_LE(p.roofs.interiorFraction(), 0.005) << c.name << ": " << describe(p.roofs);
        EXPECT_LE(p.roofs.seeThrough, p.flat.seeThrough) << c.name << ": " << describe(p.roofs);
        // Without roofs the column shows flat lids at eave height where the mesh shows slopes: at -25,
        // 1.11 % differing against 0.20 % with roofs.
        if (c.fromAbove) {
            EXPECT_GT(double(p.flat.differing), 1.3 * double(p.roofs.differing)) << c.name << ": " << describe(p.flat);
        }
    }
}

// A closed box whose flat roof reaches `overhang` metres beyond its walls on every side (eaves).
void addEavedBox(InputScene& scene, double x0, double z0, double x1, double z1, double height, double overhang) {
    addBox(scene, x0, z0, x1, z1, 0, height);
    InputFace& roof = scene.faces[scene.faces.size() - 2]; // addBox: walls, roof, floor
    const glm::dvec3 corners[4] = {{x0 - overhang, height, z0 - overhang}, {x0 - overhang, height, z1 + overhang},
                                   {x1 + overhang, height, z1 + overhang}, {x1 + overhang, height, z0 - overhang}};
    for (uint32_t k = 0; k < 4; ++k) {
        scene.cornerVertex[roof.firstCorner + k] = uint32_t(scene.vertices.size());
        scene.vertices.push_back(corners[k]);
    }
}

TEST_F(GlTest, AnEaveSeenFromBelowPaintsNoRoofOverWhatLiesBeyondIt) {
    // Rays passing beside a tall house, under its 1 m eave but not through its walls, then reach a low
    // house far behind whose own eave (seen from above) waits for its wall. The two waiting roof pieces
    // were once joined into one, which painted roof from the far eave up to the near one (whole Linz:
    // blocks of roof beside a building in the street view).
    BakedInput s;
    addEavedBox(s.input, 0, 0, 10, 10, 20, 1.0);
    addEavedBox(s.input, 20, 60, 35, 70, 1.0, 0.3);
    s.baked = bakeScene(s.input, BakeOptions{}, s.report);
    const CameraPose pose{{5, 1.7, -20}, 90, 10};
    const Pair p = compare(s, pose, "eave_from_below");
    // The eave's underside is not drawn (a few rows beside the house): well under 0.5 %; the joined roof
    // covered about 100 rows of 10 columns (1.7 %).
    EXPECT_LE(p.roofs.interiorFraction(), 0.005) << describe(p.roofs);
}

// A 40 m flat roof over 2 m cells, seen from above: a ray crosses it in some twenty cells, and it is one
// hit, met in the first cell where the ray is over it and drawn to its far edge (once it was a piece in
// every cell: twenty hits a ray). The picture is the mesh's.
TEST_F(GlTest, ARoofOverManyCellsIsOneHitARay) {
    BakedInput s;
    addBox(s.input, 0, 0, 40, 40, 0, 12);
    BakeOptions bake;
    bake.cellSize = 2.0f;
    s.baked = bakeScene(s.input, bake, s.report);
    const CameraPose pose{{20, 60, -25}, 90, -50};
    uint64_t hits[2] = {0, 0}, rays = 0;
    for (bool roofs : {true, false}) {
        ColumnRendererOptions options;
        options.roofs = roofs;
        options.gpuCounters = true;
        ColumnRenderer renderer(s.baked, options);
        RenderTarget target(kView.width, kView.height);
        target.bind();
        const FrameStats stats = renderer.render(pose, kView, Shading::Classes, true);
        ASSERT_TRUE(stats.counters.valid);
        hits[roofs ? 0 : 1] = stats.counters.hitsAccepted;
        rays = stats.counters.rays;
    }
    std::printf("[ counters ] hits a ray: %.2f with the roof, %.2f with the flat lid\n", double(hits[0]) / double(rays),
                double(hits[1]) / double(rays));
    EXPECT_LE(double(hits[0]), double(hits[1]) + 1.5 * double(rays));
    const Pair p = compare(s, pose, "roof_over_many_cells");
    EXPECT_LE(p.roofs.interiorFraction(), 0.005) << describe(p.roofs);
}

// Eaved houses seen from above: each roof's near edge projects above the ground in front of it, so the
// roof waits for the wall under its eave to rise past that edge. A walk paused between cells (a small
// loop budget, a small GS window) must resume with the waiting roof: once it was not part of the saved
// state, and a pause there drew the wall or the ground where the roof is.
TEST_F(GlTest, AWaitingRoofSurvivesAPausedWalk) {
    BakedInput s;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 3; ++j)
            addEavedBox(s.input, 14.0 * i, 40 + 14.0 * j, 14.0 * i + 8, 48 + 14.0 * j, 4.0 + 3.0 * ((i + j) % 3), 1.2);
    BakeOptions bake;
    bake.cellSize = 1.0f; // the eave and the wall under it in different cells
    s.baked = bakeScene(s.input, bake, s.report);
    const CameraPose pose{{25, 30, 10}, 90, -35};
    for (const Pipeline pipeline : {Pipeline::Geometry, Pipeline::Compute}) {
        ColumnRendererOptions whole;
        whole.pipeline = pipeline;
        whole.iterationBudget = -1;
        ColumnRendererOptions paused = whole;
        paused.iterationBudget = 24;
        paused.spansPerPass = pipeline == Pipeline::Geometry ? 3 : 0;
        ColumnRenderer a(s.baked, whole), b(s.baked, paused);
        RenderTarget ta(kView.width, kView.height), tb(kView.width, kView.height);
        ta.bind();
        const FrameStats sa = a.render(pose, kView, Shading::Classes, false);
        const ImageRGBA8 ia = ta.readColor();
        tb.bind();
        const FrameStats sb = b.render(pose, kView, Shading::Classes, false);
        const ImageRGBA8 ib = tb.readColor();
        const char* what = pipeline == Pipeline::Geometry ? "geometry" : "compute";
        EXPECT_GT(sb.passes, sa.passes + 5) << what << ": the small budget must pause walks";
        int roofPixels = 0;
        for (int y = 0; y < kView.height; ++y)
            for (int x = 0; x < kView.width; ++x)
                roofPixels += ia.rgb(x, y) == CITY_COLOR_CEILING ? 1 : 0; // roofs and lids
        EXPECT_GT(roofPixels, 2000) << what << ": the roofs are in view";
        EXPECT_EQ(compareClassImages(ib, ia).differing, 0u) << what;
        EXPECT_EQ(tb.readDepth(), ta.readDepth()) << what;
    }
}

// A building open toward the eye, as the input has it (no wall on that side and no floor: a part whose
// neighbour the input left out, like one of the Rotterdam sample's), seen from above: the rays entering
// through the open side meet its back wall first. Its ceiling once ran from lastPoint, which painted roof
// down the whole column below the building (the Rotterdam fly-over: a streak to the bottom of the screen).
TEST_F(GlTest, ABuildingOpenTowardTheEyePaintsNoRoofBelowItFromAbove) {
    BakedInput s;
    addBox(s.input, 0, 40, 10, 50, 0, 10);
    // addBox writes the walls z = z0, x = x1, z = z1, x = x0, then the roof and the floor.
    s.input.faces.erase(s.input.faces.begin() + 5);
    s.input.faces.erase(s.input.faces.begin());
    s.baked = bakeScene(s.input, BakeOptions{}, s.report);
    const CameraPose pose{{5, 25, 0}, 90, -25}; // south of the open side, looking north and down
    const ImageRGBA8 mesh = renderMesh(s, pose);
    for (bool roofs : {true, false}) {
        const ImageRGBA8 column = renderColumn(s.baked, pose, roofs);
        if (const auto dir = artifactDir())
            writeComparisonPng(column, mesh, *dir / (std::string("RoofRender.open_side") + (roofs ? "" : ".flat") + ".png"));
        // Roof pixels of the column renderer more than a pixel below the mesh's lowest building pixel of
        // their column (rows count from the top).
        int below = 0, buildingPixels = 0;
        for (int x = 0; x < kView.width; ++x) {
            int lowest = -1;
            for (int y = 0; y < kView.height; ++y)
                if (mesh.rgb(x, y) != CITY_COLOR_GROUND && mesh.rgb(x, y) != CITY_COLOR_SKY) {
                    lowest = y;
                    ++buildingPixels;
                }
            for (int y = lowest + 2; y < kView.height; ++y)
                below += column.rgb(x, y) == CITY_COLOR_CEILING ? 1 : 0;
        }
        EXPECT_GT(buildingPixels, 500) << "the building is in view";
        EXPECT_EQ(below, 0) << (roofs ? "with roofs" : "flat lids");
    }
}

} // namespace
} // namespace city::test
