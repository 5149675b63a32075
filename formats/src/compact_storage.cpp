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

    // Roofs: each corner by its index in a table of the distinct corners, in the order first met.
    const uint64_t count = city.manifest.roofCount;
    std::unordered_map<VertexKey, uint32_t, VertexHash> index;
    index.reserve(size_t(count) * 3 / 2);
    std::vector<uint32_t> triangles, runs, vertices; // runs: (building, triangles) for each run of one building
    triangles.reserve(size_t(count) * 3);
    for (uint64_t r = 0; r < count; ++r) {
        const RoofTriangle t = readRoof(city.roofs, uint32_t(r));
        if (t.flags != 0)
            throw Error(ExitCode::Runtime, "roof triangle " + std::to_string(r) + ": flags " +
                                               std::to_string(t.flags) + " are not stored (none are defined)");
        const float corners[3][3] = {{t.ax, t.ay, t.az}, {t.bx, t.by, t.bz}, {t.cx, t.cy, t.cz}};
        for (const auto& c : corners) {
            const VertexKey key{floatBits(c[0]), floatBits(c[1]), floatBits(c[2])};
            const auto [it, added] = index.try_emplace(key, uint32_t(vertices.size() / 3));
            if (added)
                vertices.insert(vertices.end(), {key.x, key.y, key.z});
            triangles.push_back(it->second);
        }
        if (runs.empty() || runs[runs.size() - 2] != t.building)
            runs.insert(runs.end(), {t.building, 0u});
        ++runs.back();
    }
    out.storage.roofVertices = vertices.size() / 3;
    out.storage.roofRuns = runs.size() / 2;
    const TextureShape shape = storedShape(city.manifest, out.storage, TextureKind::Roofs); // zero past the words
    out.roofs = {shape.width, shape.height, shape.channels,
                 std::vector<uint32_t>(size_t(shape.width) * shape.height * shape.channels, 0u)};
    auto at = out.roofs.texels.begin();
    for (const std::vector<uint32_t>* part : {&triangles, &runs, &vertices})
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
    const uint64_t words = storedRoofWords(count, runs, vertices);
    const std::vector<uint32_t>& w = stored.texels;
    for (size_t k = size_t(words); k < w.size(); ++k)
        if (w[k] != 0)
            throw Error(ExitCode::Input, path + ": word " + std::to_string(k) + " is past the " +
                                             std::to_string(count) + " roof triangles, " + std::to_string(runs) +
                                             " building runs and " + std::to_string(vertices) +
                                             " vertices but is not zero");
    // The building of every triangle, from the runs; they must cover the triangles exactly.
    std::vector<uint32_t> building(static_cast<size_t>(count));
    const uint32_t* run = w.data() + 3 * count;
    uint64_t covered = 0;
    for (uint64_t k = 0; k < runs; ++k) {
        const uint32_t length = run[2 * k + 1];
        if (length == 0 || length > count - covered)
            throw Error(ExitCode::Input, path + ": building run " + std::to_string(k) + " holds " +
                                             std::to_string(length) + " triangles, " + std::to_string(count - covered) +
                                             " are left of " + std::to_string(count));
        std::fill_n(building.begin() + ptrdiff_t(covered), length, run[2 * k]);
        covered += length;
    }
    if (covered != count)
        throw Error(ExitCode::Input, path + ": the building runs hold " + std::to_string(covered) + " of the " +
                                         std::to_string(count) + " roof triangles");
    const auto size = roofTextureSize(count);
    Texture out{size[0], size[1], 4, std::vector<uint32_t>(size_t(size[0]) * size[1] * 4, 0u)};
    const uint32_t* table = w.data() + 3 * count + 2 * runs;
    for (uint64_t r = 0; r < count; ++r) {
        const uint32_t* t = w.data() + 3 * r;
        float corners[9];
        for (int c = 0; c < 3; ++c) {
            if (t[c] >= vertices)
                throw Error(ExitCode::Input, path + ": roof triangle " + std::to_string(r) + " corner " +
                                                 std::to_string(c) + " names vertex " + std::to_string(t[c]) +
                                                 ", the table has " + std::to_string(vertices));
            for (int a = 0; a < 3; ++a)
                corners[3 * c + a] = bitsFloat(table[3 * size_t(t[c]) + size_t(a)]);
        }
        RoofTriangle roof;
        roof.ax = corners[0], roof.ay = corners[1], roof.az = corners[2];
        roof.bx = corners[3], roof.by = corners[4], roof.bz = corners[5];
        roof.cx = corners[6], roof.cy = corners[7], roof.cz = corners[8];
        roof.building = building[size_t(r)];
        writeRoof(out, uint32_t(r), roof);
    }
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
