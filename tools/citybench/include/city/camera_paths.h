// Camera paths for citybench, generated from a baked city (world coordinates, DESIGN camera convention).
#pragma once

#include "city/baked_city.h"
#include "city/camera.h"

#include <vector>

namespace city {

struct StreetLine {
    bool alongX = true;       // the street runs along +X (a grid row) or along +Z (a grid column)
    double from = 0, to = 0;  // local coordinate along the street where the walk starts and ends
    double across = 0;        // local coordinate across the street (z for alongX, x otherwise)
    double widthMetres = 0;   // empty cells across the street, times the cell size
    bool found = false;       // false: no empty run of cells, the walk follows the grid's middle line
};

// The longest straight run of empty grid cells (a street or avenue), centred across its width.
StreetLine findStreet(const BakedCity& city);

// A street-level walk: `frames` poses evenly along findStreet's line at eyeHeight above the ground (the
// baked terrain under the eye),
// looking along the street with a gentle +-25 degree yaw sway (pitch 0).
std::vector<CameraPose> streetWalk(const BakedCity& city, int frames, double eyeHeight = 1.7);

// citybench's street frames: chooseStreetPoses' places (street_poses.h), topped up from streetWalk's line
// where the grid has fewer.
std::vector<CameraPose> streetPoses(const BakedCity& city, int frames, double eyeHeight = 1.7);

// A fly-over: `frames` poses on a circle around the grid's centre (radius 0.4 of the smaller grid side)
// at twice the tallest wall's height above the ground, facing the centre, looking down pitchDegrees.
std::vector<CameraPose> flyOver(const BakedCity& city, int frames, double pitchDegrees = -25.0);

// The high fly-over: `frames` poses `height` metres above the terrain, looking down pitchDegrees at points on
// a circle around the grid's centre (radius 0.25 of the smaller grid side), from wherever that puts the eye
// (outside the grid on a small city).
std::vector<CameraPose> highFlyOver(const BakedCity& city, int frames, double height = 1500.0,
                                    double pitchDegrees = -45.0);

// True when the pose's position lies inside the grid's XZ box and above the ground plane.
bool insideGridAboveGround(const BakedCity& city, const CameraPose& pose);

// Every `step`-th pose so that at most `count` remain, spread over the whole path (first and last kept).
std::vector<CameraPose> subsample(const std::vector<CameraPose>& poses, int count);

} // namespace city
