// Fuzz target for cityplay's input: readBakedCity on a baked folder with one file replaced by the fuzz
// input. A known-good folder (data/cube.bcn, baked once at start-up with both texture formats) is the
// base; the first input byte picks the file to replace (its low 3 bits, modulo the 7 file names) and the
// format the reader prefers (bits 3-4: binary, EXR, both); the rest of the input is that file's content.
// `CITY_FUZZ_WRITE_SEEDS=DIR` writes one seed per file of the base folder into DIR and exits.
#include "fuzz_common.h"

#include "city/bake.h"
#include "city/baked_io.h"
#include "city/error.h"
#include "city/input_readers.h"

#include <array>
#include <fstream>
#include <iterator>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::array<std::string, 7> kFiles = {
    city::kManifestFileName,
    city::textureFileName(city::TextureKind::Grid, city::TextureFileFormat::Binary),
    city::textureFileName(city::TextureKind::Lists, city::TextureFileFormat::Binary),
    city::textureFileName(city::TextureKind::Segments, city::TextureFileFormat::Binary),
    city::textureFileName(city::TextureKind::Grid, city::TextureFileFormat::Exr),
    city::textureFileName(city::TextureKind::Lists, city::TextureFileFormat::Exr),
    city::textureFileName(city::TextureKind::Segments, city::TextureFileFormat::Exr),
};

std::vector<std::vector<uint8_t>> gBase; // the base folder's files, in kFiles order

std::vector<uint8_t> readAll(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    const fs::path base = city::fuzz::scratch() / "base";
    try {
        const city::InputScene scene = city::readInput(fs::path(CITY_SOURCE_DIR) / "data" / "cube.bcn");
        city::BakeReport report;
        city::writeBakedCity(city::bakeScene(scene, city::BakeOptions{}, report), base, city::TextureFileFormat::Both);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz_baked: cannot bake the base folder: %s\n", e.what());
        std::abort();
    }
    for (const std::string& name : kFiles) gBase.push_back(readAll(base / name));
    if (const char* seeds = std::getenv("CITY_FUZZ_WRITE_SEEDS")) {
        fs::create_directories(seeds);
        for (size_t k = 0; k < kFiles.size(); ++k) {
            std::vector<uint8_t> seed{uint8_t(k | (k >= 4 ? 8 : 0))}; // EXR files with prefer = EXR
            seed.insert(seed.end(), gBase[k].begin(), gBase[k].end());
            city::fuzz::writeFile(fs::path(seeds) / ("base-" + kFiles[k]), seed.data(), seed.size());
        }
        std::exit(0);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1 || size > (1u << 20)) return -1;
    const size_t replaced = (data[0] & 7u) % kFiles.size();
    const city::TextureFileFormat prefer = std::array{city::TextureFileFormat::Binary, city::TextureFileFormat::Exr,
                                                      city::TextureFileFormat::Both,
                                                      city::TextureFileFormat::Binary}[(data[0] >> 3) & 3u];
    const fs::path folder = city::fuzz::scratch() / "folder";
    fs::create_directories(folder);
    for (size_t k = 0; k < kFiles.size(); ++k) {
        if (k == replaced)
            city::fuzz::writeFile(folder / kFiles[k], data + 1, size - 1);
        else
            city::fuzz::writeFile(folder / kFiles[k], gBase[k].data(), gBase[k].size());
    }
    try {
        (void)city::readBakedCity(folder, prefer);
    } catch (const city::Error& e) {
        if (int(e.code()) == 0 || e.what()[0] == '\0') std::abort();
    }
    return 0;
}
