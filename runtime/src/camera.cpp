#include "city/camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace city {

glm::dvec3 forwardFromYawPitch(double yawDegrees, double pitchDegrees)
{
    const double yaw = glm::radians(yawDegrees), pitch = glm::radians(pitchDegrees);
    return {std::cos(pitch) * std::cos(yaw), std::sin(pitch), std::cos(pitch) * std::sin(yaw)};
}

LocalCamera makeLocalCamera(const CameraPose& pose, const std::array<double, 3>& sceneOrigin, const Viewport& viewport)
{
    LocalCamera camera;
    // The subtraction happens in double: world coordinates may be UTM-sized.
    const glm::dvec3 local = pose.position - glm::dvec3(sceneOrigin[0], sceneOrigin[1], sceneOrigin[2]);
    camera.eye = glm::vec3(local);
    const double yaw = glm::radians(pose.yawDegrees);
    camera.forward = glm::vec3(forwardFromYawPitch(pose.yawDegrees, pose.pitchDegrees));
    // Right from the yaw alone stays defined when looking straight up or down.
    camera.right = glm::vec3(glm::dvec3(-std::sin(yaw), 0.0, std::cos(yaw)));
    camera.up = glm::normalize(glm::cross(camera.right, camera.forward));
    camera.view = glm::lookAt(camera.eye, camera.eye + camera.forward, camera.up);
    const float aspect = float(viewport.width) / float(viewport.height);
    camera.projection = glm::perspective(float(glm::radians(kVerticalFovDegrees)), aspect, kNearPlane, kFarPlane);
    camera.viewProjection = camera.projection * camera.view;
    return camera;
}

} // namespace city
