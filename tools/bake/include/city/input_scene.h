// Input geometry as read from a file, in double precision world coordinates, before anything is dropped.
#pragma once

#include "city/baked_city.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace city {

// What the input itself says a surface is (CityJSON / CityGML semantics). Unknown: judge by the normal
// (the OBJ and Barcelona rules). Ground surfaces are never drawn.
enum class SurfaceKind : uint8_t { Unknown, Wall, Roof, Ground };

// One polygon of the input. Its corners are corners[firstCorner .. firstCorner + cornerCount).
struct InputFace {
    uint32_t firstCorner = 0;
    uint32_t cornerCount = 0;
    uint32_t building = 0;  // index of the building (Barcelona record, OBJ `o`/`g` group) it belongs to
    int32_t texture = -1;   // texture index from the file, -1 when none
    uint32_t sourceLine = 0; // 1-based line in the input file where the face is defined (0 if unknown)
    SurfaceKind surface = SurfaceKind::Unknown;
};

struct InputScene {
    std::string sourceName;             // file name, used in messages
    std::vector<glm::dvec3> vertices;   // world coordinates, metres, Y up
    std::vector<uint32_t> cornerVertex; // per corner: index into vertices
    std::vector<glm::dvec2> cornerUV;   // per corner texture coordinates; empty when the file has none
    std::vector<InputFace> faces;
    uint32_t buildingCount = 0;
    // Per building index: the id as the input spells it (CityJSON key, gml:id, OBJ `o`/`g` name, Barcelona
    // record number) and the attributes it gives; Building::file stays 0 (this file). Every reader fills
    // it (buildings.size() == buildingCount); the bake names a building missing here by its index.
    std::vector<Building> buildings;

    bool hasUVs() const { return !cornerUV.empty(); }
    const glm::dvec3& corner(const InputFace& f, uint32_t k) const { return vertices[cornerVertex[f.firstCorner + k]]; }
};

} // namespace city
