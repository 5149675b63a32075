// The offscreen side of cityplay: camera path, frames, screenshot and statistics.
#include "city/player.h"

#include "city/picking.h"

#include "city/error.h"
#include "city/frame_recorder.h"
#include "city/gl_context.h"
#include "city/image_quality.h"
#include "city/render_target.h"

#include <epoxy/gl.h>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

namespace city {

CameraPose defaultPose(const BakedCity& city)
{
    const Manifest& m = city.manifest;
    // Outside the south-west corner of the walls' bounds, looking at their centre: two facades in
    // perspective, the street and the sky, and never inside a wall.
    const double centreX = 0.5 * (double(m.sceneMin[0]) + double(m.sceneMax[0]));
    const double centreZ = 0.5 * (double(m.sceneMin[2]) + double(m.sceneMax[2]));
    const double extent = std::max(double(m.sceneMax[0]) - m.sceneMin[0], double(m.sceneMax[2]) - m.sceneMin[2]);
    const double back = std::clamp(0.15 * extent, 10.0, 60.0);
    const double localX = double(m.sceneMin[0]) - back;
    const double localZ = double(m.sceneMin[2]) - back;
    CameraPose pose;
    // Eye 1.7 m above the highest terrain sample, so above the terrain under it too (on a hillside the
    // lowest ground may lie far below it): outside the samples the terrain goes on at its edge heights
    // (clamped), so a corner on a hillside would otherwise stand behind a plateau hiding the whole city.
    double ground = double(m.groundHeight);
    for (uint32_t bits : city.terrain.texels) {
        ground = std::max(ground, double(bitsFloat(bits)));
    }
    pose.position = {m.origin[0] + localX, m.origin[1] + ground + 1.7, m.origin[2] + localZ};
    pose.yawDegrees = glm::degrees(std::atan2(centreZ - localZ, centreX - localX));
    pose.pitchDegrees = 0;
    return pose;
}

std::vector<CameraPose> readCameraPath(const std::filesystem::path& file)
{
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) {
        throw Error(ExitCode::NoInput, "cannot open camera path '" + file.string() + "': no such file");
    }
    if (std::filesystem::is_directory(file, ec)) {
        throw Error(ExitCode::NoInput, "cannot open camera path '" + file.string() + "': it is a folder");
    }
    std::ifstream in(file);
    if (!in) {
        throw Error(ExitCode::NoInput, "cannot open camera path '" + file.string() + "': cannot be read");
    }
    std::vector<CameraPose> poses;
    std::string line;
    for (size_t number = 1; std::getline(in, line); ++number) {
        line = line.substr(0, line.find('#'));
        std::istringstream fields(line);
        double values[5];
        int count = 0;
        std::string token;
        while (fields >> token) {
            if (count == 5) {
                throwInputError(file.string(), number, "more than 5 numbers (expected: x y z yaw pitch)");
            }
            size_t used = 0;
            try {
                values[count] = std::stod(token, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != token.size() || !std::isfinite(values[count])) {
                throwInputError(file.string(), number, "'" + token + "' is not a finite number");
            }
            ++count;
        }
        if (count == 0) {
            continue;
        }
        if (count != 5) {
            throwInputError(file.string(), number, "expected 5 numbers (x y z yaw pitch), found " + std::to_string(count));
        }
        CameraPose pose;
        pose.position = {values[0], values[1], values[2]};
        pose.yawDegrees = values[3];
        pose.pitchDegrees = std::clamp(values[4], -89.0, 89.0); // as --pitch and the mouse are
        poses.push_back(pose);
    }
    if (poses.empty()) {
        throw Error(ExitCode::Input, file.string() + ": the camera path holds no pose");
    }
    return poses;
}

std::string cameraPathLine(const CameraPose& pose)
{
    char line[160];
    std::snprintf(line, sizeof line, "%.3f %.3f %.3f %.2f %.2f", pose.position.x, pose.position.y, pose.position.z,
                  pose.yawDegrees, pose.pitchDegrees);
    return line;
}

namespace {

struct Summary {
    double min = 0, median = 0, max = 0;
};

Summary summarize(std::vector<double> values)
{
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    return {values.front(), n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]), values.back()};
}

} // namespace

OffscreenReport runOffscreen(const PlayerSettings& settings)
{
    const BakedCity city = readBakedCity(settings.baked, settings.format);
    std::vector<CameraPose> poses;
    if (!settings.path.empty()) {
        poses = readCameraPath(settings.path);
    } else {
        CameraPose pose = defaultPose(city);
        if (settings.camera) {
            pose.position = *settings.camera;
        }
        pose.yawDegrees = settings.yawDegrees.value_or(pose.yawDegrees);
        pose.pitchDegrees = settings.pitchDegrees.value_or(pose.pitchDegrees);
        poses.push_back(pose);
    }
    const int frames = settings.frames.value_or(settings.path.empty() ? 1 : int(poses.size()));
    if (frames < 1) {
        throw Error(ExitCode::Usage, "--frames must be at least 1");
    }

    std::optional<FrameRecorder> recorder; // before the GL context: an unwritable folder fails at once
    if (!settings.record.empty()) {
        recorder.emplace(settings.record);
    }

    OffscreenContext context;
    ColumnRendererOptions options = settings.renderer;
    if (!settings.textures.empty()) {
        options.textures = loadTextureSet(settings.textures);
    }
    ColumnRenderer renderer(city, std::move(options));
    RenderTarget target(settings.size.width, settings.size.height);
    const double pixels = double(settings.size.width) * double(settings.size.height);

    OffscreenReport report;
    report.renderer = context.renderer();
    report.frames = frames;
    std::vector<double> wall, gpu, perPixel;
    for (int frame = 0; frame < frames; ++frame) {
        target.bind();
        const auto start = std::chrono::steady_clock::now();
        // The last frame also picks (top-left pixel coordinates to GL's bottom-left ones).
        std::optional<std::array<int, 2>> pickPixel;
        if (settings.pick && frame == frames - 1) {
            pickPixel = std::array<int, 2>{(*settings.pick)[0], settings.size.height - 1 - (*settings.pick)[1]};
        }
        const FrameStats stats =
            renderer.render(poses[size_t(frame) % poses.size()], settings.size, settings.shading, true, pickPixel);
        if (stats.picked) {
            report.pickJson = pickJson(city, (*settings.pick)[0], (*settings.pick)[1], *stats.picked);
        }
        glFinish();
        const auto end = std::chrono::steady_clock::now();
        wall.push_back(std::chrono::duration<double, std::milli>(end - start).count());
        gpu.push_back(stats.gpuMilliseconds);
        perPixel.push_back(double(target.countFragments()) / pixels);
        report.fragmentShaderInvocations += stats.fragments;
        report.passesMax = std::max(report.passesMax, stats.passes);
        report.maxColumnSpans = std::max(report.maxColumnSpans, stats.maxColumnSpans);
        if (stats.counters.valid) {
            GpuCounters& c = report.counters;
            c.valid = true;
            c.cellsVisited += stats.counters.cellsVisited;
            c.segmentTests += stats.counters.segmentTests;
            c.hitsAccepted += stats.counters.hitsAccepted;
            c.spansEmitted += stats.counters.spansEmitted;
            c.rays += stats.counters.rays;
        }
        if (recorder) {
            const std::filesystem::path file = recorder->write(target.readColor());
            if (settings.onFrameRecorded) {
                settings.onFrameRecorded(recorder->framesWritten(), frames, file);
            }
        }
    }
    const Summary w = summarize(wall), g = summarize(gpu), f = summarize(perPixel);
    report.wallMsMin = w.min;
    report.wallMsMedian = w.median;
    report.wallMsMax = w.max;
    report.gpuMsMin = g.min;
    report.gpuMsMedian = g.median;
    report.gpuMsMax = g.max;
    double total = 0;
    for (double value : perPixel) {
        total += value;
    }
    report.fragmentsPerPixel = total / double(perPixel.size());
    report.fragmentsPerPixelMin = f.min;
    report.fragmentsPerPixelMax = f.max;

    if (!settings.screenshot.empty()) {
        writePng(target.readColor(), settings.screenshot);
    }
    if (settings.psnrFactor > 0) {
        const CameraPose& last = poses[size_t(frames - 1) % poses.size()];
        report.psnr = supersampledQuality(renderer, last, settings.size, settings.shading, settings.psnrFactor).psnr;
    }
    if (!settings.stats.empty()) {
        nlohmann::json json = {
            {"renderer", report.renderer},
            {"width", settings.size.width},
            {"height", settings.size.height},
            {"shading", settings.shading == Shading::Classes ? "classes" : "textured"},
            {"frames", report.frames},
            {"ms_per_frame_wall", {{"min", w.min}, {"median", w.median}, {"max", w.max}}},
            {"ms_per_frame_gpu", {{"min", g.min}, {"median", g.median}, {"max", g.max}}},
            {"fragments_per_pixel", report.fragmentsPerPixel},
            {"fragments_per_pixel_per_frame", {{"min", f.min}, {"max", f.max}}},
            {"fragment_shader_invocations_query", report.fragmentShaderInvocations},
            {"passes", report.passesMax},
            {"max_column_spans", report.maxColumnSpans},
            {"spans_per_pass", renderer.spansPerPass()},
            {"projection", settings.renderer.projection == Projection::Thesis ? "thesis" : "exact"},
            {"wedge_width", settings.renderer.wedgeWidth},
            {"pipeline", settings.renderer.pipeline == Pipeline::Compute ? "compute" : "gs"},
            {"spans", settings.renderer.spanOutput == SpanOutput::Quads ? "quads" : "resolve"},
            {"traversal",
             {{"skip_low_cells", settings.renderer.skipLowCells},
              {"skip_low_segments", settings.renderer.skipLowSegments},
              {"height_pyramid", settings.renderer.heightPyramid},
              {"early_exit", settings.renderer.earlyExit},
              {"empty_space_skipping", settings.renderer.emptySpaceSkipping}}},
        };
        if (settings.psnrFactor > 0) {
            json["psnr_supersampled"] = {{"factor", settings.psnrFactor}, {"db", std::isfinite(report.psnr) ? report.psnr : 999.0}};
        }
        if (report.counters.valid) {
            // Totals over all frames, and per frame; per ray is what the traversal costs a screen line.
            const GpuCounters& c = report.counters;
            const double perFrame = 1.0 / double(frames), perRay = c.rays ? 1.0 / double(c.rays) : 0.0;
            json["gpu_counters"] = {
                {"frames", frames},
                {"total",
                 {{"cells_visited", c.cellsVisited}, {"segment_tests", c.segmentTests}, {"hits_accepted", c.hitsAccepted},
                  {"spans_emitted", c.spansEmitted}, {"rays", c.rays}}},
                {"per_frame",
                 {{"cells_visited", double(c.cellsVisited) * perFrame}, {"segment_tests", double(c.segmentTests) * perFrame},
                  {"hits_accepted", double(c.hitsAccepted) * perFrame}, {"spans_emitted", double(c.spansEmitted) * perFrame},
                  {"rays", double(c.rays) * perFrame}}},
                {"per_ray",
                 {{"cells_visited", double(c.cellsVisited) * perRay}, {"segment_tests", double(c.segmentTests) * perRay},
                  {"hits_accepted", double(c.hitsAccepted) * perRay}, {"spans_emitted", double(c.spansEmitted) * perRay}}},
            };
        }
        const std::filesystem::path temporary = settings.stats.string() + ".tmp";
        {
            std::ofstream out(temporary);
            out << json.dump(2) << "\n";
            if (!out) {
                throw Error(ExitCode::Output, "cannot write statistics '" + settings.stats.string() + "'");
            }
        }
        std::error_code ec;
        std::filesystem::rename(temporary, settings.stats, ec);
        if (ec) {
            throw Error(ExitCode::Output, "cannot write statistics '" + settings.stats.string() + "': " + ec.message());
        }
    }
    return report;
}

} // namespace city
