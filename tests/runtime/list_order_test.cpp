// The cell lists in the order the trace reads them (runtime/list_order.h): segments highest first, then
// roof polygons lowest first; and (gl) a wall listed behind a lower one in the bake's order is still drawn.
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/image.h"
#include "city/gpu_layout.h"
#include "city/list_order.h"
#include "city/render_target.h"
#include "scene_fixture.h"

#include <gtest/gtest.h>

#include <vector>

namespace city {
namespace {

using test::Box;
using test::pose;

// Two cells: cell 0 lists segments of tops 3, 9, 5, 9 and roofs of tops 7, 4; cell 1 a long list (its
// count entry first) of 300 segments, tops rising with the id.
BakedCity twoCells()
{
    BakedCity city;
    city.manifest.grid = GridSpec{0, 0, 2, 2, 1};
    const std::vector<float> tops = {3, 9, 5, 9};
    std::vector<Segment> segments;
    for (float top : tops) {
        segments.push_back(Segment{0, 0, 1, 0, 0, top});
    }
    for (int k = 0; k < 300; ++k) {
        segments.push_back(Segment{2, 0, 3, 0, 0, 1.0f + 0.1f * float(k)});
    }
    const auto [sw, sh] = segmentTextureSize(segments.size());
    city.segments = Texture{sw, sh, 4, std::vector<uint32_t>(size_t(sw) * sh * 4, 0u)};
    for (uint32_t id = 0; id < segments.size(); ++id) {
        writeSegment(city.segments, id, segments[id]);
    }
    const auto [rw, rh] = roofTextureSize(2);
    city.roofs = Texture{rw, rh, 4, std::vector<uint32_t>(size_t(rw) * rh * 4, 0u)};
    writeRoof(city.roofs, 0, RoofTriangle{0, 7, 0, 1, 7, 0, 0, 7, 1, 0, 0, 7});
    writeRoof(city.roofs, 1, RoofTriangle{0, 4, 0, 1, 4, 0, 0, 4, 1, 0, 0, 4});

    std::vector<uint32_t> entries = {0, 1, 2, 3, CITY_LIST_ROOF_BIT | 0u, CITY_LIST_ROOF_BIT | 1u};
    std::vector<uint32_t> ids;
    for (uint32_t id = 4; id < segments.size(); ++id) {
        ids.push_back(id);
    }
    city.grid = Texture{2, 1, 2, std::vector<uint32_t>(4, 0u)};
    city.grid.texels[0] = packCell(6, 0);
    city.grid.texels[2] = appendCellList(entries, ids.data(), uint32_t(ids.size()));
    const auto [lw, lh] = listTextureSize(entries.size());
    city.lists = Texture{lw, lh, 1, std::vector<uint32_t>(size_t(lw) * lh, 0u)};
    std::copy(entries.begin(), entries.end(), city.lists.texels.begin());
    return city;
}

TEST(ListOrder, SegmentsComeHighestFirstThenRoofsLowestFirst)
{
    const BakedCity city = twoCells();
    ASSERT_FALSE(listsAreInTraceOrder(city, city.lists)) << "the bake's order is not the trace's here";
    const Texture lists = listsInTraceOrder(city);
    EXPECT_TRUE(listsAreInTraceOrder(city, lists));
    // Cell 0: tops 9, 9 (ids 1 then 3: equal tops keep their order), 5, 3; roofs 4 (id 1) then 7 (id 0).
    const std::vector<uint32_t> cell0(lists.texels.begin(), lists.texels.begin() + 6);
    const std::vector<uint32_t> expected = {1, 3, 2, 0, CITY_LIST_ROOF_BIT | 1u, CITY_LIST_ROOF_BIT | 0u};
    EXPECT_EQ(cell0, expected);
    // Cell 1: the count entry stays first, then ids 303 down to 4.
    const CellList longList = cellList(city.grid.texels[2], lists);
    ASSERT_EQ(longList.count, 300u);
    EXPECT_EQ(lists.texels[longList.first - 1], 300u);
    for (uint32_t k = 0; k < 300; ++k) {
        ASSERT_EQ(listEntry(lists, longList.first + k), 303u - k) << k;
    }
}

// One 8 m cell holds a low box in front and a tall box behind it; a nearer box in the cell before hides
// the low box's top from the eye, so the trace's wall loop meets an entry too low to rise. In the bake's
// order (ids ascending) the low box comes first: a loop that stopped there would lose the tall box and
// show sky above the near box.
TEST(ListOrderGl, ATallWallListedAfterALowOneIsDrawn)
{
    OffscreenContext context; // no context is a failure, never a skip
    // Cells of 8 m from x = 0: the near box in [8, 16), the low and the tall box both in [16, 24).
    const BakedCity city = test::makeCity(
        test::boxWalls({Box{9.0f, -20, 10.0f, 20, 6.0f}, Box{17.0f, -20, 18.0f, 20, 2.0f}, Box{22.0f, -20, 23.0f, 20, 30.0f}}), 8.0f);
    ASSERT_EQ(city.manifest.grid.originX, 0.0f);
    ASSERT_FALSE(listsAreInTraceOrder(city, city.lists));
    ColumnRenderer renderer(city);
    const int width = 64, height = 96;
    RenderTarget target(width, height);
    target.bind();
    renderer.render(pose(0, 1.7, 0, 0, 0), {width, height}, Shading::Classes, true);
    const ImageRGBA8 image = target.readColor(); // top row first
    // From 1.7 m the near box's top (6 m at 9 m) is 25.5 degrees up, the low box's (2 m at 17 m) 1 degree,
    // the tall box's (30 m at 22 m) 52 degrees, above the view's 30: wall from the near box's top to the
    // top row, never sky.
    const uint32_t wall = 0xFFFF00;
    for (int row = 0; row < 8; ++row) {
        EXPECT_EQ(image.rgb(width / 2, row), wall) << "row " << row << " from the top";
    }
}

} // namespace
} // namespace city
