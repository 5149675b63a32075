// Cell lists in the order the trace reads them (list_order.h).
#include "city/list_order.h"

#include "city/gpu_layout.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace city {
namespace {

// The top the trace tests an entry by: a segment's ymax, a roof polygon's highest corner.
float entryTop(const BakedCity& city, uint32_t entry)
{
    if ((entry & CITY_LIST_ROOF_BIT) != 0u) {
        return readRoof(city.roofs, entry & ~CITY_LIST_ROOF_BIT).top;
    }
    return readSegment(city.segments, entry).ymax;
}

bool isRoof(uint32_t entry) { return (entry & CITY_LIST_ROOF_BIT) != 0u; }

// Calls visit(first, count) for every non-empty cell's list.
template <typename Visit> void forEachCellList(const BakedCity& city, const Texture& lists, Visit visit)
{
    for (size_t texel = 0; texel < size_t(city.grid.width) * city.grid.height; ++texel) {
        const uint32_t packed = city.grid.texels[texel * city.grid.channels];
        if (cellCount(packed) != 0u) {
            const CellList list = cellList(packed, lists);
            visit(list.first, list.count);
        }
    }
}

} // namespace

Texture listsInTraceOrder(const BakedCity& city)
{
    Texture lists = city.lists;
    std::vector<std::pair<float, uint32_t>> keyed;
    forEachCellList(city, city.lists, [&](uint64_t first, uint32_t count) {
        uint32_t* begin = lists.texels.data() + first;
        uint32_t* end = begin + count;
        keyed.clear();
        for (const uint32_t* e = begin; e != end; ++e) {
            keyed.emplace_back(entryTop(city, *e), *e);
        }
        const auto roofs = std::partition_point(keyed.begin(), keyed.end(), [](const auto& k) { return !isRoof(k.second); });
        std::stable_sort(keyed.begin(), roofs, [](const auto& a, const auto& b) { return a.first > b.first; });
        std::stable_sort(roofs, keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        std::transform(keyed.begin(), keyed.end(), begin, [](const auto& k) { return k.second; });
    });
    return lists;
}

bool listsAreInTraceOrder(const BakedCity& city, const Texture& lists)
{
    bool ordered = true;
    forEachCellList(city, lists, [&](uint64_t first, uint32_t count) {
        for (uint64_t i = first; i + 1 < first + count; ++i) {
            const uint32_t a = listEntry(lists, i), b = listEntry(lists, i + 1);
            const bool inOrder = isRoof(a) ? isRoof(b) && entryTop(city, a) <= entryTop(city, b)
                                           : isRoof(b) || entryTop(city, a) >= entryTop(city, b);
            ordered = ordered && inOrder;
        }
    });
    return ordered;
}

} // namespace city
