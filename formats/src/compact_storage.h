// v5: the terrain and roof textures as the files hold them, smaller than in memory (FORMAT.md "Compact
// storage"). The player and the renderer never see this form: readBakedCity expands it back to exactly
// the texels the bake had. Private to city_formats.
#pragma once

#include "texel_bytes.h"

#include <string>

namespace city::detail {

// The stored terrain and roofs of one city, and the manifest record that says how to read them back.
struct StoredTextures {
    StorageRecord storage;
    Texture terrain; // R32UI: float bits, or two 16-bit steps a texel (TerrainEncoding::Steps16)
    Texture roofs;   // RGBA32UI word stream: indexed triangles, then the shared vertex table

    // The texture a file of `kind` holds: grid, lists and segments are stored as in memory.
    const Texture& of(const BakedCity& city, TextureKind kind) const;
};

// The stored form of `city`'s terrain and roofs: 16-bit steps where every height is exactly
// base + q * 2^stepLog2 (snapTerrainToStorageSteps makes it so), else float bits; roofs indexed.
StoredTextures storeTextures(const BakedCity& city);

// The in-memory textures back from their stored form; `path` names the file for errors. Throws
// Error(Input) on a stored texture no writer produces: a vertex index past the table, a padding word
// that is not zero, a 16-bit step where there is no sample.
Texture terrainFromStorage(const Texture& stored, const Manifest& manifest, const StorageRecord& storage,
                           const std::string& path);
Texture roofsFromStorage(const Texture& stored, const Manifest& manifest, const StorageRecord& storage,
                         const std::string& path);

} // namespace city::detail
