#include "manifest_json.h"

#include "city/error.h"

#include <cfloat>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace city::detail {

namespace {

using ordered = nlohmann::ordered_json;
using json = nlohmann::json;

constexpr const char* kFloat32 = "float32";
constexpr const char* kSteps16 = "steps16";

const char* layoutText(TextureKind kind) {
    switch (kind) {
    case TextureKind::Grid:
        return "RG32UI, cellsX x cellsZ; R = count << 24 | first list entry, G = float bits of the "
               "cell's highest wall top or roof point (gpu_layout.h)";
    case TextureKind::Lists:
        return "R32UI, entry k at (k % width, k / width); each a segment id below 2^24, or 2^31 | a roof "
               "triangle id (gpu_layout.h)";
    case TextureKind::Segments:
        return "RGBA32UI, 3 texels a segment: float bits (x0,z0,x1,z1), (ymin,ymax,sRepeat,tRepeat), "
               "(layer, flags, 0, 0) (gpu_layout.h)";
    case TextureKind::Terrain:
        return "R32UI, as terrain.storage says: float bits of the ground height at terrain.origin + (i, j) * "
               "terrain.cellSize (float32), or two 16-bit steps q a texel, height base + q * 2^stepLog2 "
               "(steps16); bilinear between samples, clamped outside (FORMAT.md, gpu_layout.h)";
    case TextureKind::Roofs:
        return "RGBA32UI word stream: 3 words a roof triangle (vertex indices a, b, c), 2 a building run "
               "(building, triangles), 3 a vertex (float bits x, y, z); read back into gpu_layout.h's roofs "
               "(FORMAT.md)";
    }
    return "";
}

ordered floats(const float* v, int n) {
    ordered a = ordered::array();
    for (int i = 0; i < n; ++i)
        a.push_back(double(v[i]));
    return a;
}

// --- reading: every value fetched through one of these, so every message names its key ---

struct Reader {
    const std::filesystem::path& path;

    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        throw Error(ExitCode::Input, path.string() + ": " + key + ": " + what);
    }
    const json& at(const json& object, const std::string& parentKey, const char* key) const {
        const std::string full = parentKey.empty() ? key : parentKey + "." + key;
        if (!object.is_object())
            fail(parentKey.empty() ? "(top level)" : parentKey, "must be a JSON object");
        const auto it = object.find(key);
        if (it == object.end())
            fail(full, "missing");
        return *it;
    }
    uint64_t u64(const json& v, const std::string& key, uint64_t max) const {
        if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<int64_t>() >= 0))
            fail(key, "must be a non-negative integer (" + v.dump() + ")");
        const uint64_t x = v.get<uint64_t>();
        if (x > max)
            fail(key, "too large (" + std::to_string(x) + ", at most " + std::to_string(max) + ")");
        return x;
    }
    uint32_t u32(const json& v, const std::string& key, uint64_t max = std::numeric_limits<uint32_t>::max()) const {
        return uint32_t(u64(v, key, max));
    }
    double f64(const json& v, const std::string& key) const {
        if (!v.is_number())
            fail(key, "must be a number (" + v.dump() + ")");
        const double x = v.get<double>();
        if (!std::isfinite(x))
            fail(key, "must be finite");
        return x;
    }
    float f32(const json& v, const std::string& key) const {
        const double x = f64(v, key);
        if (std::fabs(x) > double(FLT_MAX))
            fail(key, "out of float range (" + v.dump() + ")");
        return float(x);
    }
    std::string str(const json& v, const std::string& key) const {
        if (!v.is_string())
            fail(key, "must be a string (" + v.dump() + ")");
        return v.get<std::string>();
    }
    const json& array(const json& v, const std::string& key, size_t size) const {
        if (!v.is_array() || v.size() != size)
            fail(key, "must be an array of " + std::to_string(size) + " numbers");
        return v;
    }
};

} // namespace

std::string manifestToJson(const ManifestFile& file) {
    const Manifest& m = file.manifest;
    // Keys sorted (nlohmann::json, not ordered_json), as the reader returns them: rewriting a city that
    // was read gives the same bytes.
    ordered options = ordered::object();
    if (!m.bakeOptions.empty()) {
        json parsed;
        try {
            parsed = json::parse(m.bakeOptions);
        } catch (const nlohmann::json::exception& e) {
            throw Error(ExitCode::Runtime, std::string("bake options are not valid JSON: ") + e.what());
        }
        if (!parsed.is_object())
            throw Error(ExitCode::Runtime, "bake options must be a JSON object: " + m.bakeOptions);
        options = ordered::parse(parsed.dump());
    }

    ordered j;
    j["format"] = kManifestFormatName;
    j["formatVersion"] = m.formatVersion;
    j["bakeId"] = hex64(file.bakeId);
    j["origin"] = {m.origin[0], m.origin[1], m.origin[2]};
    j["grid"] = {{"originX", double(m.grid.originX)},
                 {"originZ", double(m.grid.originZ)},
                 {"cellSize", double(m.grid.cellSize)},
                 {"cellsX", m.grid.cellsX},
                 {"cellsZ", m.grid.cellsZ}};
    j["groundHeight"] = double(m.groundHeight);
    j["terrain"] = {{"originX", double(m.terrain.originX)},
                    {"originZ", double(m.terrain.originZ)},
                    {"cellSize", double(m.terrain.cellSize)},
                    {"samplesX", m.terrain.samplesX},
                    {"samplesZ", m.terrain.samplesZ}};
    if (file.storage.terrainEncoding == TerrainEncoding::Steps16)
        j["terrain"]["storage"] = {{"encoding", kSteps16},
                                   {"base", double(file.storage.terrainBase)},
                                   {"stepLog2", file.storage.terrainStepLog2}};
    else
        j["terrain"]["storage"] = {{"encoding", kFloat32}};
    j["tallestWall"] = double(m.tallestWall);
    j["sceneBounds"] = {{"min", floats(m.sceneMin, 3)}, {"max", floats(m.sceneMax, 3)}};
    j["counts"] = {{"segments", m.segmentCount},
                   {"roofs", m.roofCount},
                   {"roofVertices", file.storage.roofVertices},
                   {"roofBuildingRuns", file.storage.roofRuns},
                   {"roofPolygons", file.storage.roofPolygons},
                   {"listEntries", m.listEntryCount},
                   {"maxSegmentsPerCell", m.maxSegmentsPerCell}};
    ordered textures = ordered::object();
    for (TextureKind kind : kAllTextures) {
        const TextureRecord& r = file.textures[size_t(kind)];
        ordered files = ordered::object();
        if (r.hasExr)
            files["exr"] = textureFileName(kind, TextureFileFormat::Exr);
        if (r.hasBinary)
            files["binary"] = textureFileName(kind, TextureFileFormat::Binary);
        textures[textureName(kind)] = {{"files", files},
                                       {"width", r.shape.width},
                                       {"height", r.shape.height},
                                       {"channels", r.shape.channels},
                                       {"channelType", "uint32"},
                                       {"layout", layoutText(kind)},
                                       {"crc32", hex32(r.crc32)}};
    }
    j["textures"] = textures;
    j["buildings"] = {{"file", kBuildingsFileName},
                      {"count", file.buildings.count},
                      {"crc32", hex32(file.buildings.crc32)}};
    j["provenance"] = {{"inputName", m.inputName},
                       {"inputHash", m.inputHash},
                       {"bakeOptions", options},
                       {"bakerVersion", m.bakerVersion}};
    // Invalid UTF-8 (a file name, say) is replaced rather than refused: provenance is informative.
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

ManifestFile parseManifest(const std::string& text, const std::filesystem::path& path) {
    json j;
    try {
        j = json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw Error(ExitCode::Input, path.string() + ": not valid JSON (" + e.what() + ")");
    }
    const Reader r{path};
    if (!j.is_object())
        r.fail("(top level)", "must be a JSON object");
    if (r.str(r.at(j, "", "format"), "format") != kManifestFormatName)
        r.fail("format", "is not \"" + std::string(kManifestFormatName) + "\"");
    const uint64_t version = r.u64(r.at(j, "", "formatVersion"), "formatVersion",
                                   std::numeric_limits<uint64_t>::max());
    if (version != CITY_FORMAT_VERSION)
        throw Error(ExitCode::Input, path.string() + ": file v" + std::to_string(version) +
                                         ", this program supports v" + std::to_string(CITY_FORMAT_VERSION) +
                                         ": re-bake");

    ManifestFile file;
    Manifest& m = file.manifest;
    m.formatVersion = uint32_t(version);
    m.bakeId = r.str(r.at(j, "", "bakeId"), "bakeId");
    if (!parseHex64(m.bakeId, file.bakeId))
        r.fail("bakeId", "must be 16 lower-case hex digits (" + m.bakeId + ")");

    const json& origin = r.array(r.at(j, "", "origin"), "origin", 3);
    for (size_t i = 0; i < 3; ++i)
        m.origin[i] = r.f64(origin[i], "origin[" + std::to_string(i) + "]");

    const json& grid = r.at(j, "", "grid");
    m.grid.originX = r.f32(r.at(grid, "grid", "originX"), "grid.originX");
    m.grid.originZ = r.f32(r.at(grid, "grid", "originZ"), "grid.originZ");
    m.grid.cellSize = r.f32(r.at(grid, "grid", "cellSize"), "grid.cellSize");
    m.grid.cellsX = r.u32(r.at(grid, "grid", "cellsX"), "grid.cellsX", kMaxTextureSide);
    m.grid.cellsZ = r.u32(r.at(grid, "grid", "cellsZ"), "grid.cellsZ", kMaxTextureSide);

    m.groundHeight = r.f32(r.at(j, "", "groundHeight"), "groundHeight");
    const json& terrain = r.at(j, "", "terrain");
    m.terrain.originX = r.f32(r.at(terrain, "terrain", "originX"), "terrain.originX");
    m.terrain.originZ = r.f32(r.at(terrain, "terrain", "originZ"), "terrain.originZ");
    m.terrain.cellSize = r.f32(r.at(terrain, "terrain", "cellSize"), "terrain.cellSize");
    if (!(m.terrain.cellSize > 0))
        r.fail("terrain.cellSize", "must be positive (" + terrain["cellSize"].dump() + ")");
    m.terrain.samplesX = r.u32(r.at(terrain, "terrain", "samplesX"), "terrain.samplesX", kMaxTextureSide);
    m.terrain.samplesZ = r.u32(r.at(terrain, "terrain", "samplesZ"), "terrain.samplesZ", kMaxTextureSide);
    if (m.terrain.samplesX < 1 || m.terrain.samplesZ < 1)
        r.fail("terrain", "needs at least 1x1 samples");
    const json& storage = r.at(terrain, "terrain", "storage");
    const std::string encoding = r.str(r.at(storage, "terrain.storage", "encoding"), "terrain.storage.encoding");
    if (encoding == kSteps16) {
        file.storage.terrainEncoding = TerrainEncoding::Steps16;
        file.storage.terrainBase = r.f32(r.at(storage, "terrain.storage", "base"), "terrain.storage.base");
        const json& step = r.at(storage, "terrain.storage", "stepLog2");
        if (!step.is_number_integer() || step.get<int64_t>() < kMinTerrainStepLog2 ||
            step.get<int64_t>() > kMaxTerrainStepLog2)
            r.fail("terrain.storage.stepLog2", "must be an integer in [" + std::to_string(kMinTerrainStepLog2) + ", " +
                                                   std::to_string(kMaxTerrainStepLog2) + "] (" + step.dump() + ")");
        file.storage.terrainStepLog2 = int32_t(step.get<int64_t>());
    } else if (encoding != kFloat32) {
        r.fail("terrain.storage.encoding", "must be \"" + std::string(kFloat32) + "\" or \"" + kSteps16 + "\" (\"" +
                                               encoding + "\")");
    }
    m.tallestWall = r.f32(r.at(j, "", "tallestWall"), "tallestWall");
    const json& bounds = r.at(j, "", "sceneBounds");
    const json& bmin = r.array(r.at(bounds, "sceneBounds", "min"), "sceneBounds.min", 3);
    const json& bmax = r.array(r.at(bounds, "sceneBounds", "max"), "sceneBounds.max", 3);
    for (size_t i = 0; i < 3; ++i) {
        m.sceneMin[i] = r.f32(bmin[i], "sceneBounds.min[" + std::to_string(i) + "]");
        m.sceneMax[i] = r.f32(bmax[i], "sceneBounds.max[" + std::to_string(i) + "]");
    }

    const json& counts = r.at(j, "", "counts");
    m.segmentCount = r.u64(r.at(counts, "counts", "segments"), "counts.segments", CITY_MAX_SEGMENTS);
    m.roofCount = r.u64(r.at(counts, "counts", "roofs"), "counts.roofs", CITY_MAX_ROOFS);
    file.storage.roofVertices =
        r.u64(r.at(counts, "counts", "roofVertices"), "counts.roofVertices", 3 * m.roofCount);
    file.storage.roofRuns = r.u64(r.at(counts, "counts", "roofBuildingRuns"), "counts.roofBuildingRuns", m.roofCount);
    file.storage.roofPolygons = r.u64(r.at(counts, "counts", "roofPolygons"), "counts.roofPolygons", m.roofCount);
    m.listEntryCount = r.u64(r.at(counts, "counts", "listEntries"), "counts.listEntries", CITY_MAX_LIST_ENTRIES);
    m.maxSegmentsPerCell = r.u32(r.at(counts, "counts", "maxSegmentsPerCell"), "counts.maxSegmentsPerCell",
                                 CITY_MAX_LIST_ENTRIES);

    const json& textures = r.at(j, "", "textures");
    for (TextureKind kind : kAllTextures) {
        const std::string key = std::string("textures.") + textureName(kind);
        const json& t = r.at(textures, "textures", textureName(kind));
        TextureRecord& record = file.textures[size_t(kind)];
        record.shape.width = r.u32(r.at(t, key, "width"), key + ".width", kMaxTextureSide);
        record.shape.height = r.u32(r.at(t, key, "height"), key + ".height", kMaxTextureSide);
        record.shape.channels = r.u32(r.at(t, key, "channels"), key + ".channels", 4);
        const TextureShape wanted = storedShape(m, file.storage, kind);
        if (record.shape != wanted)
            r.fail(key, "size " + describe(record.shape) + " does not match the counts, which need " +
                            describe(wanted));
        if (r.str(r.at(t, key, "channelType"), key + ".channelType") != "uint32")
            r.fail(key + ".channelType", "must be \"uint32\"");
        const std::string crc = r.str(r.at(t, key, "crc32"), key + ".crc32");
        if (!parseHex32(crc, record.crc32))
            r.fail(key + ".crc32", "must be 8 lower-case hex digits (" + crc + ")");
        const json& files = r.at(t, key, "files");
        if (!files.is_object())
            r.fail(key + ".files", "must be a JSON object");
        // Only the canonical names are accepted: a manifest cannot point outside its folder.
        for (const auto& [name, format] :
             {std::pair{"exr", TextureFileFormat::Exr}, std::pair{"binary", TextureFileFormat::Binary}}) {
            if (!files.contains(name))
                continue;
            if (r.str(files[name], key + ".files." + name) != textureFileName(kind, format))
                r.fail(key + ".files." + name, "must be \"" + textureFileName(kind, format) + "\"");
            (format == TextureFileFormat::Exr ? record.hasExr : record.hasBinary) = true;
        }
        if (!record.hasExr && !record.hasBinary)
            r.fail(key + ".files", "lists no file");
    }

    // v3: the building table (only the canonical name, as for the textures).
    const json& buildings = r.at(j, "", "buildings");
    if (r.str(r.at(buildings, "buildings", "file"), "buildings.file") != kBuildingsFileName)
        r.fail("buildings.file", "must be \"" + std::string(kBuildingsFileName) + "\"");
    file.buildings.count = r.u64(r.at(buildings, "buildings", "count"), "buildings.count",
                                 std::numeric_limits<uint32_t>::max());
    const std::string buildingsCrc = r.str(r.at(buildings, "buildings", "crc32"), "buildings.crc32");
    if (!parseHex32(buildingsCrc, file.buildings.crc32))
        r.fail("buildings.crc32", "must be 8 lower-case hex digits (" + buildingsCrc + ")");

    const json& provenance = r.at(j, "", "provenance");
    m.inputName = r.str(r.at(provenance, "provenance", "inputName"), "provenance.inputName");
    m.inputHash = r.str(r.at(provenance, "provenance", "inputHash"), "provenance.inputHash");
    const json& options = r.at(provenance, "provenance", "bakeOptions");
    if (!options.is_object())
        r.fail("provenance.bakeOptions", "must be a JSON object");
    m.bakeOptions = options.dump();
    m.bakerVersion = r.str(r.at(provenance, "provenance", "bakerVersion"), "provenance.bakerVersion");
    return file;
}

} // namespace city::detail
