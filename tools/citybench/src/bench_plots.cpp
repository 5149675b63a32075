#include "bench_plots.h"
#include "report_table.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace city {

namespace fs = std::filesystem;
using namespace report;

namespace {

constexpr const char* kPlotHeader =
    "set terminal pngcairo size 960,600 font ',11' noenhanced\nset grid\nset key outside right top\n";

// The pitch sweep's row of one scene, pitch and projection variant (two poses), or null.
const BenchSweepRow* pitchRow(const BenchData& data, const std::string& scene, double pitch,
                              const std::string& variant) {
    for (const BenchSweepRow* r : rowsOf(data, "pitch", scene))
        if (r->x == pitch && r->variant == variant && r->frames.size() >= 2)
            return r;
    return nullptr;
}

// Writes its .dat and .gp files; returns the scripts written (none when there is nothing to plot).
std::vector<std::string> walkPlot(const BenchData& data, const fs::path& out) {
    const std::string size = std::to_string(data.viewport.width) + "x" + std::to_string(data.viewport.height);
    std::vector<std::string> plots;
    std::ostringstream dat, gp;
    gp << kPlotHeader << "set output 'walk_ms.png'\nset title 'Walk, " << size
       << ": wall ms per frame (solid: column GS, dotted: column compute, dashed: reference)'\nset xlabel "
          "'frame'\nset ylabel 'ms'\nset logscale y\nplot ";
    int index = 0;
    for (const BenchSceneData& s : data.scenes) {
        dat << "# " << s.name << "\n";
        for (size_t k = 0; k < s.walk.size(); ++k)
            dat << k << ' ' << s.walk[k].columnWallMs << ' ' << s.walk[k].referenceWallMs << ' '
                << (s.walk[k].compute ? s.walk[k].computeWallMs : 0.0) << '\n';
        dat << "\n\n";
        gp << (index ? ", " : "") << "'walk.dat' index " << index << " using 1:2 with linespoints lw 2 lc "
           << index + 1 << " title '" << s.name << " column', '' index " << index
           << " using 1:3 with linespoints dt 2 lw 2 lc " << index + 1 << " title '" << s.name
           << " reference'";
        if (haveCompute(s.walk))
            gp << ", '' index " << index << " using 1:4 with linespoints dt 3 lw 2 lc " << index + 1
               << " notitle";
        ++index;
    }
    gp << "\n";
    writeFile(out / "walk.dat", dat.str());
    writeFile(out / "walk_ms.gp", gp.str());
    plots.push_back("walk_ms.gp");
    return plots;
}

// Writes its .dat and .gp files; returns the scripts written (none when there is nothing to plot).
std::vector<std::string> errorPlot(const BenchData& data, const fs::path& out) {
    std::vector<std::string> plots;
    std::ostringstream dat, gp;
    gp << kPlotHeader
       << "set output 'error_vs_ms.png'\nset title 'Speed against error (sweeps; labels: sweep value)'\n"
       << "set xlabel 'column renderer wall ms (median)'\nset ylabel 'mismatch vs modelled scene, % of "
          "pixels'\nplot ";
    int index = 0;
    for (const std::string& sweep :
         {std::string("cell"), std::string("resolution"), std::string("budget"), std::string("wedge")})
        for (const std::string& n : scenesOf(data, sweep)) {
            dat << "# " << sweep << ' ' << n << "\n";
            for (const BenchSweepRow* r : rowsOf(data, sweep, n))
                dat << over(r->frames, kColumnWall).median << ' ' << over(r->frames, kMismatchModelled).median
                    << ' '
                    << (sweep == "cell"    ? r->value + "m"
                        : sweep == "wedge" ? r->value + "px"
                                           : r->value)
                    << '\n';
            dat << "\n\n";
            gp << (index ? ", " : "") << "'error.dat' index " << index
               << " using 1:2 with linespoints lw 2 pt 7 title '" << n << " " << sweep << "', '' index "
               << index << " using 1:2:3 with labels offset 1,0.6 notitle";
            ++index;
        }
    if (index) {
        gp << "\n";
        writeFile(out / "error.dat", dat.str());
        writeFile(out / "error_vs_ms.gp", gp.str());
        plots.push_back("error_vs_ms.gp");
    }
    return plots;
}

// Writes its .dat and .gp files; returns the scripts written (none when there is nothing to plot).
std::vector<std::string> cellPlot(const BenchData& data, const fs::path& out) {
    std::vector<std::string> plots;
    const std::vector<std::string> cellScenes = scenesOf(data, "cell");
    if (!(!cellScenes.empty()))
        return plots;
    bool counters = true;
    for (const BenchSweepRow* r : rowsOf(data, "cell"))
        counters = counters && haveCounters(r->frames);
    std::ostringstream dat, gp;
    gp << kPlotHeader << "set output 'cells_vs_cellsize.png'\nset multiplot layout 1,2 title 'Cell size sweep"
       << (counters ? "" : " (no GPU counters: grid cells instead of cells visited)")
       << "'\nset logscale x 2\n"
       << "set xlabel 'cell size, m'\nset key top right\nset logscale y\n"
       << (counters ? "set ylabel 'per ray (solid: cells visited, dashed: segment tests)'\nplot "
                    : "set ylabel 'cells in the grid'\nplot ");
    int index = 0;
    for (const std::string& n : cellScenes) {
        dat << "# " << n << ": cell grid_cells column_ms reference_ms cells_per_ray tests_per_ray\n";
        for (const BenchSweepRow* r : rowsOf(data, "cell", n))
            dat << r->x << ' ' << r->cells << ' ' << over(r->frames, kColumnWall).median << ' '
                << over(r->frames, kReferenceWall).median << ' '
                << std::max(1e-3, over(r->frames, kCells).median) << ' '
                << std::max(1e-3, over(r->frames, kTests).median) << '\n';
        dat << "\n\n";
        if (counters)
            gp << (index ? ", " : "") << "'cells.dat' index " << index
               << " using 1:5 with linespoints lw 2 lc " << index + 1 << " title '" << n << "', '' index "
               << index << " using 1:6 with linespoints dt 2 lc " << index + 1 << " notitle";
        else
            gp << (index ? ", " : "") << "'cells.dat' index " << index
               << " using 1:2 with linespoints lw 2 title '" << n << "'";
        ++index;
    }
    gp << "\nunset logscale y\nset ylabel 'column wall ms (dashed: reference)'\nplot ";
    for (int k = 0; k < index; ++k)
        gp << (k ? ", " : "") << "'cells.dat' index " << k << " using 1:3 with linespoints lw 2 lc " << k + 1
           << " title '" << cellScenes[size_t(k)] << "', '' index " << k << " using 1:4 with lines dt 2 lc "
           << k + 1 << " notitle";
    gp << "\nunset multiplot\n";
    writeFile(out / "cells.dat", dat.str());
    writeFile(out / "cells_vs_cellsize.gp", gp.str());
    plots.push_back("cells_vs_cellsize.gp");
    return plots;
}

// Writes its .dat and .gp files; returns the scripts written (none when there is nothing to plot).
std::vector<std::string> pitchPlot(const BenchData& data, const fs::path& out) {
    std::vector<std::string> plots;
    const std::vector<std::string> pitchScenes = scenesOf(data, "pitch");
    if (!(!pitchScenes.empty()))
        return plots;
    std::ostringstream dat, ms, mm;
    ms << kPlotHeader
       << "set output 'ms_vs_pitch.png'\nset title 'Wall ms against pitch, median of the street and fly-over "
          "poses (solid: column exact, dotted: column thesis, dashed: reference)'\nset xlabel 'pitch, "
          "degrees'\n"
          "set ylabel 'ms'\nset logscale y\nplot ";
    mm << kPlotHeader
       << "set output 'mismatch_vs_pitch.png'\nset title 'Column renderer vs modelled scene, worse of the "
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
            const BenchSweepRow* e = pitchRow(data, n, p, "exact");
            const BenchSweepRow* t = pitchRow(data, n, p, "thesis");
            auto worstOf = [](const BenchSweepRow* r) {
                return r ? std::max(0.001, 100 * std::max(r->frames[0].mismatchModelled,
                                                          r->frames[1].mismatchModelled))
                         : 0.0;
            };
            dat << p << ' ' << (e ? over(e->frames, kColumnWall).median : 0.0) << ' '
                << (t ? over(t->frames, kColumnWall).median : 0.0) << ' '
                << (e   ? over(e->frames, kReferenceWall).median
                    : t ? over(t->frames, kReferenceWall).median
                        : 0.0)
                << ' ' << worstOf(e) << ' ' << worstOf(t) << '\n';
        }
        dat << "\n\n";
        ms << (index ? ", " : "") << "'pitch.dat' index " << index << " using 1:2 with linespoints lw 2 lc "
           << index + 1 << " title '" << n << "', '' index " << index
           << " using 1:3 with linespoints dt 3 lc " << index + 1 << " notitle, '' index " << index
           << " using 1:4 with lines dt 2 lc " << index + 1 << " notitle";
        mm << (index ? ", " : "") << "'pitch.dat' index " << index << " using 1:5 with linespoints lw 2 lc "
           << index + 1 << " title '" << n << "', '' index " << index
           << " using 1:6 with linespoints dt 2 lc " << index + 1 << " notitle";
        ++index;
    }
    ms << "\n";
    mm << "\n";
    writeFile(out / "pitch.dat", dat.str());
    writeFile(out / "ms_vs_pitch.gp", ms.str());
    writeFile(out / "mismatch_vs_pitch.gp", mm.str());
    plots.push_back("ms_vs_pitch.gp");
    plots.push_back("mismatch_vs_pitch.gp");
    return plots;
}

// Writes its .dat and .gp files; returns the scripts written (none when there is nothing to plot).
std::vector<std::string> cellsMsPlot(const BenchData& data, const fs::path& out) {
    std::vector<std::string> plots;
    std::ostringstream dat, gp;
    gp << kPlotHeader
       << "set output 'ms_vs_cells.png'\nset title 'Column renderer: wall ms against cells visited per frame "
          "(every walk and fly-over frame)'\nset xlabel 'cells visited in the frame, millions'\nset ylabel "
          "'ms'\n"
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
        gp << (index ? ", " : "") << "'cells_ms.dat' index " << index
           << " using 1:2 with points pt 7 ps 1.2 title '" << sc.name << "'";
        ++index;
    }
    if (index) {
        gp << "\n";
        writeFile(out / "cells_ms.dat", dat.str());
        writeFile(out / "ms_vs_cells.gp", gp.str());
        plots.push_back("ms_vs_cells.gp");
    }
    return plots;
}

// Writes its .dat and .gp files; returns the scripts written (none when there is nothing to plot).
std::vector<std::string> resolutionPlot(const BenchData& data, const fs::path& out) {
    std::vector<std::string> plots;
    const std::vector<std::string> resolutionScenes = scenesOf(data, "resolution");
    if (!(!resolutionScenes.empty()))
        return plots;
    std::ostringstream dat, gp;
    gp << kPlotHeader
       << "set output 'ms_vs_resolution.png'\nset title 'Wall ms against pixels (filled circles: column GS, "
          "triangles: column compute, open: reference; labels: size)'\nset xlabel 'pixels, millions'\nset "
          "ylabel 'ms'\nset logscale y\nplot ";
    int index = 0;
    for (const std::string& n : resolutionScenes) {
        dat << "# " << n << "\n";
        for (const BenchSweepRow* r : rowsOf(data, "resolution", n))
            if (!r->frames.empty())
                dat << double(r->frames[0].width) * double(r->frames[0].height) * 1e-6 << ' '
                    << over(r->frames, kColumnWall).median << ' ' << over(r->frames, kReferenceWall).median
                    << ' ' << r->value << ' '
                    << (haveCompute(r->frames) ? over(r->frames, kComputeWall).median : 0.0) << '\n';
        dat << "\n\n";
        gp << (index ? ", " : "") << "'resolution.dat' index " << index
           << " using 1:2 with points pt 7 ps 1.5 lc " << index + 1 << " title '" << n << "', '' index "
           << index << " using 1:3 with points pt 6 ps 1.5 lc " << index + 1 << " notitle, '' index " << index
           << " using 1:2:4 with labels offset 0,1 font ',8' notitle, '' index " << index
           << " using 1:($5 > 0 ? $5 : 1/0) with points pt 9 ps 1.5 lc " << index + 1 << " notitle";
        ++index;
    }
    gp << "\n";
    writeFile(out / "resolution.dat", dat.str());
    writeFile(out / "ms_vs_resolution.gp", gp.str());
    plots.push_back("ms_vs_resolution.gp");
    return plots;
}

} // namespace

std::vector<std::string> writePlotScripts(const BenchData& data, const fs::path& out) {
    // Every plot the report links to, in the order the report names them.
    using Plot = std::vector<std::string> (*)(const BenchData&, const fs::path&);
    const Plot plotters[] = {walkPlot, errorPlot, cellPlot, pitchPlot, cellsMsPlot, resolutionPlot};
    std::vector<std::string> scripts;
    for (const Plot plot : plotters)
        for (const std::string& script : plot(data, out))
            scripts.push_back(script);
    return scripts;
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
    return status == 0
               ? ""
               : (output.empty() ? "gnuplot failed (is it installed? scripts/install-deps.sh)" : output);
}

} // namespace city
