// The terrain height field: building base samples -> coarsest node grid that fits them. See
// terrain_builder.h.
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
                v[size_t(j) * nx + i] =
                    interpolate(coarse, sum, nx > 1 ? 0.5 * i : 0.0, nz > 1 ? 0.5 * j : 0.0);
}

// Calls visit(x, z) at points along a foot sample, its ends included, at most `spacing` apart.
template <class Visit> void forEachFootPoint(const TerrainSample& s, double spacing, Visit&& visit) {
    const double length = std::hypot(s.x1 - s.x, s.z1 - s.z);
    const uint32_t steps =
        length > 0 && std::isfinite(length) ? uint32_t(std::min(std::ceil(length / spacing), 65536.0)) : 0u;
    for (uint32_t k = 0; k <= steps; ++k) {
        const double t = steps ? double(k) / double(steps) : 0.0;
        visit(s.x + (s.x1 - s.x) * t, s.z + (s.z1 - s.z) * t);
    }
}

// The field over the feet (points every half step along each standing sample), no foot above it: every
// node under a foot first takes the highest foot in its four cells (each foot is then the bilinear mean of
// nodes at or above it), then passes lower each node in turn as far as the feet in its cells allow (no foot
// may end up above the field, none of the nodes below the lowest foot in its cells), which shrinks the
// burial of lower feet next to higher ones. Nodes with no foot in their cells are filled by pull-push.
// Clamped to [lo, hi].
struct Foot {
    uint32_t i, j;
    double fx, fz, y;
};

// The feet sorted by cell, kept from one fit to the next: the first fit (the finest, the largest) touches
// the memory once, the coarser ones reuse it (fresh pages cost more than the fit's arithmetic here).
struct FitScratch {
    std::vector<uint32_t> cellStart, fill;
    std::vector<Foot> byCell;
};

std::vector<double> fitOverFeet(const NodeGrid& g, const std::vector<TerrainSample>& feet,
                                const std::vector<uint8_t>& standing, double lo, double hi, int passes,
                                FitScratch& scratch) {
    const uint32_t cx = std::max(g.nx, 2u) - 1, cz = std::max(g.nz, 2u) - 1;
    const double spacing = 0.5 * g.cell;
    std::vector<uint32_t>& cellStart = scratch.cellStart;
    cellStart.assign(size_t(cx) * cz + 1, 0);
    const auto locateFoot = [&](double x, double z, double y) {
        Foot f;
        locate(x, g.originX, g.cell, g.nx, f.i, f.fx);
        locate(z, g.originZ, g.cell, g.nz, f.j, f.fz);
        f.y = y;
        return f;
    };
    for (size_t s = 0; s < feet.size(); ++s)
        if (standing[s])
            forEachFootPoint(feet[s], spacing, [&](double x, double z) {
                const Foot f = locateFoot(x, z, feet[s].y);
                ++cellStart[size_t(f.j) * cx + f.i + 1];
            });
    for (size_t c = 1; c < cellStart.size(); ++c)
        cellStart[c] += cellStart[c - 1];
    std::vector<Foot>& byCell = scratch.byCell;
    if (byCell.size() < cellStart.back())
        byCell.resize(cellStart.back()); // every entry up to cellStart.back() is written below
    {
        std::vector<uint32_t>& fill = scratch.fill;
        fill.assign(cellStart.begin(), cellStart.end() - 1);
        for (size_t s = 0; s < feet.size(); ++s)
            if (standing[s])
                forEachFootPoint(feet[s], spacing, [&](double x, double z) {
                    const Foot f = locateFoot(x, z, feet[s].y);
                    byCell[fill[size_t(f.j) * cx + f.i]++] = f;
                });
    }
    const size_t nodes = size_t(g.nx) * g.nz;
    std::vector<double> v(nodes, -std::numeric_limits<double>::infinity());
    std::vector<uint8_t> known(nodes, 0);
    // The feet in the (up to four) cells around node (i, j), with the node's bilinear weight for each. A
    // foot of cell (a, b) has f.i = a and f.j = b, so which weight the node takes is known per cell: the
    // inner loop does not branch on it.
    const auto forFeetAround = [&](uint32_t i, uint32_t j, auto&& visit) {
        for (uint32_t b = j > 0 ? j - 1 : 0; b <= std::min(j, cz - 1); ++b) {
            const bool lowZ = j == b; // the cell's node at its low z (weight 1 - fz), else at its high z (fz)
            for (uint32_t a = i > 0 ? i - 1 : 0; a <= std::min(i, cx - 1); ++a) {
                const bool lowX = i == a;
                const size_t c = size_t(b) * cx + a;
                for (uint32_t k = cellStart[c]; k < cellStart[c + 1]; ++k) {
                    const Foot& f = byCell[k];
                    const double wx = g.nx > 1 ? (lowX ? 1 - f.fx : f.fx) : 1.0;
                    const double wz = g.nz > 1 ? (lowZ ? 1 - f.fz : f.fz) : 1.0;
                    visit(f, wx * wz);
                }
            }
        }
    };
    for (uint32_t j = 0; j < g.nz; ++j)
        for (uint32_t i = 0; i < g.nx; ++i)
            forFeetAround(i, j, [&](const Foot& f, double) {
                v[g.index(i, j)] = std::max(v[g.index(i, j)], f.y);
                known[g.index(i, j)] = 1;
            });
    const auto fieldAt = [&](const Foot& f) {
        const uint32_t i1 = std::min(f.i + 1, g.nx - 1), j1 = std::min(f.j + 1, g.nz - 1);
        const double a = v[g.index(f.i, f.j)] + (v[g.index(i1, f.j)] - v[g.index(f.i, f.j)]) * f.fx;
        const double b = v[g.index(f.i, j1)] + (v[g.index(i1, j1)] - v[g.index(f.i, j1)]) * f.fx;
        return a + (b - a) * f.fz;
    };
    for (int pass = 0; pass < passes; ++pass)
        for (uint32_t j = 0; j < g.nz; ++j)
            for (uint32_t i = 0; i < g.nx; ++i) {
                const size_t n = g.index(i, j);
                if (!known[n])
                    continue;
                double bound = -std::numeric_limits<double>::infinity(), lowest = -bound;
                forFeetAround(i, j, [&](const Foot& f, double w) {
                    lowest = std::min(lowest, f.y);
                    if (w > 0)
                        bound = std::max(bound, v[n] + (f.y - fieldAt(f)) / w);
                });
                v[n] = std::min(v[n], std::max(bound, lowest));
            }
    for (size_t n = 0; n < nodes; ++n)
        v[n] = known[n] ? std::clamp(v[n], lo, hi) : 0.0;
    pullPush(v, known, g.nx, g.nz);
    return v;
}

} // namespace

std::vector<TerrainSample> terrainSamples(const InputScene& scene, const std::vector<Wall>& walls,
                                          const std::array<double, 3>& origin,
                                          const TerrainOptions& options) {
    const uint32_t buildings = std::max<uint32_t>(scene.buildingCount, 1);
    std::vector<double> base(buildings, std::numeric_limits<double>::infinity());
    auto slot = [&](uint32_t building) { return std::min(building, buildings - 1); };
    for (const Wall& w : walls)
        base[slot(w.building)] = std::min(base[slot(w.building)], w.ymin);
    std::vector<size_t> groundFaces;
    for (size_t f = 0; f < scene.faces.size(); ++f) {
        const InputFace& face = scene.faces[f];
        if (face.cornerCount < 3 || face.surface == SurfaceKind::Roof || face.surface == SurfaceKind::Wall)
            continue;
        if (face.surface == SurfaceKind::Ground) { // the input says so: whatever its normal
            groundFaces.push_back(f);
            for (uint32_t k = 0; k < face.cornerCount; ++k)
                base[slot(face.building)] = std::min(base[slot(face.building)], scene.corner(face, k).y);
            continue;
        }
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
            const glm::dvec3 a = scene.corner(face, k) - p0,
                             b = scene.corner(face, (k + 1) % face.cornerCount) - p0;
            normal +=
                glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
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
        return std::isfinite(lowest)
                   ? std::vector<TerrainSample>{{0, 0, lowest - origin[1], lowest - origin[1], 0, 0}}
                   : std::vector<TerrainSample>{};
    std::vector<TerrainSample> samples;
    // Only walls standing on their building's base say where the building meets the ground; walls higher
    // up (upper storeys, the rectangles covering a gable) would only repeat the same base elsewhere.
    constexpr double kOnBase = 0.25;
    size_t count = 0; // reserved: growing by doubling copies, and touches twice the memory, of ~100 MB in a city
    for (const Wall& w : walls)
        count += !(w.ymin > base[slot(w.building)] + kOnBase);
    for (size_t f : groundFaces)
        count += scene.faces[f].cornerCount;
    samples.reserve(count);
    for (const Wall& w : walls) {
        if (w.ymin > base[slot(w.building)] + kOnBase)
            continue;
        samples.push_back({w.p0.x - origin[0], w.p0.y - origin[2], w.ymin - origin[1], w.ymax - origin[1],
                           w.p1.x - origin[0], w.p1.y - origin[2]});
    }
    for (size_t f : groundFaces) {
        const InputFace& face = scene.faces[f];
        const double y = base[slot(face.building)] - origin[1];
        for (uint32_t k = 0; k < face.cornerCount; ++k) {
            const glm::dvec3& p = scene.corner(face, k);
            samples.push_back({p.x - origin[0], p.z - origin[2], y, y, p.x - origin[0], p.z - origin[2]});
        }
    }
    return samples;
}

namespace {

// Which samples stand on the ground: per square of `bucket` metres (by their midpoints), a sample whose
// foot lies on another one's wall top (within 0.25 m, and above that one's foot) does not.
std::vector<uint8_t> standingSamples(const std::vector<TerrainSample>& samples, const GridSpec& grid,
                                     double bucket) {
    std::vector<uint64_t> keys(samples.size());
    const double columns = std::ceil(double(grid.cellsX) * grid.cellSize / bucket) + 1;
    const double rows = std::ceil(double(grid.cellsZ) * grid.cellSize / bucket) + 1;
    if (columns * rows >= 4294967296.0)
        bucket *= std::sqrt(columns * rows / 4294967296.0) * 1.01;
    const uint64_t width = uint64_t(std::ceil(double(grid.cellsX) * grid.cellSize / bucket) + 1);
    const uint64_t height = uint64_t(std::ceil(double(grid.cellsZ) * grid.cellSize / bucket) + 1);
    for (size_t s = 0; s < samples.size(); ++s) {
        const double x = 0.5 * (samples[s].x + samples[s].x1), z = 0.5 * (samples[s].z + samples[s].z1);
        const double i = std::clamp(std::floor((x - grid.originX) / bucket), 0.0, double(width - 1));
        const double j = std::clamp(std::floor((z - grid.originZ) / bucket), 0.0, double(height - 1));
        keys[s] = std::min<uint64_t>(uint64_t(j) * width + uint64_t(i), 0xFFFFFFFFu) << 32 | uint64_t(s);
    }
    // Stable LSD radix sort on the bucket (the high 32 bits) in two 16-bit passes.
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
    std::vector<uint8_t> standing(samples.size(), 1);
    constexpr double kStacked = 0.25; // metres between a wall top and a base standing on it
    for (size_t a = 0; a < keys.size();) {
        size_t b = a;
        double low = std::numeric_limits<double>::infinity(), high = -low;
        while (b < keys.size() && keys[b] >> 32 == keys[a] >> 32) {
            low = std::min(low, samples[size_t(keys[b] & 0xFFFFFFFFu)].y);
            high = std::max(high, samples[size_t(keys[b] & 0xFFFFFFFFu)].y);
            ++b;
        }
        if (!(high - low > kStacked)) { // one foot height (the usual bucket): nothing stands on another
            a = b;
            continue;
        }
        for (size_t t = a; t < b; ++t) {
            const TerrainSample& st = samples[size_t(keys[t] & 0xFFFFFFFFu)];
            for (size_t u = a; u < b; ++u) {
                const TerrainSample& su = samples[size_t(keys[u] & 0xFFFFFFFFu)];
                if (su.y < st.y - kStacked && std::fabs(su.top - st.y) <= kStacked) {
                    standing[size_t(keys[t] & 0xFFFFFFFFu)] = 0;
                    break;
                }
            }
        }
        a = b;
    }
    return standing;
}

// The field beyond the fitted nodes: `border` rings on each side relaxing (smoothstep) from the edge's
// heights to `plain`; the outermost ring is the plain itself.
std::vector<double> addBorder(const std::vector<double>& v, uint32_t nx, uint32_t nz, uint32_t border,
                              double plain) {
    const uint32_t wx = nx + 2 * border, wz = nz + 2 * border;
    std::vector<double> out(size_t(wx) * wz);
    for (uint32_t j = 0; j < wz; ++j)
        for (uint32_t i = 0; i < wx; ++i) {
            const int64_t ci = std::clamp<int64_t>(int64_t(i) - border, 0, nx - 1);
            const int64_t cj = std::clamp<int64_t>(int64_t(j) - border, 0, nz - 1);
            const int64_t ri =
                std::max<int64_t>({int64_t(border) - int64_t(i), int64_t(i) - int64_t(border + nx - 1), 0});
            const int64_t rj =
                std::max<int64_t>({int64_t(border) - int64_t(j), int64_t(j) - int64_t(border + nz - 1), 0});
            const double t = border ? double(std::max(ri, rj)) / double(border) : 0.0;
            const double edge = v[size_t(cj) * nx + size_t(ci)];
            out[size_t(j) * wx + i] = edge + (plain - edge) * t * t * (3 - 2 * t);
        }
    return out;
}

} // namespace

TerrainResult buildTerrain(const std::vector<TerrainSample>& feet, const GridSpec& grid, uint32_t maxSide,
                           const TerrainOptions& options) {
    if (feet.empty())
        throw Error(ExitCode::Input, "no building bases to derive a terrain from");
    if (feet.size() >= (uint64_t(1) << 32) - 1)
        throw Error(ExitCode::Input, "too many building base samples for the terrain");
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const TerrainSample& s : feet) {
        lo = std::min(lo, s.y);
        hi = std::max(hi, s.y);
    }
    TerrainResult result;
    result.spec = {grid.originX, grid.originZ, grid.cellSize, 1, 1};
    result.texture = {1, 1, 1, {floatBits(float(lo))}};
    result.plainLevel = lo;
    result.levelsTried = 1;
    // Against the stored field, at the fit's points along the standing samples; `cells` (the fitted
    // field's nodes) tells which feet share a cell.
    const auto measureFeet = [&](const std::vector<uint8_t>* standing, const NodeGrid* cells) {
        result.feet = result.feetWithin = result.stepFeet = 0;
        result.maxGap = result.maxBurial = result.maxBurialOffStep = 0;
        const auto cellOf = [&](double x, double z) {
            uint32_t i, j;
            double f;
            locate(x, cells->originX, cells->cell, cells->nx, i, f);
            locate(z, cells->originZ, cells->cell, cells->nz, j, f);
            return std::array<uint32_t, 2>{i, j};
        };
        const double spacing = cells ? 0.5 * cells->cell : 1.0;
        std::vector<double> highest(cells ? size_t(cells->nx) * cells->nz : 0,
                                    -std::numeric_limits<double>::infinity());
        if (cells)
            for (size_t s = 0; s < feet.size(); ++s)
                if ((*standing)[s])
                    forEachFootPoint(feet[s], spacing, [&](double x, double z) {
                        const auto [i, j] = cellOf(x, z);
                        double& h = highest[size_t(j) * cells->nx + i];
                        h = std::max(h, feet[s].y);
                    });
        // The highest foot in the 3 x 3 cells around a foot's: they hold every foot the nodes of its cell
        // saw.
        const auto highestAround = [&](double x, double z) {
            const auto [i, j] = cellOf(x, z);
            double h = -std::numeric_limits<double>::infinity();
            for (uint32_t b = j > 0 ? j - 1 : 0; b <= std::min(j + 1, cells->nz - 1); ++b)
                for (uint32_t a = i > 0 ? i - 1 : 0; a <= std::min(i + 1, cells->nx - 1); ++a)
                    h = std::max(h, highest[size_t(b) * cells->nx + a]);
            return h;
        };
        for (size_t s = 0; s < feet.size(); ++s) {
            if (standing && !(*standing)[s])
                continue;
            const double y = feet[s].y;
            forEachFootPoint(feet[s], spacing, [&](double x, double z) {
                const double d = y - double(terrainHeightAt(result.spec, result.texture, x, z));
                const bool step = cells && highestAround(x, z) > y + options.footTolerance;
                ++result.feet;
                result.feetWithin += std::fabs(d) <= options.footTolerance;
                result.stepFeet += step;
                result.maxGap = std::max(result.maxGap, d);
                result.maxBurial = std::max(result.maxBurial, -d);
                if (!step)
                    result.maxBurialOffStep = std::max(result.maxBurialOffStep, -d);
            });
        }
    };
    if (hi - lo <= options.tolerance) {
        measureFeet(nullptr, nullptr);
        return result; // flat: nothing to merge or fit
    }
    const std::vector<uint8_t> standing =
        standingSamples(feet, grid, std::min(double(grid.cellSize), options.mergeDistance));

    // The candidate steps, coarsest first: grid.cellSize * 2^k from one spanning the grid down to about
    // finestCell, as long as the field fits maxSide and maxSamples.
    const double width = double(grid.cellsX) * grid.cellSize, depth = double(grid.cellsZ) * grid.cellSize;
    const double finest = std::min(double(grid.cellSize), options.finestCell);
    const auto nodeGrid = [&](double spacing) {
        return NodeGrid{double(float(grid.originX)), double(float(grid.originZ)), double(float(spacing)),
                        uint32_t(std::ceil(width / spacing)) + 1, uint32_t(std::ceil(depth / spacing)) + 1};
    };
    const auto fits = [&](double cell) {
        const double nx = std::ceil(width / cell) + 1, nz = std::ceil(depth / cell) + 1;
        return nx <= maxSide && nz <= maxSide &&
               (!options.maxSamples || nx * nz <= double(options.maxSamples));
    };
    double cell = finest;
    if (!fits(cell)) {
        // The finest step the budget allows: from the area per sample, grown by 1% until it fits.
        cell =
            std::max(cell, options.maxSamples ? std::sqrt(width * depth / double(options.maxSamples)) : 0.0);
        while (!fits(cell))
            cell *= 1.01;
    }
    std::vector<double> spacings{cell}; // coarsest first
    for (cell *= 2; cell < 2 * std::max(width, depth); cell *= 2)
        spacings.insert(spacings.begin(), cell);
    FitScratch scratch;
    const auto fit = [&](const NodeGrid& g) {
        return fitOverFeet(g, feet, standing, lo, hi, options.descentPasses, scratch);
    };
    // The ground estimate: the finest field allowed. Then the coarsest field within the tolerance of it.
    const NodeGrid fine = nodeGrid(spacings.back());
    std::vector<double> estimate = fit(fine);
    uint32_t tried = 1;
    NodeGrid chosen = fine;
    std::vector<double> values; // the chosen field; empty while that is the estimate (no copy of it)
    // Binary search over the steps, coarsest first (a field follows the estimate more closely as its step
    // shrinks): every fit costs about the same (each node visits the feet of its cells), so try few.
    size_t coarse = 0, fineIndex = spacings.size() - 1; // the answer lies in [coarse, fineIndex]
    while (coarse < fineIndex) {
        const size_t mid = (coarse + fineIndex) / 2;
        const NodeGrid g = nodeGrid(spacings[mid]);
        std::vector<double> v = fit(g);
        ++tried;
        double worst = 0;
        for (uint32_t j = 0; j < fine.nz && worst <= options.tolerance; ++j)
            for (uint32_t i = 0; i < fine.nx; ++i)
                worst = std::max(worst, std::fabs(interpolate(g, v, fine.originX + i * fine.cell,
                                                              fine.originZ + j * fine.cell) -
                                                  estimate[fine.index(i, j)]));
        if (worst <= options.tolerance) {
            chosen = g;
            values = std::move(v);
            result.levelError = worst;
            fineIndex = mid;
        } else {
            coarse = mid + 1;
        }
    }
    scratch = {};
    if (values.empty())
        values = std::move(estimate);
    estimate = {};
    result.step = chosen.cell;
    result.finestStep = fine.cell;

    // The border, descending to the lowest edge height: a plain at the city's lowest ground, so that
    // nothing beyond the edge rises above it (an eye standing just outside at the edge's height stays above
    // the ground).
    double plain = std::numeric_limits<double>::infinity(), edgeMax = 0;
    const auto forEdge = [&](auto&& f) {
        for (uint32_t j = 0; j < chosen.nz; ++j)
            for (uint32_t i = 0; i < chosen.nx; ++i)
                if (i == 0 || j == 0 || i + 1 == chosen.nx || j + 1 == chosen.nz)
                    f(values[chosen.index(i, j)]);
    };
    forEdge([&](double h) { plain = std::min(plain, h); });
    forEdge([&](double h) { edgeMax = std::max(edgeMax, std::fabs(h - plain)); });
    uint32_t border = 0;
    if (options.borderSlope > 0 && edgeMax > options.footTolerance) {
        const double wanted = std::ceil(edgeMax / (options.borderSlope * chosen.cell));
        const double room = std::floor((double(maxSide) - double(std::max(chosen.nx, chosen.nz))) / 2);
        border = uint32_t(std::max(0.0, std::min({wanted, room, 4096.0})));
    }
    const std::vector<double> field = addBorder(values, chosen.nx, chosen.nz, border, plain);
    const uint32_t wx = chosen.nx + 2 * border, wz = chosen.nz + 2 * border;
    result.borderSamples = border;
    result.plainLevel = plain;
    result.spec = {float(chosen.originX - double(border) * chosen.cell),
                   float(chosen.originZ - double(border) * chosen.cell), float(chosen.cell), wx, wz};
    result.texture = {wx, wz, 1, std::vector<uint32_t>(field.size())};
    for (size_t k = 0; k < field.size(); ++k)
        result.texture.texels[k] = floatBits(float(field[k]));
    result.storageSnap = snapTerrainToStorageSteps(result.texture);
    result.levelsTried = tried;
    measureFeet(&standing, &chosen);
    return result;
}

} // namespace city
