// The order in which the column renderer's trace reads a cell's list (column.trace.glsl, processCell):
// the cell's segments highest top first, then its roof polygons lowest top first (the trace reads those
// from the list's end). Each of the trace's two loops then stops at the first entry too low to rise above
// the rows the column already shows, instead of reading the rest. The files keep the bake's order (the
// format is unchanged); the renderer reorders every cell's list when it uploads the lists. GL-free.
#pragma once

#include "city/baked_city.h"

namespace city {

// `city.lists` with each cell's entries in trace order; equal tops keep their order, long lists their
// count entry.
Texture listsInTraceOrder(const BakedCity& city);

// Whether every cell's list of `lists` is in trace order for `city`'s segments and roofs.
bool listsAreInTraceOrder(const BakedCity& city, const Texture& lists);

} // namespace city
