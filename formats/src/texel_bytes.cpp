#include "texel_bytes.h"

#include "buildings_json.h"
#include "compact_storage.h"

#include "city/error.h"

#include <bit>
#include <cstring>
#include <stdexcept>
#include <zlib.h>

namespace city {

std::string textureFileName(TextureKind kind, TextureFileFormat format) {
    if (format == TextureFileFormat::Both)
        throw std::invalid_argument("textureFileName: pick Exr or Binary");
    return std::string(detail::textureName(kind)) + (format == TextureFileFormat::Exr ? ".exr" : ".bin");
}

std::string computeBakeId(const BakedCity& city) {
    return detail::hex64(detail::bakeIdValue(city));
}

} // namespace city

namespace city::detail {

const char* textureName(TextureKind kind) {
    switch (kind) {
    case TextureKind::Grid: return "grid";
    case TextureKind::Lists: return "lists";
    case TextureKind::Segments: return "segments";
    case TextureKind::Terrain: return "terrain";
    case TextureKind::Roofs: return "roofs";
    }
    return "?";
}

const Texture& textureOf(const BakedCity& city, TextureKind kind) {
    switch (kind) {
    case TextureKind::Grid: return city.grid;
    case TextureKind::Lists: return city.lists;
    case TextureKind::Segments: return city.segments;
    case TextureKind::Terrain: return city.terrain;
    case TextureKind::Roofs: return city.roofs;
    }
    return city.grid;
}

Texture& textureOf(BakedCity& city, TextureKind kind) {
    return const_cast<Texture&>(textureOf(static_cast<const BakedCity&>(city), kind));
}

TextureShape memoryShape(const Manifest& manifest, TextureKind kind) {
    switch (kind) {
    case TextureKind::Grid: return {manifest.grid.cellsX, manifest.grid.cellsZ, 2};
    case TextureKind::Lists: {
        const auto size = listTextureSize(manifest.listEntryCount);
        return {size[0], size[1], 1};
    }
    case TextureKind::Segments: {
        const auto size = segmentTextureSize(manifest.segmentCount);
        return {size[0], size[1], 4};
    }
    case TextureKind::Terrain: return {manifest.terrain.samplesX, manifest.terrain.samplesZ, 1};
    case TextureKind::Roofs: {
        const auto size = roofTextureSize(manifest.roofCount);
        return {size[0], size[1], 4};
    }
    }
    return {};
}

uint64_t storedRoofWords(uint64_t roofs, uint64_t runs, uint64_t polygons, uint64_t vertices) {
    return roofs + 3 * polygons + 2 * runs + 3 * vertices;
}

TextureShape storedShape(const Manifest& manifest, const StorageRecord& storage, TextureKind kind) {
    if (kind == TextureKind::Terrain && storage.terrainEncoding == TerrainEncoding::Steps16)
        return {(manifest.terrain.samplesX + 1) / 2, manifest.terrain.samplesZ, 1};
    if (kind == TextureKind::Roofs) {
        const uint64_t texels = (storedRoofWords(manifest.roofCount, storage.roofRuns, storage.roofPolygons, storage.roofVertices) + 3) / 4;
        const auto size = listTextureSize(texels);
        return {size[0], size[1], 4};
    }
    return memoryShape(manifest, kind);
}

std::string describe(const TextureShape& shape) {
    return std::to_string(shape.width) + "x" + std::to_string(shape.height) + "x" + std::to_string(shape.channels);
}

void texelsToLittleEndian(const uint32_t* texels, size_t count, unsigned char* out) {
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(out, texels, count * sizeof(uint32_t));
    } else {
        for (size_t i = 0; i < count; ++i)
            for (unsigned b = 0; b < 4; ++b)
                out[4 * i + b] = static_cast<unsigned char>(texels[i] >> (8 * b));
    }
}

void littleEndianToTexels(const unsigned char* bytes, size_t count, uint32_t* out) {
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(out, bytes, count * sizeof(uint32_t));
    } else {
        for (size_t i = 0; i < count; ++i)
            out[i] = uint32_t(bytes[4 * i]) | uint32_t(bytes[4 * i + 1]) << 8 | uint32_t(bytes[4 * i + 2]) << 16 |
                     uint32_t(bytes[4 * i + 3]) << 24;
    }
}

uint32_t texelCrc32(const Texture& texture) {
    constexpr size_t kChunkTexels = size_t(1) << 14; // 64 KiB of bytes; zlib takes 32-bit lengths
    unsigned char buffer[kChunkTexels * 4];
    uLong crc = crc32(0L, Z_NULL, 0);
    for (size_t first = 0; first < texture.texels.size(); first += kChunkTexels) {
        const size_t count = std::min(kChunkTexels, texture.texels.size() - first);
        texelsToLittleEndian(texture.texels.data() + first, count, buffer);
        crc = crc32(crc, buffer, uInt(count * 4));
    }
    return uint32_t(crc);
}

namespace {
// FNV-1a, 64 bit: an identity, not an integrity check (the CRCs it covers are the integrity check).
struct Fnv64 {
    uint64_t state = 0xcbf29ce484222325ull;
    void add(uint64_t word) {
        for (unsigned b = 0; b < 8; ++b) {
            state ^= (word >> (8 * b)) & 0xFF;
            state *= 0x100000001b3ull;
        }
    }
    void add(double value) { add(std::bit_cast<uint64_t>(value)); }
    void add(float value) { add(uint64_t(std::bit_cast<uint32_t>(value))); }
};
} // namespace

uint64_t bakeIdValue(const BakedCity& city) {
    const StoredTextures stored = storeTextures(city);
    std::array<uint32_t, kTextureKinds> crcs{};
    for (TextureKind kind : kAllTextures)
        crcs[size_t(kind)] = texelCrc32(stored.of(city, kind));
    return bakeIdValue(city, stored.storage, crcs);
}

uint64_t bakeIdValue(const BakedCity& city, const StorageRecord& storage,
                     const std::array<uint32_t, kTextureKinds>& crcs) {
    const Manifest& m = city.manifest;
    Fnv64 h;
    h.add(uint64_t(m.formatVersion));
    for (double v : m.origin)
        h.add(v);
    h.add(m.grid.originX);
    h.add(m.grid.originZ);
    h.add(m.grid.cellSize);
    h.add(uint64_t(m.grid.cellsX));
    h.add(uint64_t(m.grid.cellsZ));
    h.add(m.groundHeight);
    h.add(m.tallestWall);
    for (int i = 0; i < 3; ++i) {
        h.add(m.sceneMin[i]);
        h.add(m.sceneMax[i]);
    }
    h.add(m.segmentCount);
    h.add(m.roofCount);
    h.add(m.listEntryCount);
    h.add(uint64_t(m.maxSegmentsPerCell));
    h.add(m.terrain.originX);
    h.add(m.terrain.originZ);
    h.add(m.terrain.cellSize);
    h.add(uint64_t(m.terrain.samplesX));
    h.add(uint64_t(m.terrain.samplesZ));
    // v5: how terrain and roofs are stored; the CRCs are of the stored texels.
    h.add(uint64_t(storage.terrainEncoding));
    h.add(storage.terrainBase);
    h.add(uint64_t(uint32_t(storage.terrainStepLog2)));
    h.add(storage.roofVertices);
    h.add(storage.roofRuns);
    h.add(storage.roofPolygons);
    for (TextureKind kind : kAllTextures) {
        const TextureShape t = storedShape(m, storage, kind);
        h.add(uint64_t(t.width));
        h.add(uint64_t(t.height));
        h.add(uint64_t(t.channels));
        h.add(uint64_t(crcs[size_t(kind)]));
    }
    // v3: the building table (buildings.json), by its count and the CRC of its canonical text.
    h.add(uint64_t(city.buildings.size()));
    h.add(uint64_t(textCrc32(buildingsToJson(city))));
    return h.state;
}

namespace {
std::string hexDigits(uint64_t value, int digits) {
    static const char* kDigits = "0123456789abcdef";
    std::string s(size_t(digits), '0');
    for (int i = digits - 1; i >= 0; --i, value >>= 4)
        s[size_t(i)] = kDigits[value & 0xF];
    return s;
}

bool parseHex(const std::string& text, size_t digits, uint64_t& value) {
    if (text.size() != digits)
        return false;
    uint64_t v = 0;
    for (char c : text) {
        int d;
        if (c >= '0' && c <= '9')
            d = c - '0';
        else if (c >= 'a' && c <= 'f')
            d = c - 'a' + 10;
        else
            return false;
        v = v << 4 | uint64_t(d);
    }
    value = v;
    return true;
}
} // namespace

std::string hex64(uint64_t value) { return hexDigits(value, 16); }
std::string hex32(uint32_t value) { return hexDigits(value, 8); }

bool parseHex32(const std::string& text, uint32_t& value) {
    uint64_t v;
    if (!parseHex(text, 8, v))
        return false;
    value = uint32_t(v);
    return true;
}

bool parseHex64(const std::string& text, uint64_t& value) { return parseHex(text, 16, value); }

} // namespace city::detail
