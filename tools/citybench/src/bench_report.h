// citybench's measurements and the report writer (report.md, CSV, gnuplot scripts and PNGs).
#pragma once

#include "calibration.h"
#include "city/bake.h"
#include "city/camera.h"
#include "city/citybench.h"
#include "city/image.h"

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace city {

struct BenchFrame {
    CameraPose pose;
    int width = 0, height = 0;
    double columnGpuMs = 0, columnWallMs = 0; // column renderer: timer query, glFinish wall clock
    // The same renderer textured (wall ms), and the calibrated floor (TexturedFloor) timed beside it.
    double texturedWallMs = 0, floorWallMs = 0;
    double texturedOverFloor() const { return floorWallMs > 0 ? texturedWallMs / floorWallMs : 0.0; }
    double texturedOverReference() const {
        return referenceWallMs > 0 ? texturedWallMs / referenceWallMs : 0.0;
    }
    double referenceGpuMs = 0, referenceWallMs = 0; // original-mesh rasterizer
    // The compute-shader pipeline of the same renderer (Pipeline::Compute), when compared.
    bool compute = false;
    double computeGpuMs = 0, computeWallMs = 0, computeFragmentsPerPixel = 0;
    double computeChanged = 0;   // share of pixels differing from the geometry-shader image
    double computeMismatchModelled = 0;
    double ratioComputeWall() const { return referenceWallMs > 0 ? computeWallMs / referenceWallMs : 0.0; }
    double columnFragmentsPerPixel = 0, referenceFragmentsPerPixel = 0;
    uint32_t passes = 0, maxColumnSpans = 0;
    double mismatchModelled = 0, interiorModelled = 0, seeThroughModelled = 0; // fractions of pixels
    double mismatchOriginal = 0, interiorOriginal = 0;
    // The sampling floor: the modelled scene's reference against itself shifted a quarter of the widest wedge
    // sideways (a pixel's mean offset from its ray where wedges are widest); -1 = not measured (pitch sweep
    // only).
    double samplingFloor = -1;
    // Shader work counters (a second, counting render of the same frame; ColumnRendererOptions::gpuCounters).
    bool counters = false;
    uint64_t rays = 0, cellsVisited = 0, segmentTests = 0, hitsAccepted = 0, spansEmitted = 0;
    double cellsPerRay() const { return rays ? double(cellsVisited) / double(rays) : 0.0; }
    double testsPerRay() const { return rays ? double(segmentTests) / double(rays) : 0.0; }
    double spansPerRay() const { return rays ? double(spansEmitted) / double(rays) : 0.0; }
    double changedFromBaseline = -1; // flag sweep: share of pixels differing from the all-on image (-1: not compared)
    double ratioWall() const { return referenceWallMs > 0 ? columnWallMs / referenceWallMs : 0.0; }
    double ratioGpu() const { return referenceGpuMs > 0 ? columnGpuMs / referenceGpuMs : 0.0; }
};

struct BenchImages {
    ImageRGBA8 column, mesh, modelled;
};

struct BenchSweepRow {
    std::string sweep, scene, value; // value as printed
    std::string variant;             // pitch sweep: projection ("exact", "thesis")
    double x = 0;                    // value as plotted
    std::vector<BenchFrame> frames;
    // cell sweep only
    double bakeSeconds = 0;
    uint64_t bakeBytes = 0, cells = 0;
    uint32_t maxSegmentsPerCell = 0;
    double meanSegmentsPerCell = 0;
};

struct BenchSceneData {
    std::string name;
    uint64_t inputFaces = 0;
    double readSeconds = 0, bakeSeconds = 0;
    BakeReport report;
    int spansPerPass = 0;
    uint64_t meshTriangles = 0, meshWallTriangles = 0, meshBadPolygons = 0, modelledTriangles = 0;
    double meshGroundTolerance = 0,
           modelledGroundTolerance = 0; // metres: the terrain triangles' distance to the field
    std::string walkDescription;
    std::vector<BenchFrame> walk, fly,
        high;                      // street places, fly-over (pitch -25), high fly-over (-45 from 1,500 m)
    BenchImages images, flyImages; // the walk's middle frame, the first fly-over frame
    std::vector<std::string> notes;
    // The walk's middle pose, column renderer only, median of 3: class view against textured shading.
    double classesMs = 0, texturedMs = 0;
    // Texture filtering (issue 12): PSNR in dB of the textured frame against its 4x4 supersampled frame
    // (city/image_quality.h), the walk's middle pose and the first fly-over pose; 0 = not measured.
    double psnrWalk = 0, psnrFly = 0;
};

struct BenchData {
    std::string glRenderer;
    Viewport viewport;
    std::vector<BenchSceneData> scenes;
    std::vector<BenchSweepRow> sweeps;
    std::vector<CalibrationRow> calibration; // at the main viewport
    int calibrationSpans = 0, calibrationMaxVertices = 0;
};

std::string formatNumber(double value, int decimals);

// Writes report.md, frames.csv, scenes.csv, sweeps.csv, the .gp scripts and (gnuplot permitting) the
// PNG plots into options.out. Returns the report's path.
std::filesystem::path writeBenchReport(const BenchData& data, const BenchOptions& options, std::ostream& log);

BenchSceneSummary summarise(const BenchSceneData& scene);

} // namespace city
