// Fuzz target for cityplay's input: readBakedCity on a baked folder with one file replaced by the fuzz
// input. A known-good folder (data/cube.obj: walls and a roof of two triangles, baked once at start-up with
// both texture formats) is the base; the first input byte picks the file to replace (its low 4 bits, modulo the number of files in the
// base folder, sorted by name: buildings.json, grid.bin, grid.exr, ..., manifest.json, ...) and the
// format the reader prefers (bits 4-5: binary, EXR, both); the rest of the input is that file's content.
// `CITY_FUZZ_WRITE_SEEDS=DIR` writes one seed per file of the base folder into DIR and exits.
#include "fuzz_common.h"

#include "city/bake.h"
#include "city/baked_io.h"
#include "city/error.h"
#include "city/input_readers.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <iterator>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::vector<std::string> gFiles;         // the base folder's file names, sorted (manifest and textures)
std::vector<std::vector<uint8_t>> gBase; // their contents, in gFiles order

std::vector<uint8_t> readAll(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    const fs::path base = city::fuzz::scratch() / "base";
    try {
        const city::InputScene scene = city::readInput(fs::path(CITY_SOURCE_DIR) / "data" / "cube.obj");
        city::BakeReport report;
        city::writeBakedCity(city::bakeScene(scene, city::BakeOptions{}, report), base, city::TextureFileFormat::Both);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz_baked: cannot bake the base folder: %s\n", e.what());
        std::abort();
    }
    for (const auto& entry : fs::directory_iterator(base)) gFiles.push_back(entry.path().filename().string());
    std::sort(gFiles.begin(), gFiles.end());
    if (gFiles.empty() || gFiles.size() > 16) std::abort(); // the selector has 4 bits
    for (const std::string& name : gFiles) gBase.push_back(readAll(base / name));
    if (const char* seeds = std::getenv("CITY_FUZZ_WRITE_SEEDS")) {
        fs::create_directories(seeds);
        for (size_t k = 0; k < gFiles.size(); ++k) {
            const bool exr = fs::path(gFiles[k]).extension() == ".exr";
            std::vector<uint8_t> seed{uint8_t(k | (exr ? 16 : 0))}; // EXR files with prefer = EXR
            seed.insert(seed.end(), gBase[k].begin(), gBase[k].end());
            city::fuzz::writeFile(fs::path(seeds) / ("base-" + gFiles[k]), seed.data(), seed.size());
        }
        std::exit(0);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1 || size > (1u << 20)) return -1;
    const size_t replaced = (data[0] & 15u) % gFiles.size();
    const city::TextureFileFormat prefer = std::array{city::TextureFileFormat::Binary, city::TextureFileFormat::Exr,
                                                      city::TextureFileFormat::Both,
                                                      city::TextureFileFormat::Binary}[(data[0] >> 4) & 3u];
    const fs::path folder = city::fuzz::scratch() / "folder";
    fs::create_directories(folder);
    for (size_t k = 0; k < gFiles.size(); ++k) {
        if (k == replaced)
            city::fuzz::writeFile(folder / gFiles[k], data + 1, size - 1);
        else
            city::fuzz::writeFile(folder / gFiles[k], gBase[k].data(), gBase[k].size());
    }
    try {
        (void)city::readBakedCity(folder, prefer);
    } catch (const city::Error& e) {
        if (int(e.code()) == 0 || e.what()[0] == '\0') std::abort();
    }
    return 0;
}
