// citybake: bakes building files (Barcelona-style .bcn, .obj, CityJSON, CityJSONSeq, CityGML) into baked-city folders for cityplay.
#include "city/batch_bake.h"
#include "city/error.h"

#include <cmath>
#include <cxxopts.hpp>

#include <cstdlib>
#include <iostream>
#include <thread>

namespace {

const char* kInputFormats = R"(
Input formats (by file name, case-insensitive):
  .obj                 Wavefront OBJ, through OpenMesh after a strict pre-pass (a UTF-8 byte-order mark
                       and backslash line continuations are accepted); a building per `o` (else `g`)
  .bcn, .txt           Barcelona-style text (formats/BARCELONA.md)
  .json, .city.json    CityJSON 1.1 / 2.0
  .city.jsonl, .jsonl  CityJSONSeq (a header line, then one CityJSONFeature per line, read one at a time)
  .gml, .citygml       CityGML 2.0, through libcitygml
City models: a Building with its BuildingParts is one building; MultiSurface, CompositeSurface, Solid,
MultiSolid and CompositeSolid are read (outer rings; holes counted), geometry templates and non-building
objects are skipped and counted. WallSurface/ClosureSurface, RoofSurface and GroundSurface classify
faces. Files are z up: a file point (x, y, z) = (east, north, up) becomes (x, z, y), y up, in double
precision. --lod picks the level of detail (default: per building the highest up to 2.2).
)";

const char* kExitCodes = R"(
Exit codes:
  0   success
  64  usage: bad command line
  65  input: an input file is malformed, or yields no walls, or overflows the format
  66  no input: an input file is missing or unreadable
  70  runtime: internal error or out of memory
  73  output: the output cannot be created or written (nothing partial is left behind)
)";

city::TextureFileFormat parseFormat(const std::string& name) {
    if (name == "exr")
        return city::TextureFileFormat::Exr;
    if (name == "bin")
        return city::TextureFileFormat::Binary;
    if (name == "both")
        return city::TextureFileFormat::Both;
    throw city::Error(city::ExitCode::Usage, "--format must be exr, bin or both, not '" + name + "'");
}

} // namespace

int main(int argc, char** argv) {
    cxxopts::Options cli("citybake", "Bake building files into the grid, list and segment textures cityplay renders.\n"
                                     "One input bakes into OUT itself; several bake into OUT/<input name>/.\n");
    cli.positional_help("INPUT... -o OUT");
    city::BatchOptions o;
    // clang-format off
    cli.add_options()
        ("inputs", "input files: .obj (Wavefront, through OpenMesh), .bcn/.txt (Barcelona-style text), .json/.city.json "
            "(CityJSON 1.1/2.0), .city.jsonl (CityJSONSeq, read a feature at a time), .gml/.citygml (CityGML 2.0, "
            "through libcitygml). City models are z up and become y up: file (x, y, z) -> (x, z, y); their "
            "WallSurface/ClosureSurface, RoofSurface and GroundSurface semantics classify the faces",
            cxxopts::value<std::vector<std::string>>())
        ("o,output", "output folder (created; its parent must exist)", cxxopts::value<std::string>())
        ("lod", "city models: the level of detail to read (e.g. 1.2, 2.2; CityGML 0-4); default: per building the "
            "highest it has up to 2.2 (the report lists the LODs used)", cxxopts::value<std::string>())
        ("cell-size", "grid cell size in metres; 0 picks one from wall density and refines it when a cell would "
            "list more than 1024 walls and roof triangles (a cell may list any number)", cxxopts::value<double>()->default_value("0"))
        ("shop-height", "walls starting less than this many metres above the ground get a shop texture",
            cxxopts::value<double>()->default_value("4"))
        ("format", "texture files to write: exr, bin or both", cxxopts::value<std::string>()->default_value("both"))
        ("seed", "seed for the texture choice (same seed, same city)", cxxopts::value<uint64_t>()->default_value("1"))
        ("report", "write a JSON report of every input to this file", cxxopts::value<std::string>())
        ("j,jobs", "inputs baked in parallel (default: the number of cores)", cxxopts::value<unsigned>())
        ("max-texture-size", "largest grid side in cells (the player's GL_MAX_TEXTURE_SIZE)",
            cxxopts::value<uint32_t>()->default_value("16384"))
        ("vertical-tolerance", "a face is vertical when |normal.y| is at most this",
            cxxopts::value<double>()->default_value("0.02"))
        ("wall-tolerance", "metres the segments covering a non-rectangular wall (gable, sloped top, step, kinked "
            "footprint) may deviate from its true outline: fewer segments against more error. A segment's top "
            "follows a sloped top as a chord within this both ways (format v5)",
            cxxopts::value<double>()->default_value("0.25"))
        ("uncovered-tolerance", "metres of a non-rectangular wall's bottom (with --flat-wall-tops, also its top) the "
            "covering segments may leave uncovered (default: 4 x the wall tolerance; equal to it: the outline is "
            "matched within the tolerance both ways)",
            cxxopts::value<double>())
        ("flat-wall-tops", "cover non-rectangular walls with flat-topped rectangles only (format v4's segments: a "
            "gable becomes steps), for comparison")
        ("angle-tolerance", "degrees: faces leaning at most this are walls, and edge-connected faces whose normals "
            "differ by at most this form one wall face", cxxopts::value<double>()->default_value("6"))
        ("plane-tolerance", "metres: the faces of one wall face lie within a vertical slab this thick (default: "
            "the wall tolerance)", cxxopts::value<double>())
        ("terrain-tolerance", "metres: the terrain's step is the largest whose field stays within this of the finest "
            "ground estimate (coarse where the ground is smooth); a scene whose bases all lie within it is flat",
            cxxopts::value<double>()->default_value("0.1"))
        ("terrain-max-samples", "most samples the terrain's fitted field may hold (default: half the segment "
            "texture's bytes, at least 65536)", cxxopts::value<uint64_t>())
        ("keep-inside-out", "do not flip closed buildings whose faces all point inwards")
        ("no-roofs", "walls only: leave out the input's roof faces (format v3 roof triangles); the player then "
                     "draws the thesis' flat lid at the top of each building's walls")
        ("roof-tolerance", "metres: a building's roof triangles that share an edge join into one convex polygon "
            "(up to 8 corners) where every corner lies within this of the polygon's plane, and move onto it; "
            "fewer, larger roof pieces for the renderer to test. Negative: keep every triangle apart",
            cxxopts::value<double>()->default_value("0.01"))
        ("keep-hidden-walls", "keep back-to-back walls that no viewer can see")
        ("tolerance-sweep", "also report walls and represented wall area for wall tolerances 0.05, 0.1, 0.25, 0.5, 1 "
            "and 2 m (summary and --report)")
        ("q,quiet", "no progress lines on stderr")
        ("version", "print the version")
        ("h,help", "show this help");
    // clang-format on
    cli.parse_positional({"inputs"});
    try {
        const auto args = cli.parse(argc, argv);
        if (args.count("help")) {
            std::cout << cli.help() << kInputFormats << kExitCodes;
            return 0;
        }
        if (args.count("version")) {
            std::cout << "citybake " << CITY_VERSION << " (baked format v" << CITY_FORMAT_VERSION << ")\n";
            return 0;
        }
        if (!args.count("inputs"))
            throw city::Error(city::ExitCode::Usage, "no input files (see --help)");
        if (!args.count("output"))
            throw city::Error(city::ExitCode::Usage, "no output folder: give -o OUT (see --help)");
        for (const std::string& input : args["inputs"].as<std::vector<std::string>>())
            o.inputs.emplace_back(input);
        o.output = args["output"].as<std::string>();
        if (args.count("lod")) {
            o.cityModel.lod = args["lod"].as<std::string>();
            char* end = nullptr;
            const double lod = std::strtod(o.cityModel.lod.c_str(), &end);
            if (o.cityModel.lod.empty() || end != o.cityModel.lod.c_str() + o.cityModel.lod.size() || !(lod >= 0) || lod > 4)
                throw city::Error(city::ExitCode::Usage, "--lod must be a number from 0 to 4 such as 2 or 2.2, not '" +
                                                             o.cityModel.lod + "'");
        }
        o.bake.cellSize = args["cell-size"].as<double>();
        o.bake.shopHeight = args["shop-height"].as<double>();
        o.bake.seed = args["seed"].as<uint64_t>();
        o.bake.maxTextureSize = args["max-texture-size"].as<uint32_t>();
        o.bake.extract.verticalTolerance = args["vertical-tolerance"].as<double>();
        o.bake.extract.wallTolerance = args["wall-tolerance"].as<double>();
        o.bake.extract.slopedTops = args.count("flat-wall-tops") == 0;
        o.bake.extract.angleTolerance = args["angle-tolerance"].as<double>();
        if (args.count("uncovered-tolerance"))
            o.bake.extract.uncoveredTolerance = args["uncovered-tolerance"].as<double>();
        if (args.count("plane-tolerance"))
            o.bake.extract.planeTolerance = args["plane-tolerance"].as<double>();
        o.bake.terrain.tolerance = args["terrain-tolerance"].as<double>();
        if (!(o.bake.terrain.tolerance >= 0))
            throw city::Error(city::ExitCode::Usage, "--terrain-tolerance must not be negative");
        if (args.count("terrain-max-samples"))
            o.bake.terrain.maxSamples = std::max<uint64_t>(args["terrain-max-samples"].as<uint64_t>(), 4);
        o.bake.extract.fixInsideOut = args.count("keep-inside-out") == 0;
        o.bake.roofs = args.count("no-roofs") == 0;
        o.bake.roofTolerance = args["roof-tolerance"].as<double>();
        if (!std::isfinite(o.bake.roofTolerance))
            throw city::Error(city::ExitCode::Usage, "--roof-tolerance must be a number of metres");
        o.bake.hidden.enabled = args.count("keep-hidden-walls") == 0;
        o.toleranceSweep = args.count("tolerance-sweep") > 0;
        if (!(o.bake.extract.wallTolerance > 0) || !(o.bake.extract.angleTolerance >= 0) ||
            !(o.bake.extract.angleTolerance < 90) || (args.count("plane-tolerance") && !(o.bake.extract.planeTolerance >= 0)) ||
            (args.count("uncovered-tolerance") && !(o.bake.extract.uncoveredTolerance >= 0)))
            throw city::Error(city::ExitCode::Usage, "--wall-tolerance must be positive, --angle-tolerance in [0, 90), "
                                                     "--plane-tolerance and --uncovered-tolerance not negative");
        o.format = parseFormat(args["format"].as<std::string>());
        if (args.count("report"))
            o.reportFile = args["report"].as<std::string>();
        o.jobs = args.count("jobs") ? args["jobs"].as<unsigned>() : std::max(1u, std::thread::hardware_concurrency());
        o.quiet = args.count("quiet") > 0;
        if (o.bake.cellSize < 0 || o.bake.shopHeight < 0)
            throw city::Error(city::ExitCode::Usage, "--cell-size and --shop-height must not be negative");
    } catch (const cxxopts::exceptions::exception& e) {
        std::cerr << "citybake: error: " << e.what() << " (see --help)\n";
        return int(city::ExitCode::Usage);
    } catch (const city::Error& e) {
        std::cerr << "citybake: error: " << e.what() << "\n";
        return int(e.code());
    }
    return city::runBatch(o, std::cout, std::cerr);
}
