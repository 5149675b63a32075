// cityplay as a library: the offscreen batch renderer (screenshots, camera paths, timing statistics) and
// the interactive GLFW window. The executable only parses options into PlayerSettings.
#pragma once

#include "city/baked_io.h"
#include "city/camera.h"
#include "city/column_renderer.h"

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace city {

struct PlayerSettings {
    std::filesystem::path baked;
    TextureFileFormat format = TextureFileFormat::Binary; // preferred when the folder has both
    bool offscreen = false;
    Viewport size{1280, 720};
    std::optional<glm::dvec3> camera; // world coordinates; default: defaultPose()
    std::optional<double> yawDegrees, pitchDegrees;
    Shading shading = Shading::Textured;
    std::optional<int> frames;         // offscreen: frames to render (default 1, or one per path pose)
    std::filesystem::path path;        // camera path file (see readCameraPath)
    std::filesystem::path screenshot;  // offscreen: PNG of the last frame; window: name for P / F12
    std::filesystem::path stats;       // JSON statistics (offscreen)
    std::filesystem::path record;      // offscreen: every frame as record/frame_000000.png ... (FrameRecorder)
    // Called after each recorded frame is complete: frames written so far, frames in all, the file.
    std::function<void(int written, int frames, const std::filesystem::path& file)> onFrameRecorded;
    std::filesystem::path textures;    // folder of PNGs instead of the procedural set
    bool fly = false;                  // window: start in fly mode
    // Offscreen: the pixel (x from the left, y from the TOP, as in the screenshot) whose building the last
    // frame reports (OffscreenReport::pickJson; picking.h).
    std::optional<std::array<int, 2>> pick;
    int psnrFactor = 0;                // offscreen: > 0 measures the last pose's PSNR against factor x factor supersampling
    // Projection, traversal flags and GPU counters (textures come from `textures` above).
    ColumnRendererOptions renderer;
};

// On the ground (eye height 1.7 m above groundHeight) outside the south-west (min x, min z) corner of the
// walls' bounds, 15% of their extent back (10..60 m), looking at their centre. World coordinates.
CameraPose defaultPose(const BakedCity& city);

// A camera path: one pose a line, "x y z yaw pitch" (world coordinates, degrees), separated by blanks;
// '#' starts a comment; blank lines are ignored; pitch is clamped to +-89 degrees. Throws city::Error(ExitCode::NoInput) when the file is
// missing, ExitCode::Input with "file:line: what" for a malformed line or an empty path.
std::vector<CameraPose> readCameraPath(const std::filesystem::path& file);

// One camera path line for `pose`, "x y z yaw pitch" (millimetres, hundredths of a degree), without the
// newline: what the window's K key prints, so that a path can be made by walking it.
std::string cameraPathLine(const CameraPose& pose);

struct OffscreenReport {
    std::string renderer;
    int frames = 0;
    double wallMsMin = 0, wallMsMedian = 0, wallMsMax = 0;
    double gpuMsMin = 0, gpuMsMedian = 0, gpuMsMax = 0;
    double fragmentsPerPixel = 0, fragmentsPerPixelMin = 0, fragmentsPerPixelMax = 0; // exact counts
    uint64_t fragmentShaderInvocations = 0; // pipeline-statistics cross-check, all frames
    uint32_t passesMax = 0;
    uint32_t maxColumnSpans = 0;
    double psnr = 0; // dB against the supersampled frame (settings.psnrFactor > 0)
    GpuCounters counters; // summed over all frames (valid with settings.renderer.gpuCounters)
    std::string pickJson; // with settings.pick: what drew that pixel in the last frame (pickJson in picking.h)
};

// Renders offscreen, records every frame if asked (the folder is prepared before rendering starts), writes
// the screenshot of the last frame and the statistics JSON if asked. Throws city::Error.
OffscreenReport runOffscreen(const PlayerSettings& settings);

// Opens the window and runs until it is closed. Throws city::Error(ExitCode::Runtime) without a display.
void runWindow(const PlayerSettings& settings);

} // namespace city
