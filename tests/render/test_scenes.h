// Scenes built in code for the render tests, and the reference input built from an input scene.
#pragma once

#include "city/input_scene.h"
#include "city/reference_renderer.h"

#include <array>
#include <cstdint>
#include <vector>

namespace city::test {

// An axis-aligned box building in world coordinates.
struct Box {
    double x0, z0, x1, z1; // footprint, x0 < x1, z0 < z1
    double ymin, ymax;
};

// A rows x cols block grid: boxes of `size` metres separated by `street` metres, starting at (x, z),
// with heights drawn from [minHeight, maxHeight] by a fixed-seed generator (the same on every library).
std::vector<Box> boxGrid(int rows, int cols, double x, double z, double size, double street, double minHeight,
                         double maxHeight, uint64_t seed);

// Every box as five faces, each its own building: four walls (counter-clockwise seen from outside,
// quads) and a flat roof facing up. No bottom face (the ground hides it). `offset` is added to every
// vertex, in double.
InputScene boxScene(const std::vector<Box>& boxes, const std::array<double, 3>& offset = {0, 0, 0});

// Appends one wall quad from (p0, ymin) to (p1, ymax) as its own building, facing (-dz, dx) as
// gpu_layout.h orients segments (counter-clockwise seen from outside).
void addWall(InputScene& scene, glm::dvec2 p0, glm::dvec2 p1, double ymin, double ymax);

// The polygons of `scene` whose unit normal has y > 0.98 (flat roofs and other up-facing faces), in
// the local frame of `origin` (subtracted in double, then rounded to float).
std::vector<std::vector<glm::vec3>> upFacingPolygons(const InputScene& scene, const std::array<double, 3>& origin);

} // namespace city::test
