// The exact projection's fan of wedges (wedge_fan.h).
#include "city/wedge_fan.h"

#include <glm/trigonometric.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace city {

namespace {

constexpr double kExactPitchLimit = 60.0; // degrees: V is on the screen's edge there
constexpr double kParallelPitch = 1e-4;   // degrees: below, V is treated as infinitely far (columns)

CameraPose clampedPose(const CameraPose& pose)
{
    CameraPose clamped = pose;
    clamped.pitchDegrees = std::clamp(pose.pitchDegrees, -89.0, 89.0);
    return clamped;
}

// The shaders' boundary arithmetic (column.wedge.glsl rowsFromAnchor, fixedSegmentOf, fixedSegment,
// onSegment), in the same float operations.
struct FixedSegment {
    int j;
    float vertex, step; // the vertex at u = j * fixedRows, and the step per row
};

int rowsFromAnchor(const WedgeFan& fan, int row) { return (fan.side > 0.0f ? 1 : -1) * (fan.fixedAnchor - row); }

FixedSegment fixedSegment(const WedgeFan& fan, int k, int u) {
    const int j = std::clamp(u / fan.fixedRows, 0, fan.fixedCount - 2);
    const float f0 = fan.fixed[size_t(k) * size_t(fan.fixedCount) + size_t(j)];
    const float f1 = fan.fixed[size_t(k) * size_t(fan.fixedCount) + size_t(j) + 1];
    return {j, f0, (f1 - f0) / float(fan.fixedRows)};
}

float onSegment(const WedgeFan& fan, const FixedSegment& segment, int u) {
    return segment.vertex + float(u - segment.j * fan.fixedRows) * segment.step;
}

} // namespace

WedgeFan makeWedgeFan(const CameraPose& rawPose, const Viewport& viewport, double wedgeWidth,
                                  int subpixelBits) {
    const CameraPose pose = clampedPose(rawPose);
    wedgeWidth = std::clamp(wedgeWidth, 0.05, 4.0);
    WedgeFan fan;
    const double pitch = pose.pitchDegrees;
    if (std::abs(pitch) < kParallelPitch || std::abs(pitch) > kExactPitchLimit + 1e-9) {
        return fan;
    }
    const double w = viewport.width, h = viewport.height;
    const double p = glm::radians(pitch);
    const double tanY = std::tan(glm::radians(kVerticalFovDegrees) / 2.0);
    const double side = pitch > 0 ? 1.0 : -1.0;
    double vanishY = 0.5 * h * (1.0 + std::cos(p) / (std::sin(p) * tanY));
    vanishY = side > 0 ? std::max(vanishY, h) : std::min(vanishY, 0.0);
    const double nearest = std::max(side > 0 ? vanishY - h : -vanishY, 0.0);
    const double halfWidth = 0.5 * w;
    const double tMax = halfWidth / (nearest + 0.5);
    const double farthest = std::hypot(halfWidth, nearest + h);
    const double step = wedgeWidth / farthest;
    const double phiMax = std::atan(tMax);
    const int wedges = int(std::ceil(2.0 * phiMax / step));
    const double dPhi = 2.0 * phiMax / wedges;
    fan.wedges = wedges;
    fan.phiMax = phiMax;
    fan.dPhi = dPhi;
    fan.vanishX = float(halfWidth);
    fan.vanishY = float(vanishY);
    fan.side = float(side);
    fan.fixedAnchor = side > 0 ? viewport.height : 0;
    while (fan.fixedRows > 1 && tMax * fan.fixedRows > 32768.0) {
        fan.fixedRows /= 2;
    }
    const double subpixel = std::ldexp(1.0, -subpixelBits);
    const double grid = fan.fixedRows * subpixel;
    fan.fixedGrid = float(grid);
    fan.vertexBias = float(subpixel / 4);
    fan.boundaryT.resize(size_t(wedges) + 1);
    fan.middleT.resize(size_t(wedges) + 1);
    for (int k = 0; k <= wedges; ++k) {
        const double phi = -phiMax + k * dPhi;
        fan.boundaryT[size_t(k)] = float(std::tan(phi));
        fan.middleT[size_t(k)] = float(std::tan(phi + 0.5 * dPhi));
    }
    fan.fixedCount = (viewport.height + fan.fixedRows - 1) / fan.fixedRows + 1;
    fan.fixed.assign(size_t(wedges + 1) * size_t(fan.fixedCount), 0.0f);
    for (int k = 0; k <= wedges; ++k) {
        const double t = fan.boundaryT[size_t(k)];
        for (int j = 0; j < fan.fixedCount; ++j) {
            const double row = fan.fixedAnchor - side * j * fan.fixedRows;
            const double x = halfWidth + side * (double(fan.vanishY) - row) * t;
            const double snapped = std::floor(std::clamp(x, -65536.0, 65536.0) / grid + 0.5) * grid;
            fan.fixed[size_t(k) * size_t(fan.fixedCount) + size_t(j)] = float(snapped);
        }
    }
    // t = 0 is the screen line straight ahead (its ray the forward direction's XZ, scaled by |sin pitch|
    // as V's distance makes it), t = 1 a step of one pixel per pixel of distance from V to the right.
    const LocalCamera camera = makeLocalCamera(pose, {0, 0, 0}, viewport); // only the axes are used
    const double yaw = glm::radians(pose.yawDegrees);
    fan.rayStep = glm::normalize(glm::vec2(camera.right.x, camera.right.z));
    fan.rayBase = float(std::abs(std::sin(glm::radians(pose.pitchDegrees)))) * glm::vec2(float(std::cos(yaw)), float(std::sin(yaw)));
    return fan;
}

double WedgeFan::exactMiddleT(int wedge) const {
    return std::tan(-phiMax + (wedge + 0.5) * dPhi);
}

float WedgeFan::boundaryX(int k, int row) const {
    const int u = rowsFromAnchor(*this, row);
    return onSegment(*this, fixedSegment(*this, k, u), u);
}

float WedgeFan::boundaryAtCentre(int k, int row) const {
    const int u = rowsFromAnchor(*this, row), next = rowsFromAnchor(*this, row + 1);
    const FixedSegment segment = fixedSegment(*this, k, std::min(u, next));
    return 0.5f * (onSegment(*this, segment, u) + onSegment(*this, segment, next));
}

std::pair<int, int> WedgeFan::ownedPixels(int wedge, int row, int width) const {
    const float left = boundaryAtCentre(wedge, row);
    const float right = boundaryAtCentre(wedge + 1, row);
    const int x0 = int(std::clamp(std::ceil(left - 0.5f), 0.0f, float(width)));
    const int x1 = int(std::clamp(std::ceil(right - 0.5f), 0.0f, float(width)));
    return {x0, x1};
}

std::pair<int, int> WedgeFan::drawnRows(int wedge, const Viewport& viewport) const {
    int lo = 0, hi = viewport.height;
    const float tL = boundaryT[size_t(wedge)], tR = boundaryT[size_t(wedge) + 1];
    const float tOut = tL > 0.0f ? tL : (tR < 0.0f ? -tR : 0.0f);
    if (tOut > 0.0f) {
        const float reach = std::min((0.5f * float(viewport.width) + kWedgeOffscreenMargin) / tOut, 1e7f);
        const float h = float(viewport.height);
        if (side > 0.0f) {
            lo = int(std::clamp(std::floor(vanishY - reach), 0.0f, h));
        } else {
            hi = int(std::clamp(std::ceil(vanishY + reach), 0.0f, h));
        }
    }
    return {lo, hi};
}

glm::vec2 WedgeFan::ray(int wedge) const {
    return rayBase + rayStep * middleT[size_t(wedge)];
}

std::vector<float> WedgeFan::shaderTable() const
{
    std::vector<float> table(boundaryT.size() * 4, 0.0f);
    for (size_t k = 0; k < boundaryT.size(); ++k) {
        table[k * 4] = boundaryT[k];
        table[k * 4 + 2] = middleT[k];
    }
    return table;
}

} // namespace city
