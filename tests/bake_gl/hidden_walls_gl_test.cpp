// Hidden-wall removal leaves the image unchanged: the same scene baked with and without removal, rendered
// by the column renderer in the class view from street level and from above, pixel by pixel.
#include "city/bake.h"
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/render_target.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace city {
namespace {

// A closed box (4 walls as quads wound counter-clockwise seen from outside, roof, floor) as one building.
void addBox(InputScene& scene, double x0, double z0, double x1, double z1, double y0, double y1) {
    const uint32_t base = uint32_t(scene.vertices.size());
    const glm::dvec3 v[8] = {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1},
                             {x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}};
    scene.vertices.insert(scene.vertices.end(), v, v + 8);
    const uint32_t faces[6][4] = {{0, 4, 5, 1}, {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 4, 0}, {4, 7, 6, 5}, {0, 1, 2, 3}};
    for (const auto& f : faces) {
        InputFace face;
        face.firstCorner = uint32_t(scene.cornerVertex.size());
        face.cornerCount = 4;
        face.building = scene.buildingCount;
        for (uint32_t k : f) scene.cornerVertex.push_back(base + k);
        scene.faces.push_back(face);
    }
    ++scene.buildingCount;
}

// A street of row houses with party walls: equal tops (removed), a taller and a lower neighbour (kept), a
// neighbour shifted along the party line (cut to its exposed pieces), one against two neighbours, and a
// second row across the street.
InputScene partyWallStreet() {
    InputScene s;
    s.sourceName = "party_walls";
    addBox(s, 0, 0, 10, 12, 0, 15);
    addBox(s, 10, 0, 20, 12, 0, 15);  // same top as the first: their party wall goes
    addBox(s, 20, 0, 30, 12, 0, 21);  // taller
    addBox(s, 30, 0, 40, 12, 0, 9);   // lower
    addBox(s, 40, 0, 50, 12, 0, 9);   // same top as the lower one
    addBox(s, 50, 4, 60, 16, 0, 9);   // shifted 4 m back: partly shared with the previous
    addBox(s, 60, 0, 70, 6, 0, 12);   // two neighbours on one party wall
    addBox(s, 60, 6, 70, 12, 0, 12);
    addBox(s, 70, 0, 80, 12, 0, 12);
    addBox(s, 0, 30, 20, 42, 0, 18);  // across the street
    addBox(s, 20, 30, 35, 42, 0, 18);
    addBox(s, 35, 30, 50, 42, 0, 11);
    return s;
}

class HiddenWallsGl : public ::testing::Test {
protected:
    OffscreenContext context;

    ImageRGBA8 render(const BakedCity& city, const CameraPose& pose, int width, int height) {
        ColumnRenderer renderer(city);
        RenderTarget target(width, height);
        target.bind();
        renderer.render(pose, {width, height}, Shading::Classes, false);
        return target.readColor();
    }
};

CameraPose pose(double x, double y, double z, double yaw, double pitch) {
    CameraPose p;
    p.position = {x, y, z};
    p.yawDegrees = yaw;
    p.pitchDegrees = pitch;
    return p;
}

TEST_F(HiddenWallsGl, ClassViewIsUnchangedByRemovingHiddenWalls) {
    const InputScene scene = partyWallStreet();
    BakeOptions keep, remove;
    keep.hidden.enabled = false;
    keep.cellSize = remove.cellSize = 2.0; // the same grid for both
    BakeReport keptReport, removedReport;
    const BakedCity all = bakeScene(scene, keep, keptReport);
    const BakedCity fewer = bakeScene(scene, remove, removedReport);
    // By hand: 12 boxes, 48 walls. Removed whole (same top on both sides): x = 10 (15 m, 2 walls), x = 40
    // (9 m, 2), z = 6 between the two 12 m halves (2), x = 70 where both halves' +X walls face the 12 m
    // box's -X wall (3), x = 20 across the street (18 m, 2): 11. Kept: x = 20 (15 vs 21), x = 30 (21 vs 9),
    // x = 60 (9 vs 12), x = 35 (18 vs 11). Cut: x = 50, the 9 m box's +X wall (z 0..12) against the shifted
    // 9 m box's -X wall (z 4..16): they keep z 0..4 and z 12..16.
    EXPECT_EQ(all.manifest.segmentCount, 48u);
    EXPECT_EQ(removedReport.hidden.wallsRemoved, 2u + 2u + 2u + 3u + 2u);
    EXPECT_EQ(removedReport.hidden.wallsSplit, 2u);
    EXPECT_EQ(fewer.manifest.segmentCount, 48u - 11u);
    EXPECT_GT(removedReport.hidden.areaRemoved, 0.0);

    struct View {
        CameraPose pose;
        const char* what;
    };
    const View views[] = {
        {pose(-15, 1.7, 20, 0, 0), "street, along the row"},
        {pose(40, 1.7, 22, -90, 5), "street, facing the row"},
        {pose(40, 1.7, 22, 90, 5), "street, facing across"},
        {pose(-20, 40, -20, 30, -30), "above, corner"},
        {pose(35, 60, 6, 0, -60), "above the party walls, looking along"},
        {pose(35, 45, -25, 90, -45), "above, looking across the row"},
        {pose(90, 30, 40, 200, -25), "above, from the far end"},
        {pose(65, 14, 20, -100, -20), "just above the 12 m roofs"},
        {pose(55, 10, -10, 120, -10), "just above the 9 m roofs"},
    };
    for (const View& v : views) {
        const ImageRGBA8 a = render(all, v.pose, 320, 180);
        const ImageRGBA8 b = render(fewer, v.pose, 320, 180);
        ASSERT_EQ(a.width, b.width);
        ASSERT_EQ(a.height, b.height);
        size_t differ = 0, notSky = 0;
        for (int y = 0; y < a.height; ++y)
            for (int x = 0; x < a.width; ++x) {
                differ += a.rgb(x, y) != b.rgb(x, y);
                notSky += a.rgb(x, y) != 0x00FFFFu;
            }
        EXPECT_EQ(differ, 0u) << v.what;
        EXPECT_GT(notSky, size_t(a.width) * size_t(a.height) / 10) << v.what << ": the view must see the buildings";
    }
}

TEST_F(HiddenWallsGl, RemovingWallsWithDifferentTopsWouldShowInTheImage) {
    // The naive rule (any back-to-back pair goes, here: tops "equal" within 100 m) loses the lower roof's
    // edge and the taller wall above it; this is why removal needs the same top, and it shows that the
    // comparison above can fail.
    const InputScene scene = partyWallStreet();
    BakeOptions keep, naive;
    keep.hidden.enabled = false;
    naive.hidden.tolerance = 100.0;
    keep.cellSize = naive.cellSize = 2.0;
    BakeReport r1, r2;
    const BakedCity all = bakeScene(scene, keep, r1);
    const BakedCity fewer = bakeScene(scene, naive, r2);
    EXPECT_LT(fewer.manifest.segmentCount, 37u);
    const CameraPose above = pose(35, 45, -25, 90, -45);
    const ImageRGBA8 a = render(all, above, 320, 180), b = render(fewer, above, 320, 180);
    size_t differ = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) differ += a.rgb(x, y) != b.rgb(x, y);
    EXPECT_GT(differ, 0u);
}

} // namespace
} // namespace city
