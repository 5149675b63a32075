#include "exr_texture_file.h"

#include "city/error.h"
#include "file_io.h"

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfTestFile.h>

#include <exception>
#include <fstream>

namespace city::detail {

namespace {

constexpr const char* kChannelNames[4] = {"R", "G", "B", "A"};

// OpenEXR writes through this stream. OutputFile's destructor writes the line offset table and
// swallows any exception doing so, so the first failure is also remembered and rethrown afterwards.
class CheckedOStream : public Imf::OStream {
public:
    explicit CheckedOStream(OutputFile& file) : Imf::OStream(file.path().c_str()), file_(file) {}
    void write(const char c[], int n) override { guard([&] { file_.write(c, size_t(n)); }); }
    uint64_t tellp() override { return file_.position(); }
    void seekp(uint64_t pos) override { guard([&] { file_.seek(pos); }); }
    void rethrowFailure() const {
        if (failure_)
            std::rethrow_exception(failure_);
    }

private:
    template <class F> void guard(F&& f) {
        try {
            f();
        } catch (...) {
            if (!failure_)
                failure_ = std::current_exception();
            throw;
        }
    }
    OutputFile& file_;
    std::exception_ptr failure_;
};

Imf::FrameBuffer frameBufferFor(Texture& texture) {
    Imf::FrameBuffer frameBuffer;
    char* base = reinterpret_cast<char*>(texture.texels.data());
    const size_t xStride = size_t(texture.channels) * sizeof(uint32_t);
    const size_t yStride = xStride * texture.width;
    for (uint32_t c = 0; c < texture.channels; ++c)
        frameBuffer.insert(kChannelNames[c],
                           Imf::Slice(Imf::UINT, base + c * sizeof(uint32_t), xStride, yStride, 1, 1, 0.0));
    return frameBuffer;
}

[[noreturn]] void reject(const std::filesystem::path& path, const std::string& what) {
    throw Error(ExitCode::Input, path.string() + ": " + what);
}

// OpenEXR 3.1.5 allocates (and zero-fills) whatever size a header attribute declares before finding
// the file too short: a 500-byte file could make it allocate gigabytes (found by fuzz/fuzz_baked). And
// its attribute readers consume what their type implies, not the declared size, so a walk that merely
// skips declared sizes can fall out of step with it. So walk the single-part header the way OpenEXR
// does, accepting only the attribute types a citybake texture uses, each exactly as large as declared
// (chlist entries parsed), every value inside the file: for a header that passes, OpenEXR reads the
// same attributes at the same offsets and allocates no more than the file holds.
void checkHeaderLayout(const std::filesystem::path& path) {
    constexpr size_t kMaxHeader = 64 * 1024; // ours are well under 1 KiB
    std::ifstream in(path, std::ios::binary);
    std::string h(kMaxHeader, '\0');
    in.read(h.data(), std::streamsize(h.size()));
    h.resize(size_t(in.gcount()));
    const auto fail = [&](const std::string& what) { reject(path, "malformed OpenEXR header: " + what); };
    if (h.size() < 8) fail("shorter than 8 bytes");
    const size_t maxName = (uint8_t(h[5]) & 0x04) ? 255 : 31; // version flag 0x400: long names
    size_t p = 8;
    const auto readName = [&](const char* what) {
        const size_t end = h.find('\0', p);
        if (end == std::string::npos || end - p > maxName)
            fail(std::string(what) + " at byte " + std::to_string(p) + " is unterminated or too long");
        std::string name = h.substr(p, end - p);
        p = end + 1;
        return name;
    };
    const auto readInt = [&] {
        if (p + 4 > h.size()) fail("ends inside an attribute size");
        const uint32_t v = uint32_t(uint8_t(h[p])) | uint32_t(uint8_t(h[p + 1])) << 8 | uint32_t(uint8_t(h[p + 2])) << 16 |
                           uint32_t(uint8_t(h[p + 3])) << 24;
        p += 4;
        return int32_t(v);
    };
    for (int count = 0;; ++count) {
        if (count > 64) fail("more than 64 attributes");
        const std::string name = readName("an attribute name");
        if (name.empty()) return; // the end of the header
        const std::string type = readName("an attribute type");
        const int32_t size = readInt();
        const std::string shown = "attribute '" + name + "' (" + type + ", " + std::to_string(size) + " bytes)";
        if (size < 0 || size_t(size) > h.size() - p) fail(shown + " is larger than the file");
        const size_t end = p + size_t(size);
        static const std::pair<const char*, int32_t> kFixed[] = {
            {"compression", 1}, {"lineOrder", 1}, {"int", 4}, {"float", 4}, {"v2f", 8}, {"v2i", 8}, {"box2i", 16}};
        bool known = false;
        for (const auto& [fixedType, fixedSize] : kFixed)
            if (type == fixedType) {
                if (size != fixedSize) fail(shown + ": a " + type + " takes " + std::to_string(fixedSize) + " bytes");
                known = true;
            }
        if (type == "chlist") { // entries: name, then pixel type, pLinear + 3 reserved, x and y sampling
            known = true;
            for (int channels = 0;; ++channels) {
                if (channels > 16) fail(shown + ": more than 16 channels");
                if (readName("a channel name").empty()) break;
                p += 16;
                if (p > end) fail(shown + ": channel list longer than declared");
            }
            if (p != end) fail(shown + ": channel list shorter than declared");
        } else if (type == "string") {
            known = true;
        }
        if (!known) fail(shown + ": not an attribute type of a citybake texture");
        p = end;
    }
}

const char* compressionName(Imf::Compression c) {
    switch (c) {
    case Imf::NO_COMPRESSION: return "NONE";
    case Imf::RLE_COMPRESSION: return "RLE";
    case Imf::ZIPS_COMPRESSION: return "ZIPS";
    case Imf::ZIP_COMPRESSION: return "ZIP";
    case Imf::PIZ_COMPRESSION: return "PIZ";
    case Imf::PXR24_COMPRESSION: return "PXR24";
    case Imf::B44_COMPRESSION: return "B44";
    case Imf::B44A_COMPRESSION: return "B44A";
    case Imf::DWAA_COMPRESSION: return "DWAA";
    case Imf::DWAB_COMPRESSION: return "DWAB";
    default: return "unknown";
    }
}

// Everything checked before a single pixel is decoded (DESIGN "Input you cannot trust").
void checkHeader(const std::filesystem::path& path, const Imf::Header& header, const TextureFileInfo& expected) {
    const Imf::Compression compression = header.compression();
    if (compression != Imf::NO_COMPRESSION && compression != Imf::ZIP_COMPRESSION &&
        compression != Imf::ZIPS_COMPRESSION)
        reject(path, std::string("unsupported compression ") + compressionName(compression) +
                         " (only NONE, ZIP and ZIPS are read)");

    const auto* version = header.findTypedAttribute<Imf::IntAttribute>(kExrVersionAttribute);
    if (!version)
        reject(path, std::string("no ") + kExrVersionAttribute + " attribute: not a citybake texture");
    if (version->value() != CITY_FORMAT_VERSION)
        reject(path, "file v" + std::to_string(version->value()) + ", this program supports v" +
                         std::to_string(CITY_FORMAT_VERSION) + ": re-bake");
    const auto* texture = header.findTypedAttribute<Imf::StringAttribute>(kExrTextureAttribute);
    if (!texture || texture->value() != textureName(expected.kind))
        reject(path, std::string("holds texture '") + (texture ? texture->value() : std::string("?")) +
                         "', expected '" + textureName(expected.kind) + "'");
    const auto* bakeId = header.findTypedAttribute<Imf::StringAttribute>(kExrBakeIdAttribute);
    if (!bakeId)
        reject(path, std::string("no ") + kExrBakeIdAttribute + " attribute");
    if (bakeId->value() != hex64(expected.bakeId))
        reject(path, "belongs to another bake (bake id " + bakeId->value() + ", manifest says " +
                         hex64(expected.bakeId) + ")");

    const Imath::Box2i window = header.dataWindow();
    const Imath::Box2i wanted(Imath::V2i(0, 0),
                              Imath::V2i(int(expected.shape.width) - 1, int(expected.shape.height) - 1));
    if (window != wanted)
        reject(path, "data window (" + std::to_string(window.min.x) + "," + std::to_string(window.min.y) + ")-(" +
                         std::to_string(window.max.x) + "," + std::to_string(window.max.y) + "), expected (0,0)-(" +
                         std::to_string(wanted.max.x) + "," + std::to_string(wanted.max.y) + ")");

    // A requested channel that is absent would be silently zero-filled: insist on the exact set.
    uint32_t count = 0;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it, ++count) {
        const std::string name = it.name();
        bool known = false;
        for (uint32_t c = 0; c < expected.shape.channels; ++c)
            known = known || name == kChannelNames[c];
        if (!known)
            reject(path, "unexpected channel '" + name + "' (expected " + std::to_string(expected.shape.channels) +
                             " channels of R, G, B, A)");
        const Imf::Channel& channel = it.channel();
        if (channel.type != Imf::UINT || channel.xSampling != 1 || channel.ySampling != 1)
            reject(path, "channel '" + name + "' is not full-resolution UINT");
    }
    if (count != expected.shape.channels)
        reject(path, "has " + std::to_string(count) + " channels, manifest says " +
                         std::to_string(expected.shape.channels));
}

} // namespace

void writeExrTexture(const std::filesystem::path& path, const Texture& texture, const TextureFileInfo& info,
                     ExrCompression compression) {
    OutputFile file = OutputFile::create(path);
    CheckedOStream stream(file);
    try {
        Imf::Header header(int(texture.width), int(texture.height));
        header.compression() = compression == ExrCompression::Zip ? Imf::ZIP_COMPRESSION : Imf::NO_COMPRESSION;
        // zlib level 1: deflate at the default level 6 was 55% of writing a city in both formats, for
        // files only a little smaller. Fixed, so equal input still gives equal bytes.
        header.zipCompressionLevel() = kExrZipLevel;
        for (uint32_t c = 0; c < texture.channels; ++c)
            header.channels().insert(kChannelNames[c], Imf::Channel(Imf::UINT));
        header.insert(kExrVersionAttribute, Imf::IntAttribute(CITY_FORMAT_VERSION));
        header.insert(kExrBakeIdAttribute, Imf::StringAttribute(hex64(info.bakeId)));
        header.insert(kExrTextureAttribute, Imf::StringAttribute(textureName(info.kind)));
        // No other attributes: in particular no capDate/owner, so equal input gives equal bytes.
        {
            Imf::OutputFile out(stream, header);
            Texture& mutableView = const_cast<Texture&>(texture); // FrameBuffer takes char*; only read
            out.setFrameBuffer(frameBufferFor(mutableView));
            out.writePixels(int(texture.height));
        } // the destructor writes the line offset table
        stream.rethrowFailure();
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        stream.rethrowFailure(); // a failed write surfaces as OpenEXR's exception; report ours
        throw Error(ExitCode::Output, path.string() + ": " + e.what());
    }
    file.syncAndClose();
}

Texture readExrTexture(const std::filesystem::path& path, const TextureFileInfo& expected) {
    { const InputFile exists(path); } // NoInput with strerror for a missing or unreadable file

    Texture texture;
    try {
        bool tiled = false, deep = false, multiPart = false;
        if (!Imf::isOpenExrFile(path.c_str(), tiled, deep, multiPart))
            reject(path, "not an OpenEXR file");
        if (tiled || deep || multiPart)
            reject(path, std::string("is a ") + (multiPart ? "multi-part" : deep ? "deep" : "tiled") +
                             " OpenEXR file; only flat single-part scanline files are read");
        checkHeaderLayout(path);
        Imf::Header::setMaxImageSize(int(kMaxTextureSide), int(kMaxTextureSide));
        Imf::Header::setMaxTileSize(int(kMaxTextureSide), int(kMaxTextureSide));

        Imf::InputFile in(path.c_str());
        checkHeader(path, in.header(), expected);

        texture.width = expected.shape.width;
        texture.height = expected.shape.height;
        texture.channels = expected.shape.channels;
        texture.texels.assign(size_t(texture.width) * texture.height * texture.channels, 0);
        in.setFrameBuffer(frameBufferFor(texture));
        in.readPixels(0, int(texture.height) - 1);
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) { // Iex::BaseExc and std::bad_alloc alike
        reject(path, e.what());
    }

    const uint32_t crc = texelCrc32(texture);
    if (crc != expected.crc32)
        reject(path, "pixels are corrupt (CRC32 " + hex32(crc) + ", manifest says " + hex32(expected.crc32) + ")");
    return texture;
}

} // namespace city::detail
