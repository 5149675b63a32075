#include "report_table.h"
#include "city/error.h"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace city {

std::string formatNumber(double value, int decimals) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(decimals) << value;
    return s.str();
}

namespace report {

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

Range over(const std::vector<BenchFrame>& frames, const Field& field) {
    std::vector<double> v;
    for (const BenchFrame& f : frames)
        v.push_back(field(f));
    return range(v);
}

bool haveCounters(const std::vector<BenchFrame>& frames) {
    return !frames.empty() &&
           std::all_of(frames.begin(), frames.end(), [](const BenchFrame& f) { return f.counters; });
}

bool haveCompute(const std::vector<BenchFrame>& frames) {
    return !frames.empty() &&
           std::all_of(frames.begin(), frames.end(), [](const BenchFrame& f) { return f.compute; });
}

std::string counterCell(const std::vector<BenchFrame>& frames, const Field& field) {
    return haveCounters(frames) ? formatNumber(over(frames, field).median, 1) : std::string("–");
}

std::string med(const Range& r, int d) {
    return formatNumber(r.median, d);
}
std::string mmm(const Range& r, int d) {
    return formatNumber(r.median, d) + " [" + formatNumber(r.min, d) + "–" + formatNumber(r.max, d) + "]";
}

std::string bytesText(uint64_t bytes) {
    if (bytes >= (uint64_t(1) << 20))
        return formatNumber(double(bytes) / double(1 << 20), 1) + " MiB";
    return formatNumber(double(bytes) / 1024.0, 1) + " KiB";
}

std::string plain(double value, int precision) {
    std::ostringstream s;
    s << std::setprecision(precision) << value;
    return s.str();
}

void writeFile(const std::filesystem::path& file, const std::string& text) {
    const std::filesystem::path tmp = file.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        if (!out)
            throw Error(ExitCode::Output, file.string() + ": cannot write");
    }
    std::filesystem::rename(tmp, file);
}

std::vector<const BenchSweepRow*> rowsOf(const BenchData& data, const std::string& sweep,
                                         const std::string& scene) {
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
const Field kCells = [](const BenchFrame& f) { return f.cellsPerRay(); };
const Field kTests = [](const BenchFrame& f) { return f.testsPerRay(); };
const Field kSpans = [](const BenchFrame& f) { return f.spansPerRay(); };
const Field kChanged = [](const BenchFrame& f) { return 100.0 * f.changedFromBaseline; };
const Field kTexturedWall = [](const BenchFrame& f) { return f.texturedWallMs; };
const Field kFloorWall = [](const BenchFrame& f) { return f.floorWallMs; };
const Field kTexturedOverReference = [](const BenchFrame& f) { return f.texturedOverReference(); };
const Field kTexturedOverFloor = [](const BenchFrame& f) { return f.texturedOverFloor(); };

} // namespace report
} // namespace city
