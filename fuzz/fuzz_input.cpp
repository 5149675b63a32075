// Fuzz target for citybake's input side: readInput (the Barcelona-style reader, or the OBJ pre-pass plus
// OpenMesh) on the fuzz input, then, if it reads, the bake itself (wall extraction, rasterization,
// packing, validation) in memory, as runBatch does before writing. Built twice: CITY_FUZZ_EXTENSION
// picks the reader (".bcn" or ".obj"). Any city::Error is a clean rejection; anything else is a bug.
#include "fuzz_common.h"

#include "city/bake.h"
#include "city/baked_io.h"
#include "city/error.h"
#include "city/input_readers.h"

#include <cstdio>
#include <new>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size > (1u << 20)) return -1; // small inputs only (OpenEXR's and assimp's fuzzers do the same)
    const std::filesystem::path file = city::fuzz::scratch() / ("input" CITY_FUZZ_EXTENSION);
    city::fuzz::writeFile(file, data, size);
    try {
        const city::InputScene scene = city::readInput(file);
        city::BakeOptions options;
        options.maxTextureSize = 512; // keeps grids of far-apart walls small; the limit's checks are what matter
        city::BakeReport report;
        const city::BakedCity city = city::bakeScene(scene, options, report);
        city::validateBakedCity(city, file.string());
    } catch (const city::Error& e) {
        if (int(e.code()) == 0 || e.what()[0] == '\0') std::abort(); // an error must say what and exit non-zero
    }
    return 0;
}
