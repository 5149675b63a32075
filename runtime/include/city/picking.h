// Building identity on screen: which building drew a pixel. The renderer reports the span the resolve pass
// shaded there (ColumnRenderer::render with a pick pixel, FrameStats::picked); these map it to the baked
// folder's building table (buildings.json) without any GL.
#pragma once

#include "city/baked_city.h"
#include "city/column_renderer.h"

#include <cstdint>
#include <optional>
#include <string>

namespace city {

// "ground", "wall", "shop", "ceiling", "sky" (CITY_CLASS_*), "unknown" otherwise.
const char* spanClassName(uint32_t spanClass);

// The building (an index into city.buildings) that drew a span with info word `info` (class << 24 | id), or
// none for ground and sky. The one place where a span's class and id are mapped to a building.
std::optional<uint32_t> buildingOfSpan(const BakedCity& city, uint32_t info);

// cityplay --pick's answer, one JSON object on one line:
// {"pixel":[x,y],"class":"wall","building":{"index":..,
// "id":"..","file":"..","height":..,"roofType":"..","year":..}} (attributes only where given), or with
// "building":null for ground and sky. `x`, `y` are the pixel as the user gave it (top-left origin).
std::string pickJson(const BakedCity& city, int x, int y, const PickedSpan& picked);

// The window title's note for a pick: "building <id> (<file>)" plus the attributes, or "ground" / "sky".
std::string pickNote(const BakedCity& city, const PickedSpan& picked);

} // namespace city
