// Texture choice for walls (thesis 4.1.1): a shop texture for walls starting below the shop height, a
// facade texture above, picked by a seeded hash so the same input and seed always give the same city.
#pragma once

#include <cstdint>

namespace city {

// Layer in the shop or facade texture array for a wall of `building`; one look per building and kind.
uint32_t pickTextureLayer(uint64_t seed, uint32_t building, bool shop);

} // namespace city
