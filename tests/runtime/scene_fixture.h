// Small baked cities built in memory for the runtime tests: axis-aligned boxes turned into outward-facing
// wall segments, a brute-force conservative cell assignment and the packing of formats/baked_city.h.
#pragma once

#include "city/baked_city.h"
#include "city/camera.h"

#include <optional>
#include <vector>

namespace city::test {

struct Box {
    float x0, z0, x1, z1; // min and max corner in XZ, local metres
    float height;         // walls from y = 0 to height
    bool shop = false;
};

// Four walls per box (outward normals), plus any extra segments given as is. Box k is building k.
std::vector<Segment> boxWalls(const std::vector<Box>& boxes);

// Packs the segments into a baked city. Without `grid`, a grid of `cellSize` cells fits the segments with
// one cell of margin. Every cell whose square (grown by 1 mm) a segment touches lists it. The building
// table names every index the segments use "b<index>", from the file "test".
BakedCity makeCity(const std::vector<Segment>& segments, float cellSize = 2.0f, std::optional<GridSpec> grid = {});

// A camera at world (x, y, z) looking along yaw and pitch (degrees).
inline CameraPose pose(double x, double y, double z, double yaw, double pitch = 0)
{
    CameraPose p;
    p.position = {x, y, z};
    p.yawDegrees = yaw;
    p.pitchDegrees = pitch;
    return p;
}

} // namespace city::test
