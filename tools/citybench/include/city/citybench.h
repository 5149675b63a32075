// citybench: the column renderer against the renderer a user would pick instead (depth-buffered
// rasterization of the original mesh), on the same GL context, over camera paths and parameter sweeps.
// Writes report.md, CSV files and gnuplot PNGs into an output folder. See tools/citybench/README.md.
#pragma once

#include "city/camera.h"
#include "city/column_renderer.h"

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace city {

struct BenchSceneSource {
    std::filesystem::path file; // .obj / .bcn / .txt input; empty when generated
    std::string generate;       // "boxes", "eixample", "city" (scene_generator.h) when file is empty
    uint32_t blocks = 100;      // generated: blocks (boxes: a near-square grid of this many boxes)
    uint64_t seed = 1;
    std::string name() const;   // file stem, or "<kind>-<blocks>"
};

// Parses a scene argument: a file path, or "gen:KIND[:BLOCKS]" (e.g. gen:city:10000).
BenchSceneSource parseBenchScene(const std::string& text, uint32_t defaultBlocks = 100);

struct BenchOptions {
    std::vector<BenchSceneSource> scenes;
    std::filesystem::path out;      // report folder (created)
    std::filesystem::path path;     // camera path file (cityplay --path format) replacing the generated walk
    double cellSize = 0;            // bake cell size, metres; 0 = the baker's automatic choice
    double shopHeight = 4.0;
    bool flatWallTops = false; // bake format v4's flat-topped rectangles (citybake --flat-wall-tops)
    Viewport viewport{1280, 720};
    int walkFrames = 16, flyFrames = 8;
    int highFrames = 4; // the high fly-over: pitch -45 from 1,500 m above the terrain
    // Seconds of rendering one scene's walk and fly-over may take (0 = no limit): the frame counts are
    // reduced (poses spread over the whole path) after timing a first frame. Sweeps are not limited.
    double sceneSeconds = 0;
    // Sweeps to run: any of "cell", "resolution", "pitch" (both projections), "budget", "flags" (the
    // chapter-6 optimisations off one by one). Empty = none.
    // "wedge": the exact projection's wedge width on fly-over poses.
    std::vector<std::string> sweeps{"cell", "resolution", "pitch", "budget", "flags", "wedge"};
    bool thesisProjection = false; // walk, fly-over and sweeps other than pitch: the thesis' projection
    float wedgeWidth = ColumnRendererOptions{}.wedgeWidth; // exact projection: widest wedge (px), all but the wedge sweep
    bool counters = true;          // cells visited / segment tests per ray from a second, counting render
    bool computePipeline = false;  // the column renderer on its compute pipeline instead of the geometry shader
    bool comparePipelines = true;  // walk, fly-over and pitch sweep: also time the compute pipeline (same image)
    // Scenes (by name) that get the cell, resolution, budget and flags sweeps; empty = every scene. The pitch
    // sweep runs on every scene (it is a target).
    std::vector<std::string> sweepScenes;
    int sweepFrames = 3; // walk poses per sweep value
    std::vector<double> cellSizes{1, 2, 4, 8, 16};
    std::vector<Viewport> resolutions{{320, 180}, {640, 360}, {960, 540}, {1280, 720}, {1280, 180}, {320, 720}};
    std::vector<double> pitches{-60, -45, -30, -15, 0, 15, 30, 45, 60};
    std::vector<int> budgets{0, 32, 16, 8, 4};
    std::vector<double> wedgeWidths{0.25, 0.5, 1, 2, 4};
    uint64_t maxSweepCells = uint64_t(1) << 25; // cell-size sweep: grids larger than this are skipped
    bool calibrate = true; // time the column renderer's pixel pattern without its traversal (see calibration.h)
    bool plots = true;  // run gnuplot on the generated .gp scripts
    bool images = true; // comparison PNGs (column | reference | diff) of one walk frame per scene
};

// What the report's headline says about one scene's walk, for tests and the main's exit line.
struct BenchSceneSummary {
    std::string name;
    int frames = 0;
    double columnWallMsMedian = 0, referenceWallMsMedian = 0;
    double columnFragmentsPerPixelMin = 0, columnFragmentsPerPixelMax = 0;
    double referenceFragmentsPerPixelMedian = 0;
    double mismatchModelledMax = 0, mismatchOriginalMax = 0; // differing pixel fractions
};

struct BenchResult {
    std::vector<BenchSceneSummary> scenes;
    std::filesystem::path report; // out/report.md
};

// Runs the benchmark; logs progress on `log`. Needs an EGL offscreen GL 4.5 context (creates one).
// Throws city::Error on unreadable input, an unusable output folder or a GL failure.
BenchResult runCityBench(const BenchOptions& options, std::ostream& log);

} // namespace city
