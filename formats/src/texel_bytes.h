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
// In memory (what validateBakedCity checks):
TextureShape memoryShape(const Manifest& manifest, TextureKind kind);

// v5: how the files store the terrain and the roofs (FORMAT.md "Compact storage"); the manifest records it.
enum class TerrainEncoding { Float32, Steps16 };
struct StorageRecord {
    TerrainEncoding terrainEncoding = TerrainEncoding::Float32;
    float terrainBase = 0;       // Steps16: the height of step 0 (local metres)
    int32_t terrainStepLog2 = 0; // Steps16: a step is 2^terrainStepLog2 metres
    uint64_t roofVertices = 0;   // vertices in the stored roofs' shared table
    uint64_t roofRuns = 0;       // runs of consecutive roof triangles of one building
    uint64_t roofPolygons = 0;   // v6: convex roof polygons (fans of consecutive triangles)
};
// Steps16 steps are powers of two in this range, so that base + q * step is exact and rounds the same
// in every implementation (the product is exact; the sum is one IEEE rounding).
inline constexpr int32_t kMinTerrainStepLog2 = -24;
inline constexpr int32_t kMaxTerrainStepLog2 = 100;
// The words a stored roof texture holds (v6): per polygon its corner count and corners' vertex indices
// (triangles + 3 polygons in all), 2 per building run (building, triangles), 3 per vertex.
uint64_t storedRoofWords(uint64_t roofs, uint64_t runs, uint64_t polygons, uint64_t vertices);
// In the files:
TextureShape storedShape(const Manifest& manifest, const StorageRecord& storage, TextureKind kind);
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
// The same from the storage record and the CRCs already computed (texelCrc32 of each stored texture,
// indexed by TextureKind).
uint64_t bakeIdValue(const BakedCity& city, const StorageRecord& storage,
                     const std::array<uint32_t, kTextureKinds>& crcs);
std::string hex64(uint64_t value); // 16 lower-case digits
std::string hex32(uint32_t value); // 8 lower-case digits
// Parses exactly 8/16 hex digits; false on anything else.
bool parseHex32(const std::string& text, uint32_t& value);
bool parseHex64(const std::string& text, uint64_t& value);

} // namespace city::detail
