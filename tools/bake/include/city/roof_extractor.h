// Turns the input's upward-facing surfaces (roofs: flat, sloped, stepped, with dormers) into triangles.
#pragma once

#include "city/input_scene.h"
#include "city/wall_extractor.h"

#include <array>
#include <cstdint>
#include <vector>

namespace city {

// A roof triangle in world coordinates (Y up), corners counter-clockwise seen from above.
struct WorldRoofTriangle {
    glm::dvec3 a, b, c;
    uint32_t building = 0;
};

// What happened to the faces that are not walls (the wall extractor counts them as not_vertical or
// roof_surface; this says which of those became roofs). Every face the roof stage looks at lands in one.
enum class RoofFaceFate : uint8_t {
    Roof,        // kept: triangulated into roof triangles
    Downward,    // faces down (a building's floor, the underside of an overhang): never seen from above
    Floor,       // faces up but lies at its building's foot (kFloorBand): a floor wound the wrong way
    Degenerate,  // fewer than 3 distinct corners, no area in plan, invalid numbers
    Untriangulated, // the tessellator made no triangles of it (a self-overlapping outline)
    Count
};
const char* roofFaceFateName(RoofFaceFate fate); // "roof", "downward", ...

// Metres above its building's lowest corner within which a face of unknown kind is a floor, not a roof,
// whichever way it faces, when the building rises higher than that (a lone plate stays a roof): whole Linz has 59,483 upward faces within 0.1 m of their building's foot (floors
// wound the wrong way) and 304 more within 0.5 m; as roofs at ground level they showed through the walls.
constexpr double kFloorBand = 0.5;

struct RoofResult {
    std::vector<WorldRoofTriangle> triangles;      // in the input order of their faces
    std::array<uint64_t, size_t(RoofFaceFate::Count)> faces{}; // faces by fate
    double planArea = 0;   // square metres: the kept triangles' area seen from above
    double surfaceArea = 0; // square metres: their true (sloped) area
};

// The roof faces: those the input calls RoofSurface, and faces of unknown kind whose normal points up
// more than the wall extractor's lean limit (sin of angleTolerance; the buildings marked in `insideOut`,
// ExtractResult::insideOut, are judged turned right side out, as the wall extractor did). Ground and wall
// surfaces are never roofs, nor faces lying within kFloorBand of their building's lowest corner (unless the
// input calls them RoofSurface). Polygons are triangulated in plan (XZ) by the GLU tessellator (odd winding rule).
RoofResult extractRoofs(const InputScene& scene, const ExtractOptions& options, const std::vector<uint8_t>& insideOut);

} // namespace city
