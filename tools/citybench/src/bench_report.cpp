#include "bench_report.h"
#include "bench_csv.h"
#include "bench_plots.h"
#include "city/image_compare.h"
#include "report_table.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

namespace city {

namespace fs = std::filesystem;
using namespace report;

namespace {

// What every section reads.
struct ReportInput {
    const BenchData& data;
    const BenchOptions& options;
    std::string size; // "1280x720"
};

// One path's frames of one scene: a row of the path tables.
struct PathRow {
    const BenchSceneData* scene = nullptr;
    const std::vector<BenchFrame>* frames = nullptr;
};

std::string fasterCount(const std::vector<BenchFrame>& frames, double BenchFrame::*ms) {
    size_t faster = 0;
    for (const BenchFrame& f : frames)
        faster += f.*ms < f.referenceWallMs;
    return std::to_string(faster) + "/" + std::to_string(frames.size());
}

// The columns of the walk and fly-over tables.
Columns<PathRow> pathColumns() {
    using R = const PathRow&;
    const auto compute = [](std::string (*cell)(const std::vector<BenchFrame>&)) {
        return [cell](R r) { return haveCompute(*r.frames) ? cell(*r.frames) : std::string("–"); };
    };
    return {
        {"scene", [](R r) { return r.scene->name; }},
        {"frames", [](R r) { return std::to_string(r.frames->size()); }},
        {"column ms", [](R r) { return mmm(over(*r.frames, kColumnWall), 1); }},
        {"reference ms", [](R r) { return mmm(over(*r.frames, kReferenceWall), 1); }},
        {"column / reference", [](R r) { return mmm(over(*r.frames, kRatioWall), 2); }},
        {"column faster", [](R r) { return fasterCount(*r.frames, &BenchFrame::columnWallMs); }},
        {"textured ms", [](R r) { return mmm(over(*r.frames, kTexturedWall), 1); }},
        {"textured / reference", [](R r) { return mmm(over(*r.frames, kTexturedOverReference), 2); }},
        {"floor ms", [](R r) { return med(over(*r.frames, kFloorWall), 1); }},
        {"textured / floor", [](R r) { return mmm(over(*r.frames, kTexturedOverFloor), 1); }},
        {"column GPU ms", [](R r) { return med(over(*r.frames, kColumnGpu), 1); }},
        {"reference GPU ms", [](R r) { return med(over(*r.frames, kReferenceGpu), 1); }},
        {"fragments/pixel column",
         [](R r) {
             const Range cf = over(*r.frames, kColumnFpp);
             return cf.min == cf.max ? formatNumber(cf.min, 4)
                                     : formatNumber(cf.min, 4) + "–" + formatNumber(cf.max, 4);
         }},
        {"fragments/pixel reference", [](R r) { return mmm(over(*r.frames, kReferenceFpp), 2); }},
        {"mismatch vs modelled %", [](R r) { return mmm(over(*r.frames, kMismatchModelled), 2); }},
        {"vs original %", [](R r) { return mmm(over(*r.frames, kMismatchOriginal), 2); }},
        {"passes", [](R r) { return formatNumber(over(*r.frames, kPasses).max, 0); }},
        {"cells/ray", [](R r) { return counterCell(*r.frames, kCells); }},
        {"segment tests/ray", [](R r) { return counterCell(*r.frames, kTests); }},
        {"compute ms",
         compute([](const std::vector<BenchFrame>& f) { return mmm(over(f, kComputeWall), 1); })},
        {"compute / reference",
         compute([](const std::vector<BenchFrame>& f) { return mmm(over(f, kRatioCompute), 2); })},
        {"compute faster", compute([](const std::vector<BenchFrame>& f) {
             return fasterCount(f, &BenchFrame::computeWallMs);
         })},
        {"compute ≠ GS px %", compute([](const std::vector<BenchFrame>& f) {
             return formatNumber(over(f, kComputeChanged).max, 3);
         })},
    };
}

// The headline table over one path (walk, fly or high) of every scene.
void pathTable(std::ostream& md, const BenchData& data, std::vector<BenchFrame> BenchSceneData::*path) {
    std::vector<PathRow> rows;
    for (const BenchSceneData& s : data.scenes)
        if (!(s.*path).empty())
            rows.push_back({&s, &(s.*path)});
    markdownTable(md, pathColumns(), rows);
}

void introSection(std::ostream& md, const ReportInput& in) {
    const BenchData& data = in.data;
    const std::string& size = in.size;
    md << "# citybench: column renderer against conventional rasterization\n\n"
       << "GL renderer: `" << data.glRenderer << "`. Frames " << size
       << ", class view, both renderers in one GL context, "
       << "alternating frame by frame (the order swaps every frame). **column** = the thesis' "
          "geometry-shader column "
          "renderer on the baked city; **reference** = depth-buffered rasterization of the original input "
          "mesh (every "
          "face, sloped roofs included; `runtime/src/mesh_renderer.cpp`), what a user would pick instead. "
       << "`ms` is wall-clock time between two glFinish calls; GPU ms are GL timer queries (on llvmpipe both "
          "measure the "
          "same CPU work, timer queries less reliably). Each cell reads median [min–max] over the frames. "
       << "**Mismatch vs modelled** is the share of pixels whose class differs between the column renderer "
          "and a "
          "depth-buffered rasterization of the modelled scene (the kept walls and roof triangles as baked, "
          "`ReferenceRenderer`): the algorithm's error, mostly 1-pixel boundary differences. **vs original** "
          "compares "
          "against the original-mesh rasterization, buildings only (shop pixels count as walls in both: wall, "
          "roof, not a building): modelling error (dropped faces, stepped gable walls) included. "
          "Fragments "
          "per pixel are exact (RenderTarget's counter attachment). Terrain: both references stand on the "
          "baked terrain, "
          "the original-mesh one on its height field's quads, the modelled scene's `ReferenceRenderer` on "
          "the height "
          "field as the format defines it (bilinear, drawn within 5 mm; clamped beyond the samples, out to "
          "the far "
          "plane), so on a scene with terrain (Linz) the mismatch vs modelled compares the same ground.\n\n";
    md << "Cells visited and segment tests per ray come from the shader's own counters "
          "(ColumnRendererOptions::gpuCounters) "
          "in a second, untimed render of each frame; a ray is a screen column (thesis projection) or a "
          "screen line through "
          "the vertical vanishing point (exact projection). `–`: counters unavailable.\n\n";
    md << "**textured** is the column renderer again in its textured shading (timed in the same "
          "alternation), **floor** "
          "the calibrated floor timed beside every frame: one full-screen pass that samples one mipmapped "
          "texture "
          "(`TexturedFloor`, tools/citybench/src/calibration.h; the fastest of 3 beside each frame), what "
          "shading every pixel once from a "
          "texture costs "
          "at least; **textured / floor** says how far above it a frame is.\n\n";
}

void scenesSection(std::ostream& md, const ReportInput& in) {
    using R = const BenchSceneData&;
    const Columns<BenchSceneData> columns = {
        {"scene", [](R s) { return s.name; }},
        {"input faces", [](R s) { return std::to_string(s.inputFaces); }},
        {"walls kept", [](R s) { return std::to_string(s.report.wallsKept); }},
        {"grid", [](R s) { return std::to_string(s.report.cellsX) + "x" + std::to_string(s.report.cellsZ); }},
        {"cell m", [](R s) { return formatNumber(s.report.cellSize, 2); }},
        {"max/cell", [](R s) { return std::to_string(s.report.maxSegmentsPerCell); }},
        {"mean/non-empty cell", [](R s) { return formatNumber(s.report.meanSegmentsPerNonEmptyCell, 1); }},
        {"bake s", [](R s) { return formatNumber(s.bakeSeconds, 2); }},
        {"read s", [](R s) { return formatNumber(s.readSeconds, 2); }},
        {"grid+lists+segments",
         [](R s) { return bytesText(s.report.gridBytes + s.report.listBytes + s.report.segmentBytes); }},
        {"reference triangles (walls)",
         [](R s) {
             return std::to_string(s.meshTriangles) + " (" + std::to_string(s.meshWallTriangles) + ")";
         }},
        {"modelled triangles", [](R s) { return std::to_string(s.modelledTriangles); }},
        {"terrain within m (reference / modelled)",
         [](R s) {
             return s.modelledGroundTolerance > 0 ? formatNumber(s.meshGroundTolerance, 3) + " / " +
                                                        formatNumber(s.modelledGroundTolerance, 3)
                                                  : std::string("–");
         }},
        {"spans/pass K", [](R s) { return std::to_string(s.spansPerPass); }},
    };
    md << "## Scenes and bake\n\n";
    markdownTable(md, columns, in.data.scenes);
    md << "\nBake s = bakeScene in process (extract, rasterize, pack; no file writing). Modelled triangles "
          "include the ground "
          "rings. Terrain within m: both references draw the bilinear terrain as triangles at most this far "
          "(vertically) "
          "from it: 0.005 where their triangle budgets allow (2M for the original-mesh rasterizer's ground, "
          "12M for the "
          "modelled scene's), more on a whole city's terrain.\n\n";
    for (const BenchSceneData& s : in.data.scenes)
        for (const std::string& n : s.notes)
            md << "- " << s.name << ": " << n << "\n";
}

void walkSection(std::ostream& md, const ReportInput& in) {
    const BenchData& data = in.data;
    md << "\n## Street-level walk (" << in.size << ")\n\n";
    for (const BenchSceneData& s : data.scenes)
        md << "- " << s.name << ": " << s.walkDescription << "\n";
    md << "\n";
    pathTable(md, data, &BenchSceneData::walk);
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
        md << "\nReading: the column renderer (geometry shader, the thesis' pipeline) was faster than the "
              "original-mesh "
              "rasterizer on "
           << faster << " of " << frames << " walk frames; its worst frame took " << formatNumber(worst, 2)
           << "x the reference's time (" << worstScene << "). Column fragments per pixel ranged "
           << formatNumber(fppMin, 4) << "–" << formatNumber(fppMax, 4)
           << " (the design's limit is exactly 1.0); the reference's overdraw is its median fragments per "
              "pixel.";
        if (computeFrames)
            md << " The compute pipeline was faster than the reference on " << computeFaster << " of "
               << computeFrames << " walk frames (worst " << formatNumber(computeWorst, 2)
               << "x); its fragments are those of the final "
                  "full-screen copy (1.0 per pixel).";
        md << "\n";
    }
}

void flySection(std::ostream& md, const ReportInput& in) {
    md << "\n## Fly-over (" << in.size << ", pitch -25°, twice the tallest wall)\n\n";
    pathTable(md, in.data, &BenchSceneData::fly);
}

void highSection(std::ostream& md, const ReportInput& in) {
    md << "\n## High fly-over (" << in.size << ", pitch -45°, 1,500 m above the terrain)\n\n";
    pathTable(md, in.data, &BenchSceneData::high);
}

// Every timed frame against the floor beside it: the column renderer in both shadings, the original-mesh
// raster.
void floorSection(std::ostream& md, const ReportInput& in) {
    struct Row {
        const BenchSceneData* scene;
        const char* path;
        size_t index;
        const BenchFrame* f;
    };
    using R = const Row&;
    const Columns<Row> columns = {
        {"scene", [](R r) { return r.scene->name; }},
        {"frame", [](R r) { return std::string(r.path) + " " + std::to_string(r.index); }},
        {"pitch", [](R r) { return formatNumber(r.f->pose.pitchDegrees, 0); }},
        {"column ms (class)", [](R r) { return formatNumber(r.f->columnWallMs, 1); }},
        {"textured ms", [](R r) { return formatNumber(r.f->texturedWallMs, 1); }},
        {"reference ms", [](R r) { return formatNumber(r.f->referenceWallMs, 1); }},
        {"floor ms", [](R r) { return formatNumber(r.f->floorWallMs, 1); }},
        {"textured / floor", [](R r) { return formatNumber(r.f->texturedOverFloor(), 1); }},
        {"reference / floor",
         [](R r) {
             return formatNumber(r.f->floorWallMs > 0 ? r.f->referenceWallMs / r.f->floorWallMs : 0.0, 1);
         }},
        {"reference / textured",
         [](R r) {
             return formatNumber(r.f->texturedWallMs > 0 ? r.f->referenceWallMs / r.f->texturedWallMs : 0.0,
                                 2);
         }},
    };
    std::vector<Row> rows;
    for (const BenchSceneData& s : in.data.scenes)
        for (const auto& [path, frames] :
             {std::pair{"walk", &s.walk}, std::pair{"fly", &s.fly}, std::pair{"high", &s.high}})
            for (size_t k = 0; k < frames->size(); ++k)
                rows.push_back({&s, path, k, &(*frames)[k]});
    if (rows.empty())
        return;
    md << "\n## Every frame against the floor (" << in.size << ")\n\n";
    markdownTable(md, columns, rows);
    md << "\nReading: textured / floor is the frame's textured time in multiples of the calibrated floor "
          "timed beside it "
          "(the issue's target: a street frame within 3x); reference / textured above 1 means the column "
          "renderer, "
          "textured, beat the original-mesh rasterizer (class view, untextured: a lower bound of a textured "
          "raster).\n";
}

// The targets per scene, by the numbers (textured column renderer against the original-mesh raster).
void targetsSection(std::ostream& md, const ReportInput& in) {
    using R = const BenchSceneData&;
    // The worst frame's speed-up (reference ms / textured ms) on a path, with "met" against the target.
    const auto speedUp = [](const std::vector<BenchFrame>& frames, double target) {
        if (frames.empty())
            return std::string("–");
        double worst = 1e30;
        for (const BenchFrame& f : frames)
            worst = std::min(worst, f.texturedWallMs > 0 ? f.referenceWallMs / f.texturedWallMs : 0.0);
        return formatNumber(worst, 2) + "x " + (worst >= target ? "(met)" : "(not met)");
    };
    const Columns<BenchSceneData> columns = {
        {"scene", [](R s) { return s.name; }},
        {"street: worst speed-up (target 4x)", [=](R s) { return speedUp(s.walk, 4.0); }},
        {"fly-over -25°: worst (2x)", [=](R s) { return speedUp(s.fly, 2.0); }},
        {"fly-over -45° 1,500 m: worst (2x)", [=](R s) { return speedUp(s.high, 2.0); }},
        {"street: best textured / floor (3x)",
         [](R s) {
             if (s.walk.empty())
                 return std::string("–");
             const double best = over(s.walk, kTexturedOverFloor).min;
             return formatNumber(best, 1) + "x " + (best <= 3.0 ? "(met)" : "(not met)");
         }},
        {"fragments/pixel (1.0)",
         [](R s) {
             std::vector<BenchFrame> all = s.walk;
             all.insert(all.end(), s.fly.begin(), s.fly.end());
             all.insert(all.end(), s.high.begin(), s.high.end());
             const Range r = over(all, kColumnFpp);
             return formatNumber(r.min, 4) + "–" + formatNumber(r.max, 4) +
                    (r.min == 1.0 && r.max == 1.0 ? " (met)" : " (not met)");
         }},
    };
    md << "\n## Targets (issue 10, " << in.size
       << ")\n\nSpeed-up = original-mesh raster ms / column renderer textured ms, "
          "the worst frame of the path; the raster draws the class view (untextured), so a textured raster "
          "would be "
          "slower. The targets are for 1280x720 on the city-scale scenes.\n\n";
    markdownTable(md, columns, in.data.scenes);
}

const BenchSweepRow* pitchRow(const BenchData& data, const std::string& scene, double pitch,
                              const std::string& variant) {
    for (const BenchSweepRow* r : rowsOf(data, "pitch", scene))
        if (r->x == pitch && r->variant == variant && r->frames.size() >= 2)
            return r;
    return nullptr;
}

void pitchSection(std::ostream& md, const ReportInput& in) {
    const BenchData& data = in.data;
    const BenchOptions& options = in.options;
    const std::string& size = in.size;
    const std::vector<std::string> pitchScenes = scenesOf(data, "pitch");
    if (pitchScenes.empty())
        return;
    const auto pitchRowOf = [&](const std::string& n, double p, const std::string& v) {
        return pitchRow(data, n, p, v);
    };
    md << "\n## Pitch sweep (" << size
       << "): exact projection against the thesis' projection\n\nTwo poses per pitch: the "
          "walk's middle pose (eye 1.7 m) and the first fly-over pose. Mismatch against the modelled scene "
          "in % of pixels, "
          "`street / fly`; ms are medians of the two poses. Sampling floor: the reference against itself "
          "drawn a quarter of the "
          "widest wedge to the right ("
       << formatNumber(0.25 * options.wedgeWidth, 3)
       << " px, the mean distance of a pixel "
          "centre from its ray where wedges are widest): what two exact renderers sampling that far apart "
          "differ by, at "
          "edges and where buildings are smaller than a pixel.\n\n"
          "`exact ½` is the exact projection with wedges half as wide (`--wedge-width`).\n\n"
          "| scene | pitch | exact: mismatch % | exact ½: mismatch % | sampling floor % | thesis: mismatch % "
          "| "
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
            const BenchSweepRow* e = pitchRowOf(n, p, "exact");
            const BenchSweepRow* t = pitchRowOf(n, p, "thesis");
            const BenchSweepRow* e2 = pitchRowOf(n, p, "exact-half");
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
            md << "| " << n << " | " << formatNumber(p, 0) << " | " << mismatch(e, 0) << " | "
               << mismatch(e2, 2) << " | " << floorCell(e) << " | " << mismatch(t, 1) << " | "
               << (e ? med(over(e->frames, kColumnWall), 1) : "–") << " | "
               << (e2 ? med(over(e2->frames, kColumnWall), 1) : "–") << " | "
               << (t ? med(over(t->frames, kColumnWall), 1) : "–") << " | "
               << (e && haveCompute(e->frames) ? med(over(e->frames, kComputeWall), 1) : "–") << " | "
               << (e ? med(over(e->frames, kReferenceWall), 1) : "–") << " | "
               << (e ? counterCell(e->frames, kCells) : "–") << " |\n";
        }
    }
    md << "\nReading: the largest mismatch against the modelled scene was " << formatNumber(100 * worst[0], 2)
       << "% with the exact projection (" << worstScene[0] << ", pitch " << formatNumber(worstPitch[0], 0)
       << "°) and " << formatNumber(100 * worst[1], 2) << "% with the thesis' projection (" << worstScene[1]
       << ", pitch " << formatNumber(worstPitch[1], 0) << "°); with wedges half as wide "
       << formatNumber(100 * worst[2], 2) << "% (" << worstScene[2] << ", pitch "
       << formatNumber(worstPitch[2], 0)
       << "°). The issue's target is at most 0.5% at any "
          "pitch within ±60°. The sampling "
          "floor reached "
       << formatNumber(100 * worstFloor, 2)
       << "%, and the exact projection exceeded its frame's floor by "
          "at most "
       << formatNumber(100 * worstExcess, 2)
       << " points. The thesis "
          "projects hit points with the full view-projection matrix but keeps them in screen columns, exact "
          "only at pitch "
          "0: with pitch, vertical edges lean in true perspective, so its error grows with |pitch| and with "
          "the wall "
          "edges in view. The exact projection casts one ray per screen line through the vertical vanishing "
          "point.\n";
}

// A sweep's table: one row per sweep value of every scene that ran it, the columns as given.
void sweepTable(std::ostream& md, const BenchData& data, const std::string& sweep,
                const Columns<const BenchSweepRow*>& columns) {
    std::vector<const BenchSweepRow*> rows;
    for (const std::string& n : scenesOf(data, sweep))
        for (const BenchSweepRow* r : rowsOf(data, sweep, n))
            rows.push_back(r);
    markdownTable(md, columns, rows);
}

using S = const BenchSweepRow* const&;
const auto kSceneColumn = Column<const BenchSweepRow*>{"scene", [](S r) { return r->scene; }};
Column<const BenchSweepRow*> medianColumn(const char* header, const Field& field, int decimals) {
    return {header, [field, decimals](S r) { return med(over(r->frames, field), decimals); }};
}
Column<const BenchSweepRow*> counterColumn(const char* header, const Field& field) {
    return {header, [field](S r) { return counterCell(r->frames, field); }};
}

void resolutionSection(std::ostream& md, const ReportInput& in) {
    if (scenesOf(in.data, "resolution").empty())
        return;
    md << "\n## Resolution sweep\n\n" << in.options.sweepFrames << " walk poses per row.\n\n";
    sweepTable(md, in.data, "resolution",
               {kSceneColumn,
                {"size", [](S r) { return r->value; }},
                medianColumn("column ms", kColumnWall, 1),
                medianColumn("reference ms", kReferenceWall, 1),
                medianColumn("column / reference", kRatioWall, 2),
                {"column µs per screen column",
                 [](S r) { return formatNumber(1000.0 * over(r->frames, kColumnWall).median / r->x, 1); }},
                {"column ns per pixel",
                 [](S r) {
                     return formatNumber(1e6 * over(r->frames, kColumnWall).median /
                                             (r->x * double(r->frames.empty() ? 1 : r->frames[0].height)),
                                         0);
                 }},
                {"compute ms",
                 [](S r) {
                     return haveCompute(r->frames) ? med(over(r->frames, kComputeWall), 1) : std::string("–");
                 }},
                medianColumn("mismatch vs modelled %", kMismatchModelled, 2),
                medianColumn("vs original %", kMismatchOriginal, 2)});
    md << "\nReading: the column renderer runs one geometry-shader invocation per screen column, so its time "
          "grows with "
          "the width (and with the rows each span covers), while the reference's grows with its triangles "
          "and its "
          "overdrawn pixels. A roughly constant µs per column means the per-column walk and line emission "
          "dominate, "
          "not the fragments; sizes of equal width and different heights (1280x180 against 1280x720, 320x720 "
          "against 320x180) separate the two.\n";
}

void budgetSection(std::ostream& md, const ReportInput& in) {
    if (scenesOf(in.data, "budget").empty())
        return;
    md << "\n## Geometry-shader budget (spans per invocation and pass)\n\n";
    sweepTable(md, in.data, "budget",
               {kSceneColumn,
                {"K", [](S r) { return r->value; }},
                {"passes (max)", [](S r) { return formatNumber(over(r->frames, kPasses).max, 0); }},
                medianColumn("column ms", kColumnWall, 1),
                medianColumn("column / reference", kRatioWall, 2),
                counterColumn("spans/ray", kSpans),
                medianColumn("mismatch vs modelled %", kMismatchModelled, 2)});
    md << "\nReading: a smaller K forces further passes, each of which walks every column's grid again from "
          "the start; "
          "the image must not change (mismatch constant across K). The cost of a pass is the difference "
          "between rows.\n";
}

void flagsSection(std::ostream& md, const ReportInput& in) {
    if (scenesOf(in.data, "flags").empty())
        return;
    md << "\n## The thesis' future work (chapter 6), switched off one at a time\n\n";
    sweepTable(
        md, in.data, "flags",
        {kSceneColumn,
         {"variant", [](S r) { return r->value; }},
         medianColumn("column ms", kColumnWall, 1),
         medianColumn("column / reference", kRatioWall, 2),
         counterColumn("cells/ray", kCells),
         counterColumn("segment tests/ray", kTests),
         counterColumn("spans/ray", kSpans),
         {"pixels changed vs all on %", [](S r) { return formatNumber(over(r->frames, kChanged).max, 4); }},
         medianColumn("mismatch vs modelled %", kMismatchModelled, 2)});
    md << "\nReading: per-cell maximum height skips cells (and segments) that cannot rise above the rows "
          "already "
          "filled; early exit stops a ray once it is above the tallest wall for good; empty-space skipping "
          "jumps over "
          "runs of empty cells using a distance field. Each must leave the image unchanged (pixels changed "
          "0), and saves "
          "the cells and tests shown; the ms column shows what that work costs on this GL.\n";
}

void wedgeSection(std::ostream& md, const ReportInput& in) {
    if (scenesOf(in.data, "wedge").empty())
        return;
    md << "\n## Exact projection: wedge width (fly-over poses, pitch -25°)\n\n";
    sweepTable(
        md, in.data, "wedge",
        {kSceneColumn,
         {"wedge px", [](S r) { return r->value; }},
         {"rays",
          [](S r) {
              return haveCounters(r->frames)
                         ? formatNumber(
                               over(r->frames, [](const BenchFrame& f) { return double(f.rays); }).median, 0)
                         : std::string("–");
          }},
         medianColumn("column ms", kColumnWall, 1),
         medianColumn("column / reference", kRatioWall, 2),
         medianColumn("mismatch vs modelled %", kMismatchModelled, 2),
         medianColumn("interior %", kInteriorModelled, 2)});
    md << "\nReading: the exact projection traces one ray per wedge of screen lines through the vertical "
          "vanishing "
          "point; wider wedges mean fewer rays (less time) and pixels farther from their ray (more error).\n";
}

void cellSection(std::ostream& md, const ReportInput& in) {
    if (scenesOf(in.data, "cell").empty())
        return;
    md << "\n## Cell size\n\n";
    sweepTable(md, in.data, "cell",
               {kSceneColumn,
                {"cell m", [](S r) { return r->value; }},
                {"cells", [](S r) { return std::to_string(r->cells); }},
                {"max/cell", [](S r) { return std::to_string(r->maxSegmentsPerCell); }},
                {"mean/non-empty cell", [](S r) { return formatNumber(r->meanSegmentsPerCell, 1); }},
                {"bytes", [](S r) { return bytesText(r->bakeBytes); }},
                {"bake s", [](S r) { return formatNumber(r->bakeSeconds, 2); }},
                medianColumn("column ms", kColumnWall, 1),
                medianColumn("column / reference", kRatioWall, 2),
                counterColumn("cells/ray", kCells),
                counterColumn("segment tests/ray", kTests),
                medianColumn("mismatch vs modelled %", kMismatchModelled, 2),
                medianColumn("vs original %", kMismatchOriginal, 2)});
    md << "\nReading: small cells mean many cell steps per ray (and a big grid texture), large cells many "
          "segment tests "
          "per cell; the column time has its minimum in between. The image should not depend on the cell "
          "size (the "
          "traversal is exact); a mismatch that changes with it is an algorithm error.\n";
}

void timeSection(std::ostream& md, const ReportInput& in) {
    const BenchData& data = in.data;
    const std::string& size = in.size;
    const std::vector<std::string> resolutionScenes = scenesOf(data, "resolution");
    md << "\n## Where the time goes\n\n";
    {
        bool any = false;
        std::ostringstream t;
        t << "| scene | path | column ms | rays | cells/ray | segment tests/ray | hits/ray | spans/ray | ns "
             "per cell visited "
             "| reference ms | reference fragments/pixel |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const BenchSceneData& sc : data.scenes)
            for (int path = 0; path < 3; ++path) {
                const std::vector<BenchFrame>& frames = path == 0 ? sc.walk : path == 1 ? sc.fly : sc.high;
                if (!haveCounters(frames))
                    continue;
                any = true;
                std::vector<double> nsPerCell, hits, rays;
                for (const BenchFrame& f : frames) {
                    nsPerCell.push_back(f.cellsVisited ? 1e6 * f.columnWallMs / double(f.cellsVisited) : 0.0);
                    hits.push_back(f.rays ? double(f.hitsAccepted) / double(f.rays) : 0.0);
                    rays.push_back(double(f.rays));
                }
                t << "| " << sc.name << " | "
                  << (path == 0   ? "walk"
                      : path == 1 ? "fly"
                                  : "high")
                  << " | " << med(over(frames, kColumnWall), 1) << " | "
                  << formatNumber(range(rays).median, 0) << " | " << counterCell(frames, kCells) << " | "
                  << counterCell(frames, kTests) << " | " << formatNumber(range(hits).median, 1) << " | "
                  << counterCell(frames, kSpans) << " | " << formatNumber(range(nsPerCell).median, 0) << " | "
                  << med(over(frames, kReferenceWall), 1) << " | " << med(over(frames, kReferenceFpp), 2)
                  << " |\n";
            }
        if (any)
            md << t.str()
               << "\nMedians over the path's frames (`ms_vs_cells.png` plots every frame). ns per cell "
                  "visited = column wall ms / cells visited in the frame: the whole frame's cost spread over "
                  "the "
                  "grid walk.\n\n";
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
            const double x[3] = {1.0, double(r->frames[0].width),
                                 double(r->frames[0].width) * double(r->frames[0].height) * 1e-3};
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
           << " µs × columns + " << formatNumber(c, 3)
           << " ms per 1000 pixels (least squares over the resolution sweep; "
           << "at 1280x720: " << formatNumber(1.28 * b * 1000, 0) << " ms for the columns, "
           << formatNumber(c * 921.6, 0) << " ms for the pixels).\n";
    }
    {
        md << "\n### Shading\n\nThe walk's middle frame, column renderer only (median of 3): class view "
              "against textured "
              "shading (procedural textures, the natural look); texture filtering as the PSNR of the textured "
              "frame against the same renderer's 4x4 supersampled frame (box-filtered down in linear light), on "
              "that frame and on the first fly-over frame (issue 12: at least 38 dB).\n\n"
              "| scene | class view ms | textured ms | PSNR walk dB | PSNR fly-over dB |\n|---|---|---|---|---|\n";
        for (const BenchSceneData& sc : data.scenes)
            md << "| " << sc.name << " | " << formatNumber(sc.classesMs, 1) << " | "
               << formatNumber(sc.texturedMs, 1) << " | " << formatNumber(sc.psnrWalk, 1) << " | "
               << formatNumber(sc.psnrFly, 1) << " |\n";
    }
    if (!data.calibration.empty()) {
        md << "\n### This GL, without the column renderer's traversal\n\nThe same " << size
           << " screen filled by a trivial "
              "shader in the ways the column renderer fills it ("
           << data.calibrationSpans << " spans per column, the walk's median; max_vertices "
           << data.calibrationMaxVertices
           << " as the renderer declares for K spans), timed like the renderers (median of 3, glFinish to "
              "glFinish):\n\n"
              "| pattern | ms | fragments/pixel |\n|---|---|---|\n";
        for (const CalibrationRow& c : data.calibration)
            md << "| " << c.name << " | " << formatNumber(c.ms, 1) << " | "
               << formatNumber(c.fragmentsPerPixel, 3) << " |\n";
        md << "\nReading: compare each row with the one above it; what a row adds is the cost of that "
              "feature on this GL. "
              "The column renderer pays for all of them on top of its grid walk.\n\n";
    }
    md << "- The geometry shader runs one invocation per screen column: on llvmpipe (" << data.glRenderer
       << ") geometry shaders execute on the CPU threads without the SIMD width the fragment stage gets, and "
          "every emitted "
          "vertex is stored and re-read by the rasterizer; DESIGN's calibration measured ~78 ms for 1280 "
          "columns of 2000 "
          "texel fetches and 16 lines, against ~23 ms for the same loop in a compute shader.\n"
       << "- The reference rasterizes whole triangles with llvmpipe's vectorised fragment path: its cost "
          "follows triangles "
          "(vertex work, binning) plus overdrawn fragments (its fragments per pixel above).\n";
    md << "\n## Files\n\n`frames.csv` (every frame of every path), `sweeps.csv` (every sweep frame), "
          "`scenes.csv`, plots "
          "`walk_ms.png`, `error_vs_ms.png`, `ms_vs_pitch.png`, `mismatch_vs_pitch.png`, "
          "`ms_vs_resolution.png`, "
          "`cells_vs_cellsize.png`, `ms_vs_cells.png`, and `<scene>_vs_modelled.png` / "
          "`<scene>_vs_original.png` (column | reference | "
          "differences: red interior, grey 1-pixel edges, magenta see-through) for the walk's middle frame, "
          "`<scene>_fly_vs_*.png` for the first fly-over frame.\n";
}

// The report's sections, in order; each writes nothing where its data is missing.
using Section = void (*)(std::ostream&, const ReportInput&);
constexpr Section kSections[] = {introSection, scenesSection,  walkSection,  flySection,        highSection,
                                 floorSection, targetsSection, pitchSection, resolutionSection, budgetSection,
                                 flagsSection, wedgeSection,   cellSection,  timeSection};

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
    const ReportInput in{data, options,
                         std::to_string(data.viewport.width) + "x" + std::to_string(data.viewport.height)};
    std::ostringstream md;
    for (const Section section : kSections)
        section(md, in);
    const std::vector<std::string> plots = writePlotScripts(data, out);
    writeBenchCsv(data, out);
    writeFile(out / "report.md", md.str());
    for (const BenchSceneData& s : data.scenes)
        if (s.images.column.width > 0) {
            writeComparisonPng(s.images.column, s.images.modelled, out / (s.name + "_vs_modelled.png"));
            writeComparisonPng(shopsAsWalls(s.images.column), shopsAsWalls(s.images.mesh), out / (s.name + "_vs_original.png"));
        }
    for (const BenchSceneData& s : data.scenes)
        if (s.flyImages.column.width > 0) {
            writeComparisonPng(s.flyImages.column, s.flyImages.modelled,
                               out / (s.name + "_fly_vs_modelled.png"));
            writeComparisonPng(shopsAsWalls(s.flyImages.column), shopsAsWalls(s.flyImages.mesh),
                               out / (s.name + "_fly_vs_original.png"));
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
