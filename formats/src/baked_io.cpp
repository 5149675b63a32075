// writeBakedCity / readBakedCity: the folder as a whole. The files themselves are handled by
// manifest_json, binary_texture_file and exr_texture_file; the atomic replacement by staging_folder.
#include "city/baked_io.h"

#include "binary_texture_file.h"
#include "buildings_json.h"
#include "city/error.h"
#include "compact_storage.h"
#include "exr_texture_file.h"
#include "file_io.h"
#include "manifest_json.h"
#include "city/parallel.h"
#include "staging_folder.h"

#include <sys/stat.h>

#include <algorithm>
#include <array>

namespace city {

namespace fs = std::filesystem;
using namespace detail;

namespace {

std::vector<std::string> bakedFileNames() {
    std::vector<std::string> names{kManifestFileName, kBuildingsFileName};
    for (TextureKind kind : kAllTextures)
        for (TextureFileFormat format : {TextureFileFormat::Exr, TextureFileFormat::Binary})
            names.push_back(textureFileName(kind, format));
    return names;
}

// One file of the folder to write or verify: a texture in one format, or the manifest (kind unset).
struct FileTask {
    TextureKind kind = TextureKind::Grid;
    TextureFileFormat format = TextureFileFormat::Binary;
    uint64_t cost = 0; // bytes, for ordering: largest first
};

// v3: buildings.json; its count and CRC go into the manifest record `file`.
void writeBuildingsFile(const BakedCity& city, const fs::path& folder, ManifestFile& file) {
    const std::string text = buildingsToJson(city);
    file.buildings = {city.buildings.size(), textCrc32(text)};
    OutputFile out = OutputFile::create(folder / kBuildingsFileName);
    out.write(text.data(), text.size());
    out.syncAndClose();
}

// Reads buildings.json into `city`: its bytes must have the manifest's CRC, then it must parse.
void readBuildingsFile(const fs::path& folder, const BuildingsRecord& record, BakedCity& city) {
    const fs::path path = folder / kBuildingsFileName;
    const std::string text = readSmallFile(path, kMaxBuildingsBytes);
    const uint32_t crc = textCrc32(text);
    if (crc != record.crc32)
        throw Error(ExitCode::Input, path.string() + ": CRC32 " + hex32(crc) + " differs from the manifest's " +
                                         hex32(record.crc32) + " (damaged, edited or from another bake)");
    parseBuildings(text, path, record.count, city);
}

// Writes every file of the folder (textures in parallel, each fsynced and closed, then the manifest), and
// returns the manifest record it wrote.
ManifestFile writeFolderContents(const BakedCity& city, const StoredTextures& stored, const fs::path& folder,
                                 TextureFileFormat format, unsigned threads) {
    const bool exr = format != TextureFileFormat::Binary;
    const bool binary = format != TextureFileFormat::Exr;
    ManifestFile file;
    file.manifest = city.manifest;
    file.storage = stored.storage;
    std::array<uint32_t, kTextureKinds> crcs{};
    runTasks(std::size(kAllTextures), threads,
             [&](size_t k) { crcs[k] = texelCrc32(stored.of(city, kAllTextures[k])); });
    file.bakeId = bakeIdValue(city, stored.storage, crcs);
    file.manifest.bakeId = hex64(file.bakeId);
    std::vector<FileTask> tasks;
    for (TextureKind kind : kAllTextures) {
        const Texture& texture = stored.of(city, kind);
        TextureRecord& record = file.textures[size_t(kind)];
        record.shape = {texture.width, texture.height, texture.channels};
        record.crc32 = crcs[size_t(kind)];
        record.hasExr = exr;
        record.hasBinary = binary;
        // EXR costs more per byte (ZIP compression) than a plain binary write.
        if (exr)
            tasks.push_back({kind, TextureFileFormat::Exr, texture.bytes() * 4});
        if (binary)
            tasks.push_back({kind, TextureFileFormat::Binary, texture.bytes()});
    }
    std::stable_sort(tasks.begin(), tasks.end(), [](const FileTask& a, const FileTask& b) { return a.cost > b.cost; });
    runTasks(tasks.size(), threads, [&](size_t k) {
        const FileTask& t = tasks[k];
        const TextureRecord& record = file.textures[size_t(t.kind)];
        const TextureFileInfo info{t.kind, record.shape, record.crc32, file.bakeId};
        const fs::path path = folder / textureFileName(t.kind, t.format);
        if (t.format == TextureFileFormat::Exr)
            writeExrTexture(path, stored.of(city, t.kind), info);
        else
            writeBinaryTexture(path, stored.of(city, t.kind), info);
    });
    writeBuildingsFile(city, folder, file);
    const std::string text = manifestToJson(file);
    OutputFile manifest = OutputFile::create(folder / kManifestFileName);
    manifest.write(text.data(), text.size());
    manifest.syncAndClose();
    return file;
}

// Reads back what was just written, as a player would, but by checksum only: the city was validated in
// memory before writing, so each file need only prove it holds exactly those texels (every header field;
// a binary payload equal to the texels byte for byte; the EXR attributes and the CRC32 of its decoded
// texels) and the manifest must parse to the same record.
void verifyFolderContents(const BakedCity& city, const StoredTextures& stored, const fs::path& folder,
                          const ManifestFile& written, unsigned threads) {
    const fs::path manifestPath = folder / kManifestFileName;
    const ManifestFile file = parseManifest(readSmallFile(manifestPath, kMaxManifestBytes), manifestPath);
    if (file.bakeId != written.bakeId || manifestToJson(file) != manifestToJson(written))
        throw Error(ExitCode::Input, manifestPath.string() + ": does not read back as written");
    {
        BakedCity buildings;
        readBuildingsFile(folder, file.buildings, buildings);
    }
    std::vector<FileTask> tasks;
    for (TextureKind kind : kAllTextures) {
        const TextureRecord& record = file.textures[size_t(kind)];
        const uint64_t bytes = uint64_t(record.shape.width) * record.shape.height * record.shape.channels * 4;
        if (record.hasExr)
            tasks.push_back({kind, TextureFileFormat::Exr, bytes * 4});
        if (record.hasBinary)
            tasks.push_back({kind, TextureFileFormat::Binary, bytes});
    }
    std::stable_sort(tasks.begin(), tasks.end(), [](const FileTask& a, const FileTask& b) { return a.cost > b.cost; });
    runTasks(tasks.size(), threads, [&](size_t k) {
        const FileTask& t = tasks[k];
        const TextureRecord& record = file.textures[size_t(t.kind)];
        const TextureFileInfo info{t.kind, record.shape, record.crc32, file.bakeId};
        const fs::path path = folder / textureFileName(t.kind, t.format);
        if (t.format == TextureFileFormat::Exr)
            (void)readExrTexture(path, info);
        else
            verifyBinaryTexture(path, info, stored.of(city, t.kind));
    });
}

// The file format readBakedCity decodes a texture from (Both: the binary, after comparing the two).
TextureFileFormat formatRead(const TextureRecord& record, TextureFileFormat prefer) {
    return record.hasExr && (prefer == TextureFileFormat::Exr || !record.hasBinary) ? TextureFileFormat::Exr
                                                                                    : TextureFileFormat::Binary;
}

Texture readTexture(const fs::path& folder, const TextureFileInfo& info, const TextureRecord& record,
                    TextureFileFormat prefer) {
    const fs::path exrPath = folder / textureFileName(info.kind, TextureFileFormat::Exr);
    const fs::path binPath = folder / textureFileName(info.kind, TextureFileFormat::Binary);
    if (prefer == TextureFileFormat::Both && record.hasExr && record.hasBinary) {
        Texture fromExr = readExrTexture(exrPath, info);
        Texture fromBin = readBinaryTexture(binPath, info);
        if (fromExr.texels != fromBin.texels) // both matched the CRC: only a CRC collision gets here
            throw Error(ExitCode::Input, exrPath.string() + ": texels differ from " + binPath.string());
        return fromBin;
    }
    return formatRead(record, prefer) == TextureFileFormat::Exr ? readExrTexture(exrPath, info)
                                                                : readBinaryTexture(binPath, info);
}

} // namespace

void writeBakedCity(const BakedCity& city, const fs::path& folder, TextureFileFormat format) {
    writeBakedCity(city, folder, format, 0);
}

void writeBakedCity(const BakedCity& city, const fs::path& folder, TextureFileFormat format, unsigned threads) {
    if (threads == 0)
        threads = defaultThreads();
    try {
        validateBakedCity(city, folder.string());
    } catch (const Error& e) {
        throw Error(ExitCode::Runtime, std::string("refusing to write an invalid baked city: ") + e.what());
    }
    const StoredTextures stored = storeTextures(city);
    StagingFolder staging(folder, bakedFileNames());
    ManifestFile written;
    try {
        written = writeFolderContents(city, stored, staging.path(), format, threads);
    } catch (const fs::filesystem_error& e) {
        throw Error(ExitCode::Output, e.path1().string() + ": " + e.code().message());
    }
    // Read back what was written (KTX's "convert re-validates" habit): a writer bug must not produce a
    // folder the player refuses. The semantic validation ran on the city above; here every file must
    // decode to the texels whose CRCs the manifest records.
    try {
        verifyFolderContents(city, stored, staging.path(), written, threads);
    } catch (const Error& e) {
        if (e.code() == ExitCode::Output)
            throw;
        throw Error(ExitCode::Runtime, std::string("the folder just written does not read back: ") + e.what());
    }
    staging.commit();
}

std::vector<fs::path> removeStaleStagingFolders(const fs::path& parent) { return detail::removeStaleStagingFolders(parent); }

BakedCity readBakedCity(const fs::path& folder, TextureFileFormat prefer) {
    struct stat st {};
    if (::stat(folder.c_str(), &st) != 0)
        throw Error(ExitCode::NoInput, systemMessage(folder, errno));
    if (!S_ISDIR(st.st_mode))
        throw Error(ExitCode::NoInput, folder.string() + ": not a folder (a baked city is a folder)");

    const fs::path manifestPath = folder / kManifestFileName;
    const ManifestFile file = parseManifest(readSmallFile(manifestPath, kMaxManifestBytes), manifestPath);

    BakedCity city;
    city.manifest = file.manifest;
    std::array<uint32_t, kTextureKinds> crcs{};
    for (TextureKind kind : kAllTextures) {
        const TextureRecord& record = file.textures[size_t(kind)];
        const TextureFileInfo info{kind, record.shape, record.crc32, file.bakeId};
        textureOf(city, kind) = readTexture(folder, info, record, prefer); // its texels' CRC is record.crc32
        crcs[size_t(kind)] = record.crc32;
    }
    // v5: terrain and roofs back from their stored form (FORMAT.md "Compact storage").
    const auto storedName = [&](TextureKind kind) {
        return (folder / textureFileName(kind, formatRead(file.textures[size_t(kind)], prefer))).string();
    };
    city.terrain = terrainFromStorage(city.terrain, city.manifest, file.storage, storedName(TextureKind::Terrain));
    city.roofs = roofsFromStorage(city.roofs, city.manifest, file.storage, storedName(TextureKind::Roofs));
    readBuildingsFile(folder, file.buildings, city);
    const uint64_t bakeId = bakeIdValue(city, file.storage, crcs);
    if (bakeId != file.bakeId)
        throw Error(ExitCode::Input, manifestPath.string() + ": bake id " + hex64(file.bakeId) +
                                         " does not match the manifest's own values (" + hex64(bakeId) +
                                         "); was it edited?");
    validateBakedCity(city, folder.string());
    return city;
}

} // namespace city
