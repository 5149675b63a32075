#include "city/texture_assignment.h"
#include "city/gpu_layout.h"

namespace city {

namespace {
// splitmix64: a fixed, portable mix (std:: distributions differ between standard libraries).
uint64_t mix(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}
} // namespace

uint32_t pickTextureLayer(uint64_t seed, uint32_t building, bool shop) {
    const uint64_t h = mix(mix(seed) ^ (uint64_t(building) << 1 | (shop ? 1u : 0u)));
    const uint32_t layers = shop ? CITY_SHOP_TEXTURES : CITY_FACADE_TEXTURES;
    return uint32_t(h % layers);
}

} // namespace city
