// Hidden-wall removal leaves the image unchanged: the same scene baked with and without removal, rendered
// by the column renderer in the class view from street level and from above, pixel by pixel. The only
// pixels allowed to change are ones where the image without the hidden walls agrees with the depth-buffered
// reference rendering of the true scene (the column renderer's corner rule can show a one-pixel sliver of
// a party wall's end where it meets the facade; removing the wall removes the artefact, never adds one).
#include "city/bake.h"
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/reference_renderer.h"
#include "city/render_target.h"

#include "../common/box_scene.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <string>
#include <vector>

namespace city {
namespace {

using test::addBox;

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

// A gabled house: 10 m along x from x0, 8 m deep, eaves at 6 m, ridge (along x, at z = 4) at 9 m. Its two
// gable ends are pentagons in the planes x = x0 and x = x0 + 10; all faces wound outwards.
void addGabledHouse(InputScene& scene, double x0) {
    const uint32_t base = uint32_t(scene.vertices.size());
    const glm::dvec3 v[10] = {{x0, 0, 0},      {x0 + 10, 0, 0}, {x0 + 10, 0, 8}, {x0, 0, 8},     {x0, 6, 0},
                              {x0 + 10, 6, 0}, {x0 + 10, 6, 8}, {x0, 6, 8},     {x0, 9, 4},     {x0 + 10, 9, 4}};
    scene.vertices.insert(scene.vertices.end(), v, v + 10);
    const std::vector<std::vector<uint32_t>> faces = {
        {0, 4, 5, 1}, {1, 5, 9, 6, 2}, {2, 6, 7, 3}, {3, 7, 8, 4, 0}, // walls: -Z, +X gable, +Z, -X gable
        {4, 8, 9, 5}, {6, 9, 8, 7},                                   // roof slopes
        {0, 1, 2, 3}};                                                // floor
    for (const auto& f : faces) {
        InputFace face;
        face.firstCorner = uint32_t(scene.cornerVertex.size());
        face.cornerCount = uint32_t(f.size());
        face.building = scene.buildingCount;
        for (uint32_t k : f) scene.cornerVertex.push_back(base + k);
        scene.faces.push_back(face);
    }
    ++scene.buildingCount;
}

class HiddenWallsGl : public ::testing::Test {
protected:
    OffscreenContext context;

    // The reference: every wall of the full bake, and the boxes' roofs from the input's up-facing faces.
    ImageRGBA8 reference(const BakedCity& city, const InputScene& scene, const CameraPose& pose, int width, int height) {
        ReferenceScene ref = referenceSceneFromBaked(city);
        for (const InputFace& f : scene.faces) {
            std::vector<glm::vec3> poly;
            for (uint32_t k = 0; k < f.cornerCount; ++k) {
                const glm::dvec3 p = scene.corner(f, k);
                poly.push_back(glm::vec3(float(p.x - city.manifest.origin[0]), float(p.y - city.manifest.origin[1]),
                                         float(p.z - city.manifest.origin[2])));
            }
            const glm::vec3 n = glm::cross(poly[1] - poly[0], poly[2] - poly[0]);
            if (n.y > 0.5f * glm::length(n)) ref.roofs.push_back(poly); // flat roofs (up-facing)
        }
        ReferenceRenderer renderer(ref);
        RenderTarget target(width, height);
        target.bind();
        renderer.render(pose, {width, height});
        return target.readColor();
    }

    // Pixels where removal changed the column renderer's image and did not bring it to the reference.
    size_t worse(const ImageRGBA8& all, const ImageRGBA8& fewer, const ImageRGBA8& ref, size_t& changed) {
        size_t bad = 0;
        changed = 0;
        for (int y = 0; y < all.height; ++y)
            for (int x = 0; x < all.width; ++x)
                if (all.rgb(x, y) != fewer.rgb(x, y)) {
                    ++changed;
                    bad += fewer.rgb(x, y) != ref.rgb(x, y);
                }
        return bad;
    }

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
        size_t notSky = 0, changed = 0;
        for (int y = 0; y < a.height; ++y)
            for (int x = 0; x < a.width; ++x) notSky += a.rgb(x, y) != 0x00FFFFu;
        const size_t bad = worse(a, b, reference(all, scene, v.pose, 320, 180), changed);
        EXPECT_EQ(bad, 0u) << v.what << ": " << changed << " pixels changed";
        EXPECT_LE(changed, size_t(a.height)) << v.what; // at most a column's worth of artefacts fixed
        EXPECT_GT(notSky, size_t(a.width) * size_t(a.height) / 10) << v.what << ": the view must see the buildings";
    }
}

TEST_F(HiddenWallsGl, StackedStoreysKeepTheImage) {
    // Buildings of a shop storey (0..4 m) with an upper part stacked on the same footprint, as citygen
    // writes them: equal uppers (all four party walls go), different uppers (the shops go), a neighbour
    // only a shop storey high (the taller one's shop wall goes, the low one's stays).
    InputScene s;
    s.sourceName = "stacked";
    auto building = [&](double x0, double x1, double top) {
        const int b = int(s.buildingCount++);
        addBox(s, x0, 0, x1, 12, 0, 4, b);
        if (top > 4) addBox(s, x0, 0, x1, 12, 4, top, b);
    };
    building(0, 10, 14);
    building(10, 20, 14);
    building(20, 30, 20);
    building(30, 40, 4);
    building(40, 50, 11);
    BakeOptions keep, remove;
    keep.hidden.enabled = false;
    keep.cellSize = remove.cellSize = 2.0;
    BakeReport r1, r2;
    const BakedCity all = bakeScene(s, keep, r1);
    const BakedCity fewer = bakeScene(s, remove, r2);
    // By hand: x = 10: shops and uppers (14 = 14): 4. x = 20: shops (uppers 14 vs 20 stay): 2. x = 30: the
    // 20 m building's shop (the 4 m neighbour's wall stays): 1. x = 40: the 11 m building's shop: 1.
    EXPECT_EQ(all.manifest.segmentCount, 36u);
    EXPECT_EQ(r2.hidden.wallsRemoved, 8u);
    const CameraPose views[] = {pose(-15, 1.7, 20, -20, 0), pose(25, 1.7, 25, -90, 10), pose(25, 30, 30, -90, -40),
                                pose(35, 8, -10, 60, -15), pose(60, 25, 6, 180, -35), pose(25, 40, 6, 0, -80)};
    for (const CameraPose& v : views) {
        const ImageRGBA8 a = render(all, v, 320, 180), b = render(fewer, v, 320, 180);
        size_t changed = 0;
        const size_t bad = worse(a, b, reference(all, s, v, 320, 180), changed);
        EXPECT_EQ(bad, 0u) << "camera " << v.position.x << "," << v.position.y << "," << v.position.z << ": " << changed
                           << " pixels changed";
        EXPECT_LE(changed, size_t(a.height));
    }
}

TEST_F(HiddenWallsGl, BackToBackGablesStay) {
    // Two identical gabled houses side by side: their gable ends at x = 10 are covered by the same segments
    // (laid out from the same world end). By hand, with sloped tops (format v5) a gable end is 2 segments:
    // [0, 4] rising from the 6 m eaves to the 9 m ridge (0.75 m/m) and [4, 8] falling again. They are back
    // to back with the same tops, but above the 6 m eaves: from the street a ray over the eaves meets their
    // back faces, which draw the house's upper part (removing the stepped strips of format v4 showed 59 and
    // 36 different pixels from the first and fourth camera here). So they stay, and the image with them.
    InputScene scene;
    scene.sourceName = "gables";
    addGabledHouse(scene, 0);
    addGabledHouse(scene, 10);
    BakeOptions keep, remove;
    keep.hidden.enabled = false;
    keep.cellSize = remove.cellSize = 1.0;
    BakeReport r1, r2;
    const BakedCity all = bakeScene(scene, keep, r1);
    const BakedCity fewer = bakeScene(scene, remove, r2);
    EXPECT_EQ(r1.flippedBuildings, 0u);
    EXPECT_EQ(all.manifest.segmentCount, 4u * 2u + 4u); // 4 gable ends of 2 segments, 4 long walls
    EXPECT_EQ(r2.hidden.wallsRemoved, 0u);
    EXPECT_EQ(fewer.manifest.segmentCount, all.manifest.segmentCount);
    const CameraPose views[] = {pose(-12, 1.7, -12, 45, 10), pose(10, 25, -15, 90, -45), pose(10, 12, 4, 0, -20),
                                pose(30, 14, 20, 215, -25), pose(10, 30, 4, 0, -89)};
    for (const CameraPose& v : views) {
        const ImageRGBA8 a = render(all, v, 320, 180), b = render(fewer, v, 320, 180);
        size_t differ = 0, notSky = 0;
        for (int y = 0; y < a.height; ++y)
            for (int x = 0; x < a.width; ++x) {
                differ += a.rgb(x, y) != b.rgb(x, y);
                notSky += a.rgb(x, y) != 0x00FFFFu;
            }
        EXPECT_EQ(differ, 0u) << "camera " << v.position.x << "," << v.position.y << "," << v.position.z;
        EXPECT_GT(notSky, size_t(a.width) * size_t(a.height) / 20);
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
    size_t changed = 0;
    EXPECT_GT(worse(a, b, reference(all, scene, above, 320, 180), changed), 100u); // wrong pixels, not artefacts fixed
}

} // namespace
} // namespace city
