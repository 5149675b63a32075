// citybake-bench: times the bake stages on the Linz tile and on a generated city of >= 1M wall segments.
// A benchmark, not a test: it prints a Markdown report (and writes it, plus CSV, with --out).
#include "city/bake_benchmark.h"
#include "city/error.h"

#include <cxxopts.hpp>

#include <iostream>

int main(int argc, char** argv) {
    cxxopts::Options cli("citybake-bench", "Time citybake's stages (read, extract, rasterize, pack, write), segments per\n"
                                           "second and peak memory on the Linz tile and a generated city.\n");
    city::BakeBenchmarkOptions o;
    o.linz = CITY_LINZ_TILE;
    o.cityjson = CITY_CITYJSON_SAMPLE;
    // clang-format off
    cli.add_options()
        ("linz", "the Linz tile OBJ (skipped when missing)", cxxopts::value<std::string>()->default_value(o.linz.string()))
        ("segments", "wall segments in the generated city (at least)", cxxopts::value<uint64_t>()->default_value("1000000"))
        ("scale-blocks", "blocks of the whole-city stand-in (2300: ~85,000 buildings, 2.5M triangles; 0 skips it)", cxxopts::value<uint32_t>()->default_value("2300"))
        ("repeats", "runs per scene; the report gives the fastest and the median", cxxopts::value<unsigned>()->default_value("3"))
        ("cityjson", "CityJSON file for the parsing section (skipped when missing)", cxxopts::value<std::string>()->default_value(o.cityjson.string()))
        ("parsing-only", "run only the parsing section (CityJSON, CityJSONSeq, OBJ pre-pass MB/s)")
        ("work", "scratch folder for baked output", cxxopts::value<std::string>()->default_value(o.work.string()))
        ("out", "write report.md and bake.csv into this folder", cxxopts::value<std::string>())
        ("h,help", "show this help");
    // clang-format on
    try {
        const auto args = cli.parse(argc, argv);
        if (args.count("help")) {
            std::cout << cli.help();
            return 0;
        }
        o.linz = args["linz"].as<std::string>();
        o.segments = args["segments"].as<uint64_t>();
        o.repeats = args["repeats"].as<unsigned>();
        o.scaleBlocks = args["scale-blocks"].as<uint32_t>();
        o.work = args["work"].as<std::string>();
        o.cityjson = args["cityjson"].as<std::string>();
        o.parsingOnly = args.count("parsing-only") > 0;
        if (args.count("out"))
            o.out = args["out"].as<std::string>();
        std::cout << (o.parsingOnly ? city::parsingBenchmark(o, std::cerr) : city::runBakeBenchmark(o, std::cerr));
        return 0;
    } catch (const cxxopts::exceptions::exception& e) {
        std::cerr << "citybake-bench: error: " << e.what() << " (see --help)\n";
        return int(city::ExitCode::Usage);
    } catch (const city::Error& e) {
        std::cerr << "citybake-bench: error: " << e.what() << "\n";
        return int(e.code());
    }
}
