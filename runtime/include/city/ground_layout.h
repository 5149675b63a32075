// The ground's layout, derived from the walls at load time (no road layer in any input, no change to the
// baked format): for points of the ground, the distance to the nearest wall, the width of the open space
// across (wall to the wall opposite), and the direction of the nearest wall. From these the textured view
// draws pavement along facades, roadway between them, a dashed centre line on wide streets and plain
// ground (earth, grass) away from buildings (classifyGround; column.shade.glsl mirrors it).
#pragma once

#include "city/baked_city.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace city {

// A raster over the grid's rectangle (local metres), RGBA8 per texel, texel (i, j) centred at
// (originX + (i + 0.5) * texel, originZ + (j + 0.5) * texel):
//   A = width across, 0.25 m units (0..254 = 0..63.5 m); 255 = open ground (no wall opposite within
//       kGroundOpenWidth, or no wall within range at all).
//   R = street:  128 + round(v / 0.25 m), v = (d - width / 2) * side: the signed offset from the street's
//                centre line (side = the sign of the larger component of the direction away from the
//                nearest wall, so it is continuous, and linear, across the centre of a street);
//       open:    round(d / 0.25 m), the distance to the nearest wall, 255 = 63.75 m or more.
//   G = the nearest wall's direction, angle in [0, pi) in 256 steps (for patterns along the street).
//   B = 1 where the nearest wall point is a wall's end (around street corners, crossings: no centre
//       line there), else 0.
struct GroundLayout {
    float originX = 0, originZ = 0;
    float texel = 1;             // metres per texel
    uint32_t width = 1, height = 1;
    std::vector<uint8_t> rgba{0, 0, 0, 255}; // width * height texels, row j = z index
};

constexpr float kGroundOpenWidth = 60.0f;  // wider than this (wall to wall) is a square or a park, not a street
constexpr float kGroundUnit = 0.25f;       // metres per step of R and A
constexpr size_t kGroundLayoutMaxTexels = 12u << 20; // 48 MiB of RGBA8 at most (a whole city: ~4 m texels)

// Texel size: 1 m, coarser when the grid's rectangle would need more than maxTexels (11 x 18 km: 4.1 m).
// Needs the segments of `city` only (texel 0 of each: the wall's foot line).
GroundLayout makeGroundLayout(const BakedCity& city, size_t maxTexels = kGroundLayoutMaxTexels);

// The layout at a local point, decoded and interpolated bilinearly between texel centres like the shader
// (nearest texel where the four disagree on street/open).
struct GroundSample {
    bool open = true;    // no wall opposite: a square, a park, land outside the city
    float distance = 64; // to the nearest wall, metres
    float width = 0;     // street: wall to wall across, metres
    float centre = 0;    // street: signed offset from the centre line, metres
    float angle = 0;     // the nearest wall's direction, radians in [0, pi)
    bool corner = false; // nearest to a wall's end: a corner or crossing (no centre line)
};
GroundSample sampleGroundLayout(const GroundLayout& layout, float x, float z);

enum class GroundKind { Pavement, Kerb, Roadway, Marking, Earth, Grass };

// The rule both sides use. Streets: pavement up to clamp(0.15 width, 1.5, 4) m from the facade, a 0.15 m
// kerb, roadway; a 0.15 m centre line on streets at least 9 m wide (`along`: metres along the street;
// dashes of 3 m every 6 m; none at corners); streets under 6 m are paved throughout. Open ground: pavement within 2.5 m of
// a wall, earth to 5 m, grass beyond.
GroundKind classifyGround(const GroundSample& sample, float along);

} // namespace city
