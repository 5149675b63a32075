#include "bench_report.h"
#include "city/error.h"
#include "city/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

namespace city {

namespace fs = std::filesystem;

std::string formatNumber(double value, int decimals) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(decimals) << value;
    return s.str();
}

namespace {

struct Range {
    double min = 0, median = 0, max = 0;
    size_t count = 0;
};

Range range(std::vector<double> v) {
    Range r;
    r.count = v.size();
    if (v.empty())
        return r;
    std::sort(v.begin(), v.end());
    r.min = v.front();
    r.max = v.back();
    r.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    return r;
}

using Field = std::function<double(const BenchFrame&)>;

Range over(const std::vector<BenchFrame>& frames, const Field& field) {
    std::vector<double> v;
    for (const BenchFrame& f : frames)
        v.push_back(field(f));
    return range(v);
}

const Field kColumnWall = [](const BenchFrame& f) { return f.columnWallMs; };
const Field kReferenceWall = [](const BenchFrame& f) { return f.referenceWallMs; };
const Field kColumnGpu = [](const BenchFrame& f) { return f.columnGpuMs; };
const Field kReferenceGpu = [](const BenchFrame& f) { return f.referenceGpuMs; };
const Field kRatioWall = [](const BenchFrame& f) { return f.ratioWall(); };
const Field kRatioGpu = [](const BenchFrame& f) { return f.ratioGpu(); };
const Field kColumnFpp = [](const BenchFrame& f) { return f.columnFragmentsPerPixel; };
const Field kReferenceFpp = [](const BenchFrame& f) { return f.referenceFragmentsPerPixel; };
const Field kMismatchModelled = [](const BenchFrame& f) { return 100.0 * f.mismatchModelled; };
const Field kInteriorModelled = [](const BenchFrame& f) { return 100.0 * f.interiorModelled; };
const Field kMismatchOriginal = [](const BenchFrame& f) { return 100.0 * f.mismatchOriginal; };
const Field kInteriorOriginal = [](const BenchFrame& f) { return 100.0 * f.interiorOriginal; };
const Field kPasses = [](const BenchFrame& f) { return double(f.passes); };
const Field kComputeWall = [](const BenchFrame& f) { return f.computeWallMs; };
const Field kRatioCompute = [](const BenchFrame& f) { return f.ratioComputeWall(); };
const Field kComputeChanged = [](const BenchFrame& f) { return 100.0 * f.computeChanged; };
bool haveCompute(const std::vector<BenchFrame>& frames) {
    return !frames.empty() && std::all_of(frames.begin(), frames.end(), [](const BenchFrame& f) { return f.compute; });
}
const Field kCells = [](const BenchFrame& f) { return f.cellsPerRay(); };
const Field kTests = [](const BenchFrame& f) { return f.testsPerRay(); };
const Field kSpans = [](const BenchFrame& f) { return f.spansPerRay(); };
const Field kChanged = [](const BenchFrame& f) { return 100.0 * f.changedFromBaseline; };

bool haveCounters(const std::vector<BenchFrame>& frames) {
    return !frames.empty() && std::all_of(frames.begin(), frames.end(), [](const BenchFrame& f) { return f.counters; });
}

// "12.3" or "–" when the frames carry no counters.
std::string counterCell(const std::vector<BenchFrame>& frames, const Field& field) {
    return haveCounters(frames) ? formatNumber(range([&] {
                                                   std::vector<double> v;
                                                   for (const BenchFrame& f : frames)
                                                       v.push_back(field(f));
                                                   return v;
                                               }())
                                                   .median,
                                               1)
                                : std::string("–");
}

std::string med(const Range& r, int d) { return formatNumber(r.median, d); }
std::string mmm(const Range& r, int d) {
    return formatNumber(r.median, d) + " [" + formatNumber(r.min, d) + "–" + formatNumber(r.max, d) + "]";
}

std::string bytesText(uint64_t bytes) {
    if (bytes >= (uint64_t(1) << 20))
        return formatNumber(double(bytes) / double(1 << 20), 1) + " MiB";
    return formatNumber(double(bytes) / 1024.0, 1) + " KiB";
}

void writeFile(const fs::path& file, const std::string& text) {
    const fs::path tmp = file.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        if (!out)
            throw Error(ExitCode::Output, file.string() + ": cannot write");
    }
    fs::rename(tmp, file);
}

std::vector<const BenchSweepRow*> rowsOf(const BenchData& data, const std::string& sweep, const std::string& scene = "") {
    std::vector<const BenchSweepRow*> rows;
    for (const BenchSweepRow& r : data.sweeps)
        if (r.sweep == sweep && (scene.empty() || r.scene == scene))
            rows.push_back(&r);
    return rows;
}

std::vector<std::string> scenesOf(const BenchData& data, const std::string& sweep) {
    std::vector<std::string> names;
    for (const BenchSweepRow& r : data.sweeps)
        if (r.sweep == sweep && std::find(names.begin(), names.end(), r.scene) == names.end())
            names.push_back(r.scene);
    return names;
}

void framesCsv(std::ostringstream& c, const std::string& scene, const std::string& path, const std::vector<BenchFrame>& frames) {
    for (size_t k = 0; k < frames.size(); ++k) {
        const BenchFrame& f = frames[k];
        c << scene << ',' << path << ',' << k << ',' << f.width << ',' << f.height << ',' << std::setprecision(10)
          << f.pose.position.x << ',' << f.pose.position.y << ',' << f.pose.position.z << ',' << std::setprecision(6)
          << f.pose.yawDegrees << ',' << f.pose.pitchDegrees << ',' << f.columnGpuMs << ',' << f.columnWallMs << ','
          << f.referenceGpuMs << ',' << f.referenceWallMs << ',' << f.ratioGpu() << ',' << f.ratioWall() << ','
          << f.columnFragmentsPerPixel << ',' << f.referenceFragmentsPerPixel << ',' << f.passes << ',' << f.maxColumnSpans
          << ',' << f.mismatchModelled << ',' << f.interiorModelled << ',' << f.seeThroughModelled << ','
          << f.mismatchOriginal << ',' << f.interiorOriginal << ',';
        if (f.counters)
            c << f.cellsPerRay() << ',' << f.testsPerRay() << ',' << f.spansPerRay() << ',' << f.rays;
        else
            c << ",,,";
        c << ',' << (f.changedFromBaseline >= 0 ? std::to_string(f.changedFromBaseline) : std::string());
        c << ',' << (f.samplingFloor >= 0 ? std::to_string(f.samplingFloor) : std::string()) << '\n';
    }
}

const char* kFrameCsvHeader =
    "scene,path,frame,width,height,x,y,z,yaw,pitch,column_gpu_ms,column_wall_ms,reference_gpu_ms,reference_wall_ms,"
    "ratio_gpu,ratio_wall,column_fragments_per_pixel,reference_fragments_per_pixel,column_passes,column_max_spans,"
    "mismatch_modelled,interior_modelled,see_through_modelled,mismatch_original,interior_original,"
    "cells_visited_per_column,segment_tests_per_column,spans_per_column,rays,changed_from_baseline,sampling_floor\n";

// The headline table over one path of every scene.
void pathTable(std::ostringstream& md, const BenchData& data, bool walk) {
    md << "| scene | frames | column ms | reference ms | column / reference | column faster | column GPU ms | reference GPU ms "
          "| fragments/pixel column | fragments/pixel reference | mismatch vs modelled % | vs original % | passes | cells/ray | "
          "segment tests/ray | compute ms | compute / reference | compute faster | compute ≠ GS px % |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const BenchSceneData& s : data.scenes) {
        const std::vector<BenchFrame>& frames = walk ? s.walk : s.fly;
        if (frames.empty())
            continue;
        size_t faster = 0;
        for (const BenchFrame& f : frames)
            faster += f.columnWallMs < f.referenceWallMs;
        const Range cf = over(frames, kColumnFpp);
        md << "| " << s.name << " | " << frames.size() << " | " << mmm(over(frames, kColumnWall), 1) << " | "
           << mmm(over(frames, kReferenceWall), 1) << " | " << mmm(over(frames, kRatioWall), 2) << " | " << faster << "/"
           << frames.size() << " | " << med(over(frames, kColumnGpu), 1) << " | " << med(over(frames, kReferenceGpu), 1) << " | "
           << (cf.min == cf.max ? formatNumber(cf.min, 4) : formatNumber(cf.min, 4) + "–" + formatNumber(cf.max, 4)) << " | "
           << mmm(over(frames, kReferenceFpp), 2) << " | " << mmm(over(frames, kMismatchModelled), 2) << " | "
           << mmm(over(frames, kMismatchOriginal), 2) << " | " << formatNumber(over(frames, kPasses).max, 0) << " | "
           << counterCell(frames, kCells) << " | " << counterCell(frames, kTests) << " | ";
        if (haveCompute(frames)) {
            size_t computeFaster = 0;
            for (const BenchFrame& f : frames)
                computeFaster += f.computeWallMs < f.referenceWallMs;
            md << mmm(over(frames, kComputeWall), 1) << " | " << mmm(over(frames, kRatioCompute), 2) << " | " << computeFaster << "/"
               << frames.size() << " | " << formatNumber(over(frames, kComputeChanged).max, 3) << " |\n";
        } else {
            md << "– | – | – | – |\n";
        }
    }
}

std::string runGnuplot(const fs::path& out, const std::string& script) {
    const std::string command = "cd '" + out.string() + "' && gnuplot '" + script + "' 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe)
        return "cannot run gnuplot";
    std::string output;
    char buffer[512];
    while (fgets(buffer, sizeof buffer, pipe))
        output += buffer;
    const int status = pclose(pipe);
    return status == 0 ? "" : (output.empty() ? "gnuplot failed (is it installed? scripts/install-deps.sh)" : output);
}

constexpr const char* kPlotHeader =
    "set terminal pngcairo size 960,600 font ',11' noenhanced\nset grid\nset key outside right top\n";

} // namespace

BenchSceneSummary summarise(const BenchSceneData& s) {
    BenchSceneSummary r;
    r.name = s.name;
    r.frames = int(s.walk.size());
    r.columnWallMsMedian = over(s.walk, kColumnWall).median;
    r.referenceWallMsMedian = over(s.walk, kReferenceWall).median;
    const Range cf = over(s.walk, kColumnFpp);
    r.columnFragmentsPerPixelMin = cf.min;
    r.columnFragmentsPerPixelMax = cf.max;
    r.referenceFragmentsPerPixelMedian = over(s.walk, kReferenceFpp).median;
    r.mismatchModelledMax = over(s.walk, kMismatchModelled).max / 100.0;
    r.mismatchOriginalMax = over(s.walk, kMismatchOriginal).max / 100.0;
    return r;
}

fs::path writeBenchReport(const BenchData& data, const BenchOptions& options, std::ostream& log) {
    const fs::path& out = options.out;
    std::ostringstream md;
    const std::string size = std::to_string(data.viewport.width) + "x" + std::to_string(data.viewport.height);
    md << "# citybench: column renderer against conventional rasterization\n\n"
       << "GL renderer: `" << data.glRenderer << "`. Frames " << size << ", class view, both renderers in one GL context, "
       << "alternating frame by frame (the order swaps every frame). **column** = the thesis' geometry-shader column "
          "renderer on the baked city; **reference** = depth-buffered rasterization of the original input mesh (every "
          "face, sloped roofs included; `runtime/src/mesh_renderer.cpp`), what a user would pick instead. "
       << "`ms` is wall-clock time between two glFinish calls; GPU ms are GL timer queries (on llvmpipe both measure the "
          "same CPU work, timer queries less reliably). Each cell reads median [min–max] over the frames. "
       << "**Mismatch vs modelled** is the share of pixels whose class differs between the column renderer and a "
          "depth-buffered rasterization of the modelled scene (the kept walls as baked + the input's flat roofs, "
          "`ReferenceRenderer`): the algorithm's error, mostly 1-pixel boundary differences. **vs original** compares "
          "against the original-mesh rasterization: modelling error (sloped roofs, dropped faces) included. Fragments "
          "per pixel are exact (RenderTarget's counter attachment). Terrain: both references stand on the baked terrain, "
          "the original-mesh one on its height field's quads, the modelled scene's `ReferenceRenderer` on the height "
          "field as the format defines it (bilinear, drawn within 5 mm; clamped beyond the samples, out to the far "
          "plane), so on a scene with terrain (Linz) the mismatch vs modelled compares the same ground.\n\n";
    md << "Cells visited and segment tests per ray come from the shader's own counters (ColumnRendererOptions::gpuCounters) "
          "in a second, untimed render of each frame; a ray is a screen column (thesis projection) or a screen line through "
          "the vertical vanishing point (exact projection). `–`: counters unavailable.\n\n";

    // Scenes and bake.
    md << "## Scenes and bake\n\n"
       << "| scene | input faces | walls kept | grid | cell m | max/cell | mean/non-empty cell | bake s | read s | grid+lists+segments "
          "| reference triangles (walls) | modelled triangles | spans/pass K |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::ostringstream scenesCsv;
    scenesCsv << "scene,input_faces,walls_kept,cells_x,cells_z,cell_size,max_segments_per_cell,mean_segments_per_nonempty_cell,"
                 "bake_s,read_s,grid_bytes,list_bytes,segment_bytes,reference_triangles,reference_wall_triangles,"
                 "modelled_triangles,spans_per_pass,walk_frames,fly_frames\n";
    for (const BenchSceneData& s : data.scenes) {
        const BakeReport& b = s.report;
        md << "| " << s.name << " | " << s.inputFaces << " | " << b.wallsKept << " | " << b.cellsX << "x" << b.cellsZ << " | "
           << formatNumber(b.cellSize, 2) << " | " << b.maxSegmentsPerCell << " | " << formatNumber(b.meanSegmentsPerNonEmptyCell, 1)
           << " | " << formatNumber(s.bakeSeconds, 2) << " | " << formatNumber(s.readSeconds, 2) << " | "
           << bytesText(b.gridBytes + b.listBytes + b.segmentBytes) << " | " << s.meshTriangles << " (" << s.meshWallTriangles
           << ") | " << s.modelledTriangles << " | " << s.spansPerPass << " |\n";
        scenesCsv << s.name << ',' << s.inputFaces << ',' << b.wallsKept << ',' << b.cellsX << ',' << b.cellsZ << ','
                  << b.cellSize << ',' << b.maxSegmentsPerCell << ',' << b.meanSegmentsPerNonEmptyCell << ',' << s.bakeSeconds
                  << ',' << s.readSeconds << ',' << b.gridBytes << ',' << b.listBytes << ',' << b.segmentBytes << ','
                  << s.meshTriangles << ',' << s.meshWallTriangles << ',' << s.modelledTriangles << ',' << s.spansPerPass << ','
                  << s.walk.size() << ',' << s.fly.size() << '\n';
    }
    md << "\nBake s = bakeScene in process (extract, rasterize, pack; no file writing). Modelled triangles include the ground "
          "rings.\n\n";
    for (const BenchSceneData& s : data.scenes)
        for (const std::string& n : s.notes)
            md << "- " << s.name << ": " << n << "\n";

    // Headline.
    md << "\n## Street-level walk (" << size << ")\n\n";
    for (const BenchSceneData& s : data.scenes)
        md << "- " << s.name << ": " << s.walkDescription << "\n";
    md << "\n";
    pathTable(md, data, true);
    {
        size_t frames = 0, faster = 0;
        double worst = 0;
        std::string worstScene;
        double fppMin = 1e9, fppMax = 0;
        for (const BenchSceneData& s : data.scenes)
            for (const BenchFrame& f : s.walk) {
                ++frames;
                faster += f.columnWallMs < f.referenceWallMs;
                if (f.ratioWall() > worst) {
                    worst = f.ratioWall();
                    worstScene = s.name;
                }
                fppMin = std::min(fppMin, f.columnFragmentsPerPixel);
                fppMax = std::max(fppMax, f.columnFragmentsPerPixel);
            }
        size_t computeFrames = 0, computeFaster = 0;
        double computeWorst = 0;
        for (const BenchSceneData& sc : data.scenes)
            for (const BenchFrame& f : sc.walk)
                if (f.compute) {
                    ++computeFrames;
                    computeFaster += f.computeWallMs < f.referenceWallMs;
                    computeWorst = std::max(computeWorst, f.ratioComputeWall());
                }
        md << "\nReading: the column renderer (geometry shader, the thesis' pipeline) was faster than the original-mesh "
              "rasterizer on " << faster << " of " << frames
           << " walk frames; its worst frame took " << formatNumber(worst, 2) << "x the reference's time (" << worstScene
           << "). Column fragments per pixel ranged " << formatNumber(fppMin, 4) << "–" << formatNumber(fppMax, 4)
           << " (the design's limit is exactly 1.0); the reference's overdraw is its median fragments per pixel.";
        if (computeFrames)
            md << " The compute pipeline was faster than the reference on " << computeFaster << " of " << computeFrames
               << " walk frames (worst " << formatNumber(computeWorst, 2) << "x); its fragments are those of the final "
                  "full-screen copy (1.0 per pixel).";
        md << "\n";
    }
    md << "\n## Fly-over (" << size << ", pitch -25°, twice the tallest wall)\n\n";
    pathTable(md, data, false);

    // Pitch sweep.
    const std::vector<std::string> pitchScenes = scenesOf(data, "pitch");
    auto pitchRow = [&](const std::string& scene, double pitch, const std::string& variant) -> const BenchSweepRow* {
        for (const BenchSweepRow* r : rowsOf(data, "pitch", scene))
            if (r->x == pitch && r->variant == variant && r->frames.size() >= 2)
                return r;
        return nullptr;
    };
    if (!pitchScenes.empty()) {
        md << "\n## Pitch sweep (" << size << "): exact projection against the thesis' projection\n\nTwo poses per pitch: the "
              "walk's middle pose (eye 1.7 m) and the first fly-over pose. Mismatch against the modelled scene in % of pixels, "
              "`street / fly`; ms are medians of the two poses. Sampling floor: the reference against itself drawn a quarter of the "
              "widest wedge to the right (" << formatNumber(0.25 * options.wedgeWidth, 3) << " px, the mean distance of a pixel "
              "centre from its ray where wedges are widest): what two exact renderers sampling that far apart differ by, at "
              "edges and where buildings are smaller than a pixel.\n\n"
              "`exact ½` is the exact projection with wedges half as wide (`--wedge-width`).\n\n"
              "| scene | pitch | exact: mismatch % | exact ½: mismatch % | sampling floor % | thesis: mismatch % | "
              "exact ms | exact ½ ms | thesis ms | compute (exact) ms | reference ms | exact cells/ray |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        double worst[3] = {0, 0, 0}, worstPitch[3] = {0, 0, 0}, worstFloor = 0, worstExcess = 0;
        std::string worstScene[3];
        for (const std::string& n : pitchScenes) {
            std::vector<double> pitches;
            for (const BenchSweepRow* r : rowsOf(data, "pitch", n))
                if (std::find(pitches.begin(), pitches.end(), r->x) == pitches.end())
                    pitches.push_back(r->x);
            for (double p : pitches) {
                const BenchSweepRow* e = pitchRow(n, p, "exact");
                const BenchSweepRow* t = pitchRow(n, p, "thesis");
                const BenchSweepRow* e2 = pitchRow(n, p, "exact-half");
                auto mismatch = [&](const BenchSweepRow* r, int k) {
                    if (!r)
                        return std::string("–");
                    for (const BenchFrame& f : r->frames)
                        if (f.mismatchModelled > worst[k]) {
                            worst[k] = f.mismatchModelled;
                            worstPitch[k] = p;
                            worstScene[k] = n;
                        }
                    return formatNumber(100 * r->frames[0].mismatchModelled, 2) + " / " +
                           formatNumber(100 * r->frames[1].mismatchModelled, 2);
                };
                auto floorCell = [&](const BenchSweepRow* r) {
                    if (!r || r->frames[0].samplingFloor < 0 || r->frames[1].samplingFloor < 0)
                        return std::string("–");
                    for (const BenchFrame& f : r->frames) {
                        worstFloor = std::max(worstFloor, f.samplingFloor);
                        worstExcess = std::max(worstExcess, f.mismatchModelled - f.samplingFloor);
                    }
                    return formatNumber(100 * r->frames[0].samplingFloor, 2) + " / " +
                           formatNumber(100 * r->frames[1].samplingFloor, 2);
                };
                md << "| " << n << " | " << formatNumber(p, 0) << " | " << mismatch(e, 0) << " | " << mismatch(e2, 2) << " | "
                   << floorCell(e) << " | " << mismatch(t, 1) << " | "
                   << (e ? med(over(e->frames, kColumnWall), 1) : "–") << " | " << (e2 ? med(over(e2->frames, kColumnWall), 1) : "–")
                   << " | " << (t ? med(over(t->frames, kColumnWall), 1) : "–")
                   << " | " << (e && haveCompute(e->frames) ? med(over(e->frames, kComputeWall), 1) : "–") << " | "
                   << (e ? med(over(e->frames, kReferenceWall), 1) : "–") << " | "
                   << (e ? counterCell(e->frames, kCells) : "–") << " |\n";
            }
        }
        md << "\nReading: the largest mismatch against the modelled scene was " << formatNumber(100 * worst[0], 2)
           << "% with the exact projection (" << worstScene[0] << ", pitch " << formatNumber(worstPitch[0], 0) << "°) and "
           << formatNumber(100 * worst[1], 2) << "% with the thesis' projection (" << worstScene[1] << ", pitch "
           << formatNumber(worstPitch[1], 0) << "°); with wedges half as wide " << formatNumber(100 * worst[2], 2) << "% ("
           << worstScene[2] << ", pitch " << formatNumber(worstPitch[2], 0) << "°). The issue's target is at most 0.5% at any "
              "pitch within ±60°. The sampling "
              "floor reached " << formatNumber(100 * worstFloor, 2) << "%, and the exact projection exceeded its frame's floor by "
              "at most " << formatNumber(100 * worstExcess, 2) << " points. The thesis "
              "projects hit points with the full view-projection matrix but keeps them in screen columns, exact only at pitch "
              "0: with pitch, vertical edges lean in true perspective, so its error grows with |pitch| and with the wall "
              "edges in view. The exact projection casts one ray per screen line through the vertical vanishing point.\n";
    }

    // Resolution sweep.
    const std::vector<std::string> resolutionScenes = scenesOf(data, "resolution");
    if (!resolutionScenes.empty()) {
        md << "\n## Resolution sweep\n\n"
           << options.sweepFrames << " walk poses per row.\n\n| scene | size | column ms | reference ms | column / reference | "
              "column µs per screen column | column ns per pixel | compute ms | mismatch vs modelled % | vs original % |\n"
              "|---|---|---|---|---|---|---|---|---|---|\n";
        for (const std::string& n : resolutionScenes)
            for (const BenchSweepRow* r : rowsOf(data, "resolution", n)) {
                const Range c = over(r->frames, kColumnWall);
                md << "| " << n << " | " << r->value << " | " << med(c, 1) << " | " << med(over(r->frames, kReferenceWall), 1)
                   << " | " << med(over(r->frames, kRatioWall), 2) << " | " << formatNumber(1000.0 * c.median / r->x, 1)
                   << " | " << formatNumber(1e6 * c.median / (r->x * double(r->frames.empty() ? 1 : r->frames[0].height)), 0)
                   << " | " << (haveCompute(r->frames) ? med(over(r->frames, kComputeWall), 1) : std::string("–"))
                   << " | " << med(over(r->frames, kMismatchModelled), 2) << " | " << med(over(r->frames, kMismatchOriginal), 2)
                   << " |\n";
            }
        md << "\nReading: the column renderer runs one geometry-shader invocation per screen column, so its time grows with "
              "the width (and with the rows each span covers), while the reference's grows with its triangles and its "
              "overdrawn pixels. A roughly constant µs per column means the per-column walk and line emission dominate, "
              "not the fragments; sizes of equal width and different heights (1280x180 against 1280x720, 320x720 "
              "against 320x180) separate the two.\n";
    }

    // Budget sweep.
    const std::vector<std::string> budgetScenes = scenesOf(data, "budget");
    if (!budgetScenes.empty()) {
        md << "\n## Geometry-shader budget (spans per invocation and pass)\n\n| scene | K | passes (max) | column ms | "
              "column / reference | spans/ray | mismatch vs modelled % |\n|---|---|---|---|---|---|---|\n";
        for (const std::string& n : budgetScenes)
            for (const BenchSweepRow* r : rowsOf(data, "budget", n))
                md << "| " << n << " | " << r->value << " | " << formatNumber(over(r->frames, kPasses).max, 0) << " | "
                   << med(over(r->frames, kColumnWall), 1) << " | " << med(over(r->frames, kRatioWall), 2) << " | "
                   << counterCell(r->frames, kSpans) << " | " << med(over(r->frames, kMismatchModelled), 2) << " |\n";
        md << "\nReading: a smaller K forces further passes, each of which walks every column's grid again from the start; "
              "the image must not change (mismatch constant across K). The cost of a pass is the difference between rows.\n";
    }

    // Optimisation flags.
    const std::vector<std::string> flagScenes = scenesOf(data, "flags");
    if (!flagScenes.empty()) {
        md << "\n## The thesis' future work (chapter 6), switched off one at a time\n\n| scene | variant | column ms | column / "
              "reference | cells/ray | segment tests/ray | spans/ray | pixels changed vs all on % | mismatch vs modelled % "
              "|\n|---|---|---|---|---|---|---|---|---|\n";
        for (const std::string& n : flagScenes)
            for (const BenchSweepRow* r : rowsOf(data, "flags", n))
                md << "| " << n << " | " << r->value << " | " << med(over(r->frames, kColumnWall), 1) << " | "
                   << med(over(r->frames, kRatioWall), 2) << " | " << counterCell(r->frames, kCells) << " | "
                   << counterCell(r->frames, kTests) << " | " << counterCell(r->frames, kSpans) << " | "
                   << formatNumber(over(r->frames, kChanged).max, 4) << " | " << med(over(r->frames, kMismatchModelled), 2)
                   << " |\n";
        md << "\nReading: per-cell maximum height skips cells (and segments) that cannot rise above the rows already "
              "filled; early exit stops a ray once it is above the tallest wall for good; empty-space skipping jumps over "
              "runs of empty cells using a distance field. Each must leave the image unchanged (pixels changed 0), and saves "
              "the cells and tests shown; the ms column shows what that work costs on this GL.\n";
    }

    // Wedge width.
    const std::vector<std::string> wedgeScenes = scenesOf(data, "wedge");
    if (!wedgeScenes.empty()) {
        md << "\n## Exact projection: wedge width (fly-over poses, pitch -25°)\n\n| scene | wedge px | rays | column ms | "
              "column / reference | mismatch vs modelled % | interior % |\n|---|---|---|---|---|---|---|\n";
        for (const std::string& n : wedgeScenes)
            for (const BenchSweepRow* r : rowsOf(data, "wedge", n)) {
                std::vector<double> rays;
                for (const BenchFrame& f : r->frames)
                    rays.push_back(double(f.rays));
                md << "| " << n << " | " << r->value << " | " << (haveCounters(r->frames) ? formatNumber(range(rays).median, 0) : "–")
                   << " | " << med(over(r->frames, kColumnWall), 1) << " | " << med(over(r->frames, kRatioWall), 2) << " | "
                   << med(over(r->frames, kMismatchModelled), 2) << " | " << med(over(r->frames, kInteriorModelled), 2) << " |\n";
            }
        md << "\nReading: the exact projection traces one ray per wedge of screen lines through the vertical vanishing "
              "point; wider wedges mean fewer rays (less time) and pixels farther from their ray (more error).\n";
    }

    // Cell-size sweep.
    const std::vector<std::string> cellScenes = scenesOf(data, "cell");
    if (!cellScenes.empty()) {
        md << "\n## Cell size\n\n| scene | cell m | cells | max/cell | mean/non-empty cell | bytes | bake s | column ms | column / "
              "reference | cells/ray | segment tests/ray | mismatch vs modelled % | vs original % |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const std::string& n : cellScenes)
            for (const BenchSweepRow* r : rowsOf(data, "cell", n))
                md << "| " << n << " | " << r->value << " | " << r->cells << " | " << r->maxSegmentsPerCell << " | "
                   << formatNumber(r->meanSegmentsPerCell, 1) << " | " << bytesText(r->bakeBytes) << " | "
                   << formatNumber(r->bakeSeconds, 2) << " | " << med(over(r->frames, kColumnWall), 1) << " | "
                   << med(over(r->frames, kRatioWall), 2) << " | " << counterCell(r->frames, kCells) << " | "
                   << counterCell(r->frames, kTests) << " | " << med(over(r->frames, kMismatchModelled), 2) << " | "
                   << med(over(r->frames, kMismatchOriginal), 2) << " |\n";
        md << "\nReading: small cells mean many cell steps per ray (and a big grid texture), large cells many segment tests "
              "per cell; the column time has its minimum in between. The image should not depend on the cell size (the "
              "traversal is exact); a mismatch that changes with it is an algorithm error.\n";
    }

    // Where the time goes.
    md << "\n## Where the time goes\n\n";
    {
        bool any = false;
        std::ostringstream t;
        t << "| scene | path | column ms | rays | cells/ray | segment tests/ray | hits/ray | spans/ray | ns per cell visited "
             "| reference ms | reference fragments/pixel |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const BenchSceneData& sc : data.scenes)
            for (int path = 0; path < 2; ++path) {
                const std::vector<BenchFrame>& frames = path == 0 ? sc.walk : sc.fly;
                if (!haveCounters(frames))
                    continue;
                any = true;
                std::vector<double> nsPerCell, hits, rays;
                for (const BenchFrame& f : frames) {
                    nsPerCell.push_back(f.cellsVisited ? 1e6 * f.columnWallMs / double(f.cellsVisited) : 0.0);
                    hits.push_back(f.rays ? double(f.hitsAccepted) / double(f.rays) : 0.0);
                    rays.push_back(double(f.rays));
                }
                t << "| " << sc.name << " | " << (path == 0 ? "walk" : "fly") << " | " << med(over(frames, kColumnWall), 1) << " | "
                  << formatNumber(range(rays).median, 0) << " | " << counterCell(frames, kCells) << " | "
                  << counterCell(frames, kTests) << " | " << formatNumber(range(hits).median, 1) << " | "
                  << counterCell(frames, kSpans) << " | " << formatNumber(range(nsPerCell).median, 0) << " | "
                  << med(over(frames, kReferenceWall), 1) << " | " << med(over(frames, kReferenceFpp), 2) << " |\n";
            }
        if (any)
            md << t.str() << "\nMedians over the path's frames (`ms_vs_cells.png` plots every frame). ns per cell visited = "
                             "column wall ms / cells visited in the frame: the whole frame's cost spread over the grid walk.\n\n";
    }
    for (const std::string& n : resolutionScenes) {
        const auto rows = rowsOf(data, "resolution", n);
        if (rows.size() < 3)
            continue;
        // Least squares: ms = a + b * columns + c * pixels (separates per-column from per-pixel cost when the
        // sweep has sizes of equal width and different heights).
        double m[3][4] = {};
        for (const BenchSweepRow* r : rows) {
            if (r->frames.empty())
                continue;
            const double x[3] = {1.0, double(r->frames[0].width), double(r->frames[0].width) * double(r->frames[0].height) * 1e-3};
            const double y = over(r->frames, kColumnWall).median;
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j)
                    m[i][j] += x[i] * x[j];
                m[i][3] += x[i] * y;
            }
        }
        bool solved = true;
        for (int i = 0; i < 3 && solved; ++i) {
            int pivot = i;
            for (int k = i + 1; k < 3; ++k)
                if (std::abs(m[k][i]) > std::abs(m[pivot][i]))
                    pivot = k;
            std::swap(m[i], m[pivot]);
            if (std::abs(m[i][i]) < 1e-9) {
                solved = false;
                break;
            }
            for (int k = 0; k < 3; ++k)
                if (k != i) {
                    const double f = m[k][i] / m[i][i];
                    for (int j = i; j < 4; ++j)
                        m[k][j] -= f * m[i][j];
                }
        }
        if (!solved)
            continue;
        const double a0 = m[0][3] / m[0][0], b = m[1][3] / m[1][1], c = m[2][3] / m[2][2];
        md << "- " << n << ": column ms ≈ " << formatNumber(a0, 1) << " + " << formatNumber(1000.0 * b, 1)
           << " µs × columns + " << formatNumber(c, 3) << " ms per 1000 pixels (least squares over the resolution sweep; "
           << "at 1280x720: " << formatNumber(1.28 * b * 1000, 0) << " ms for the columns, " << formatNumber(c * 921.6, 0)
           << " ms for the pixels).\n";
    }
    {
        md << "\n### Shading\n\nThe walk's middle frame, column renderer only (median of 3): class view against textured "
              "shading (procedural textures).\n\n| scene | class view ms | textured ms |\n|---|---|---|\n";
        for (const BenchSceneData& sc : data.scenes)
            md << "| " << sc.name << " | " << formatNumber(sc.classesMs, 1) << " | " << formatNumber(sc.texturedMs, 1) << " |\n";
    }
    if (!data.calibration.empty()) {
        md << "\n### This GL, without the column renderer's traversal\n\nThe same " << size << " screen filled by a trivial "
              "shader in the ways the column renderer fills it (" << data.calibrationSpans
           << " spans per column, the walk's median; max_vertices " << data.calibrationMaxVertices
           << " as the renderer declares for K spans), timed like the renderers (median of 3, glFinish to glFinish):\n\n"
              "| pattern | ms | fragments/pixel |\n|---|---|---|\n";
        for (const CalibrationRow& c : data.calibration)
            md << "| " << c.name << " | " << formatNumber(c.ms, 1) << " | " << formatNumber(c.fragmentsPerPixel, 3) << " |\n";
        md << "\nReading: compare each row with the one above it; what a row adds is the cost of that feature on this GL. "
              "The column renderer pays for all of them on top of its grid walk.\n\n";
    }
    md << "- The geometry shader runs one invocation per screen column: on llvmpipe (" << data.glRenderer
       << ") geometry shaders execute on the CPU threads without the SIMD width the fragment stage gets, and every emitted "
          "vertex is stored and re-read by the rasterizer; DESIGN's calibration measured ~78 ms for 1280 columns of 2000 "
          "texel fetches and 16 lines, against ~23 ms for the same loop in a compute shader.\n"
       << "- The reference rasterizes whole triangles with llvmpipe's vectorised fragment path: its cost follows triangles "
          "(vertex work, binning) plus overdrawn fragments (its fragments per pixel above).\n";

    md << "\n## Files\n\n`frames.csv` (every frame of every path), `sweeps.csv` (every sweep frame), `scenes.csv`, plots "
          "`walk_ms.png`, `error_vs_ms.png`, `ms_vs_pitch.png`, `mismatch_vs_pitch.png`, `ms_vs_resolution.png`, "
          "`cells_vs_cellsize.png`, `ms_vs_cells.png`, and `<scene>_vs_modelled.png` / `<scene>_vs_original.png` (column | reference | "
          "differences: red interior, grey 1-pixel edges, magenta see-through) for the walk's middle frame, "
          "`<scene>_fly_vs_*.png` for the first fly-over frame.\n";

    // Plots.
    std::vector<std::string> plots;
    {
        std::ostringstream dat, gp;
        gp << kPlotHeader << "set output 'walk_ms.png'\nset title 'Walk, " << size
           << ": wall ms per frame (solid: column GS, dotted: column compute, dashed: reference)'\nset xlabel 'frame'\nset ylabel 'ms'\nset logscale y\nplot ";
        int index = 0;
        for (const BenchSceneData& s : data.scenes) {
            dat << "# " << s.name << "\n";
            for (size_t k = 0; k < s.walk.size(); ++k)
                dat << k << ' ' << s.walk[k].columnWallMs << ' ' << s.walk[k].referenceWallMs << ' '
                    << (s.walk[k].compute ? s.walk[k].computeWallMs : 0.0) << '\n';
            dat << "\n\n";
            gp << (index ? ", " : "") << "'walk.dat' index " << index << " using 1:2 with linespoints lw 2 lc " << index + 1
               << " title '" << s.name << " column', '' index " << index << " using 1:3 with linespoints dt 2 lw 2 lc "
               << index + 1 << " title '" << s.name << " reference'";
            if (haveCompute(s.walk))
                gp << ", '' index " << index << " using 1:4 with linespoints dt 3 lw 2 lc " << index + 1 << " notitle";
            ++index;
        }
        gp << "\n";
        writeFile(out / "walk.dat", dat.str());
        writeFile(out / "walk_ms.gp", gp.str());
        plots.push_back("walk_ms.gp");
    }
    {
        std::ostringstream dat, gp;
        gp << kPlotHeader << "set output 'error_vs_ms.png'\nset title 'Speed against error (sweeps; labels: sweep value)'\n"
           << "set xlabel 'column renderer wall ms (median)'\nset ylabel 'mismatch vs modelled scene, % of pixels'\nplot ";
        int index = 0;
        for (const std::string& sweep : {std::string("cell"), std::string("resolution"), std::string("budget"), std::string("wedge")})
            for (const std::string& n : scenesOf(data, sweep)) {
                dat << "# " << sweep << ' ' << n << "\n";
                for (const BenchSweepRow* r : rowsOf(data, sweep, n))
                    dat << over(r->frames, kColumnWall).median << ' ' << over(r->frames, kMismatchModelled).median << ' '
                        << (sweep == "cell" ? r->value + "m" : sweep == "wedge" ? r->value + "px" : r->value) << '\n';
                dat << "\n\n";
                gp << (index ? ", " : "") << "'error.dat' index " << index << " using 1:2 with linespoints lw 2 pt 7 title '" << n
                   << " " << sweep << "', '' index " << index << " using 1:2:3 with labels offset 1,0.6 notitle";
                ++index;
            }
        if (index) {
            gp << "\n";
            writeFile(out / "error.dat", dat.str());
            writeFile(out / "error_vs_ms.gp", gp.str());
            plots.push_back("error_vs_ms.gp");
        }
    }
    if (!cellScenes.empty()) {
        bool counters = true;
        for (const BenchSweepRow* r : rowsOf(data, "cell"))
            counters = counters && haveCounters(r->frames);
        std::ostringstream dat, gp;
        gp << kPlotHeader << "set output 'cells_vs_cellsize.png'\nset multiplot layout 1,2 title 'Cell size sweep"
           << (counters ? "" : " (no GPU counters: grid cells instead of cells visited)") << "'\nset logscale x 2\n"
           << "set xlabel 'cell size, m'\nset key top right\nset logscale y\n"
           << (counters ? "set ylabel 'per ray (solid: cells visited, dashed: segment tests)'\nplot "
                        : "set ylabel 'cells in the grid'\nplot ");
        int index = 0;
        for (const std::string& n : cellScenes) {
            dat << "# " << n << ": cell grid_cells column_ms reference_ms cells_per_ray tests_per_ray\n";
            for (const BenchSweepRow* r : rowsOf(data, "cell", n))
                dat << r->x << ' ' << r->cells << ' ' << over(r->frames, kColumnWall).median << ' '
                    << over(r->frames, kReferenceWall).median << ' ' << std::max(1e-3, over(r->frames, kCells).median) << ' '
                    << std::max(1e-3, over(r->frames, kTests).median) << '\n';
            dat << "\n\n";
            if (counters)
                gp << (index ? ", " : "") << "'cells.dat' index " << index << " using 1:5 with linespoints lw 2 lc " << index + 1
                   << " title '" << n << "', '' index " << index << " using 1:6 with linespoints dt 2 lc " << index + 1
                   << " notitle";
            else
                gp << (index ? ", " : "") << "'cells.dat' index " << index << " using 1:2 with linespoints lw 2 title '" << n
                   << "'";
            ++index;
        }
        gp << "\nunset logscale y\nset ylabel 'column wall ms (dashed: reference)'\nplot ";
        for (int k = 0; k < index; ++k)
            gp << (k ? ", " : "") << "'cells.dat' index " << k << " using 1:3 with linespoints lw 2 lc " << k + 1 << " title '"
               << cellScenes[size_t(k)] << "', '' index " << k << " using 1:4 with lines dt 2 lc " << k + 1 << " notitle";
        gp << "\nunset multiplot\n";
        writeFile(out / "cells.dat", dat.str());
        writeFile(out / "cells_vs_cellsize.gp", gp.str());
        plots.push_back("cells_vs_cellsize.gp");
    }
    if (!pitchScenes.empty()) {
        std::ostringstream dat, ms, mm;
        ms << kPlotHeader << "set output 'ms_vs_pitch.png'\nset title 'Wall ms against pitch, median of the street and fly-over "
              "poses (solid: column exact, dotted: column thesis, dashed: reference)'\nset xlabel 'pitch, degrees'\n"
              "set ylabel 'ms'\nset logscale y\nplot ";
        mm << kPlotHeader << "set output 'mismatch_vs_pitch.png'\nset title 'Column renderer vs modelled scene, worse of the "
              "street and fly-over poses (solid: exact, dashed: thesis)'\nset xlabel 'pitch, degrees'\n"
              "set ylabel '% of pixels differing'\nset logscale y\nset yrange [0.001:*]\n"
              "set arrow from -60,0.5 to 60,0.5 nohead dt 3 lw 2 lc rgb 'red'\n"
              "set label 'target 0.5%' at -58,0.6 tc rgb 'red'\nplot ";
        int index = 0;
        for (const std::string& n : pitchScenes) {
            dat << "# " << n << ": pitch exact_ms thesis_ms reference_ms exact_mismatch% thesis_mismatch%\n";
            std::vector<double> pitches;
            for (const BenchSweepRow* r : rowsOf(data, "pitch", n))
                if (std::find(pitches.begin(), pitches.end(), r->x) == pitches.end())
                    pitches.push_back(r->x);
            for (double p : pitches) {
                const BenchSweepRow* e = pitchRow(n, p, "exact");
                const BenchSweepRow* t = pitchRow(n, p, "thesis");
                auto worstOf = [](const BenchSweepRow* r) {
                    return r ? std::max(0.001, 100 * std::max(r->frames[0].mismatchModelled, r->frames[1].mismatchModelled))
                             : 0.0;
                };
                dat << p << ' ' << (e ? over(e->frames, kColumnWall).median : 0.0) << ' '
                    << (t ? over(t->frames, kColumnWall).median : 0.0) << ' '
                    << (e ? over(e->frames, kReferenceWall).median : t ? over(t->frames, kReferenceWall).median : 0.0) << ' '
                    << worstOf(e) << ' ' << worstOf(t) << '\n';
            }
            dat << "\n\n";
            ms << (index ? ", " : "") << "'pitch.dat' index " << index << " using 1:2 with linespoints lw 2 lc " << index + 1
               << " title '" << n << "', '' index " << index << " using 1:3 with linespoints dt 3 lc " << index + 1
               << " notitle, '' index " << index << " using 1:4 with lines dt 2 lc " << index + 1 << " notitle";
            mm << (index ? ", " : "") << "'pitch.dat' index " << index << " using 1:5 with linespoints lw 2 lc " << index + 1
               << " title '" << n << "', '' index " << index << " using 1:6 with linespoints dt 2 lc " << index + 1 << " notitle";
            ++index;
        }
        ms << "\n";
        mm << "\n";
        writeFile(out / "pitch.dat", dat.str());
        writeFile(out / "ms_vs_pitch.gp", ms.str());
        writeFile(out / "mismatch_vs_pitch.gp", mm.str());
        plots.push_back("ms_vs_pitch.gp");
        plots.push_back("mismatch_vs_pitch.gp");
    }
    {
        std::ostringstream dat, gp;
        gp << kPlotHeader << "set output 'ms_vs_cells.png'\nset title 'Column renderer: wall ms against cells visited per frame "
              "(every walk and fly-over frame)'\nset xlabel 'cells visited in the frame, millions'\nset ylabel 'ms'\n"
              "set logscale xy\nplot ";
        int index = 0;
        for (const BenchSceneData& sc : data.scenes) {
            if (!haveCounters(sc.walk) && !haveCounters(sc.fly))
                continue;
            dat << "# " << sc.name << "\n";
            for (const std::vector<BenchFrame>* frames : {&sc.walk, &sc.fly})
                for (const BenchFrame& f : *frames)
                    if (f.counters && f.cellsVisited > 0)
                        dat << double(f.cellsVisited) * 1e-6 << ' ' << f.columnWallMs << '\n';
            dat << "\n\n";
            gp << (index ? ", " : "") << "'cells_ms.dat' index " << index << " using 1:2 with points pt 7 ps 1.2 title '" << sc.name
               << "'";
            ++index;
        }
        if (index) {
            gp << "\n";
            writeFile(out / "cells_ms.dat", dat.str());
            writeFile(out / "ms_vs_cells.gp", gp.str());
            plots.push_back("ms_vs_cells.gp");
        }
    }
    if (!resolutionScenes.empty()) {
        std::ostringstream dat, gp;
        gp << kPlotHeader << "set output 'ms_vs_resolution.png'\nset title 'Wall ms against pixels (filled circles: column GS, "
              "triangles: column compute, open: reference; labels: size)'\nset xlabel 'pixels, millions'\nset ylabel 'ms'\nset logscale y\nplot ";
        int index = 0;
        for (const std::string& n : resolutionScenes) {
            dat << "# " << n << "\n";
            for (const BenchSweepRow* r : rowsOf(data, "resolution", n))
                if (!r->frames.empty())
                    dat << double(r->frames[0].width) * double(r->frames[0].height) * 1e-6 << ' '
                        << over(r->frames, kColumnWall).median << ' ' << over(r->frames, kReferenceWall).median << ' '
                        << r->value << ' ' << (haveCompute(r->frames) ? over(r->frames, kComputeWall).median : 0.0) << '\n';
            dat << "\n\n";
            gp << (index ? ", " : "") << "'resolution.dat' index " << index << " using 1:2 with points pt 7 ps 1.5 lc " << index + 1
               << " title '" << n << "', '' index " << index << " using 1:3 with points pt 6 ps 1.5 lc " << index + 1
               << " notitle, '' index " << index << " using 1:2:4 with labels offset 0,1 font ',8' notitle, '' index " << index
               << " using 1:($5 > 0 ? $5 : 1/0) with points pt 9 ps 1.5 lc " << index + 1 << " notitle";
            ++index;
        }
        gp << "\n";
        writeFile(out / "resolution.dat", dat.str());
        writeFile(out / "ms_vs_resolution.gp", gp.str());
        plots.push_back("ms_vs_resolution.gp");
    }

    // CSV.
    std::ostringstream frames;
    frames << kFrameCsvHeader;
    for (const BenchSceneData& s : data.scenes) {
        framesCsv(frames, s.name, "walk", s.walk);
        framesCsv(frames, s.name, "fly", s.fly);
    }
    std::ostringstream sweeps;
    sweeps << "sweep,value,bake_s,bake_bytes,cells,max_segments_per_cell," << std::string(kFrameCsvHeader);
    for (const BenchSweepRow& r : data.sweeps) {
        std::ostringstream rows;
        framesCsv(rows, r.scene, r.sweep, r.frames);
        std::istringstream in(rows.str());
        for (std::string line; std::getline(in, line);)
            sweeps << r.sweep << ',' << r.value << ',' << r.bakeSeconds << ',' << r.bakeBytes << ',' << r.cells << ','
                   << r.maxSegmentsPerCell << ',' << line << '\n';
    }
    writeFile(out / "frames.csv", frames.str());
    writeFile(out / "sweeps.csv", sweeps.str());
    writeFile(out / "scenes.csv", scenesCsv.str());
    writeFile(out / "report.md", md.str());

    for (const BenchSceneData& s : data.scenes)
        if (s.images.column.width > 0) {
            writeComparisonPng(s.images.column, s.images.modelled, out / (s.name + "_vs_modelled.png"));
            writeComparisonPng(s.images.column, s.images.mesh, out / (s.name + "_vs_original.png"));
        }
    for (const BenchSceneData& s : data.scenes)
        if (s.flyImages.column.width > 0) {
            writeComparisonPng(s.flyImages.column, s.flyImages.modelled, out / (s.name + "_fly_vs_modelled.png"));
            writeComparisonPng(s.flyImages.column, s.flyImages.mesh, out / (s.name + "_fly_vs_original.png"));
        }
    if (options.plots)
        for (const std::string& script : plots) {
            const std::string error = runGnuplot(out, script);
            if (!error.empty())
                log << "citybench: warning: " << script << ": " << error << "\n";
        }
    log << "citybench: wrote " << (out / "report.md").string() << "\n";
    return out / "report.md";
}

} // namespace city
