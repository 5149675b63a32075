// Reading and writing a baked city folder: manifest.json plus the four textures as OpenEXR and/or raw
// little-endian binary files. One reader for both formats; it validates everything before returning.
#pragma once

#include "city/baked_city.h"

#include <filesystem>
#include <vector>
#include <string>

namespace city {

enum class TextureFileFormat { Exr, Binary, Both };

// The data textures of a baked folder (layouts in gpu_layout.h). Terrain since format v2.
enum class TextureKind { Grid, Lists, Segments, Terrain, Roofs };

// File names inside a baked folder; see formats/FORMAT.md.
inline constexpr const char* kManifestFileName = "manifest.json";
inline constexpr const char* kBuildingsFileName = "buildings.json"; // v3: the building table
// "grid.exr", "lists.bin", ...; `format` must be Exr or Binary (throws std::invalid_argument for Both).
std::string textureFileName(TextureKind kind, TextureFileFormat format);

// The bake id: 16 lower-case hex digits, a hash over the manifest's numbers and every texture's size
// and CRC32. writeBakedCity records it in the manifest and in every texture file; readBakedCity
// rejects a texture file carrying another bake's id. Same BakedCity, same id; provenance excluded.
std::string computeBakeId(const BakedCity& city);

// What each texture's files hold, in bytes of texels (v5: the terrain in 16-bit steps where its heights
// are on that lattice, the roofs as indexed triangles over a shared vertex table; FORMAT.md "Compact
// storage"), and how the terrain and roofs were stored. The player's GPU textures keep the in-memory
// layouts of gpu_layout.h.
struct StoredSizes {
    uint64_t grid = 0, lists = 0, segments = 0, terrain = 0, roofs = 0;
    bool terrainInSteps = false; // false: float bits (a height off the lattice, e.g. a hand-built city)
    double terrainStep = 0;      // metres, when in steps
    uint64_t roofVertices = 0;   // distinct roof corners stored
};
StoredSizes storedSizes(const BakedCity& city);

// Writes `city` into `folder` (created if missing; its parent must exist). Files are written under
// temporary names and renamed only when all of them are complete, so a failure leaves no partial
// output behind. Throws city::Error(ExitCode::Output) on any write failure. An existing `folder` is
// replaced only if it holds nothing but baked-city file names (else Output, untouched). A city that
// fails validateBakedCity is refused with ExitCode::Runtime before anything is created.
void writeBakedCity(const BakedCity& city, const std::filesystem::path& folder, TextureFileFormat format);
// The same on up to `threads` threads (0: one per core): checksums, the texture files and their
// read-back verification run in parallel. The files are the same whatever the thread count.
void writeBakedCity(const BakedCity& city, const std::filesystem::path& folder, TextureFileFormat format,
                    unsigned threads);

// Removes the staging folders a killed bake left in `parent` (".<name>.tmp-<pid>" whose process is gone;
// writeBakedCity stages every folder that way) and returns their paths, for the caller to report.
std::vector<std::filesystem::path> removeStaleStagingFolders(const std::filesystem::path& parent);

// Reads and fully validates a baked folder: format version, texture sizes and channel layouts against
// the manifest, checksums, every cell's offset+count inside the list texture, every list entry inside
// the segment texture, finite segment data. `prefer` picks the file format when both are present
// (falling back to the other one if only that is listed); Both reads both and requires them to agree.
// The returned manifest has bakeId filled in.
// Throws city::Error(ExitCode::NoInput) for a missing folder/file, ExitCode::Input for anything invalid,
// with a message naming the file and what is wrong.
BakedCity readBakedCity(const std::filesystem::path& folder, TextureFileFormat prefer = TextureFileFormat::Binary);

// Semantic validation shared by the reader and the baker (run after packing, before writing).
// `source` names the folder or file in messages.
void validateBakedCity(const BakedCity& city, const std::string& source);

} // namespace city
