// The OpenEXR texture file (*.exr): one flat scanline part, UINT channels R, G, B, A (as many as the
// texture has), ZIP compression, and three attributes that tie it to its bake. Details and the
// reasons for each check: formats/FORMAT.md. Private to city_formats.
#pragma once

#include "texture_file.h"

namespace city::detail {

// Attribute names carried by every .exr texture.
inline constexpr const char* kExrVersionAttribute = "cityFormatVersion"; // int
inline constexpr const char* kExrBakeIdAttribute = "cityBakeId";         // string, 16 hex digits
inline constexpr const char* kExrTextureAttribute = "cityTexture";       // string: grid, lists, segments

// The baker writes Zip. Uncompressed exists so that tests can check the reader's CRC catches the bit
// flips OpenEXR itself does not notice in uncompressed files.
enum class ExrCompression { Zip, None };
inline constexpr int kExrZipLevel = 1; // zlib level of the ZIP compression the baker writes

// Writes a new file at `path` (it must not exist), fsyncs and closes it. Throws Error(Output).
void writeExrTexture(const std::filesystem::path& path, const Texture& texture, const TextureFileInfo& info,
                     ExrCompression compression = ExrCompression::Zip);

// Reads `path`, checking before any pixel is decoded that it is a flat single-part scanline file
// with NONE/ZIP/ZIPS compression, exactly the expected UINT channels, the expected data window and
// the version, texture and bake id attributes; then checks the CRC of the texels. Throws
// Error(NoInput) if missing, Error(Input, "<path>: <what>") otherwise (OpenEXR's own exceptions too).
Texture readExrTexture(const std::filesystem::path& path, const TextureFileInfo& expected);

} // namespace city::detail
