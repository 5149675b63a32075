#include "compact_storage.h"

#include "city/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

namespace city::detail {

namespace {

constexpr uint32_t kMaxStep = 0xFFFF;

struct Lattice {
    float base = 0;
    int32_t stepLog2 = 0;
    float step() const { return std::ldexp(1.0f, stepLog2); }
    // Exact: q * step is exact, and (see latticeOf) base + q * step is a float for every step used.
    float height(uint32_t q) const { return base + float(q) * step(); }
};

// The 16-bit lattice for `terrain`'s heights: step 0 at the lowest, steps the smallest power of two that
// spans the range in 65535 steps and is no finer than the float spacing at the largest height (so that
// every lattice point near a height is itself a float). None for a height that is not finite.
std::optional<Lattice> latticeOf(const Texture& terrain) {
    if (terrain.texels.empty())
        return std::nullopt;
    float lo = std::numeric_limits<float>::infinity(), hi = -lo, largest = 0;
    for (uint32_t bits : terrain.texels) {
        const float h = bitsFloat(bits);
        if (!std::isfinite(h))
            return std::nullopt;
        lo = std::min(lo, h);
        hi = std::max(hi, h);
        largest = std::max(largest, std::fabs(h));
    }
    int32_t k = kMinTerrainStepLog2;
    if (largest > 0)
        k = std::max(k, int32_t(std::ilogb(largest)) - (std::numeric_limits<float>::digits - 1));
    while (double(kMaxStep) * std::ldexp(1.0, k) < double(hi) - double(lo))
        ++k;
    if (k > kMaxTerrainStepLog2)
        return std::nullopt;
    return Lattice{lo, k};
}

uint32_t nearestStep(const Lattice& lattice, float h) {
    const double q = std::nearbyint((double(h) - double(lattice.base)) / double(lattice.step()));
    return uint32_t(std::clamp(q, 0.0, double(kMaxStep)));
}

// The terrain in 16-bit steps, or nothing where some height is not exactly on the lattice.
std::optional<Texture> packSteps(const Texture& terrain, const Lattice& lattice) {
    Texture out{(terrain.width + 1) / 2, terrain.height, 1, {}};
    out.texels.assign(size_t(out.width) * out.height, 0u);
    for (uint32_t j = 0; j < terrain.height; ++j)
        for (uint32_t i = 0; i < terrain.width; ++i) {
            const uint32_t bits = terrain.at(i, j, 0);
            const uint32_t q = nearestStep(lattice, bitsFloat(bits));
            if (floatBits(lattice.height(q)) != bits)
                return std::nullopt;
            out.texels[size_t(j) * out.width + i / 2] |= q << (16 * (i % 2));
        }
    return out;
}

struct VertexKey {
    uint32_t x, y, z;
    bool operator==(const VertexKey&) const = default;
};
struct VertexHash {
    size_t operator()(const VertexKey& k) const {
        uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
        h ^= (h >> 29) + k.y * 0xBF58476D1CE4E5B9ull;
        h ^= (h >> 31) + k.z * 0x94D049BB133111EBull;
        return size_t(h ^ (h >> 32));
    }
};

} // namespace

const Texture& StoredTextures::of(const BakedCity& city, TextureKind kind) const {
    if (kind == TextureKind::Terrain)
        return terrain;
    if (kind == TextureKind::Roofs)
        return roofs;
    return textureOf(city, kind);
}

StoredTextures storeTextures(const BakedCity& city) {
    StoredTextures out;
    const std::optional<Lattice> lattice = latticeOf(city.terrain);
    std::optional<Texture> steps = lattice ? packSteps(city.terrain, *lattice) : std::nullopt;
    if (steps) {
        out.storage.terrainEncoding = TerrainEncoding::Steps16;
        out.storage.terrainBase = lattice->base;
        out.storage.terrainStepLog2 = lattice->stepLog2;
        out.terrain = std::move(*steps);
    } else {
        out.terrain = city.terrain;
    }

    // Roofs: each polygon (v6) as its corner count and its corners, each by its index in a table of the
    // distinct corners, in the order first met; a fan's triangles are its first corner and two neighbours.
    const uint64_t count = city.manifest.roofCount;
    std::unordered_map<VertexKey, uint32_t, VertexHash> index;
    index.reserve(size_t(count) * 3 / 2);
    std::vector<uint32_t> polygons, runs, vertices; // runs: (building, triangles) for each run of one building
    polygons.reserve(size_t(count) * 2);
    const auto corner = [&](float x, float y, float z) {
        const VertexKey key{floatBits(x), floatBits(y), floatBits(z)};
        const auto [it, added] = index.try_emplace(key, uint32_t(vertices.size() / 3));
        if (added)
            vertices.insert(vertices.end(), {key.x, key.y, key.z});
        polygons.push_back(it->second);
    };
    uint64_t polygonCount = 0;
    for (uint64_t r = 0; r < count;) {
        const RoofTriangle head = readRoof(city.roofs, uint32_t(r));
        const uint64_t end = std::min(count, r + 1 + head.fan); // validated: the fan fits
        polygons.push_back(uint32_t(end - r + 2));
        ++polygonCount;
        corner(head.ax, head.ay, head.az);
        corner(head.bx, head.by, head.bz);
        for (uint64_t k = r; k < end; ++k) {
            const RoofTriangle t = k == r ? head : readRoof(city.roofs, uint32_t(k));
            corner(t.cx, t.cy, t.cz);
            if (runs.empty() || runs[runs.size() - 2] != t.building)
                runs.insert(runs.end(), {t.building, 0u});
            ++runs.back();
        }
        r = end;
    }
    out.storage.roofVertices = vertices.size() / 3;
    out.storage.roofRuns = runs.size() / 2;
    out.storage.roofPolygons = polygonCount;
    const TextureShape shape = storedShape(city.manifest, out.storage, TextureKind::Roofs); // zero past the words
    out.roofs = {shape.width, shape.height, shape.channels,
                 std::vector<uint32_t>(size_t(shape.width) * shape.height * shape.channels, 0u)};
    auto at = out.roofs.texels.begin();
    for (const std::vector<uint32_t>* part : {&polygons, &runs, &vertices})
        at = std::copy(part->begin(), part->end(), at);
    return out;
}

Texture terrainFromStorage(const Texture& stored, const Manifest& manifest, const StorageRecord& storage,
                           const std::string& path) {
    if (storage.terrainEncoding == TerrainEncoding::Float32)
        return stored;
    const Lattice lattice{storage.terrainBase, storage.terrainStepLog2};
    const uint32_t nx = manifest.terrain.samplesX, nz = manifest.terrain.samplesZ;
    Texture out{nx, nz, 1, std::vector<uint32_t>(size_t(nx) * nz)};
    for (uint32_t j = 0; j < nz; ++j) {
        for (uint32_t i = 0; i < nx; ++i)
            out.texels[size_t(j) * nx + i] = floatBits(lattice.height((stored.at(i / 2, j, 0) >> (16 * (i % 2))) & 0xFFFF));
        if (nx % 2 == 1 && stored.at(nx / 2, j, 0) >> 16 != 0)
            throw Error(ExitCode::Input, path + ": terrain row " + std::to_string(j) +
                                             " has a step past its last sample (the padding must be zero)");
    }
    return out;
}

Texture roofsFromStorage(const Texture& stored, const Manifest& manifest, const StorageRecord& storage,
                         const std::string& path) {
    const uint64_t count = manifest.roofCount, vertices = storage.roofVertices, runs = storage.roofRuns;
    const uint64_t polygons = storage.roofPolygons;
    const uint64_t words = storedRoofWords(count, runs, polygons, vertices);
    const std::vector<uint32_t>& w = stored.texels;
    for (size_t k = size_t(words); k < w.size(); ++k)
        if (w[k] != 0)
            throw Error(ExitCode::Input, path + ": word " + std::to_string(k) + " is past the " +
                                             std::to_string(count) + " roof triangles, " + std::to_string(runs) +
                                             " building runs, " + std::to_string(polygons) + " polygons and " +
                                             std::to_string(vertices) +
                                             " vertices but is not zero");
    // The polygons: corner counts and corners, their fans covering the triangles exactly.
    const uint64_t polygonWords = count + 3 * polygons;
    std::vector<RoofTriangle> roofs(static_cast<size_t>(count));
    const uint32_t* table = w.data() + polygonWords + 2 * runs;
    const auto at = [&](uint64_t triangle, uint32_t vertex, float& x, float& y, float& z) {
        if (vertex >= vertices)
            throw Error(ExitCode::Input, path + ": roof triangle " + std::to_string(triangle) + " names vertex " +
                                             std::to_string(vertex) + ", the table has " + std::to_string(vertices));
        x = bitsFloat(table[3 * size_t(vertex)]);
        y = bitsFloat(table[3 * size_t(vertex) + 1]);
        z = bitsFloat(table[3 * size_t(vertex) + 2]);
    };
    uint64_t pos = 0, triangle = 0;
    for (uint64_t k = 0; k < polygons; ++k) {
        const uint32_t corners = pos < polygonWords ? w[size_t(pos)] : 0u;
        if (corners < 3 || corners > CITY_MAX_ROOF_FAN + 3 || corners - 2 > count - triangle ||
            pos + 1 + corners > polygonWords)
            throw Error(ExitCode::Input, path + ": roof polygon " + std::to_string(k) + " has " +
                                             std::to_string(corners) + " corners (3 to " +
                                             std::to_string(CITY_MAX_ROOF_FAN + 3) + "), " +
                                             std::to_string(count - triangle) + " of " + std::to_string(count) +
                                             " triangles are left");
        const uint32_t* c = w.data() + pos + 1;
        for (uint32_t f = 0; f + 2 < corners; ++f) {
            RoofTriangle& t = roofs[size_t(triangle + f)];
            at(triangle + f, c[0], t.ax, t.ay, t.az);
            at(triangle + f, c[f + 1], t.bx, t.by, t.bz);
            at(triangle + f, c[f + 2], t.cx, t.cy, t.cz);
            t.fan = f == 0 ? corners - 3 : 0u;
        }
        triangle += corners - 2;
        pos += 1 + corners;
    }
    if (triangle != count || pos != polygonWords)
        throw Error(ExitCode::Input, path + ": the roof polygons hold " + std::to_string(triangle) + " of the " +
                                         std::to_string(count) + " roof triangles");
    // The building of every triangle, from the runs; they must cover the triangles exactly.
    const uint32_t* run = w.data() + polygonWords;
    uint64_t covered = 0;
    for (uint64_t k = 0; k < runs; ++k) {
        const uint32_t length = run[2 * k + 1];
        if (length == 0 || length > count - covered)
            throw Error(ExitCode::Input, path + ": building run " + std::to_string(k) + " holds " +
                                             std::to_string(length) + " triangles, " + std::to_string(count - covered) +
                                             " are left of " + std::to_string(count));
        for (uint64_t r = covered; r < covered + length; ++r)
            roofs[size_t(r)].building = run[2 * k];
        covered += length;
    }
    if (covered != count)
        throw Error(ExitCode::Input, path + ": the building runs hold " + std::to_string(covered) + " of the " +
                                         std::to_string(count) + " roof triangles");
    const auto size = roofTextureSize(count);
    Texture out{size[0], size[1], 4, std::vector<uint32_t>(size_t(size[0]) * size[1] * 4, 0u)};
    setRoofPolygonTops(roofs);
    for (uint64_t r = 0; r < count; ++r)
        writeRoof(out, uint32_t(r), roofs[size_t(r)]);
    return out;
}

} // namespace city::detail

namespace city {

StoredSizes storedSizes(const BakedCity& city) {
    const detail::StoredTextures stored = detail::storeTextures(city);
    StoredSizes sizes;
    sizes.grid = city.grid.bytes();
    sizes.lists = city.lists.bytes();
    sizes.segments = city.segments.bytes();
    sizes.terrain = stored.terrain.bytes();
    sizes.roofs = stored.roofs.bytes();
    sizes.terrainInSteps = stored.storage.terrainEncoding == detail::TerrainEncoding::Steps16;
    sizes.terrainStep = sizes.terrainInSteps ? std::ldexp(1.0, stored.storage.terrainStepLog2) : 0.0;
    sizes.roofVertices = stored.storage.roofVertices;
    return sizes;
}

double snapTerrainToStorageSteps(Texture& terrain) {
    const std::vector<uint32_t> original = terrain.texels;
    // Snapping can move the highest sample across a power of two and so coarsen the lattice the snapped
    // heights get; a second round then lands on that one. The first round decides for nearly every input.
    for (int round = 0; round < 3; ++round) {
        const std::optional<detail::Lattice> lattice = detail::latticeOf(terrain);
        if (!lattice)
            return 0;
        if (detail::packSteps(terrain, *lattice))
            break;
        for (uint32_t& bits : terrain.texels)
            bits = floatBits(lattice->height(detail::nearestStep(*lattice, bitsFloat(bits))));
    }
    double change = 0;
    for (size_t k = 0; k < original.size(); ++k)
        change = std::max(change, std::fabs(double(bitsFloat(terrain.texels[k])) - double(bitsFloat(original[k]))));
    return change;
}

} // namespace city
