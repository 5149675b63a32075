// cityplay: plays a baked city in a window, or renders it offscreen. Parses options, calls the library.
#include "city/error.h"
#include "city/player.h"

#include <cxxopts.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#ifndef CITY_VERSION
#define CITY_VERSION "unknown"
#endif

namespace {

[[noreturn]] void usage(const std::string& what)
{
    throw city::Error(city::ExitCode::Usage, what + " (see cityplay --help)");
}

std::vector<double> numbers(const std::string& text, size_t count, const std::string& option)
{
    std::vector<double> values;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        size_t used = 0;
        double value = 0;
        try {
            value = std::stod(item, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != item.size()) {
            usage("--" + option + " '" + text + "': '" + item + "' is not a number");
        }
        values.push_back(value);
    }
    if (values.size() != count) {
        usage("--" + option + " '" + text + "': expected " + std::to_string(count) + " comma-separated numbers");
    }
    return values;
}

// Recording progress is one updating line on a terminal; an error must start on a line of its own.
bool gProgressLineOpen = false;

void endProgressLine()
{
    if (gProgressLineOpen) {
        std::fputc('\n', stderr);
        gProgressLineOpen = false;
    }
}

const char* kEpilog = R"(
Camera: positions are world coordinates of the input (as the baked manifest's origin records them, UTM
for real tiles); yaw 0 looks along +X, yaw 90 along +Z, pitch > 0 looks up; vertical field of view 60
degrees. The default pose stands outside the city's min-x, min-z corner, 1.7 m above its highest ground
(on flat ground: at eye height), looking level at its centre; --camera, --yaw and --pitch each replace
their part of it.

Camera path (--path FILE): one pose a line, "x y z yaw pitch" separated by blanks (the same numbers as
--camera, --yaw and --pitch), '#' starts a comment, blank lines are ignored, pitch is clamped to +-89.
Frame k shows pose k; with more --frames than poses the poses repeat. The source tree's
data/sample_city.path is an example for the bundled sample city (data/README.md); the window's K key
prints poses in this format.

Recording (--record DIR): one PNG a frame, numbered from frame_000000.png, progress on stderr. DIR is
created if missing (its parent must exist); a DIR that already holds frame_000000.png is refused, so two
recordings never mix. The folder is checked before the first frame is rendered; if a frame cannot be
written (disk full) cityplay stops with exit code 73, keeping the frames already complete and no partial
file (and removing DIR again if it created it and no frame was complete). To make a video:
  ffmpeg -framerate 30 -i DIR/frame_%06d.png -c:v libx264 -pix_fmt yuv420p city.mp4
(yuv420p needs an even width and height.) On Mesa llvmpipe a 1280x720 frame takes about a second: try a
small --size such as 640x360 first.

Textures (--textures DIR): facade_00.png, facade_01.png, ... and shop_00.png, ... (consecutive numbers
from 00; the facades and the shop fronts all one size: one texture array holds them), ground.png (tiles 8 m of ground) and sky.png (x:
azimuth, top row: zenith, bottom row: horizon). Without it a procedural set is generated.

Picking (--pick X,Y): renders offscreen like --screenshot would (same --size, --camera, --yaw, --pitch,
--path) and prints what the resolve pass shaded at that pixel of the last frame, X from the left and Y
from the top (0,0 is the top-left pixel of the screenshot), e.g.
  {"pixel":[640,360],"class":"wall","building":{"index":0,"id":"BLDG_0003000e002837e8",
   "file":"berlin.citygml","roofType":"1130"}}
with the id as the input spells it (CityJSON key, gml:id, OBJ o/g name, Barcelona record number), and
height, roofType and year where the input gives them; "building":null for ground and sky. Exact: the
building is that of the wall (or roof) that drew the pixel. A pixel outside the image is a usage error.

Window keys: WASD move, mouse look, F walk/fly (E/Q up/down in fly mode), Shift faster, Ctrl slower,
R reset view, P or F12 screenshot, C class view, K print the pose as a camera path line on stdout, left
click show the building at the centre of the view in the title (the mouse looks around), Esc quit.
To make a path by walking it: cityplay BAKED > walk.path, K at each pose (a recording shows one frame
a pose, no in-between: press K often, or write the poses with a script as data/README.md does).
The title shows the wall-clock time per frame, the GPU timer's time in brackets (it misses work a
driver defers, e.g. llvmpipe's) and frames per second.

Exit codes: 0 success, 64 bad command line, 65 malformed baked folder / path / texture, 66 missing
input, 70 GPU or driver failure (no display, no GL 4.5, shader error), 73 output cannot be written.
)";

} // namespace

int main(int argc, char** argv)
{
    try {
        cxxopts::Options options("cityplay", "Plays BAKED, a city folder written by citybake, in a window (walk and fly), or renders it\n"
                                             "offscreen for screenshots, recordings and timings (--offscreen, --record).");
        options.positional_help("BAKED");
        options.add_options()
            ("baked", "baked city folder (manifest.json and textures)", cxxopts::value<std::string>())
            ("offscreen", "render without a window (EGL), print the frame time and exit; add --screenshot, --record or --stats to keep the result")
            ("size", "image or window size WxH in pixels", cxxopts::value<std::string>()->default_value("1280x720"), "WxH")
            ("camera", "eye position x,y,z in world coordinates (default: see Camera below)", cxxopts::value<std::string>(), "X,Y,Z")
            ("yaw", "yaw in degrees: 0 looks along +X, 90 along +Z (default: see Camera below)", cxxopts::value<double>(), "DEG")
            ("pitch", "pitch in degrees: positive looks up, clamped to +-89 (default 0)", cxxopts::value<double>(), "DEG")
            ("screenshot", "write the last offscreen frame to this PNG (window: the file P / F12 write, numbered _1, _2, ... after the first)", cxxopts::value<std::string>(), "FILE")
            ("shading", "textured, or classes: flat class colours (ground green, wall yellow, shop orange, roof blue, sky cyan)", cxxopts::value<std::string>()->default_value("textured"), "textured|classes")
            ("look", "textured view: natural (ground from the city: pavement, roadway, markings, grass; one sun and haze; "
                     "linear light) or classic (one street texture everywhere, fixed wall shade: the look before issue 12)",
             cxxopts::value<std::string>()->default_value("natural"), "natural|classic")
            ("psnr", "offscreen: also render the last pose at N x N the size (4 is the issue-12 measure) and print the PSNR of the frame against it "
                     "(box-filtered down in linear light; into --stats too)", cxxopts::value<int>(), "N")
            ("frames", "offscreen: frames to render (default 1, or one per --path pose); more give steadier timings", cxxopts::value<int>(), "N")
            ("path", "offscreen: camera path file, one 'x y z yaw pitch' a line (see Camera path below)", cxxopts::value<std::string>(), "FILE")
            ("record", "render offscreen and write every frame as DIR/frame_000000.png, frame_000001.png, ... "
             "(usually with --path; see Recording below)", cxxopts::value<std::string>(), "DIR")
            ("stats", "offscreen: write frame times, fragments per pixel and passes as JSON to this file", cxxopts::value<std::string>(), "FILE")
            ("format", "the texture files of BAKED to read when it holds both: bin or exr", cxxopts::value<std::string>()->default_value("bin"), "bin|exr")
            ("textures", "folder of PNGs to use instead of the procedural textures (see Textures below)", cxxopts::value<std::string>(), "DIR")
            ("fly", "start the window in fly mode (else walk: the eye stays 1.7 m above the ground)")
            ("projection", "exact (screen lines through the vertical vanishing point, exact at any pitch within +-60) or thesis (screen columns)",
             cxxopts::value<std::string>()->default_value("exact"), "exact|thesis")
            ("wedge-width", "exact projection: widest wedge (one ray each) in pixels, 0.05 to 4", cxxopts::value<float>()->default_value("0.5"), "PIXELS")
            ("pipeline", "gs (the thesis' geometry shader traces the rays) or compute (a compute shader traces them)",
             cxxopts::value<std::string>()->default_value("gs"), "gs|compute")
            ("spans", "resolve (rays record their spans, one full-screen pass shades every pixel) or quads (the thesis: "
                      "the geometry shader emits each span as a 1-pixel-wide quad; gs only)",
             cxxopts::value<std::string>()->default_value("resolve"), "resolve|quads")
            ("anisotropy", "natural look: the most samples of anisotropic texture filtering, 1 (off) to 16; 0 = automatic: 8, "
                           "or off on Mesa llvmpipe, whose shader compiler then takes minutes",
             cxxopts::value<int>()->default_value("0"), "N")
            ("flat-roofs", "ignore the baked roof triangles: every roof is the thesis' flat lid at the top of its back wall "
                           "(for comparison; a bake without roofs draws that way anyway)")
            ("pick", "render offscreen and print, as one line of JSON, the building whose wall or roof drew pixel X,Y "
                     "of the last frame (x from the left, y from the TOP, as in the screenshot; see Picking below)",
             cxxopts::value<std::string>(), "X,Y")
            ("counters", "count the shader's work (cells visited, segment tests, hits, spans) into the --stats JSON")
            ("disable", "comma-separated traversal optimisations to turn off: cells, segments, exit, empty, pyramid (all are on by default)",
             cxxopts::value<std::string>(), "LIST")
            ("version", "print the version")
            ("h,help", "show this help");
        options.parse_positional({"baked"});
        const cxxopts::ParseResult args = options.parse(argc, argv);
        if (args.count("help")) {
            std::cout << options.help() << kEpilog;
            return 0;
        }
        if (args.count("version")) {
            std::cout << "cityplay " << CITY_VERSION << "\n";
            return 0;
        }
        if (!args.count("baked")) {
            usage("missing the baked city folder");
        }
        if (!args.unmatched().empty()) {
            usage("unexpected argument '" + args.unmatched().front() + "'");
        }
        city::PlayerSettings settings;
        settings.baked = args["baked"].as<std::string>();
        settings.offscreen = args.count("offscreen") > 0;
        {
            const std::string size = args["size"].as<std::string>();
            int width = 0, height = 0;
            char x = 0, extra = 0;
            if (std::sscanf(size.c_str(), "%d%c%d%c", &width, &x, &height, &extra) != 3 || (x != 'x' && x != 'X') ||
                width < 1 || height < 1 || width > 16384 || height > 16384) {
                usage("--size '" + size + "': expected WxH, e.g. 1280x720");
            }
            settings.size = {width, height};
        }
        if (args.count("camera")) {
            const auto v = numbers(args["camera"].as<std::string>(), 3, "camera");
            settings.camera = glm::dvec3(v[0], v[1], v[2]);
        }
        if (args.count("yaw")) settings.yawDegrees = args["yaw"].as<double>();
        if (args.count("pitch")) settings.pitchDegrees = std::clamp(args["pitch"].as<double>(), -89.0, 89.0);
        const std::string shading = args["shading"].as<std::string>();
        if (shading == "classes") {
            settings.shading = city::Shading::Classes;
        } else if (shading != "textured") {
            usage("--shading '" + shading + "': expected textured or classes");
        }
        const std::string look = args["look"].as<std::string>();
        if (look == "classic") {
            settings.renderer.look = city::Look::Classic;
        } else if (look != "natural") {
            usage("--look '" + look + "': expected natural or classic");
        }
        if (args.count("psnr")) {
            settings.psnrFactor = args["psnr"].as<int>();
            if (settings.psnrFactor < 2 || settings.psnrFactor > 8) usage("--psnr must be between 2 and 8");
        }
        if (args.count("frames")) {
            settings.frames = args["frames"].as<int>();
            if (*settings.frames < 1) usage("--frames must be at least 1");
        }
        if (args.count("path")) settings.path = args["path"].as<std::string>();
        if (args.count("screenshot")) settings.screenshot = args["screenshot"].as<std::string>();
        if (args.count("record")) {
            settings.record = args["record"].as<std::string>();
            // cxxopts takes the next word as the value, so "--record --path p" would record into "--path".
            if (settings.record.string().rfind('-', 0) == 0) {
                usage("--record needs a folder name, not '" + settings.record.string() + "'");
            }
            settings.offscreen = true; // a recording is always rendered offscreen
        }
        if (args.count("stats")) settings.stats = args["stats"].as<std::string>();
        if (args.count("pick")) {
            const std::string text = args["pick"].as<std::string>();
            const auto v = numbers(text, 2, "pick");
            if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1])) {
                usage("--pick '" + text + "': pixel coordinates are whole numbers");
            }
            if (v[0] < 0 || v[1] < 0 || v[0] >= settings.size.width || v[1] >= settings.size.height) {
                usage("--pick '" + text + "': pixel outside the " + std::to_string(settings.size.width) + "x" +
                      std::to_string(settings.size.height) + " image (x 0 to " + std::to_string(settings.size.width - 1) +
                      " from the left, y 0 to " + std::to_string(settings.size.height - 1) + " from the top)");
            }
            settings.pick = std::array<int, 2>{int(v[0]), int(v[1])};
            settings.offscreen = true; // a pick is always rendered offscreen
        }
        if (args.count("textures")) settings.textures = args["textures"].as<std::string>();
        const std::string format = args["format"].as<std::string>();
        if (format == "exr") {
            settings.format = city::TextureFileFormat::Exr;
        } else if (format != "bin") {
            usage("--format '" + format + "': expected exr or bin");
        }
        settings.fly = args.count("fly") > 0;
        {
            const std::string projection = args["projection"].as<std::string>();
            if (projection == "thesis") {
                settings.renderer.projection = city::Projection::Thesis;
            } else if (projection != "exact") {
                usage("--projection '" + projection + "': expected exact or thesis");
            }
        }
        {
            const std::string pipeline = args["pipeline"].as<std::string>();
            if (pipeline == "compute") {
                settings.renderer.pipeline = city::Pipeline::Compute;
            } else if (pipeline != "gs") {
                usage("--pipeline '" + pipeline + "': expected gs or compute");
            }
            const std::string spans = args["spans"].as<std::string>();
            if (spans == "quads") {
                settings.renderer.spanOutput = city::SpanOutput::Quads;
                if (pipeline == "compute") {
                    usage("--spans quads needs --pipeline gs");
                }
            } else if (spans != "resolve") {
                usage("--spans '" + spans + "': expected resolve or quads");
            }
            if (settings.pick && settings.renderer.spanOutput == city::SpanOutput::Quads) {
                usage("--pick needs --spans resolve (quads have no resolve pass to pick from)");
            }
        }
        settings.renderer.wedgeWidth = args["wedge-width"].as<float>();
        if (!(settings.renderer.wedgeWidth >= 0.05f && settings.renderer.wedgeWidth <= 4.0f)) {
            usage("--wedge-width must be between 0.05 and 4 pixels");
        }
        settings.renderer.anisotropy = args["anisotropy"].as<int>();
        if (settings.renderer.anisotropy < 0 || settings.renderer.anisotropy > 16) {
            usage("--anisotropy must be between 0 (automatic) and 16");
        }
        settings.renderer.gpuCounters = args.count("counters") > 0;
        settings.renderer.roofs = args.count("flat-roofs") == 0;
        if (args.count("disable")) {
            std::stringstream list(args["disable"].as<std::string>());
            std::string item;
            while (std::getline(list, item, ',')) {
                if (item == "cells") {
                    settings.renderer.skipLowCells = false;
                } else if (item == "segments") {
                    settings.renderer.skipLowSegments = false;
                } else if (item == "exit") {
                    settings.renderer.earlyExit = false;
                } else if (item == "empty") {
                    settings.renderer.emptySpaceSkipping = false;
                } else if (item == "pyramid") {
                    settings.renderer.heightPyramid = false;
                } else {
                    usage("--disable '" + item + "': expected cells, segments, exit, empty or pyramid");
                }
            }
        }
        if (!settings.offscreen && (args.count("stats") || args.count("frames") || args.count("path") || args.count("psnr"))) {
            usage("--stats, --frames, --path and --psnr need --offscreen");
        }

        if (settings.offscreen) {
            const bool terminal = ::isatty(STDERR_FILENO) == 1;
            settings.onFrameRecorded = [terminal](int written, int frames, const std::filesystem::path& file) {
                // One updating line on a terminal; in a log, one line per tenth of the frames and the last.
                if (terminal) {
                    std::fprintf(stderr, "\rcityplay: recorded %d/%d frames (%s)", written, frames, file.c_str());
                    gProgressLineOpen = true;
                    if (written == frames) endProgressLine();
                } else if (written == frames || written * 10 / frames != (written - 1) * 10 / frames) {
                    std::fprintf(stderr, "cityplay: recorded %d/%d frames (%s)\n", written, frames, file.c_str());
                }
                std::fflush(stderr);
            };
            const city::OffscreenReport report = city::runOffscreen(settings);
            if (settings.pick) { // stdout is the answer alone, for scripts
                std::printf("%s\n", report.pickJson.c_str());
                return 0;
            }
            std::printf("cityplay: %d frame(s) %dx%d on %s: %.2f ms median (GPU %.2f ms), %.4f fragments/pixel, %u pass(es)\n",
                        report.frames, settings.size.width, settings.size.height, report.renderer.c_str(),
                        report.wallMsMedian, report.gpuMsMedian, report.fragmentsPerPixel, report.passesMax);
            if (settings.psnrFactor > 0) {
                std::printf("cityplay: PSNR %.2f dB against %dx%d supersampling\n", report.psnr, settings.psnrFactor, settings.psnrFactor);
            }
        } else {
            city::runWindow(settings);
        }
        return 0;
    } catch (const city::Error& error) {
        endProgressLine();
        std::fprintf(stderr, "cityplay: %s\n", error.what());
        return static_cast<int>(error.code());
    } catch (const cxxopts::exceptions::exception& error) {
        std::fprintf(stderr, "cityplay: %s (see cityplay --help)\n", error.what());
        return static_cast<int>(city::ExitCode::Usage);
    } catch (const std::exception& error) {
        endProgressLine();
        std::fprintf(stderr, "cityplay: internal error: %s\n", error.what());
        return static_cast<int>(city::ExitCode::Runtime);
    }
}
