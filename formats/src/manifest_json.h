// manifest.json: the Manifest, the texture records and the provenance as JSON, and back. Keys and an
// example: formats/FORMAT.md. Private to city_formats.
#pragma once

#include "buildings_json.h"
#include "texture_file.h"

#include <array>
#include <filesystem>
#include <string>

namespace city::detail {

inline constexpr const char* kManifestFormatName = "citycolumns baked city";
inline constexpr uint64_t kMaxManifestBytes = 1 << 20;

struct TextureRecord {
    TextureShape shape;
    uint32_t crc32 = 0;
    bool hasExr = false, hasBinary = false;
};

struct ManifestFile {
    Manifest manifest;       // manifest.bakeId filled in
    uint64_t bakeId = 0;
    StorageRecord storage;   // v5: how terrain and roofs are stored (compact_storage.h)
    std::array<TextureRecord, detail::kTextureKinds> textures; // indexed by TextureKind; shapes as stored
    BuildingsRecord buildings;             // v3: buildings.json
};

// The manifest's text: deterministic (fixed key order, shortest round-trip numbers, no time stamps),
// no trailing newline so that every truncation is invalid JSON. Throws Error(Runtime) if
// manifest.bakeOptions is neither empty nor the text of a JSON object.
std::string manifestToJson(const ManifestFile& file);

// Parses and checks types, ranges and the format version (first, so that a newer bake is told to
// re-bake rather than given a missing-key error). Does not look at any texture file.
ManifestFile parseManifest(const std::string& text, const std::filesystem::path& path);

} // namespace city::detail
