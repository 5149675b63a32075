#include "city/camera_paths.h"
#include "city/street_poses.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace city {

namespace {

bool emptyCell(const BakedCity& city, uint32_t i, uint32_t j) { return cellCount(city.grid.at(i, j, 0)) == 0; }

glm::dvec3 world(const BakedCity& city, double x, double y, double z) {
    const auto& o = city.manifest.origin;
    return {o[0] + x, o[1] + y, o[2] + z};
}

} // namespace

StreetLine findStreet(const BakedCity& city) {
    const GridSpec& g = city.manifest.grid;
    const double cell = double(g.cellSize);
    StreetLine best;
    uint32_t bestLength = 0;
    double bestCentreDistance = 0;
    // One pass along rows (alongX) and one along columns; the outermost lines are skipped when possible.
    for (int axis = 0; axis < 2; ++axis) {
        const bool alongX = axis == 0;
        const uint32_t lines = alongX ? g.cellsZ : g.cellsX, length = alongX ? g.cellsX : g.cellsZ;
        const uint32_t first = lines > 2 ? 1 : 0, last = lines > 2 ? lines - 1 : lines;
        for (uint32_t line = first; line < last; ++line) {
            uint32_t run = 0;
            for (uint32_t k = 0; k <= length; ++k) {
                const bool empty = k < length && (alongX ? emptyCell(city, k, line) : emptyCell(city, line, k));
                if (empty) {
                    ++run;
                    continue;
                }
                if (run > 0) {
                    const double centre = std::abs(double(line) + 0.5 - 0.5 * double(lines)) +
                                          std::abs(double(k) - 0.5 * double(run) - 0.5 * double(length));
                    if (run > bestLength || (run == bestLength && centre < bestCentreDistance)) {
                        bestLength = run;
                        bestCentreDistance = centre;
                        best.alongX = alongX;
                        best.from = double(k - run);
                        best.to = double(k);
                        best.across = double(line);
                    }
                }
                run = 0;
            }
        }
    }
    if (bestLength < 4) {
        // No street: the grid's middle line along its longer side.
        StreetLine middle;
        middle.alongX = g.cellsX >= g.cellsZ;
        const double along = double(middle.alongX ? g.cellsX : g.cellsZ) * cell;
        const double across = double(middle.alongX ? g.cellsZ : g.cellsX) * cell;
        const double start = middle.alongX ? double(g.originX) : double(g.originZ);
        middle.from = start + 0.05 * along;
        middle.to = start + 0.95 * along;
        middle.across = (middle.alongX ? double(g.originZ) : double(g.originX)) + 0.5 * across;
        return middle;
    }
    // Widen across the street: neighbouring lines whose cells over the whole run are empty too.
    const auto i0 = uint32_t(best.from), i1 = uint32_t(best.to), line = uint32_t(best.across);
    auto lineEmpty = [&](uint32_t l) {
        for (uint32_t k = i0; k < i1; ++k)
            if (!(best.alongX ? emptyCell(city, k, l) : emptyCell(city, l, k)))
                return false;
        return true;
    };
    const uint32_t lines = best.alongX ? g.cellsZ : g.cellsX;
    uint32_t lo = line, hi = line;
    while (lo > 0 && lineEmpty(lo - 1))
        --lo;
    while (hi + 1 < lines && lineEmpty(hi + 1))
        ++hi;
    const double originAlong = best.alongX ? double(g.originX) : double(g.originZ);
    const double originAcross = best.alongX ? double(g.originZ) : double(g.originX);
    const double runMetres = (best.to - best.from) * cell;
    best.from = originAlong + double(i0) * cell + 0.05 * runMetres;
    best.to = originAlong + double(i1) * cell - 0.05 * runMetres;
    best.across = originAcross + 0.5 * double(lo + hi + 1) * cell;
    best.widthMetres = double(hi - lo + 1) * cell;
    best.found = true;
    return best;
}

std::vector<CameraPose> streetWalk(const BakedCity& city, int frames, double eyeHeight) {
    const StreetLine street = findStreet(city);
    std::vector<CameraPose> poses;
    for (int k = 0; k < frames; ++k) {
        const double t = frames > 1 ? double(k) / double(frames - 1) : 0.5;
        const double along = street.from + t * (street.to - street.from);
        // Eye height above the terrain under the eye (flat at the ground height without a terrain).
        const double x = street.alongX ? along : street.across, z = street.alongX ? street.across : along;
        const double y = std::max(double(city.manifest.groundHeight),
                                  double(terrainHeightAt(city.manifest.terrain, city.terrain, x, z))) +
                         eyeHeight;
        CameraPose pose;
        pose.position = street.alongX ? world(city, along, y, street.across) : world(city, street.across, y, along);
        pose.yawDegrees = (street.alongX ? 0.0 : 90.0) + 25.0 * std::sin(3.0 * std::numbers::pi * t);
        pose.pitchDegrees = 0;
        poses.push_back(pose);
    }
    return poses;
}

std::vector<CameraPose> streetPoses(const BakedCity& city, int frames, double eyeHeight) {
    StreetPoseOptions options;
    options.eyeHeight = eyeHeight;
    std::vector<CameraPose> poses;
    for (const StreetPose& p : chooseStreetPoses(city, frames, options))
        poses.push_back(p.pose);
    if (poses.size() < size_t(frames)) {
        const std::vector<CameraPose> line = streetWalk(city, frames - int(poses.size()), eyeHeight);
        poses.insert(poses.end(), line.begin(), line.end());
    }
    return poses;
}

std::vector<CameraPose> highFlyOver(const BakedCity& city, int frames, double height, double pitchDegrees) {
    const GridSpec& g = city.manifest.grid;
    const double sx = double(g.cellsX) * double(g.cellSize), sz = double(g.cellsZ) * double(g.cellSize);
    const double cx = double(g.originX) + 0.5 * sx, cz = double(g.originZ) + 0.5 * sz;
    const double radius = 0.25 * std::min(sx, sz);
    const double back =
        height / std::tan(-pitchDegrees * std::numbers::pi / 180.0); // eye to target, horizontally
    std::vector<CameraPose> poses;
    for (int k = 0; k < frames; ++k) {
        const double angle = 2.0 * std::numbers::pi * double(k) / double(std::max(frames, 1));
        const double tx = cx + radius * std::cos(angle), tz = cz + radius * std::sin(angle);
        const double yaw = angle + std::numbers::pi; // towards the centre, as the fly-over
        const double ground = std::max(double(city.manifest.groundHeight),
                                       double(terrainHeightAt(city.manifest.terrain, city.terrain, tx, tz)));
        CameraPose pose;
        pose.position = world(city, tx - back * std::cos(yaw), ground + height, tz - back * std::sin(yaw));
        pose.yawDegrees = std::fmod(yaw * 180.0 / std::numbers::pi, 360.0);
        pose.pitchDegrees = pitchDegrees;
        poses.push_back(pose);
    }
    return poses;
}

std::vector<CameraPose> flyOver(const BakedCity& city, int frames, double pitchDegrees) {
    const GridSpec& g = city.manifest.grid;
    const double sx = double(g.cellsX) * double(g.cellSize), sz = double(g.cellsZ) * double(g.cellSize);
    const double cx = double(g.originX) + 0.5 * sx, cz = double(g.originZ) + 0.5 * sz;
    const double radius = 0.4 * std::min(sx, sz);
    const double ground = double(city.manifest.groundHeight);
    const double y = ground + std::max(2.0 * (double(city.manifest.tallestWall) - ground), 10.0);
    std::vector<CameraPose> poses;
    for (int k = 0; k < frames; ++k) {
        const double angle = 2.0 * std::numbers::pi * double(k) / double(std::max(frames, 1));
        CameraPose pose;
        pose.position = world(city, cx + radius * std::cos(angle), y, cz + radius * std::sin(angle));
        pose.yawDegrees = std::fmod(angle * 180.0 / std::numbers::pi + 180.0, 360.0);
        pose.pitchDegrees = pitchDegrees;
        poses.push_back(pose);
    }
    return poses;
}

bool insideGridAboveGround(const BakedCity& city, const CameraPose& pose) {
    const GridSpec& g = city.manifest.grid;
    const auto& o = city.manifest.origin;
    const double x = pose.position.x - o[0], y = pose.position.y - o[1], z = pose.position.z - o[2];
    return x >= double(g.originX) && x <= double(g.originX) + double(g.cellsX) * double(g.cellSize) &&
           z >= double(g.originZ) && z <= double(g.originZ) + double(g.cellsZ) * double(g.cellSize) &&
           y > double(city.manifest.groundHeight);
}

std::vector<CameraPose> subsample(const std::vector<CameraPose>& poses, int count) {
    if (count <= 0 || size_t(count) >= poses.size())
        return poses;
    std::vector<CameraPose> out;
    for (int k = 0; k < count; ++k) {
        const size_t index = count > 1 ? size_t(std::llround(double(k) * double(poses.size() - 1) / double(count - 1)))
                                       : poses.size() / 2;
        out.push_back(poses[index]);
    }
    return out;
}

} // namespace city
