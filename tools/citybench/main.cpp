// citybench: the column renderer against depth-buffered rasterization of the original mesh, per frame
// of a street walk and a fly-over, plus sweeps (cell size, resolution, pitch, GS budget). Writes
// report.md, CSV and gnuplot PNGs into --out. A benchmark, not a test. See tools/citybench/README.md.
#include "city/citybench.h"
#include "city/error.h"

#include <cxxopts.hpp>

#include <iostream>
#include <sstream>

namespace {

std::vector<std::string> splitList(const std::string& text) {
    std::vector<std::string> items;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty())
            items.push_back(item);
    return items;
}

double number(const std::string& text, const char* option) {
    size_t used = 0;
    double value = 0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != text.size())
        throw city::Error(city::ExitCode::Usage, std::string("--") + option + ": '" + text + "' is not a number");
    return value;
}

city::Viewport parseSize(const std::string& text) {
    const size_t x = text.find('x');
    city::Viewport v;
    if (x == std::string::npos)
        throw city::Error(city::ExitCode::Usage, "size '" + text + "': expected WxH, e.g. 1280x720");
    v.width = int(number(text.substr(0, x), "size"));
    v.height = int(number(text.substr(x + 1), "size"));
    if (v.width < 1 || v.height < 1 || v.width > 8192 || v.height > 8192)
        throw city::Error(city::ExitCode::Usage, "size '" + text + "': width and height must be 1..8192");
    return v;
}

} // namespace

int main(int argc, char** argv) {
    cxxopts::Options cli("citybench", "Time the column renderer against depth-buffered rasterization of the original mesh\n"
                                      "(same GL context, alternating frames), measure both renderers' error and overdraw,\n"
                                      "and sweep the knobs that trade speed for error. Writes report.md, CSV and PNG plots.\n");
    // clang-format off
    cli.add_options()
        ("scenes", "input files (.obj, .bcn, .txt) or gen:KIND[:BLOCKS] (KIND: boxes, eixample, city)",
         cxxopts::value<std::vector<std::string>>())
        ("generate", "add a generated scene: boxes, eixample or city (repeatable)", cxxopts::value<std::vector<std::string>>())
        ("blocks", "blocks of a generated scene without :BLOCKS", cxxopts::value<uint32_t>()->default_value("100"))
        ("o,out", "output folder (created): report.md, *.csv, *.png", cxxopts::value<std::string>())
        ("path", "camera path file (cityplay --path format: x y z yaw pitch per line) instead of the street walk",
         cxxopts::value<std::string>())
        ("cell-size", "bake cell size in metres (0 = automatic)", cxxopts::value<double>()->default_value("0"))
        ("shop-height", "metres above the ground below which walls are shops", cxxopts::value<double>()->default_value("4"))
        ("flat-wall-tops", "bake non-rectangular walls as flat-topped rectangles (citybake --flat-wall-tops), for "
                           "comparison with the sloped tops of format v5")
        ("size", "frame size WxH", cxxopts::value<std::string>()->default_value("1280x720"))
        ("walk-frames", "frames of the street walk", cxxopts::value<int>()->default_value("16"))
        ("fly-frames", "frames of the fly-over (pitch -25 at twice the tallest wall)", cxxopts::value<int>()->default_value("8"))
        ("high-frames", "frames of the high fly-over (pitch -45 from 1,500 m)", cxxopts::value<int>()->default_value("4"))
        ("scene-seconds", "time budget per scene for walk + fly-over; frames are reduced to fit (0 = none)",
         cxxopts::value<double>()->default_value("0"))
        ("sweeps", "sweeps to run: cell,resolution,pitch,budget,flags,wedge or none (pitch compares both projections)",
         cxxopts::value<std::string>()->default_value("cell,resolution,pitch,budget,flags,wedge"))
        ("sweep-scenes", "scene names that get the cell, resolution, budget and flags sweeps (default: all)",
         cxxopts::value<std::string>())
        ("sweep-frames", "walk poses per sweep value", cxxopts::value<int>()->default_value("3"))
        ("cell-sizes", "cell sizes of the cell sweep, metres", cxxopts::value<std::string>()->default_value("1,2,4,8,16"))
        ("pitches", "pitches of the pitch sweep, degrees",
         cxxopts::value<std::string>()->default_value("-60,-45,-30,-15,0,15,30,45,60"))
        ("resolutions", "sizes of the resolution sweep",
         cxxopts::value<std::string>()->default_value("320x180,640x360,960x540,1280x720,1280x180,320x720"))
        ("wedge-widths", "wedge widths of the wedge sweep, pixels", cxxopts::value<std::string>()->default_value("0.25,0.5,1,2,4"))
        ("budgets", "spans per pass of the budget sweep (0 = the GL limit)", cxxopts::value<std::string>()->default_value("0,32,16,8,4"))
        ("thesis", "the thesis' projection for the walk, fly-over and sweeps other than pitch (default: exact)")
        ("wedge-width", "exact projection: widest wedge in pixels, everywhere but the wedge sweep (cityplay --wedge-width)",
         cxxopts::value<double>()->default_value("0.5"))
        ("pipeline", "column renderer pipeline: geometry (the thesis) or compute", cxxopts::value<std::string>()->default_value("geometry"))
        ("no-compute", "do not also time the compute pipeline on the walk, fly-over and pitch sweep")
        ("no-counters", "no second, counting render per frame (no cells visited / segment tests)")
        ("no-calibration", "skip the GL calibration (screen patterns without the traversal)")
        ("no-plots", "write the gnuplot scripts but do not run gnuplot")
        ("no-images", "no comparison PNGs")
        ("h,help", "show this help");
    // clang-format on
    cli.parse_positional({"scenes"});
    cli.positional_help("SCENE...");
    try {
        const auto args = cli.parse(argc, argv);
        if (args.count("help")) {
            std::cout << cli.help()
                      << "\nExample:\n  citybench data/boxes.obj gen:city:400 --out bench-report\n"
                         "\nExit status: 0 ok, 64 usage, 65 bad input, 66 missing input, 70 GL failure, 73 "
                         "output not "
                         "writable.\n";
            return 0;
        }
        city::BenchOptions o;
        const uint32_t blocks = args["blocks"].as<uint32_t>();
        if (args.count("scenes"))
            for (const std::string& s : args["scenes"].as<std::vector<std::string>>())
                o.scenes.push_back(city::parseBenchScene(s, blocks));
        if (args.count("generate"))
            for (const std::string& kind : args["generate"].as<std::vector<std::string>>())
                o.scenes.push_back(city::parseBenchScene("gen:" + kind, blocks));
        if (o.scenes.empty())
            throw city::Error(city::ExitCode::Usage, "no scene given (a file or --generate KIND)");
        if (!args.count("out"))
            throw city::Error(city::ExitCode::Usage, "--out is required");
        o.out = args["out"].as<std::string>();
        if (args.count("path"))
            o.path = args["path"].as<std::string>();
        o.cellSize = args["cell-size"].as<double>();
        o.shopHeight = args["shop-height"].as<double>();
        o.flatWallTops = args.count("flat-wall-tops") != 0;
        if (o.cellSize < 0)
            throw city::Error(city::ExitCode::Usage, "--cell-size must not be negative");
        o.viewport = parseSize(args["size"].as<std::string>());
        o.walkFrames = args["walk-frames"].as<int>();
        o.flyFrames = args["fly-frames"].as<int>();
        o.highFrames = args["high-frames"].as<int>();
        o.sweepFrames = args["sweep-frames"].as<int>();
        if (o.walkFrames < 1 || o.flyFrames < 1 || o.sweepFrames < 1 || o.highFrames < 0)
            throw city::Error(city::ExitCode::Usage, "--walk-frames, --fly-frames and --sweep-frames must be "
                                                     "at least 1, --high-frames at least 0");
        o.sceneSeconds = args["scene-seconds"].as<double>();
        o.sweeps = splitList(args["sweeps"].as<std::string>());
        for (const std::string& s : o.sweeps)
            if (s != "cell" && s != "resolution" && s != "pitch" && s != "budget" && s != "flags" && s != "wedge" && s != "none")
                throw city::Error(city::ExitCode::Usage, "--sweeps: unknown sweep '" + s + "'");
        if (args.count("sweep-scenes"))
            o.sweepScenes = splitList(args["sweep-scenes"].as<std::string>());
        o.cellSizes.clear();
        for (const std::string& s : splitList(args["cell-sizes"].as<std::string>())) {
            o.cellSizes.push_back(number(s, "cell-sizes"));
            if (!(o.cellSizes.back() > 0))
                throw city::Error(city::ExitCode::Usage, "--cell-sizes must be positive");
        }
        o.pitches.clear();
        for (const std::string& s : splitList(args["pitches"].as<std::string>()))
            o.pitches.push_back(number(s, "pitches"));
        o.resolutions.clear();
        for (const std::string& s : splitList(args["resolutions"].as<std::string>()))
            o.resolutions.push_back(parseSize(s));
        o.wedgeWidths.clear();
        for (const std::string& s : splitList(args["wedge-widths"].as<std::string>()))
            o.wedgeWidths.push_back(number(s, "wedge-widths"));
        o.budgets.clear();
        for (const std::string& s : splitList(args["budgets"].as<std::string>()))
            o.budgets.push_back(int(number(s, "budgets")));
        o.thesisProjection = args.count("thesis") > 0;
        o.wedgeWidth = float(args["wedge-width"].as<double>());
        if (!(o.wedgeWidth >= 0.05f && o.wedgeWidth <= 4.0f))
            throw city::Error(city::ExitCode::Usage, "--wedge-width: expected 0.05 to 4 pixels");
        o.counters = !args.count("no-counters");
        const std::string pipeline = args["pipeline"].as<std::string>();
        if (pipeline != "geometry" && pipeline != "compute")
            throw city::Error(city::ExitCode::Usage, "--pipeline: expected geometry or compute, not '" + pipeline + "'");
        o.computePipeline = pipeline == "compute";
        o.comparePipelines = !args.count("no-compute");
        o.plots = !args.count("no-plots");
        o.calibrate = !args.count("no-calibration");
        o.images = !args.count("no-images");
        const city::BenchResult result = city::runCityBench(o, std::cerr);
        for (const city::BenchSceneSummary& s : result.scenes)
            std::cout << s.name << ": walk " << s.frames << " frames, column " << s.columnWallMsMedian << " ms, reference "
                      << s.referenceWallMsMedian << " ms (medians), fragments/pixel " << s.columnFragmentsPerPixelMin << "-"
                      << s.columnFragmentsPerPixelMax << " vs " << s.referenceFragmentsPerPixelMedian << "\n";
        std::cout << "report: " << result.report.string() << "\n";
        return 0;
    } catch (const cxxopts::exceptions::exception& e) {
        std::cerr << "citybench: error: " << e.what() << " (see --help)\n";
        return int(city::ExitCode::Usage);
    } catch (const city::Error& e) {
        std::cerr << "citybench: error: " << e.what() << "\n";
        return int(e.code());
    } catch (const std::exception& e) {
        std::cerr << "citybench: error: " << e.what() << "\n";
        return int(city::ExitCode::Runtime);
    }
}
