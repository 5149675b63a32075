#include "bench_csv.h"
#include "report_table.h"

#include <sstream>

namespace city {

using namespace report;

namespace {

struct FrameRow {
    const std::string* scene = nullptr;
    std::string path;
    size_t index = 0;
    const BenchFrame* frame = nullptr;
};

std::string fraction(double value) {
    return value >= 0 ? std::to_string(value) : std::string();
}

Columns<FrameRow> frameColumns() {
    using R = const FrameRow&;
    const auto field = [](const char* header, double (*get)(const BenchFrame&), int precision = 6) {
        return Column<FrameRow>{header, [get, precision](R r) { return plain(get(*r.frame), precision); }};
    };
    const auto counter = [](const char* header, double (*get)(const BenchFrame&)) {
        return Column<FrameRow>{
            header, [get](R r) { return r.frame->counters ? plain(get(*r.frame)) : std::string(); }};
    };
    return {
        {"scene", [](R r) { return *r.scene; }},
        {"path", [](R r) { return r.path; }},
        {"frame", [](R r) { return std::to_string(r.index); }},
        {"width", [](R r) { return std::to_string(r.frame->width); }},
        {"height", [](R r) { return std::to_string(r.frame->height); }},
        field(
            "x", [](const BenchFrame& f) { return f.pose.position.x; }, 10),
        field(
            "y", [](const BenchFrame& f) { return f.pose.position.y; }, 10),
        field(
            "z", [](const BenchFrame& f) { return f.pose.position.z; }, 10),
        field("yaw", [](const BenchFrame& f) { return f.pose.yawDegrees; }),
        field("pitch", [](const BenchFrame& f) { return f.pose.pitchDegrees; }),
        field("column_gpu_ms", [](const BenchFrame& f) { return f.columnGpuMs; }),
        field("column_wall_ms", [](const BenchFrame& f) { return f.columnWallMs; }),
        field("reference_gpu_ms", [](const BenchFrame& f) { return f.referenceGpuMs; }),
        field("reference_wall_ms", [](const BenchFrame& f) { return f.referenceWallMs; }),
        field("ratio_gpu", [](const BenchFrame& f) { return f.ratioGpu(); }),
        field("ratio_wall", [](const BenchFrame& f) { return f.ratioWall(); }),
        field("column_fragments_per_pixel", [](const BenchFrame& f) { return f.columnFragmentsPerPixel; }),
        field("reference_fragments_per_pixel",
              [](const BenchFrame& f) { return f.referenceFragmentsPerPixel; }),
        field("column_passes", [](const BenchFrame& f) { return double(f.passes); }),
        field("column_max_spans", [](const BenchFrame& f) { return double(f.maxColumnSpans); }),
        field("mismatch_modelled", [](const BenchFrame& f) { return f.mismatchModelled; }),
        field("interior_modelled", [](const BenchFrame& f) { return f.interiorModelled; }),
        field("see_through_modelled", [](const BenchFrame& f) { return f.seeThroughModelled; }),
        field("mismatch_original", [](const BenchFrame& f) { return f.mismatchOriginal; }),
        field("interior_original", [](const BenchFrame& f) { return f.interiorOriginal; }),
        counter("cells_visited_per_column", [](const BenchFrame& f) { return f.cellsPerRay(); }),
        counter("segment_tests_per_column", [](const BenchFrame& f) { return f.testsPerRay(); }),
        counter("spans_per_column", [](const BenchFrame& f) { return f.spansPerRay(); }),
        {"rays", [](R r) { return r.frame->counters ? std::to_string(r.frame->rays) : std::string(); }},
        {"changed_from_baseline", [](R r) { return fraction(r.frame->changedFromBaseline); }},
        {"sampling_floor", [](R r) { return fraction(r.frame->samplingFloor); }},
        field("textured_wall_ms", [](const BenchFrame& f) { return f.texturedWallMs; }),
        field("floor_wall_ms", [](const BenchFrame& f) { return f.floorWallMs; }),
        field("textured_over_floor", [](const BenchFrame& f) { return f.texturedOverFloor(); }),
    };
}

std::vector<FrameRow> frameRows(const std::string& scene, const std::string& path,
                                const std::vector<BenchFrame>& frames) {
    std::vector<FrameRow> rows;
    for (size_t k = 0; k < frames.size(); ++k)
        rows.push_back({&scene, path, k, &frames[k]});
    return rows;
}

struct SweepFrameRow {
    const BenchSweepRow* sweep = nullptr;
    FrameRow frame;
};

Columns<SweepFrameRow> sweepColumns() {
    using R = const SweepFrameRow&;
    Columns<SweepFrameRow> columns = {
        {"sweep", [](R r) { return r.sweep->sweep; }},
        {"value", [](R r) { return r.sweep->value; }},
        {"bake_s", [](R r) { return plain(r.sweep->bakeSeconds); }},
        {"bake_bytes", [](R r) { return std::to_string(r.sweep->bakeBytes); }},
        {"cells", [](R r) { return std::to_string(r.sweep->cells); }},
        {"max_segments_per_cell", [](R r) { return std::to_string(r.sweep->maxSegmentsPerCell); }},
    };
    for (const Column<FrameRow>& c : frameColumns())
        columns.push_back({c.header, [cell = c.cell](R r) { return cell(r.frame); }});
    return columns;
}

Columns<BenchSceneData> sceneColumns() {
    using R = const BenchSceneData&;
    return {
        {"scene", [](R s) { return s.name; }},
        {"input_faces", [](R s) { return std::to_string(s.inputFaces); }},
        {"walls_kept", [](R s) { return std::to_string(s.report.wallsKept); }},
        {"cells_x", [](R s) { return std::to_string(s.report.cellsX); }},
        {"cells_z", [](R s) { return std::to_string(s.report.cellsZ); }},
        {"cell_size", [](R s) { return plain(s.report.cellSize); }},
        {"max_segments_per_cell", [](R s) { return std::to_string(s.report.maxSegmentsPerCell); }},
        {"mean_segments_per_nonempty_cell", [](R s) { return plain(s.report.meanSegmentsPerNonEmptyCell); }},
        {"bake_s", [](R s) { return plain(s.bakeSeconds); }},
        {"read_s", [](R s) { return plain(s.readSeconds); }},
        {"grid_bytes", [](R s) { return std::to_string(s.report.gridBytes); }},
        {"list_bytes", [](R s) { return std::to_string(s.report.listBytes); }},
        {"segment_bytes", [](R s) { return std::to_string(s.report.segmentBytes); }},
        {"reference_triangles", [](R s) { return std::to_string(s.meshTriangles); }},
        {"reference_wall_triangles", [](R s) { return std::to_string(s.meshWallTriangles); }},
        {"modelled_triangles", [](R s) { return std::to_string(s.modelledTriangles); }},
        {"spans_per_pass", [](R s) { return std::to_string(s.spansPerPass); }},
        {"walk_frames", [](R s) { return std::to_string(s.walk.size()); }},
        {"fly_frames", [](R s) { return std::to_string(s.fly.size()); }},
        {"high_fly_frames", [](R s) { return std::to_string(s.high.size()); }},
        {"reference_ground_tolerance_m", [](R s) { return plain(s.meshGroundTolerance); }},
        {"modelled_ground_tolerance_m", [](R s) { return plain(s.modelledGroundTolerance); }},
    };
}

} // namespace

void writeBenchCsv(const BenchData& data, const std::filesystem::path& out) {
    std::ostringstream frames, sweeps, scenes;
    const Columns<FrameRow> fc = frameColumns();
    csvHeader(frames, fc);
    for (const BenchSceneData& s : data.scenes) {
        csvRows(frames, fc, frameRows(s.name, "walk", s.walk));
        csvRows(frames, fc, frameRows(s.name, "fly", s.fly));
        csvRows(frames, fc, frameRows(s.name, "high", s.high));
    }
    const Columns<SweepFrameRow> sc = sweepColumns();
    csvHeader(sweeps, sc);
    for (const BenchSweepRow& r : data.sweeps) {
        std::vector<SweepFrameRow> rows;
        for (const FrameRow& f : frameRows(r.scene, r.sweep, r.frames))
            rows.push_back({&r, f});
        csvRows(sweeps, sc, rows);
    }
    const Columns<BenchSceneData> bc = sceneColumns();
    csvHeader(scenes, bc);
    csvRows(scenes, bc, data.scenes);
    writeFile(out / "frames.csv", frames.str());
    writeFile(out / "sweeps.csv", sweeps.str());
    writeFile(out / "scenes.csv", scenes.str());
}

} // namespace city
