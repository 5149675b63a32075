// The raw binary texture file (*.bin): a 56-byte little-endian header, then the texels as
// little-endian uint32, row-major. Byte layout: formats/FORMAT.md. Private to city_formats.
#pragma once

#include "texture_file.h"

namespace city::detail {

inline constexpr char kBinaryMagic[8] = {'C', 'I', 'T', 'Y', 'T', 'E', 'X', '\0'};
inline constexpr uint16_t kBinaryMinorVersion = 0; // major version = CITY_FORMAT_VERSION
inline constexpr uint32_t kBinaryHeaderSize = 56;
inline constexpr uint32_t kBinaryMaxHeaderSize = 4096; // a newer minor version may append fields

// Writes a new file at `path` (it must not exist), fsyncs and closes it. Throws Error(Output).
void writeBinaryTexture(const std::filesystem::path& path, const Texture& texture, const TextureFileInfo& info);

// Reads `path`, checking every header field against `expected` (shape, kind, bake id, CRC) and the
// payload length against the file size before allocating. Throws Error(NoInput) if the file is
// missing, Error(Input, "<path>: <what> (<values>)") on any mismatch.
Texture readBinaryTexture(const std::filesystem::path& path, const TextureFileInfo& expected);

// The writer's read-back: readBinaryTexture's header checks (shape, kind, bake id, CRC field), then the
// payload, streamed, must equal `texels` byte for byte (cheaper than a CRC, and exact). Throws like the reader.
void verifyBinaryTexture(const std::filesystem::path& path, const TextureFileInfo& expected, const Texture& texels);

} // namespace city::detail
