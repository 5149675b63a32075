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
    // The matrices are built in double and rounded once: in float, eye + forward 12 km from the origin
    // is rounded to 1/1024 m, which pitched the view 9.3e-5 rad off and moved every row 0.06-0.08 px
    // (the far-field residual of runtime/README.md).
    const glm::dvec3 f = forwardFromYawPitch(pose.yawDegrees, pose.pitchDegrees);
    const glm::dvec3 r(-std::sin(yaw), 0.0, std::cos(yaw));
    const glm::dmat4 view = glm::lookAt(local, local + f, glm::normalize(glm::cross(r, f)));
    const glm::dmat4 projection = glm::perspective(glm::radians(kVerticalFovDegrees), double(viewport.width) / double(viewport.height),
                                                   double(kNearPlane), double(kFarPlane));
    camera.view = glm::mat4(view);
    camera.projection = glm::mat4(projection);
    camera.viewProjection = glm::mat4(projection * view);
    return camera;
}

} // namespace city
