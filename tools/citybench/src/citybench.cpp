#include "city/image_quality.h"
#include "city/citybench.h"
#include "bench_report.h"
#include "city/bake.h"
#include "city/camera_paths.h"
#include "city/column_renderer.h"
#include "city/error.h"
#include "city/gl_context.h"
#include "city/image_compare.h"
#include "city/input_readers.h"
#include "city/mesh_renderer.h"
#include "city/player.h"
#include "city/reference_renderer.h"
#include "city/render_target.h"
#include "city/scene_generator.h"
#include "city/street_poses.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <ostream>

namespace city {

namespace fs = std::filesystem;

std::string BenchSceneSource::name() const {
    if (!file.empty())
        return file.stem().string();
    return generate + "-" + std::to_string(blocks);
}

BenchSceneSource parseBenchScene(const std::string& text, uint32_t defaultBlocks) {
    BenchSceneSource s;
    if (text.rfind("gen:", 0) != 0) {
        s.file = text;
        return s;
    }
    const std::string rest = text.substr(4);
    const size_t colon = rest.find(':');
    s.generate = rest.substr(0, colon);
    parseSceneKind(s.generate); // throws Error(Usage) for an unknown kind
    s.blocks = defaultBlocks;
    if (colon != std::string::npos) {
        size_t used = 0;
        unsigned long blocks = 0;
        try {
            blocks = std::stoul(rest.substr(colon + 1), &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != rest.size() - colon - 1 || blocks == 0 || blocks > 1000000)
            throw Error(ExitCode::Usage, "scene '" + text + "': blocks must be a number from 1 to 1000000");
        s.blocks = uint32_t(blocks);
    }
    return s;
}

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

InputScene loadScene(const BenchSceneSource& source) {
    if (!source.file.empty()) {
        ObjReadOptions objOptions;
        objOptions.openMeshCheck = false; // the strict pre-pass builds the scene; OpenMesh only cross-checks
        return readInput(source.file, objOptions);
    }
    SceneSpec spec;
    spec.kind = parseSceneKind(source.generate);
    spec.seed = source.seed;
    spec.blocks = source.blocks;
    if (spec.kind == SceneKind::Boxes) {
        const auto side = uint32_t(std::max(1.0, std::round(std::sqrt(double(source.blocks)))));
        spec.boxesX = side;
        spec.boxesZ = std::max<uint32_t>(1, (source.blocks + side - 1) / side);
    }
    InputScene scene = generateScene(spec);
    scene.sourceName = source.name();
    return scene;
}

// Flat roofs of the modelled scene: the input's polygons whose unit normal has y > 0.98, in local
// coordinates (what the column renderer's ceiling spans stand for).
std::vector<std::vector<glm::vec3>> flatRoofs(const InputScene& scene, const std::array<double, 3>& origin) {
    std::vector<std::vector<glm::vec3>> roofs;
    for (const InputFace& f : scene.faces) {
        if (f.cornerCount < 3)
            continue;
        const glm::dvec3 p0 = scene.corner(f, 0);
        glm::dvec3 n(0.0);
        for (uint32_t k = 0; k < f.cornerCount; ++k) {
            const glm::dvec3 a = scene.corner(f, k) - p0, b = scene.corner(f, (k + 1) % f.cornerCount) - p0;
            n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
        }
        const double length = glm::length(n);
        if (!(length > 0) || n.y / length <= 0.98)
            continue;
        std::vector<glm::vec3> polygon;
        for (uint32_t k = 0; k < f.cornerCount; ++k) {
            const glm::dvec3 c = scene.corner(f, k);
            polygon.emplace_back(float(c.x - origin[0]), float(c.y - origin[1]), float(c.z - origin[2]));
        }
        roofs.push_back(std::move(polygon));
    }
    return roofs;
}

// The original-mesh rasterizer's terrain: within 5 mm where 2M triangles allow, coarser where not.
constexpr double kMeshGroundTolerance = 5e-3;
constexpr uint64_t kMeshGroundTriangles = 2'000'000;

std::unique_ptr<MeshRenderer> makeMeshRenderer(const InputScene& scene, const BakedCity& baked,
                                               double shopHeight, double& groundTolerance) {
    groundTolerance = 0;
    MeshRendererOptions o;
    o.origin = baked.manifest.origin;
    o.groundHeight = baked.manifest.groundHeight;
    o.shopHeight = shopHeight;
    auto mesh = std::make_unique<MeshRenderer>(o);
    std::vector<glm::dvec3> corners;
    for (const InputFace& f : scene.faces) {
        corners.clear();
        for (uint32_t k = 0; k < f.cornerCount; ++k)
            corners.push_back(scene.corner(f, k));
        mesh->addPolygon(corners);
    }
    // The baked terrain (a height field fitted under the buildings), when there is one, as ground
    // triangles: the reference stands on the same ground as the column renderer. Adaptive (flat ground in
    // few triangles) and bounded, as a user's terrain mesh would be: two triangles per sample cell would
    // be 90M on a whole city.
    const TerrainSpec& t = baked.manifest.terrain;
    if ((t.samplesX > 1 || t.samplesZ > 1) &&
        baked.terrain.texels.size() == size_t(t.samplesX) * t.samplesZ) {
        const auto& origin = baked.manifest.origin;
        std::vector<float> heights;
        heights.reserve(baked.terrain.texels.size());
        for (uint32_t bits : baked.terrain.texels)
            heights.push_back(bitsFloat(bits));
        const TerrainTriangles ground =
            triangulateTerrain(t, heights, kMeshGroundTolerance, kMeshGroundTriangles);
        groundTolerance = ground.tolerance;
        for (size_t k = 0; k + 2 < ground.corners.size(); k += 3) {
            glm::dvec3 tri[3];
            for (size_t c = 0; c < 3; ++c)
                tri[c] = glm::dvec3(ground.corners[k + c]) + glm::dvec3(origin[0], origin[1], origin[2]);
            mesh->addGroundPolygon(tri);
        }
    }
    return mesh;
}

// What the column renderer is built with, in citybench's terms.
struct ColumnVariant {
    int spansPerPass = 0;
    bool thesisProjection = false;
    bool skipLowCells = true, skipLowSegments = true, earlyExit = true, emptySpaceSkipping = true, heightPyramid = true;
    bool compute = false; // Pipeline::Compute instead of the geometry shader
    bool quads = false;   // SpanOutput::Quads (the thesis' quads, bounded per pass) instead of record + resolve
    float wedgeWidth = ColumnRendererOptions{}.wedgeWidth; // exact projection: widest wedge in pixels
};

ColumnRendererOptions columnOptions(const ColumnVariant& v, bool counters) {
    ColumnRendererOptions o;
    o.spansPerPass = v.spansPerPass;
    o.projection = v.thesisProjection ? Projection::Thesis : Projection::Exact;
    o.pipeline = v.compute ? Pipeline::Compute : Pipeline::Geometry;
    o.wedgeWidth = v.wedgeWidth;
    o.gpuCounters = counters;
    o.skipLowCells = v.skipLowCells;
    o.skipLowSegments = v.skipLowSegments;
    o.earlyExit = v.earlyExit;
    o.emptySpaceSkipping = v.emptySpaceSkipping;
    o.heightPyramid = v.heightPyramid;
    o.spanOutput = v.quads ? SpanOutput::Quads : SpanOutput::Resolve;
    return o;
}

struct Renderers {
    std::unique_ptr<ColumnRenderer> column;   // timed, counters compiled out
    std::unique_ptr<ColumnRenderer> counting; // the same options with GPU counters, rendered untimed (may be null)
    std::unique_ptr<ColumnRenderer> compute;  // the same options on the compute pipeline, timed too (may be null)
    bool cold = true; // renderers rebuilt: the next measure() first renders once untimed (llvmpipe compiles
                      // shader variants at their first draw, which must not be timed)
    std::unique_ptr<MeshRenderer> mesh;
    std::unique_ptr<ReferenceRenderer> modelled;
    std::unique_ptr<ReferenceRenderer> modelledShifted; // the same, a quarter wedge width to the right
    bool measureFloor = false;                          // measure(): also the sampling floor
    std::unique_ptr<TexturedFloor>
        texturedFloor; // measure(): timed beside every frame (the calibrated floor)
    std::map<std::pair<int, int>, std::unique_ptr<RenderTarget>> targets;

    void setColumn(const BakedCity& city, const ColumnVariant& v, bool counters, bool withCompute = false) {
        column.reset();
        counting.reset();
        compute.reset();
        column = std::make_unique<ColumnRenderer>(city, columnOptions(v, false));
        if (counters)
            counting = std::make_unique<ColumnRenderer>(city, columnOptions(v, true));
        if (withCompute && !v.compute) {
            ColumnVariant c = v;
            c.compute = true;
            compute = std::make_unique<ColumnRenderer>(city, columnOptions(c, false));
        }
        cold = true;
    }

    RenderTarget& target(const Viewport& v) {
        auto& t = targets[{v.width, v.height}];
        if (!t)
            t = std::make_unique<RenderTarget>(v.width, v.height);
        return *t;
    }
};

BenchFrame measure(Renderers& r, const CameraPose& pose, const Viewport& viewport, bool columnFirst, bool keepImages,
                   BenchImages* images, ImageRGBA8* columnOut = nullptr) {
    BenchFrame f;
    f.pose = pose;
    f.width = viewport.width;
    f.height = viewport.height;
    RenderTarget& target = r.target(viewport);
    if (r.cold) {
        r.cold = false;
        for (ColumnRenderer* c : {r.column.get(), r.counting.get(), r.compute.get()})
            if (c) {
                target.bind();
                c->render(pose, viewport, Shading::Classes, false);
            }
        target.bind();
        r.column->render(pose, viewport, Shading::Textured, false);
        target.bind();
        r.mesh->render(pose, viewport);
        if (!r.texturedFloor)
            r.texturedFloor = std::make_unique<TexturedFloor>();
        target.bind();
        r.texturedFloor->time(viewport);
        glFinish();
    }
    const double pixels = double(viewport.width) * double(viewport.height);
    ImageRGBA8 columnImage, meshImage, modelledImage;
    auto runColumn = [&] {
        target.bind();
        glFinish();
        const auto t = Clock::now();
        const FrameStats stats = r.column->render(pose, viewport, Shading::Classes, false);
        glFinish();
        f.columnWallMs = msSince(t);
        f.columnGpuMs = stats.gpuMilliseconds;
        f.passes = stats.passes;
        f.maxColumnSpans = stats.maxColumnSpans;
        f.columnFragmentsPerPixel = double(target.countFragments()) / pixels;
        columnImage = target.readColor();
    };
    auto runMesh = [&] {
        target.bind();
        glFinish();
        const auto t = Clock::now();
        const MeshFrameStats stats = r.mesh->render(pose, viewport);
        glFinish();
        f.referenceWallMs = msSince(t);
        f.referenceGpuMs = stats.gpuMilliseconds;
        f.referenceFragmentsPerPixel = double(target.countFragments()) / pixels;
        meshImage = target.readColor();
    };
    ImageRGBA8 computeImage;
    auto runCompute = [&] {
        if (!r.compute)
            return;
        target.bind();
        glFinish();
        const auto t = Clock::now();
        const FrameStats stats = r.compute->render(pose, viewport, Shading::Classes, false);
        glFinish();
        f.compute = true;
        f.computeWallMs = msSince(t);
        f.computeGpuMs = stats.gpuMilliseconds;
        f.computeFragmentsPerPixel = double(target.countFragments()) / pixels;
        computeImage = target.readColor();
    };
    // The same renderer textured (its default shading), and the calibrated floor at this size.
    auto runTextured = [&] {
        target.bind();
        glFinish();
        const auto t = Clock::now();
        r.column->render(pose, viewport, Shading::Textured, false);
        glFinish();
        f.texturedWallMs = msSince(t);
    };
    auto runFloor = [&] {
        if (!r.texturedFloor)
            r.texturedFloor = std::make_unique<TexturedFloor>();
        f.floorWallMs = 1e30; // the fastest of 3: one full-screen pass is short enough to catch a busy moment
        for (int k = 0; k < 3; ++k) {
            target.bind();
            f.floorWallMs = std::min(f.floorWallMs, r.texturedFloor->time(viewport));
        }
    };
    if (columnFirst) {
        runColumn();
        runMesh();
        runCompute();
        runTextured();
        runFloor();
    } else {
        runFloor();
        runTextured();
        runCompute();
        runMesh();
        runColumn();
    }
    if (r.counting) {
        target.bind();
        const GpuCounters c = r.counting->render(pose, viewport, Shading::Classes, false).counters;
        f.counters = c.valid;
        f.rays = c.rays;
        f.cellsVisited = c.cellsVisited;
        f.segmentTests = c.segmentTests;
        f.hitsAccepted = c.hitsAccepted;
        f.spansEmitted = c.spansEmitted;
    }
    target.bind();
    r.modelled->render(pose, viewport);
    modelledImage = target.readColor();
    if (r.measureFloor && r.modelledShifted) {
        target.bind();
        r.modelledShifted->render(pose, viewport);
        f.samplingFloor = compareClassImages(target.readColor(), modelledImage).differingFraction();
    }
    const ImageComparison m = compareClassImages(columnImage, modelledImage);
    // Against the input as given, buildings only (issue 11): a wall is a wall whichever storey texture
    // (shop or facade) the two renderers picked from their different grounds.
    const ImageComparison o = compareClassImages(shopsAsWalls(columnImage), shopsAsWalls(meshImage));
    f.mismatchModelled = m.differingFraction();
    f.interiorModelled = m.interiorFraction();
    f.seeThroughModelled = m.pixels ? double(m.seeThrough) / double(m.pixels) : 0.0;
    f.mismatchOriginal = o.differingFraction();
    f.interiorOriginal = o.interiorFraction();
    if (f.compute) {
        f.computeChanged = compareClassImages(computeImage, columnImage).differingFraction();
        f.computeMismatchModelled = compareClassImages(computeImage, modelledImage).differingFraction();
    }
    if (columnOut)
        *columnOut = columnImage;
    if (keepImages && images) {
        images->column = std::move(columnImage);
        images->mesh = std::move(meshImage);
        images->modelled = std::move(modelledImage);
    }
    return f;
}

BenchSweepRow summariseSweep(const std::string& sweep, const std::string& scene, const std::string& value, double x,
                             const std::vector<BenchFrame>& frames) {
    BenchSweepRow row;
    row.sweep = sweep;
    row.scene = scene;
    row.value = value;
    row.x = x;
    row.frames = frames;
    return row;
}

} // namespace

BenchResult runCityBench(const BenchOptions& options, std::ostream& log) {
    if (options.scenes.empty())
        throw Error(ExitCode::Usage, "citybench: no scene given");
    if (options.out.empty())
        throw Error(ExitCode::Usage, "citybench: no output folder given (--out)");
    std::error_code ec;
    fs::create_directories(options.out, ec);
    if (ec || !fs::is_directory(options.out))
        throw Error(ExitCode::Output, "citybench: cannot create output folder '" + options.out.string() + "'");
    std::vector<CameraPose> filePath;
    if (!options.path.empty())
        filePath = readCameraPath(options.path);

    OffscreenContext context;
    BenchData data;
    data.glRenderer = context.renderer();
    data.viewport = options.viewport;
    auto wants = [&](const std::string& sweep) {
        return std::find(options.sweeps.begin(), options.sweeps.end(), sweep) != options.sweeps.end();
    };

    for (const BenchSceneSource& source : options.scenes) {
        BenchSceneData sd;
        sd.name = source.name();
        log << "citybench: " << sd.name << ": reading\n" << std::flush;
        auto t = Clock::now();
        const InputScene input = loadScene(source);
        sd.readSeconds = msSince(t) / 1000.0;
        BakeOptions bakeOptions;
        bakeOptions.cellSize = options.cellSize;
        bakeOptions.shopHeight = options.shopHeight;
        bakeOptions.extract.slopedTops = !options.flatWallTops;
        t = Clock::now();
        BakeReport report;
        BakedCity baked = bakeScene(input, bakeOptions, report);
        sd.bakeSeconds = msSince(t) / 1000.0;
        sd.report = report;
        sd.inputFaces = input.faces.size();
        log << "citybench: " << sd.name << ": baked " << report.wallsKept << " walls of " << report.inputFaces << " faces into "
            << report.cellsX << "x" << report.cellsZ << " cells of " << report.cellSize << " m in " << sd.bakeSeconds << " s\n"
            << std::flush;

        Renderers r;
        ColumnVariant base{0, options.thesisProjection};
        base.wedgeWidth = options.wedgeWidth;
        base.compute = options.computePipeline;
        const bool compareCompute = options.comparePipelines && !options.computePipeline;
        r.setColumn(baked, base, options.counters, compareCompute);
        sd.spansPerPass = r.column->spansPerPass();
        r.mesh = makeMeshRenderer(input, baked, options.shopHeight, sd.meshGroundTolerance);
        sd.meshTriangles = r.mesh->triangleCount();
        sd.meshWallTriangles = r.mesh->wallTriangles();
        sd.meshBadPolygons = r.mesh->badPolygons();
        // The modelled scene: the walls exactly as baked (a raised wall floats where the input puts it: the
        // column renderer draws ground below it; extending it down would make stacked walls, e.g. a facade
        // above a shop, overlap and z-fight) plus the input's flat roofs, on the baked terrain.
        ReferenceScene modelled = referenceSceneFromBaked(baked); // with the baked roof triangles (format v3)
        if (baked.manifest.roofCount == 0)
            modelled.roofs = flatRoofs(input, baked.manifest.origin); // a walls-only bake: its lids
        r.modelled = std::make_unique<ReferenceRenderer>(modelled);
        if (r.modelled->badRoofPolygons() > 0)
            sd.notes.push_back(std::to_string(r.modelled->badRoofPolygons()) + " of " +
                               std::to_string(modelled.roofs.size()) +
                               " flat roof polygons could not be triangulated completely: the modelled "
                               "reference draws them in part");
        if (wants("pitch")) {
            ReferenceOptions shifted;
            shifted.pixelShift = {0.25f * options.wedgeWidth, 0.0f}; // the mean offset at the widest wedges
            r.modelledShifted = std::make_unique<ReferenceRenderer>(modelled, shifted);
        }
        sd.modelledTriangles = r.modelled->triangleCount();
        sd.modelledGroundTolerance = r.modelled->terrainTolerance();

        const std::vector<StreetPose> places =
            filePath.empty() ? chooseStreetPoses(baked, options.walkFrames) : std::vector<StreetPose>{};
        std::vector<CameraPose> walk = filePath.empty() ? streetPoses(baked, options.walkFrames) : filePath;
        std::vector<CameraPose> fly = flyOver(baked, options.flyFrames);
        std::vector<CameraPose> high = highFlyOver(baked, options.highFrames);
        if (!filePath.empty()) {
            sd.walkDescription = "camera path " + options.path.filename().string();
        } else {
            double freeMin = 1e30, freeMax = 0;
            for (const StreetPose& p : places)
                freeMin = std::min(freeMin, p.freeMetres), freeMax = std::max(freeMax, p.freeMetres);
            sd.walkDescription =
                std::to_string(places.size()) +
                " street places chosen from the grid (empty cells among dense walls, eye "
                "1.7 m above the terrain, looking along the longest free direction: " +
                (places.empty() ? std::string("none found")
                                : formatNumber(freeMin, 0) + "-" + formatNumber(freeMax, 0) + " m free") +
                ")";
            if (places.size() < walk.size())
                sd.walkDescription += ", " + std::to_string(walk.size() - places.size()) +
                                      " more along the longest empty run of cells";
        }

        // Warm-up (shader compilation, first uploads), untimed; it also sizes the frame budget.
        t = Clock::now();
        measure(r, walk[walk.size() / 2], options.viewport, true, false, nullptr);
        const double warm = msSince(t) / 1000.0;
        t = Clock::now();
        measure(r, walk[walk.size() / 2], options.viewport, false, false, nullptr);
        const double perFrame = msSince(t) / 1000.0;
        log << "citybench: " << sd.name << ": warm-up " << warm << " s, one frame (both renderers, comparisons) " << perFrame
            << " s\n"
            << std::flush;
        if (options.sceneSeconds > 0) {
            const double total = double(walk.size() + fly.size() + high.size());
            if (perFrame * total > options.sceneSeconds) {
                const double share = options.sceneSeconds / (perFrame * total);
                walk = subsample(walk, std::max(2, int(double(walk.size()) * share)));
                fly = subsample(fly, std::max(2, int(double(fly.size()) * share)));
                high = subsample(high, std::max(1, int(double(high.size()) * share)));
                sd.notes.push_back("frames reduced to fit " + formatNumber(options.sceneSeconds, 0) + " s: " +
                                   std::to_string(walk.size()) + " walk, " + std::to_string(fly.size()) +
                                   " fly-over, " + std::to_string(high.size()) + " high fly-over");
            }
        }
        {
            // Shading cost: the same frame in the class view and textured (procedural textures), column only.
            const CameraPose& pose = walk[walk.size() / 2];
            RenderTarget& target = r.target(options.viewport);
            auto time = [&](Shading shading) {
                std::vector<double> ms;
                for (int k = 0; k < 4; ++k) {
                    target.bind();
                    glFinish();
                    const auto t0 = Clock::now();
                    r.column->render(pose, options.viewport, shading, false);
                    glFinish();
                    if (k > 0)
                        ms.push_back(msSince(t0));
                }
                std::sort(ms.begin(), ms.end());
                return ms[ms.size() / 2];
            };
            sd.classesMs = time(Shading::Classes);
            sd.texturedMs = time(Shading::Textured);
            // Texture filtering: the same renderer at 4x4 the size, box-filtered down in linear light.
            sd.psnrWalk = supersampledQuality(*r.column, pose, options.viewport).psnr;
            if (!fly.empty()) {
                sd.psnrFly = supersampledQuality(*r.column, fly.front(), options.viewport).psnr;
            }
        }
        for (size_t k = 0; k < walk.size(); ++k) {
            const bool keep = options.images && k == walk.size() / 2;
            sd.walk.push_back(measure(r, walk[k], options.viewport, k % 2 == 0, keep, &sd.images));
        }
        for (size_t k = 0; k < fly.size(); ++k)
            sd.fly.push_back(
                measure(r, fly[k], options.viewport, k % 2 == 0, options.images && k == 0, &sd.flyImages));
        for (size_t k = 0; k < high.size(); ++k)
            sd.high.push_back(measure(r, high[k], options.viewport, k % 2 == 0, false, nullptr));
        log << "citybench: " << sd.name << ": " << sd.walk.size() << " walk + " << sd.fly.size()
            << " fly-over + " << sd.high.size() << " high fly-over frames\n"
            << std::flush;

        // Pitch sweep (every scene): the walk's middle pose and the first fly-over pose, pitch varied, with
        // the exact projection and the thesis' one.
        std::vector<double> pitches = options.pitches;
        if (options.sceneSeconds > 0 && perFrame * double(4 * pitches.size()) > 2.5 * options.sceneSeconds && pitches.size() > 3) {
            // A heavy scene: every other pitch (the ends kept), so that the sweep stays near the budget.
            std::vector<double> thinned;
            for (size_t k = 0; k < pitches.size(); ++k)
                if (k % 2 == 0 || k + 1 == pitches.size())
                    thinned.push_back(pitches[k]);
            pitches = thinned;
            sd.notes.push_back("pitch sweep thinned to " + std::to_string(pitches.size()) + " pitches to fit the time budget");
        }
        if (wants("pitch")) {
            // The exact projection at the run's wedge width (with the sampling floor), at half that width
            // (the error knob: about twice the rays), and the thesis' projection.
            for (const std::string variant : {"exact", "exact-half", "thesis"}) {
                ColumnVariant v = base;
                v.thesisProjection = variant == "thesis";
                const bool half = variant == "exact-half";
                if (half)
                    v.wedgeWidth = std::max(0.05f, 0.5f * base.wedgeWidth);
                r.setColumn(baked, v, options.counters && !half, compareCompute && !half);
                r.measureFloor = variant == "exact";
                for (double pitch : pitches) {
                    std::vector<BenchFrame> frames;
                    for (CameraPose pose : {walk[walk.size() / 2], fly.front()}) {
                        pose.pitchDegrees = pitch;
                        frames.push_back(measure(r, pose, options.viewport, frames.empty(), false, nullptr));
                    }
                    BenchSweepRow row = summariseSweep("pitch", sd.name, formatNumber(pitch, 0), pitch, frames);
                    row.variant = variant;
                    data.sweeps.push_back(std::move(row));
                }
            }
            r.measureFloor = false;
            r.modelledShifted.reset();
            r.setColumn(baked, base, options.counters, compareCompute);
            log << "citybench: " << sd.name << ": pitch sweep done\n" << std::flush;
        }
        const bool sweepScene = options.sweepScenes.empty() || std::find(options.sweepScenes.begin(), options.sweepScenes.end(),
                                                                         sd.name) != options.sweepScenes.end();
        const std::vector<CameraPose> sweepPoses = subsample(walk, options.sweepFrames);
        auto sweepFramesAt = [&](const Viewport& viewport) {
            std::vector<BenchFrame> frames;
            for (size_t k = 0; k < sweepPoses.size(); ++k)
                frames.push_back(measure(r, sweepPoses[k], viewport, k % 2 == 0, false, nullptr));
            return frames;
        };
        if (sweepScene && wants("resolution")) {
            for (const Viewport& v : options.resolutions)
                data.sweeps.push_back(summariseSweep("resolution", sd.name, std::to_string(v.width) + "x" + std::to_string(v.height),
                                                     double(v.width), sweepFramesAt(v)));
            log << "citybench: " << sd.name << ": resolution sweep done\n" << std::flush;
        }
        if (sweepScene && wants("budget")) {
            for (int budget : options.budgets) {
                ColumnVariant v = base;
                v.spansPerPass = budget;
                v.quads = true; // the budget bounds the quads' output; recorded spans have none
                r.setColumn(baked, v, options.counters);
                const int k = r.column->spansPerPass();
                data.sweeps.push_back(summariseSweep("budget", sd.name, std::to_string(k), double(k), sweepFramesAt(options.viewport)));
            }
            r.setColumn(baked, base, options.counters);
            log << "citybench: " << sd.name << ": budget sweep done\n" << std::flush;
        }
        if (sweepScene && wants("flags")) {
            // The chapter-6 optimisations, each switched off alone, then all off; the image must not change.
            struct Flags {
                const char* name;
                bool ColumnVariant::*flag;
            };
            const Flags flags[] = {{"no cell skip", &ColumnVariant::skipLowCells},
                                   {"no segment skip", &ColumnVariant::skipLowSegments},
                                   {"no early exit", &ColumnVariant::earlyExit},
                                   {"no empty-space skip", &ColumnVariant::emptySpaceSkipping},
                                   {"no height pyramid", &ColumnVariant::heightPyramid}};
            std::vector<ImageRGBA8> baseline(sweepPoses.size());
            auto run = [&](const std::string& name, const ColumnVariant& v, bool isBaseline) {
                r.setColumn(baked, v, options.counters);
                std::vector<BenchFrame> frames;
                for (size_t k = 0; k < sweepPoses.size(); ++k) {
                    ImageRGBA8 image;
                    frames.push_back(measure(r, sweepPoses[k], options.viewport, k % 2 == 0, false, nullptr, &image));
                    if (isBaseline)
                        baseline[k] = std::move(image);
                    else
                        frames.back().changedFromBaseline = compareClassImages(image, baseline[k]).differingFraction();
                    if (isBaseline)
                        frames.back().changedFromBaseline = 0;
                }
                data.sweeps.push_back(summariseSweep("flags", sd.name, name, double(data.sweeps.size()), frames));
            };
            run("all on", base, true);
            for (const Flags& f : flags) {
                ColumnVariant v = base;
                v.*f.flag = false;
                run(f.name, v, false);
            }
            ColumnVariant off = base;
            for (const Flags& f : flags)
                off.*f.flag = false;
            run("all off", off, false);
            r.setColumn(baked, base, options.counters);
            log << "citybench: " << sd.name << ": optimisation-flag sweep done\n" << std::flush;
        }
        if (sweepScene && wants("wedge") && !options.thesisProjection) {
            // The exact projection's wedge width, on fly-over poses (pitched: at pitch 0 rays are columns).
            const std::vector<CameraPose> flyPoses = subsample(fly, options.sweepFrames);
            for (double width : options.wedgeWidths) {
                ColumnVariant v = base;
                v.wedgeWidth = float(width);
                r.setColumn(baked, v, options.counters);
                std::vector<BenchFrame> frames;
                for (size_t k = 0; k < flyPoses.size(); ++k)
                    frames.push_back(measure(r, flyPoses[k], options.viewport, k % 2 == 0, false, nullptr));
                data.sweeps.push_back(summariseSweep("wedge", sd.name, formatNumber(width, 2), width, frames));
            }
            r.setColumn(baked, base, options.counters);
            log << "citybench: " << sd.name << ": wedge-width sweep done\n" << std::flush;
        }
        if (sweepScene && wants("cell")) {
            for (double cell : options.cellSizes) {
                const double cellsX = (double(baked.manifest.sceneMax[0]) - double(baked.manifest.sceneMin[0])) / cell + 2;
                const double cellsZ = (double(baked.manifest.sceneMax[2]) - double(baked.manifest.sceneMin[2])) / cell + 2;
                if (cellsX * cellsZ > double(options.maxSweepCells)) {
                    sd.notes.push_back("cell size " + formatNumber(cell, 1) + " m skipped: about " +
                                       formatNumber(cellsX * cellsZ / 1e6, 1) + "M cells");
                    continue;
                }
                BakeOptions o = bakeOptions;
                o.cellSize = cell;
                BakeReport cellReport;
                BakedCity cellBaked;
                t = Clock::now();
                try {
                    cellBaked = bakeScene(input, o, cellReport);
                } catch (const Error& e) {
                    sd.notes.push_back("cell size " + formatNumber(cell, 1) + " m: bake failed: " + e.what());
                    continue;
                }
                const double seconds = msSince(t) / 1000.0;
                r.setColumn(cellBaked, base, options.counters);
                BenchSweepRow row = summariseSweep("cell", sd.name, formatNumber(cell, 1), cell, sweepFramesAt(options.viewport));
                row.bakeSeconds = seconds;
                row.bakeBytes = cellReport.gridBytes + cellReport.listBytes + cellReport.segmentBytes;
                row.cells = uint64_t(cellReport.cellsX) * cellReport.cellsZ;
                row.maxSegmentsPerCell = cellReport.maxSegmentsPerCell;
                row.meanSegmentsPerCell = cellReport.meanSegmentsPerNonEmptyCell;
                data.sweeps.push_back(std::move(row));
            }
            r.setColumn(baked, base, options.counters);
            log << "citybench: " << sd.name << ": cell-size sweep done\n" << std::flush;
        }
        data.scenes.push_back(std::move(sd));
    }

    if (options.calibrate) {
        // Spans per column like a street frame (the walk's median), the GS size the renderer declares (2K +
        // 2).
        std::vector<double> spans;
        int k = 63;
        for (const BenchSceneData& sd : data.scenes) {
            k = sd.spansPerPass;
            for (const BenchFrame& f : sd.walk)
                if (f.counters)
                    spans.push_back(f.spansPerRay());
        }
        std::sort(spans.begin(), spans.end());
        data.calibrationSpans = spans.empty() ? 3 : std::max(1, int(std::lround(spans[spans.size() / 2])));
        data.calibrationMaxVertices = 2 * k + 2;
        data.calibration = runCalibration(options.viewport, data.calibrationSpans, data.calibrationMaxVertices);
        log << "citybench: calibration done\n" << std::flush;
    }
    BenchResult result;
    result.report = writeBenchReport(data, options, log);
    for (const BenchSceneData& sd : data.scenes)
        result.scenes.push_back(summarise(sd));
    return result;
}

} // namespace city
