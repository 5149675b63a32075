// Texels as bytes: the little-endian byte order every file stores, the CRC32 over those bytes, the
// bake id, and the names and expected shapes of the textures. Private to city_formats.
#pragma once

#include "city/baked_io.h"

#include <array>
#include <cstdint>
#include <string>

namespace city::detail {

const char* textureName(TextureKind kind); // "grid", "lists", "segments", "terrain", "roofs"
inline constexpr size_t kTextureKinds = 5;
inline constexpr TextureKind kAllTextures[kTextureKinds] = {TextureKind::Grid, TextureKind::Lists, TextureKind::Segments,
                                                            TextureKind::Terrain, TextureKind::Roofs};
const Texture& textureOf(const BakedCity& city, TextureKind kind);
Texture& textureOf(BakedCity& city, TextureKind kind);

// What a texture's shape must be, derived from the manifest alone (never from a file).
struct TextureShape {
    uint32_t width = 0, height = 0, channels = 0;
    bool operator==(const TextureShape&) const = default;
};
TextureShape expectedShape(const Manifest& manifest, TextureKind kind);
std::string describe(const TextureShape& shape); // "3x1x4"

// Upper bound on width and height of any texture (and the grid's cell counts); bounds allocations
// made from sizes read in a file before anything else is read.
inline constexpr uint32_t kMaxTextureSide = 16384;

// CRC32 (zlib) of the texels as little-endian bytes, row-major: the bytes of a binary payload.
uint32_t texelCrc32(const Texture& texture);

// `count` texels to/from 4 * count little-endian bytes.
void texelsToLittleEndian(const uint32_t* texels, size_t count, unsigned char* out);
void littleEndianToTexels(const unsigned char* bytes, size_t count, uint32_t* out);

uint64_t bakeIdValue(const BakedCity& city);
// The same from CRCs already computed (texelCrc32 of each texture, indexed by TextureKind).
uint64_t bakeIdValue(const BakedCity& city, const std::array<uint32_t, kTextureKinds>& crcs);
std::string hex64(uint64_t value); // 16 lower-case digits
std::string hex32(uint32_t value); // 8 lower-case digits
// Parses exactly 8/16 hex digits; false on anything else.
bool parseHex32(const std::string& text, uint32_t& value);
bool parseHex64(const std::string& text, uint64_t& value);

} // namespace city::detail
