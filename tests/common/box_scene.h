// Test scenes built by hand: closed boxes in an InputScene (header-only, shared by the test folders).
#pragma once

#include "city/input_scene.h"

#include <cstdint>

namespace city::test {

// A closed box: 4 walls as quads wound counter-clockwise seen from outside (outward normals -Z, +X, +Z,
// -X), then a roof (+Y) and a floor (-Y), as part of `building` (a new building when negative). Each
// face's source line is its index + 1.
inline void addBox(InputScene& scene, double x0, double z0, double x1, double z1, double y0, double y1,
                   int building = -1) {
    const uint32_t base = uint32_t(scene.vertices.size());
    const glm::dvec3 v[8] = {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1},
                             {x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}};
    scene.vertices.insert(scene.vertices.end(), v, v + 8);
    const uint32_t faces[6][4] = {{0, 4, 5, 1}, {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 4, 0}, {4, 7, 6, 5}, {0, 1, 2, 3}};
    for (const auto& f : faces) {
        InputFace face;
        face.firstCorner = uint32_t(scene.cornerVertex.size());
        face.cornerCount = 4;
        face.building = building < 0 ? scene.buildingCount : uint32_t(building);
        face.sourceLine = uint32_t(scene.faces.size() + 1);
        for (uint32_t k : f)
            scene.cornerVertex.push_back(base + k);
        scene.faces.push_back(face);
    }
    if (building < 0)
        ++scene.buildingCount;
}

} // namespace city::test
