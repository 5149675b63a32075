// writeBakedCity / readBakedCity: the folder as a whole. The files themselves are handled by
// manifest_json, binary_texture_file and exr_texture_file; the atomic replacement by staging_folder.
#include "city/baked_io.h"

#include "binary_texture_file.h"
#include "city/error.h"
#include "exr_texture_file.h"
#include "file_io.h"
#include "manifest_json.h"
#include "staging_folder.h"

#include <sys/stat.h>

namespace city {

namespace fs = std::filesystem;
using namespace detail;

namespace {

std::vector<std::string> bakedFileNames() {
    std::vector<std::string> names{kManifestFileName};
    for (TextureKind kind : kAllTextures)
        for (TextureFileFormat format : {TextureFileFormat::Exr, TextureFileFormat::Binary})
            names.push_back(textureFileName(kind, format));
    return names;
}

void writeFolderContents(const BakedCity& city, const fs::path& folder, TextureFileFormat format) {
    ManifestFile file;
    file.manifest = city.manifest;
    file.bakeId = bakeIdValue(city);
    file.manifest.bakeId = hex64(file.bakeId);
    const bool exr = format != TextureFileFormat::Binary;
    const bool binary = format != TextureFileFormat::Exr;
    for (TextureKind kind : kAllTextures) {
        const Texture& texture = textureOf(city, kind);
        TextureRecord& record = file.textures[size_t(kind)];
        record.shape = {texture.width, texture.height, texture.channels};
        record.crc32 = texelCrc32(texture);
        record.hasExr = exr;
        record.hasBinary = binary;
        const TextureFileInfo info{kind, record.shape, record.crc32, file.bakeId};
        if (exr)
            writeExrTexture(folder / textureFileName(kind, TextureFileFormat::Exr), texture, info);
        if (binary)
            writeBinaryTexture(folder / textureFileName(kind, TextureFileFormat::Binary), texture, info);
    }
    const std::string text = manifestToJson(file);
    OutputFile manifest = OutputFile::create(folder / kManifestFileName);
    manifest.write(text.data(), text.size());
    manifest.syncAndClose();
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
    const bool useExr = record.hasExr && (prefer == TextureFileFormat::Exr || !record.hasBinary);
    return useExr ? readExrTexture(exrPath, info) : readBinaryTexture(binPath, info);
}

} // namespace

void writeBakedCity(const BakedCity& city, const fs::path& folder, TextureFileFormat format) {
    try {
        validateBakedCity(city, folder.string());
    } catch (const Error& e) {
        throw Error(ExitCode::Runtime, std::string("refusing to write an invalid baked city: ") + e.what());
    }
    StagingFolder staging(folder, bakedFileNames());
    try {
        writeFolderContents(city, staging.path(), format);
    } catch (const fs::filesystem_error& e) {
        throw Error(ExitCode::Output, e.path1().string() + ": " + e.code().message());
    }
    // Read back what was written, as the player will (KTX's "convert re-validates" habit): a writer
    // bug must not produce a folder the player refuses.
    try {
        (void)readBakedCity(staging.path(), TextureFileFormat::Both);
    } catch (const Error& e) {
        throw Error(ExitCode::Runtime, std::string("the folder just written does not read back: ") + e.what());
    }
    staging.commit();
}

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
    for (TextureKind kind : kAllTextures) {
        const TextureRecord& record = file.textures[size_t(kind)];
        const TextureFileInfo info{kind, record.shape, record.crc32, file.bakeId};
        textureOf(city, kind) = readTexture(folder, info, record, prefer);
    }
    const uint64_t bakeId = bakeIdValue(city);
    if (bakeId != file.bakeId)
        throw Error(ExitCode::Input, manifestPath.string() + ": bake id " + hex64(file.bakeId) +
                                         " does not match the manifest's own values (" + hex64(bakeId) +
                                         "); was it edited?");
    validateBakedCity(city, folder.string());
    return city;
}

} // namespace city
