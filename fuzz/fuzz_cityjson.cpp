// Fuzz target for the CityJSON reader: readCityJsonBuffer on the fuzz input as a whole CityJSON file, and
// (when it has a second line) as CityJSONSeq text, then the bake in memory as runBatch does. The reader
// is what citybake calls for .json / .city.json / .city.jsonl (readCityJson and readCityJsonSeq only add
// the file reading). Any city::Error is a clean rejection; anything else is a bug.
#include "city/bake.h"
#include "city/baked_io.h"
#include "city/city_model_readers.h"
#include "city/error.h"

#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

void readAndBake(const std::string& text, bool seq) {
    try {
        city::CityModelReadReport report;
        const city::InputScene scene =
            city::readCityJsonBuffer(seq ? "fuzz.city.jsonl" : "fuzz.json", text, seq, {}, report);
        city::BakeOptions options;
        options.maxTextureSize = 512; // as fuzz_input: keeps far-apart walls' grids small
        city::BakeReport bake;
        const city::BakedCity city = city::bakeScene(scene, options, bake);
        city::validateBakedCity(city, "fuzz");
    } catch (const city::Error& e) {
        if (int(e.code()) == 0 || e.what()[0] == '\0')
            std::abort(); // an error must say what and exit non-zero
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size > (1u << 20))
        return -1;
    const std::string text(reinterpret_cast<const char*>(data), size);
    readAndBake(text, false);
    const std::size_t newline = text.find('\n');
    if (newline != std::string::npos && newline + 1 < text.size())
        readAndBake(text, true);
    return 0;
}
