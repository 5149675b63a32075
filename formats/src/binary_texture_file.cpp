#include "binary_texture_file.h"

#include "city/error.h"
#include "file_io.h"

#include <bit>
#include <cstring>
#include <vector>

namespace city::detail {

namespace {

void put16(unsigned char* p, uint16_t v) {
    p[0] = uint8_t(v);
    p[1] = uint8_t(v >> 8);
}
void put32(unsigned char* p, uint32_t v) {
    for (unsigned b = 0; b < 4; ++b)
        p[b] = uint8_t(v >> (8 * b));
}
void put64(unsigned char* p, uint64_t v) {
    for (unsigned b = 0; b < 8; ++b)
        p[b] = uint8_t(v >> (8 * b));
}
uint16_t get16(const unsigned char* p) { return uint16_t(p[0] | p[1] << 8); }
uint32_t get32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint64_t get64(const unsigned char* p) { return uint64_t(get32(p)) | uint64_t(get32(p + 4)) << 32; }

// Field offsets; see FORMAT.md.
enum : size_t {
    kMagic = 0,
    kMajor = 8,
    kMinor = 10,
    kHeaderSizeField = 12,
    kWidth = 16,
    kHeight = 20,
    kChannels = 24,
    kBytesPerChannel = 28,
    kPayloadLength = 32,
    kPayloadCrc = 40,
    kKind = 44,
    kBakeId = 48,
};
static_assert(kBakeId + 8 == kBinaryHeaderSize);

uint64_t payloadBytes(const TextureShape& s) { return uint64_t(s.width) * s.height * s.channels * 4; }

[[noreturn]] void reject(const std::filesystem::path& path, const std::string& what) {
    throw Error(ExitCode::Input, path.string() + ": " + what);
}

std::string n(uint64_t v) { return std::to_string(v); }

} // namespace

void writeBinaryTexture(const std::filesystem::path& path, const Texture& texture, const TextureFileInfo& info) {
    unsigned char header[kBinaryHeaderSize] = {};
    std::memcpy(header + kMagic, kBinaryMagic, sizeof kBinaryMagic);
    put16(header + kMajor, uint16_t(CITY_FORMAT_VERSION));
    put16(header + kMinor, kBinaryMinorVersion);
    put32(header + kHeaderSizeField, kBinaryHeaderSize);
    put32(header + kWidth, texture.width);
    put32(header + kHeight, texture.height);
    put32(header + kChannels, texture.channels);
    put32(header + kBytesPerChannel, 4);
    put64(header + kPayloadLength, uint64_t(texture.texels.size()) * 4);
    put32(header + kPayloadCrc, info.crc32);
    put32(header + kKind, uint32_t(info.kind));
    put64(header + kBakeId, info.bakeId);

    OutputFile file = OutputFile::create(path);
    file.write(header, sizeof header);
    if constexpr (std::endian::native == std::endian::little) {
        file.write(texture.texels.data(), texture.texels.size() * 4); // the texels are the payload bytes
        file.syncAndClose();
        return;
    }
    constexpr size_t kChunkTexels = size_t(1) << 16;
    std::vector<unsigned char> chunk(std::min(kChunkTexels, texture.texels.size()) * 4);
    for (size_t first = 0; first < texture.texels.size(); first += kChunkTexels) {
        const size_t count = std::min(kChunkTexels, texture.texels.size() - first);
        texelsToLittleEndian(texture.texels.data() + first, count, chunk.data());
        file.write(chunk.data(), count * 4);
    }
    file.syncAndClose();
}

namespace {

// Every header check of readBinaryTexture; returns the header size (the payload's offset).
uint32_t checkHeader(const InputFile& file, const std::filesystem::path& path, const TextureFileInfo& expected) {
    const uint64_t fileSize = file.size();
    unsigned char header[kBinaryHeaderSize] = {};
    file.readAt(0, header, size_t(std::min<uint64_t>(fileSize, kBinaryHeaderSize)));

    if (fileSize >= sizeof kBinaryMagic && std::memcmp(header, kBinaryMagic, sizeof kBinaryMagic) != 0)
        reject(path, "not a city texture file (wrong magic; expected \"CITYTEX\\0\")");
    if (fileSize < kHeaderSizeField + 4)
        reject(path, "truncated header (" + n(fileSize) + " bytes)");
    const uint16_t major = get16(header + kMajor);
    const uint16_t minor = get16(header + kMinor);
    if (major != CITY_FORMAT_VERSION)
        reject(path, "file v" + n(major) + ", this program supports v" + n(CITY_FORMAT_VERSION) + ": re-bake");
    const uint32_t headerSize = get32(header + kHeaderSizeField);
    // Same minor: the header is exactly ours. Newer minor: fields may be appended; skip them.
    const bool headerSizeOk = minor <= kBinaryMinorVersion
                                  ? headerSize == kBinaryHeaderSize
                                  : headerSize >= kBinaryHeaderSize && headerSize <= kBinaryMaxHeaderSize;
    if (!headerSizeOk)
        reject(path, "bad header size (" + n(headerSize) + ", expected " + n(kBinaryHeaderSize) + " for v" +
                         n(major) + "." + n(minor) + ")");
    if (fileSize < headerSize)
        reject(path, "truncated header (" + n(fileSize) + " bytes, header size " + n(headerSize) + ")");

    const TextureShape shape{get32(header + kWidth), get32(header + kHeight), get32(header + kChannels)};
    if (shape != expected.shape)
        reject(path, "texture is " + describe(shape) + " (width x height x channels), manifest says " +
                         describe(expected.shape));
    const uint32_t bytesPerChannel = get32(header + kBytesPerChannel);
    if (bytesPerChannel != 4)
        reject(path, "bytes per channel is " + n(bytesPerChannel) + ", expected 4");
    const uint32_t kind = get32(header + kKind);
    if (kind != uint32_t(expected.kind))
        reject(path, "holds texture kind " + n(kind) + ", expected " + n(uint32_t(expected.kind)) + " (" +
                         textureName(expected.kind) + ")");
    const uint64_t payloadLength = get64(header + kPayloadLength);
    const uint64_t wanted = payloadBytes(expected.shape); // bounded: the manifest's shapes are capped
    if (payloadLength != wanted)
        reject(path, "payload length " + n(payloadLength) + " does not match " + describe(shape) + " texels (" +
                         n(wanted) + " bytes)");
    if (fileSize < headerSize + payloadLength)
        reject(path, "truncated (" + n(fileSize) + " bytes, header and payload need " +
                         n(headerSize + payloadLength) + ")");
    if (fileSize > headerSize + payloadLength)
        reject(path, "extra bytes after the payload (" + n(fileSize) + " bytes, header and payload need " +
                         n(headerSize + payloadLength) + ")");
    const uint64_t bakeId = get64(header + kBakeId);
    if (bakeId != expected.bakeId)
        reject(path, "belongs to another bake (bake id " + hex64(bakeId) + ", manifest says " +
                         hex64(expected.bakeId) + ")");
    const uint32_t headerCrc = get32(header + kPayloadCrc);
    if (headerCrc != expected.crc32)
        reject(path, "header CRC32 " + hex32(headerCrc) + " differs from the manifest's " + hex32(expected.crc32));
    return headerSize;
}

} // namespace

void verifyBinaryTexture(const std::filesystem::path& path, const TextureFileInfo& expected, const Texture& texels) {
    const InputFile file(path);
    const uint64_t headerSize = checkHeader(file, path, expected);
    const uint64_t payload = file.size() - headerSize;
    if (uint64_t(texels.texels.size()) * 4 != payload)
        reject(path, "payload of " + n(payload) + " bytes, the texture has " + n(uint64_t(texels.texels.size()) * 4));
    std::vector<unsigned char> chunk(size_t(std::min<uint64_t>(payload, uint64_t(1) << 20)));
    std::vector<unsigned char> mine(chunk.size());
    for (uint64_t done = 0; done < payload;) {
        const size_t count = size_t(std::min<uint64_t>(chunk.size(), payload - done));
        file.readAt(headerSize + done, chunk.data(), count);
        texelsToLittleEndian(texels.texels.data() + done / 4, count / 4, mine.data());
        if (std::memcmp(chunk.data(), mine.data(), count) != 0)
            reject(path, "payload differs from the texels written (at byte " + n(headerSize + done) + ")");
        done += count;
    }
}

Texture readBinaryTexture(const std::filesystem::path& path, const TextureFileInfo& expected) {
    const InputFile file(path);
    const uint32_t headerSize = checkHeader(file, path, expected);
    const TextureShape& shape = expected.shape;
    const uint64_t payloadLength = file.size() - headerSize;
    const uint32_t headerCrc = expected.crc32;

    Texture texture;
    texture.width = shape.width;
    texture.height = shape.height;
    texture.channels = shape.channels;
    texture.texels.resize(size_t(payloadLength / 4));
    constexpr size_t kChunkTexels = size_t(1) << 16;
    std::vector<unsigned char> chunk(std::min(kChunkTexels, texture.texels.size()) * 4);
    for (size_t first = 0; first < texture.texels.size(); first += kChunkTexels) {
        const size_t count = std::min(kChunkTexels, texture.texels.size() - first);
        file.readAt(headerSize + uint64_t(first) * 4, chunk.data(), count * 4);
        littleEndianToTexels(chunk.data(), count, texture.texels.data() + first);
    }
    const uint32_t crc = texelCrc32(texture);
    if (crc != headerCrc)
        reject(path, "payload is corrupt (CRC32 " + hex32(crc) + ", expected " + hex32(headerCrc) + ")");
    return texture;
}

} // namespace city::detail
