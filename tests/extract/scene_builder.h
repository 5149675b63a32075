// Hand-built input scenes for the extraction tests: faces on shared vertex ids, or each with its own.
#pragma once

#include "city/wall_extractor.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <initializer_list>
#include <vector>

namespace city::test {

using glm::dvec2;
using glm::dvec3;

struct SceneBuilder {
    city::InputScene scene;

    uint32_t vertex(dvec3 p) {
        scene.vertices.push_back(p);
        return uint32_t(scene.vertices.size() - 1);
    }
    // A face on existing vertex ids.
    uint32_t face(std::initializer_list<uint32_t> ids, uint32_t building = 0, std::initializer_list<dvec2> uvs = {}) {
        return addFace(std::vector<uint32_t>(ids), building, uvs);
    }
    // A face with its own vertices (OBJ exports often repeat shared positions).
    uint32_t face(std::initializer_list<dvec3> ps, uint32_t building = 0, std::initializer_list<dvec2> uvs = {}) {
        std::vector<uint32_t> ids;
        for (dvec3 p : ps) ids.push_back(vertex(p));
        return addFace(ids, building, uvs);
    }
    uint32_t addFace(const std::vector<uint32_t>& ids, uint32_t building, std::initializer_list<dvec2> uvs) {
        city::InputFace f;
        f.firstCorner = uint32_t(scene.cornerVertex.size());
        f.cornerCount = uint32_t(ids.size());
        f.building = building;
        scene.cornerVertex.insert(scene.cornerVertex.end(), ids.begin(), ids.end());
        scene.cornerUV.insert(scene.cornerUV.end(), uvs.begin(), uvs.end());
        scene.faces.push_back(f);
        scene.buildingCount = std::max(scene.buildingCount, building + 1);
        return uint32_t(scene.faces.size() - 1);
    }
    city::ExtractResult extract(const city::ExtractOptions& o = {}) const { return city::extractWalls(scene, o); }
};

} // namespace city::test
