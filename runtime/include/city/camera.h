// The camera as users give it (DESIGN conventions): world position, yaw and pitch in degrees,
// forward = (cos(pitch)cos(yaw), sin(pitch), cos(pitch)sin(yaw)), vertical field of view 60 degrees.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <array>

namespace city {

struct CameraPose {
    glm::dvec3 position{0.0}; // world coordinates (double: UTM-sized values survive)
    double yawDegrees = 0;
    double pitchDegrees = 0;
};

struct Viewport {
    int width = 1280, height = 720;
};

constexpr double kVerticalFovDegrees = 60.0;
constexpr float kNearPlane = 0.1f;
constexpr float kFarPlane = 20000.0f;

// The camera in the scene's local frame (position minus the manifest origin, computed in double).
struct LocalCamera {
    glm::vec3 eye{0.0f};
    glm::vec3 forward{1, 0, 0}, right{0, 0, 1}, up{0, 1, 0};
    glm::mat4 view{1.0f}, projection{1.0f}, viewProjection{1.0f};
};

glm::dvec3 forwardFromYawPitch(double yawDegrees, double pitchDegrees);
LocalCamera makeLocalCamera(const CameraPose& pose, const std::array<double, 3>& sceneOrigin, const Viewport& viewport);

} // namespace city
