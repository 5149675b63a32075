// Placeholder until the reader/writer lands.
#include "city/baked_io.h"
#include "city/error.h"

namespace city {
void writeBakedCity(const BakedCity&, const std::filesystem::path&, TextureFileFormat) {
    throw Error(ExitCode::Runtime, "writeBakedCity: not implemented yet");
}
BakedCity readBakedCity(const std::filesystem::path&, TextureFileFormat) {
    throw Error(ExitCode::Runtime, "readBakedCity: not implemented yet");
}
void validateBakedCity(const BakedCity&, const std::string&) {}
} // namespace city
