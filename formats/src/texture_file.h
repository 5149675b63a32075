// What every texture file carries besides its texels, and what a reader expects of it. Shared by the
// EXR and the binary texture file. Private to city_formats.
#pragma once

#include "texel_bytes.h"

#include <filesystem>

namespace city::detail {

struct TextureFileInfo {
    TextureKind kind = TextureKind::Grid;
    TextureShape shape;
    uint32_t crc32 = 0; // of the texels as little-endian bytes
    uint64_t bakeId = 0;
};

} // namespace city::detail
