#include "test_scenes.h"

#include <glm/glm.hpp>

#include <string>

namespace city::test {

namespace {

// splitmix64: the same sequence on every standard library (std:: distributions are not portable).
uint64_t splitmix(uint64_t& state) {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

void addFace(InputScene& scene, const std::vector<glm::dvec3>& corners, uint32_t building) {
    InputFace face;
    face.firstCorner = uint32_t(scene.cornerVertex.size());
    face.cornerCount = uint32_t(corners.size());
    face.building = building;
    face.sourceLine = uint32_t(scene.faces.size() + 1);
    for (const glm::dvec3& c : corners) {
        scene.cornerVertex.push_back(uint32_t(scene.vertices.size()));
        scene.vertices.push_back(c);
    }
    scene.faces.push_back(face);
}

} // namespace

std::vector<Box> boxGrid(int rows, int cols, double x, double z, double size, double street, double minHeight,
                         double maxHeight, uint64_t seed) {
    std::vector<Box> boxes;
    uint64_t state = seed;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            // Whole decimetres, so heights are exact in the input and readable in failure messages.
            const double u = double(splitmix(state) >> 11) * 0x1.0p-53;
            const double h = std::round((minHeight + u * (maxHeight - minHeight)) * 10.0) / 10.0;
            const double bx = x + double(c) * (size + street), bz = z + double(r) * (size + street);
            boxes.push_back({bx, bz, bx + size, bz + size, 0.0, h});
        }
    return boxes;
}

InputScene boxScene(const std::vector<Box>& boxes, const std::array<double, 3>& offset) {
    InputScene scene;
    scene.sourceName = "boxes(" + std::to_string(boxes.size()) + ")";
    const glm::dvec3 o(offset[0], offset[1], offset[2]);
    uint32_t building = 0;
    for (const Box& b : boxes) {
        // Footprint corners in the order that keeps each wall's outward normal (-dz, dx) pointing out.
        const glm::dvec2 ring[4] = {{b.x1, b.z0}, {b.x0, b.z0}, {b.x0, b.z1}, {b.x1, b.z1}};
        for (int k = 0; k < 4; ++k) {
            const glm::dvec2 p = ring[k], q = ring[(k + 1) % 4];
            addFace(scene, {o + glm::dvec3(p.x, b.ymin, p.y), o + glm::dvec3(q.x, b.ymin, q.y),
                            o + glm::dvec3(q.x, b.ymax, q.y), o + glm::dvec3(p.x, b.ymax, p.y)},
                    building);
        }
        addFace(scene, {o + glm::dvec3(b.x0, b.ymax, b.z0), o + glm::dvec3(b.x0, b.ymax, b.z1),
                        o + glm::dvec3(b.x1, b.ymax, b.z1), o + glm::dvec3(b.x1, b.ymax, b.z0)},
                building);
        ++building;
    }
    scene.buildingCount = building;
    return scene;
}

void addWall(InputScene& scene, glm::dvec2 p0, glm::dvec2 p1, double ymin, double ymax) {
    addFace(scene, {{p0.x, ymin, p0.y}, {p1.x, ymin, p1.y}, {p1.x, ymax, p1.y}, {p0.x, ymax, p0.y}}, scene.buildingCount++);
}

std::vector<std::vector<glm::vec3>> upFacingPolygons(const InputScene& scene, const std::array<double, 3>& origin) {
    const glm::dvec3 o(origin[0], origin[1], origin[2]);
    std::vector<std::vector<glm::vec3>> polygons;
    for (const InputFace& f : scene.faces) {
        if (f.cornerCount < 3)
            continue;
        // Newell's normal, on coordinates relative to the first corner (UTM-sized values cancel first).
        const glm::dvec3 base = scene.corner(f, 0);
        glm::dvec3 n(0.0);
        for (uint32_t k = 0; k < f.cornerCount; ++k) {
            const glm::dvec3 a = scene.corner(f, k) - base, b = scene.corner(f, (k + 1) % f.cornerCount) - base;
            n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
        }
        const double len = glm::length(n);
        if (!(len > 0) || n.y / len <= 0.98)
            continue;
        std::vector<glm::vec3> polygon;
        for (uint32_t k = 0; k < f.cornerCount; ++k)
            polygon.push_back(glm::vec3(scene.corner(f, k) - o));
        polygons.push_back(std::move(polygon));
    }
    return polygons;
}

} // namespace city::test
