// validateBakedCity: the semantic rules of FORMAT.md "Validation", checked on data in memory. The
// reader runs it after loading; the baker runs it before writing.
#include "city/baked_io.h"
#include "city/error.h"
#include "texel_bytes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace city {

namespace {

using detail::TextureShape;

struct Checker {
    const std::string& source;

    [[noreturn]] void fail(const std::string& what) const { throw Error(ExitCode::Input, source + ": " + what); }

    void finite(float v, const std::string& name) const {
        if (!std::isfinite(v))
            fail(name + " is not finite (" + std::to_string(v) + ")");
    }
};

std::string n(uint64_t v) { return std::to_string(v); }

std::string cellName(uint32_t x, uint32_t z) { return "cell (" + n(x) + "," + n(z) + ")"; }

bool sameBits(float a, float b) { return floatBits(a) == floatBits(b); }

// Twice the signed area of the plan triangle p, q, r: > 0 where it turns left (counter-clockwise).
double turn(float px, float pz, float qx, float qz, float rx, float rz) {
    return (double(qx) - px) * (double(rz) - pz) - (double(qz) - pz) * (double(rx) - px);
}

// The roof polygons (v6, gpu_layout.h "roofs"): fans that fit, of one building, convex, in one plane, with
// their top. Returns the first triangle of every triangle's polygon.
std::vector<uint32_t> checkRoofPolygons(const BakedCity& city, const Checker& check) {
    const uint64_t count = city.manifest.roofCount;
    std::vector<uint32_t> polygonOf(static_cast<size_t>(count));
    for (uint32_t first = 0; first < count;) {
        const RoofTriangle head = readRoof(city.roofs, first);
        const std::string name = "roof polygon at triangle " + n(first);
        if (head.fan > CITY_MAX_ROOF_FAN || head.fan >= count - first)
            check.fail(name + ": fan of " + n(head.fan) + " more triangles (at most " + n(CITY_MAX_ROOF_FAN) +
                       ", and " + n(count - first - 1) + " follow)");
        const uint32_t end = first + 1 + head.fan;
        float top = std::max({head.ay, head.by, head.cy});
        RoofTriangle previous = head;
        for (uint32_t r = first; r < end; ++r) {
            const RoofTriangle t = r == first ? head : readRoof(city.roofs, r);
            polygonOf[r] = first;
            if (r == first)
                continue;
            const std::string at = name + ", triangle " + n(r);
            if (t.fan != 0)
                check.fail(at + ": fan " + n(t.fan) + " inside another polygon's fan");
            if (t.building != head.building)
                check.fail(at + ": building " + n(t.building) + ", the polygon's is " + n(head.building));
            if (!sameBits(t.ax, head.ax) || !sameBits(t.ay, head.ay) || !sameBits(t.az, head.az) ||
                !sameBits(t.bx, previous.cx) || !sameBits(t.by, previous.cy) || !sameBits(t.bz, previous.cz))
                check.fail(at + " is not the fan's next triangle (corner a the first's, b the previous one's c)");
            // Convex at the corner it shares with the previous triangle, and (last) at the fan's first corner.
            if (!(turn(previous.bx, previous.bz, t.bx, t.bz, t.cx, t.cz) > 0))
                check.fail(at + ": the polygon is not convex at corner b");
            if (r + 1 == end && !(turn(t.bx, t.bz, t.cx, t.cz, head.ax, head.az) > 0 &&
                                  turn(t.cx, t.cz, head.ax, head.az, head.bx, head.bz) > 0))
                check.fail(at + ": the polygon is not convex where it closes");
            if (roofOffPlane(head, t.cx, t.cy, t.cz) > kRoofPlaneSlack)
                check.fail(at + ": corner c " + std::to_string(roofOffPlane(head, t.cx, t.cy, t.cz)) +
                           " m off the plane of the polygon's first triangle");
            top = std::max(top, t.cy);
            previous = t;
        }
        for (uint32_t r = first; r < end; ++r)
            if (!sameBits(readRoof(city.roofs, r).top, top))
                check.fail("roof triangle " + n(r) + ": top " + std::to_string(readRoof(city.roofs, r).top) +
                           ", its polygon's highest corner is " + std::to_string(top) + " (texel 2 A)");
        first = end;
    }
    return polygonOf;
}

} // namespace

void validateBakedCity(const BakedCity& city, const std::string& source) {
    const Checker check{source};
    const Manifest& m = city.manifest;

    if (m.formatVersion != CITY_FORMAT_VERSION)
        check.fail("file v" + n(m.formatVersion) + ", this program supports v" + n(CITY_FORMAT_VERSION) +
                   ": re-bake");
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(m.origin[size_t(i)]))
            check.fail("origin[" + n(uint64_t(i)) + "] is not finite");
    check.finite(m.grid.originX, "grid.originX");
    check.finite(m.grid.originZ, "grid.originZ");
    check.finite(m.grid.cellSize, "grid.cellSize");
    if (!(m.grid.cellSize > 0))
        check.fail("grid.cellSize must be positive (" + std::to_string(m.grid.cellSize) + ")");
    if (m.grid.cellsX < 1 || m.grid.cellsZ < 1 || m.grid.cellsX > detail::kMaxTextureSide ||
        m.grid.cellsZ > detail::kMaxTextureSide)
        check.fail("grid of " + n(m.grid.cellsX) + "x" + n(m.grid.cellsZ) + " cells (each side 1 to " +
                   n(detail::kMaxTextureSide) + ")");
    check.finite(m.groundHeight, "groundHeight");
    check.finite(m.terrain.originX, "terrain.originX");
    check.finite(m.terrain.originZ, "terrain.originZ");
    check.finite(m.terrain.cellSize, "terrain.cellSize");
    if (!(m.terrain.cellSize > 0))
        check.fail("terrain.cellSize must be positive (" + std::to_string(m.terrain.cellSize) + ")");
    if (m.terrain.samplesX < 1 || m.terrain.samplesZ < 1 || m.terrain.samplesX > detail::kMaxTextureSide ||
        m.terrain.samplesZ > detail::kMaxTextureSide)
        check.fail("terrain of " + n(m.terrain.samplesX) + "x" + n(m.terrain.samplesZ) + " samples (each side 1 to " +
                   n(detail::kMaxTextureSide) + ")");
    check.finite(m.tallestWall, "tallestWall");
    for (int i = 0; i < 3; ++i) {
        check.finite(m.sceneMin[i], "sceneBounds.min");
        check.finite(m.sceneMax[i], "sceneBounds.max");
        if (m.sceneMin[i] > m.sceneMax[i])
            check.fail("scene bounds min > max on axis " + n(uint64_t(i)));
    }
    if (m.segmentCount > CITY_MAX_SEGMENTS)
        check.fail("too many segments (" + n(m.segmentCount) + ", at most " + n(CITY_MAX_SEGMENTS) + ")");
    if (m.listEntryCount > CITY_MAX_LIST_ENTRIES)
        check.fail("too many list entries (" + n(m.listEntryCount) + ", at most " + n(CITY_MAX_LIST_ENTRIES) + ")");
    if (m.maxSegmentsPerCell > CITY_MAX_LIST_ENTRIES)
        check.fail("maxSegmentsPerCell " + n(m.maxSegmentsPerCell) + " exceeds " + n(CITY_MAX_LIST_ENTRIES));

    for (TextureKind kind : detail::kAllTextures) {
        const Texture& t = detail::textureOf(city, kind);
        const TextureShape have{t.width, t.height, t.channels};
        const TextureShape want = detail::memoryShape(m, kind);
        if (have != want)
            check.fail(std::string(detail::textureName(kind)) + " texture is " + detail::describe(have) +
                       ", the manifest's counts need " + detail::describe(want));
        if (t.texels.size() != size_t(t.width) * t.height * t.channels)
            check.fail(std::string(detail::textureName(kind)) + " texture holds " + n(t.texels.size()) +
                       " values, its size needs " + n(uint64_t(t.width) * t.height * t.channels));
    }

    // Terrain: finite heights, none below groundHeight (the scene's lowest ground).
    for (uint32_t j = 0; j < city.terrain.height; ++j)
        for (uint32_t i = 0; i < city.terrain.width; ++i) {
            const float h = bitsFloat(city.terrain.at(i, j, 0));
            if (!std::isfinite(h) || h < m.groundHeight)
                check.fail("terrain sample (" + n(i) + "," + n(j) + ") height " + std::to_string(h) +
                           (std::isfinite(h) ? " below groundHeight " + std::to_string(m.groundHeight)
                                             : std::string(" is not finite")));
        }

    // v3: the building table. Each building names one of the files.
    for (size_t b = 0; b < city.buildings.size(); ++b)
        if (city.buildings[b].file >= city.buildingFiles.size())
            check.fail("building " + n(b) + " (" + city.buildings[b].id + "): file " + n(city.buildings[b].file) +
                       " past the " + n(city.buildingFiles.size()) + " files of the building table");

    // Segments first: the cells' height check below reads them.
    const Texture& segments = city.segments;
    const uint32_t segmentCount = uint32_t(m.segmentCount);
    const uint32_t perRow = segments.width / CITY_SEGMENT_TEXELS;
    for (uint32_t s = 0; s < perRow * segments.height; ++s) {
        const size_t base = (size_t(s / perRow) * segments.width + size_t(s % perRow) * CITY_SEGMENT_TEXELS) * 4;
        const uint32_t* texel = segments.texels.data() + base;
        auto name = [s] { return "segment " + n(s); }; // built only for a message: a city has millions
        if (s >= segmentCount) {
            for (int i = 0; i < 12; ++i)
                if (texel[i] != 0)
                    check.fail(name() + " is padding past the segment count (" + n(segmentCount) +
                               ") but is not zero");
            continue;
        }
        const Segment seg = readSegment(segments, s);
        const float values[8] = {seg.x0, seg.z0, seg.x1, seg.z1, seg.ymin, seg.ymax, seg.sRepeat, seg.tRepeat};
        const char* names[8] = {"x0", "z0", "x1", "z1", "ymin", "ymax", "sRepeat", "tRepeat"};
        for (int i = 0; i < 8; ++i)
            if (!std::isfinite(values[i]))
                check.finite(values[i], name() + " " + names[i]);
        if (seg.ymin > seg.ymax)
            check.fail(name() + ": ymin > ymax (" + std::to_string(seg.ymin) + " > " + std::to_string(seg.ymax) + ")");
        if (seg.ymax > m.tallestWall)
            check.fail(name() + ": ymax " + std::to_string(seg.ymax) + " above tallestWall " +
                       std::to_string(m.tallestWall));
        if (seg.flags & ~uint32_t(CITY_FLAG_SHOP))
            check.fail(name() + ": unknown flags (" + n(seg.flags) + ")");
        const bool shop = (seg.flags & CITY_FLAG_SHOP) != 0;
        const uint32_t layers = shop ? CITY_SHOP_TEXTURES : CITY_FACADE_TEXTURES;
        if (seg.textureLayer >= layers)
            check.fail(name() + ": texture layer " + n(seg.textureLayer) + " out of range (" +
                       (shop ? "shop" : "facade") + " textures: " + n(layers) + ")");
        if (seg.building >= city.buildings.size())
            check.fail(name() + ": building " + n(seg.building) + " past the building table (" +
                       n(city.buildings.size()) + " buildings)");
        if (!std::isfinite(seg.topDrop) || std::fabs(seg.topDrop) > seg.ymax - seg.ymin)
            check.fail(name() + ": top drop " + std::to_string(seg.topDrop) + " is not finite or exceeds its height " +
                       std::to_string(seg.ymax - seg.ymin) + " (texel 2 A)");
    }

    // Roof triangles: finite, counter-clockwise seen from above (so never vertical), not above tallestWall.
    const uint32_t roofsPerRow = city.roofs.width / CITY_ROOF_TEXELS;
    for (uint32_t r = 0; r < roofsPerRow * city.roofs.height; ++r) {
        auto name = [r] { return "roof triangle " + n(r); };
        if (r >= m.roofCount) {
            const size_t base = (size_t(r / roofsPerRow) * city.roofs.width + size_t(r % roofsPerRow) * CITY_ROOF_TEXELS) * 4;
            for (int i = 0; i < 12; ++i)
                if (city.roofs.texels[base + size_t(i)] != 0)
                    check.fail(name() + " is padding past the roof count (" + n(m.roofCount) + ") but is not zero");
            continue;
        }
        const RoofTriangle roof = readRoof(city.roofs, r);
        const float values[9] = {roof.ax, roof.ay, roof.az, roof.bx, roof.by, roof.bz, roof.cx, roof.cy, roof.cz};
        bool finite = true;
        for (float v : values)
            finite = finite && std::isfinite(v);
        if (!finite) {
            check.fail(name() + " has a corner that is not finite");
            continue;
        }
        if (!(roofWinding(roof) > 0))
            check.fail(name() + " is not counter-clockwise seen from above (or is vertical)");
        for (float y : {roof.ay, roof.by, roof.cy})
            if (y > m.tallestWall)
                check.fail(name() + ": corner height " + std::to_string(y) + " above tallestWall " +
                           std::to_string(m.tallestWall));
        if (roof.building >= city.buildings.size())
            check.fail(name() + ": building " + n(roof.building) + " past the building table (" +
                       n(city.buildings.size()) + " buildings)");
    }
    const std::vector<uint32_t> polygonOf = checkRoofPolygons(city, check);

    const Texture& lists = city.lists;
    // Long lists' count entries (gpu_layout.h "grid"): not ids, and inside no cell's list of ids.
    std::vector<bool> countEntry(m.listEntryCount, false);
    for (uint32_t z = 0; z < m.grid.cellsZ; ++z)
        for (uint32_t x = 0; x < m.grid.cellsX; ++x) {
            const uint32_t packed = city.grid.at(x, z, 0);
            if (cellCount(packed) != CITY_CELL_COUNT_IN_LIST)
                continue;
            const uint32_t offset = cellOffset(packed);
            if (offset >= m.listEntryCount)
                check.fail(cellName(x, z) + ": its count entry " + n(offset) + " is outside the " + n(m.listEntryCount) +
                           " list entries");
            const uint32_t count = listEntry(lists, offset);
            if (count < CITY_CELL_COUNT_IN_LIST)
                check.fail(cellName(x, z) + ": count entry " + n(offset) + " holds " + n(count) + ", below " +
                           n(CITY_CELL_COUNT_IN_LIST) + " (a shorter list keeps its count in the grid)");
            countEntry[offset] = true;
        }

    for (uint64_t k = 0; k < lists.texels.size(); ++k) {
        const uint32_t entry = lists.texels[size_t(k)];
        if (k >= m.listEntryCount) {
            if (entry != 0)
                check.fail("list entry " + n(k) + " is padding past the entry count (" + n(m.listEntryCount) +
                           ") but is not zero (" + n(entry) + ")");
        } else if (countEntry[size_t(k)]) {
            continue;
        } else if (entry & CITY_LIST_ROOF_BIT) {
            const uint32_t roof = entry & ~CITY_LIST_ROOF_BIT;
            if (roof >= m.roofCount)
                check.fail("list entry " + n(k) + " names roof triangle " + n(roof) + ", but there are " +
                           n(m.roofCount) + (roof > CITY_CELL_OFFSET_MASK ? " (bits 24-30 set)" : ""));
        } else if (entry >= segmentCount) {
            check.fail("list entry " + n(k) + " names segment " + n(entry) + ", but there are " + n(segmentCount) +
                       (entry > CITY_CELL_OFFSET_MASK ? " (high 8 bits set)" : ""));
        }
    }

    uint32_t maxCount = 0;
    for (uint32_t z = 0; z < m.grid.cellsZ; ++z) {
        for (uint32_t x = 0; x < m.grid.cellsX; ++x) {
            const uint32_t packed = city.grid.at(x, z, 0);
            const CellList list = cellList(packed, lists);
            maxCount = std::max(maxCount, list.count);
            if (list.first + list.count > m.listEntryCount)
                check.fail(cellName(x, z) + ": list range " + n(list.first) + "+" + n(list.count) + " outside the " +
                           n(m.listEntryCount) + " list entries");
            const float top = bitsFloat(city.grid.at(x, z, 1));
            if (!std::isfinite(top))
                check.finite(top, cellName(x, z) + " height");
            // The renderer may skip a cell whose recorded height is below the ray: it must cover
            // every wall listed there.
            bool roofs = false; // the renderer reads a cell's segments up to its first roof triangle
            for (uint32_t i = 0; i < list.count; ++i) {
                const uint64_t k = list.first + i;
                const uint32_t id = listEntry(lists, k);
                if (countEntry[size_t(k)])
                    check.fail(cellName(x, z) + ": its list includes entry " + n(k) + ", another cell's count");
                if (roofs && !(id & CITY_LIST_ROOF_BIT))
                    check.fail(cellName(x, z) + ": list entry " + n(k) + " names a segment after a roof triangle");
                if (id & CITY_LIST_ROOF_BIT) {
                    roofs = true;
                    const uint32_t first = id & ~CITY_LIST_ROOF_BIT;
                    if (first < polygonOf.size() && polygonOf[first] != first)
                        check.fail(cellName(x, z) + ": list entry " + n(k) + " names roof triangle " + n(first) +
                                   ", which continues the polygon of triangle " + n(polygonOf[first]) +
                                   " (lists name a polygon's first triangle)");
                    RoofTriangle polygon[CITY_MAX_ROOF_FAN + 1]; // checkRoofPolygons: the fan fits
                    polygon[0] = readRoof(city.roofs, first);
                    for (uint32_t f = 1; f <= polygon[0].fan; ++f)
                        polygon[f] = readRoof(city.roofs, first + f);
                    const float roofTop = roofPolygonTopInCell(polygon, polygon[0].fan + 1, m.grid, x, z);
                    if (roofTop > top)
                        check.fail(cellName(x, z) + ": height " + std::to_string(top) + " below its roof's top " +
                                   std::to_string(roofTop));
                    continue;
                }
                const size_t base = (size_t(id / perRow) * segments.width + size_t(id % perRow) * CITY_SEGMENT_TEXELS) * 4;
                const float ymax = bitsFloat(segments.texels[base + 5]); // texel 1, G
                if (ymax > top)
                    check.fail(cellName(x, z) + ": height " + std::to_string(top) + " below its segment's top " +
                               std::to_string(ymax));
            }
        }
    }
    if (maxCount != m.maxSegmentsPerCell)
        check.fail("maxSegmentsPerCell is " + n(m.maxSegmentsPerCell) + " but the fullest cell holds " + n(maxCount));
}

} // namespace city
