// The terrain height field: building base samples -> coarsest node grid that fits them. See terrain_builder.h.
#include "city/terrain_builder.h"

#include "city/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace city {

namespace {

struct NodeGrid {
    double originX = 0, originZ = 0, cell = 1;
    uint32_t nx = 1, nz = 1;
    size_t index(uint32_t i, uint32_t j) const { return size_t(j) * nx + i; }
};

// Bilinear cell and fraction of coordinate v along an axis of n nodes (clamped outside).
inline void locate(double v, double origin, double cell, uint32_t n, uint32_t& i0, double& f) {
    if (n <= 1) {
        i0 = 0;
        f = 0;
        return;
    }
    const double u = std::clamp((v - origin) / cell, 0.0, double(n - 1));
    i0 = std::min(uint32_t(u), n - 2);
    f = u - double(i0);
}

double interpolate(const NodeGrid& g, const std::vector<double>& v, double x, double z) {
    uint32_t i, j;
    double fx, fz;
    locate(x, g.originX, g.cell, g.nx, i, fx);
    locate(z, g.originZ, g.cell, g.nz, j, fz);
    const uint32_t i1 = std::min(i + 1, g.nx - 1), j1 = std::min(j + 1, g.nz - 1);
    const double lo = v[g.index(i, j)] + (v[g.index(i1, j)] - v[g.index(i, j)]) * fx;
    const double hi = v[g.index(i, j1)] + (v[g.index(i1, j1)] - v[g.index(i, j1)]) * fx;
    return lo + (hi - lo) * fz;
}

// Pull-push fill: nodes with known[n] keep v[n]; the others get the known mean one level coarser,
// interpolated back. Terminates: every level at least halves one side until 1x1.
void pullPush(std::vector<double>& v, const std::vector<uint8_t>& known, uint32_t nx, uint32_t nz) {
    if (std::all_of(known.begin(), known.end(), [](uint8_t k) { return k != 0; }))
        return;
    if (nx == 1 && nz == 1)
        return; // nothing known at all: leave as is
    const uint32_t cx = nx > 1 ? (nx + 1) / 2 : 1, cz = nz > 1 ? (nz + 1) / 2 : 1;
    std::vector<double> sum(size_t(cx) * cz, 0.0), weight(size_t(cx) * cz, 0.0);
    // Fine node i feeds coarse node i/2 (even i) or both neighbours with weight 1/2 (odd i).
    auto feed = [](uint32_t i, uint32_t n, uint32_t c, uint32_t out[2], double w[2]) {
        if (n == 1 || i % 2 == 0) {
            out[0] = n == 1 ? 0 : i / 2;
            w[0] = 1;
            return 1;
        }
        out[0] = i / 2;
        w[0] = 0.5;
        if (i / 2 + 1 < c) {
            out[1] = i / 2 + 1;
            w[1] = 0.5;
            return 2;
        }
        return 1;
    };
    for (uint32_t j = 0; j < nz; ++j) {
        uint32_t jc[2];
        double wj[2];
        const int nj = feed(j, nz, cz, jc, wj);
        for (uint32_t i = 0; i < nx; ++i) {
            if (!known[size_t(j) * nx + i])
                continue;
            uint32_t ic[2];
            double wi[2];
            const int ni = feed(i, nx, cx, ic, wi);
            for (int b = 0; b < nj; ++b)
                for (int a = 0; a < ni; ++a) {
                    const size_t c = size_t(jc[b]) * cx + ic[a];
                    sum[c] += wi[a] * wj[b] * v[size_t(j) * nx + i];
                    weight[c] += wi[a] * wj[b];
                }
        }
    }
    std::vector<uint8_t> coarseKnown(sum.size());
    for (size_t c = 0; c < sum.size(); ++c) {
        coarseKnown[c] = weight[c] > 0;
        sum[c] = weight[c] > 0 ? sum[c] / weight[c] : 0.0;
    }
    pullPush(sum, coarseKnown, cx, cz);
    const NodeGrid coarse{0, 0, 1, cx, cz};
    for (uint32_t j = 0; j < nz; ++j)
        for (uint32_t i = 0; i < nx; ++i)
            if (!known[size_t(j) * nx + i])
                v[size_t(j) * nx + i] = interpolate(coarse, sum, nx > 1 ? 0.5 * i : 0.0, nz > 1 ? 0.5 * j : 0.0);
}

// Splats `values` (one per sample) onto the nodes: weighted means, with the mask of nodes reached.
void splat(const NodeGrid& g, const std::vector<TerrainSample>& samples, const std::vector<double>& values,
           std::vector<double>& v, std::vector<uint8_t>& known) {
    const size_t nodes = size_t(g.nx) * g.nz;
    std::vector<double> weight(nodes, 0.0);
    v.assign(nodes, 0.0);
    for (size_t s = 0; s < samples.size(); ++s) {
        uint32_t i, j;
        double fx, fz;
        locate(samples[s].x, g.originX, g.cell, g.nx, i, fx);
        locate(samples[s].z, g.originZ, g.cell, g.nz, j, fz);
        const uint32_t i1 = std::min(i + 1, g.nx - 1), j1 = std::min(j + 1, g.nz - 1);
        const double w[4] = {(1 - fx) * (1 - fz), fx * (1 - fz), (1 - fx) * fz, fx * fz};
        const size_t n[4] = {g.index(i, j), g.index(i1, j), g.index(i, j1), g.index(i1, j1)};
        for (int k = 0; k < 4; ++k) {
            weight[n[k]] += w[k];
            v[n[k]] += w[k] * values[s];
        }
    }
    known.assign(nodes, 0);
    for (size_t k = 0; k < nodes; ++k)
        if (weight[k] > 1e-9) {
            known[k] = 1;
            v[k] /= weight[k];
        } else {
            v[k] = 0;
        }
}

// One node grid: splat the heights and fill, then passes splatting the residuals (an iterative least-squares
// fit: a plain weighted mean is biased towards the samples' centroid near a node) until every sample is
// within `tolerance` or the fit stops improving. Clamped to the samples' range.
std::vector<double> fitLevel(const NodeGrid& g, const std::vector<TerrainSample>& samples, double lo, double hi,
                             double tolerance, double burialWeight, double& maxError) {
    std::vector<double> values(samples.size());
    for (size_t s = 0; s < samples.size(); ++s)
        values[s] = samples[s].y;
    std::vector<double> v, correction;
    std::vector<uint8_t> known;
    splat(g, samples, values, v, known);
    pullPush(v, known, g.nx, g.nz);
    maxError = std::numeric_limits<double>::infinity();
    std::vector<double> best = v;
    double previous = maxError;
    for (int pass = 0; pass < 10; ++pass) {
        double worst = 0;
        for (size_t s = 0; s < samples.size(); ++s) {
            values[s] = samples[s].y - interpolate(g, v, samples[s].x, samples[s].z);
            if (values[s] < 0)
                values[s] *= burialWeight; // ground above the base: a buried wall foot, less urgent than a gap
            worst = std::max(worst, std::fabs(values[s]));
        }
        if (worst < maxError) {
            maxError = worst;
            best = v;
        }
        if (worst <= tolerance || (pass >= 2 && worst > 0.9 * previous))
            break; // good enough, or no longer improving
        previous = worst;
        splat(g, samples, values, correction, known);
        pullPush(correction, known, g.nx, g.nz);
        for (size_t k = 0; k < v.size(); ++k)
            v[k] = std::clamp(v[k] + correction[k], lo, hi);
    }
    return best;
}

} // namespace

std::vector<TerrainSample> terrainSamples(const InputScene& scene, const std::vector<Wall>& walls,
                                          const std::array<double, 3>& origin, const TerrainOptions& options) {
    const uint32_t buildings = std::max<uint32_t>(scene.buildingCount, 1);
    std::vector<double> base(buildings, std::numeric_limits<double>::infinity());
    auto slot = [&](uint32_t building) { return std::min(building, buildings - 1); };
    for (const Wall& w : walls)
        base[slot(w.building)] = std::min(base[slot(w.building)], w.ymin);
    std::vector<size_t> groundFaces;
    for (size_t f = 0; f < scene.faces.size(); ++f) {
        const InputFace& face = scene.faces[f];
        if (face.cornerCount < 3)
            continue;
        // Newell's method, relative to the first corner (UTM-sized coordinates); its y first, since only
        // faces facing down (walls and roofs are most of a city) need the rest.
        const glm::dvec3 p0 = scene.corner(face, 0);
        double ny = 0;
        for (uint32_t k = 0; k < face.cornerCount; ++k) {
            const glm::dvec3& a = scene.corner(face, k);
            const glm::dvec3& b = scene.corner(face, (k + 1) % face.cornerCount);
            ny += (a.z - b.z) * ((a.x - p0.x) + (b.x - p0.x));
        }
        if (!(ny < 0))
            continue;
        glm::dvec3 normal(0.0);
        for (uint32_t k = 0; k < face.cornerCount; ++k) {
            const glm::dvec3 a = scene.corner(face, k) - p0, b = scene.corner(face, (k + 1) % face.cornerCount) - p0;
            normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
        }
        const double length = std::sqrt(normal.x * normal.x + normal.y * normal.y + normal.z * normal.z);
        if (!(length > 0) || !std::isfinite(length) || normal.y / length > options.groundFacingNormalY)
            continue;
        groundFaces.push_back(f);
        for (uint32_t k = 0; k < face.cornerCount; ++k)
            base[slot(face.building)] = std::min(base[slot(face.building)], scene.corner(face, k).y);
    }
    // A flat scene (every base within the tolerance of the lowest): one sample says it all.
    double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
    for (double b : base)
        if (std::isfinite(b)) {
            lowest = std::min(lowest, b);
            highest = std::max(highest, b);
        }
    if (!(highest - lowest > options.tolerance))
        return std::isfinite(lowest) ? std::vector<TerrainSample>{{0, 0, lowest - origin[1], lowest - origin[1]}}
                                     : std::vector<TerrainSample>{};
    std::vector<TerrainSample> samples;
    // Only walls standing on their building's base say where the building meets the ground; walls higher
    // up (upper storeys, the rectangles covering a gable) would only repeat the same base elsewhere.
    constexpr double kOnBase = 0.25;
    for (const Wall& w : walls) {
        if (w.ymin > base[slot(w.building)] + kOnBase)
            continue;
        const double y = base[slot(w.building)] - origin[1];
        const double top = w.ymax - origin[1];
        samples.push_back({w.p0.x - origin[0], w.p0.y - origin[2], y, top});
        samples.push_back({w.p1.x - origin[0], w.p1.y - origin[2], y, top});
    }
    for (size_t f : groundFaces) {
        const InputFace& face = scene.faces[f];
        const double y = base[slot(face.building)] - origin[1];
        for (uint32_t k = 0; k < face.cornerCount; ++k) {
            const glm::dvec3& p = scene.corner(face, k);
            samples.push_back({p.x - origin[0], p.z - origin[2], y, y});
        }
    }
    return samples;
}

// Merges the samples per square of `bucket` metres (see buildTerrain).
static std::vector<TerrainSample> mergePerBucket(const std::vector<TerrainSample>& samples, const GridSpec& grid,
                                                 double bucket) {
    std::vector<uint64_t> keys(samples.size());
    const double columns = std::ceil(double(grid.cellsX) * grid.cellSize / bucket) + 1;
    const double rows = std::ceil(double(grid.cellsZ) * grid.cellSize / bucket) + 1;
    if (columns * rows >= 4294967296.0)
        bucket *= std::sqrt(columns * rows / 4294967296.0) * 1.01;
    const uint64_t width = uint64_t(std::ceil(double(grid.cellsX) * grid.cellSize / bucket) + 1);
    const uint64_t height = uint64_t(std::ceil(double(grid.cellsZ) * grid.cellSize / bucket) + 1);
    for (size_t s = 0; s < samples.size(); ++s) {
        const double i = std::clamp(std::floor((samples[s].x - grid.originX) / bucket), 0.0, double(width - 1));
        const double j = std::clamp(std::floor((samples[s].z - grid.originZ) / bucket), 0.0, double(height - 1));
        keys[s] = std::min<uint64_t>(uint64_t(j) * width + uint64_t(i), 0xFFFFFFFFu) << 32 | uint64_t(s);
    }
    // Stable LSD radix sort on the bucket (the high 32 bits) in two 16-bit passes: the sample indices, in
    // order to begin with, stay in order within a bucket, as std::sort of the whole keys would leave them.
    {
        std::vector<uint64_t> scratch(keys.size());
        for (int shift : {32, 48}) {
            std::vector<size_t> start(65537, 0);
            for (uint64_t k : keys)
                ++start[((k >> shift) & 0xFFFF) + 1];
            for (size_t d = 1; d < start.size(); ++d)
                start[d] += start[d - 1];
            for (uint64_t k : keys)
                scratch[start[(k >> shift) & 0xFFFF]++] = k;
            keys.swap(scratch);
        }
    }
    std::vector<TerrainSample> out;
    constexpr double kStacked = 0.25; // metres between a wall top and a base standing on it
    std::vector<const TerrainSample*> cell;
    for (size_t a = 0; a < keys.size();) {
        size_t b = a;
        cell.clear();
        for (; b < keys.size() && keys[b] >> 32 == keys[a] >> 32; ++b)
            cell.push_back(&samples[size_t(keys[b] & 0xFFFFFFFFu)]);
        TerrainSample merged{0, 0, -std::numeric_limits<double>::infinity(), 0};
        uint32_t kept = 0;
        for (const TerrainSample* t : cell) {
            bool stacked = false;
            for (const TerrainSample* u : cell)
                stacked = stacked || (u->y < t->y - kStacked && std::fabs(u->top - t->y) <= kStacked);
            if (stacked)
                continue;
            merged.x += t->x;
            merged.z += t->z;
            merged.y = std::max(merged.y, t->y);
            ++kept;
        }
        merged.x /= double(kept);
        merged.z /= double(kept);
        merged.top = merged.y;
        out.push_back(merged);
        a = b;
    }
    return out;
}

TerrainResult buildTerrain(const std::vector<TerrainSample>& baseSamples, const GridSpec& grid, uint32_t maxSide,
                           const TerrainOptions& options) {
    if (baseSamples.empty())
        throw Error(ExitCode::Input, "no building bases to derive a terrain from");
    if (baseSamples.size() >= (uint64_t(1) << 32))
        throw Error(ExitCode::Input, "too many building base samples for the terrain");
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const TerrainSample& s : baseSamples) {
        lo = std::min(lo, s.y);
        hi = std::max(hi, s.y);
    }
    TerrainResult best;
    best.spec = {grid.originX, grid.originZ, grid.cellSize, 1, 1};
    best.texture = {1, 1, 1, {floatBits(float(lo))}};
    best.maxError = hi - lo;
    best.maxGap = hi - lo;
    best.levelsTried = 1;
    if (best.maxError <= options.tolerance)
        return best; // flat: nothing to merge or fit
    const std::vector<TerrainSample> samples =
        mergePerBucket(baseSamples, grid, std::min(double(grid.cellSize), options.mergeDistance));

    // The candidate spacings, coarsest first: grid.cellSize * 2^k from one spanning the grid down to about
    // finestCell, as long as each side fits in maxSide samples.
    const double width = double(grid.cellsX) * grid.cellSize, depth = double(grid.cellsZ) * grid.cellSize;
    const double finest = std::min(double(grid.cellSize), options.finestCell);
    std::vector<double> spacings;
    double cell = grid.cellSize;
    while (cell < std::max(width, depth))
        cell *= 2;
    for (;; cell *= 0.5) {
        if (std::ceil(width / cell) + 1 > maxSide || std::ceil(depth / cell) + 1 > maxSide)
            break;
        spacings.push_back(cell);
        if (cell <= finest)
            break;
    }
    auto fit = [&](double spacing) {
        NodeGrid g{double(float(grid.originX)), double(float(grid.originZ)), double(float(spacing)),
                   uint32_t(std::ceil(width / spacing)) + 1, uint32_t(std::ceil(depth / spacing)) + 1};
        double fitError = 0;
        const std::vector<double> v = fitLevel(g, samples, lo, hi, options.tolerance, options.burialWeight, fitError);
        TerrainResult r;
        r.spec = {float(g.originX), float(g.originZ), float(g.cell), g.nx, g.nz};
        r.texture = {g.nx, g.nz, 1, std::vector<uint32_t>(v.size())};
        for (size_t k = 0; k < v.size(); ++k)
            r.texture.texels[k] = floatBits(float(v[k]));
        for (const TerrainSample& t : samples) {
            const double d = t.y - double(terrainHeightAt(r.spec, r.texture, t.x, t.z));
            r.maxGap = std::max(r.maxGap, d);
            r.maxBurial = std::max(r.maxBurial, -d);
        }
        r.maxError = std::max(r.maxGap, r.maxBurial * options.burialWeight);
        return r;
    };
    // Binary search for the coarsest spacing within the tolerance (the error shrinks as the spacing does);
    // if none is, the best one tried.
    uint32_t tried = 1;
    size_t coarse = 0, fine = spacings.size(); // answer in [coarse, fine]; fine = none found yet
    TerrainResult within;
    bool found = false;
    while (coarse < fine) {
        const size_t mid = (coarse + fine) / 2;
        TerrainResult r = fit(spacings[mid]);
        ++tried;
        if (r.maxError <= options.tolerance) {
            within = std::move(r);
            found = true;
            fine = mid;
        } else {
            if (r.maxError < best.maxError || best.spec.samplesX * best.spec.samplesZ == 1)
                best = std::move(r);
            coarse = mid + 1;
        }
    }
    if (found)
        best = std::move(within);
    best.levelsTried = tried;
    return best;
}

} // namespace city
