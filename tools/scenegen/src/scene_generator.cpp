// The procedural scenes: layouts (cube, boxes, Eixample block, city) and the prism builder they share.
#include "city/scene_generator.h"

#include "city/error.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace city {

namespace {

// splitmix64: a tiny, fully specified generator, so the same seed gives the same city on every platform
// (std::uniform_real_distribution is not specified bit for bit).
class Random {
public:
    explicit Random(uint64_t seed) : state_(seed) {}
    uint64_t next() {
        uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform(double lo, double hi) { return lo + (hi - lo) * double(next() >> 11) * (1.0 / 9007199254740992.0); }

private:
    uint64_t state_;
};

// Independent stream per (seed, purpose, index): generation order never changes the result.
Random streamFor(uint64_t seed, uint64_t purpose, uint64_t index) {
    Random mix(seed ^ (purpose * 0xD1B54A32D192ED03ull));
    for (uint64_t i = 0; i < 2; ++i) mix.next();
    return Random(mix.next() ^ (index * 0x9E3779B97F4A7C15ull));
}

// Short decimals keep the checked-in files small; walls stay exactly vertical because a wall's top and
// bottom corners share the rounded (x, z).
// Dividing by the integer inverse gives the double nearest to the decimal (multiplying by 1e-3 does not).
double roundTo(double v, double inverseStep) { return std::round(v * inverseStep) / inverseStep; }
double mm(double v) { return roundTo(v, 1000.0); }

// Signed area of a footprint in the (x, z) plane; negative means our outward winding (see addPrism).
double shoelace(const std::vector<glm::dvec2>& ring) {
    double a = 0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec2& p = ring[i];
        const glm::dvec2& q = ring[(i + 1) % ring.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

struct PrismStyle {
    double shopHeight = 4.0;
    double textureMetres = 3.0;
    bool splitShop = true;
    bool floor = false;
};

// Adds a building: vertical walls over a convex footprint (x, z) from y = 0 to `height`, split at the shop
// height, a flat roof (and a floor if asked). A wall from ring[i] to ring[i+1] gets corners
// (bottom i, bottom i+1, top i+1, top i): normal (v1-v0)x(v2-v0) = h * (-dz, 0, dx), which points out when
// the footprint's shoelace area in (x, z) is negative; the roof uses the same ring order (normal +Y).
void addPrism(InputScene& s, uint32_t building, std::vector<glm::dvec2> ring, double height, const PrismStyle& style,
              double offsetX, double offsetZ) {
    if (shoelace(ring) > 0) std::reverse(ring.begin(), ring.end());
    std::vector<double> levels{0.0};
    if (style.splitShop && height > style.shopHeight + 0.5) levels.push_back(style.shopHeight);
    levels.push_back(height);
    const uint32_t n = uint32_t(ring.size());
    const uint32_t base = uint32_t(s.vertices.size());
    for (double y : levels)
        for (const glm::dvec2& p : ring) s.vertices.emplace_back(p.x + offsetX, y, p.y + offsetZ);
    auto vertex = [&](uint32_t level, uint32_t i) { return base + level * n + (i % n); };
    const double tm = style.textureMetres;
    auto uv = [&](double u, double v) { return glm::dvec2(roundTo(u / tm, 1000.0), roundTo(v / tm, 1000.0)); };
    auto face = [&](int32_t texture) {
        InputFace f;
        f.firstCorner = uint32_t(s.cornerVertex.size());
        f.building = building;
        f.texture = texture;
        return f;
    };
    for (uint32_t i = 0; i < n; ++i) {
        const double width = glm::length(ring[(i + 1) % n] - ring[i]);
        for (uint32_t l = 0; l + 1 < levels.size(); ++l) {
            InputFace f = face(style.splitShop && l == 0 && levels.size() == 3 ? kTextureShop : kTextureFacade);
            const uint32_t corners[4] = {vertex(l, i), vertex(l, i + 1), vertex(l + 1, i + 1), vertex(l + 1, i)};
            const glm::dvec2 uvs[4] = {uv(0, levels[l]), uv(width, levels[l]), uv(width, levels[l + 1]), uv(0, levels[l + 1])};
            for (int k = 0; k < 4; ++k) {
                s.cornerVertex.push_back(corners[k]);
                s.cornerUV.push_back(uvs[k]);
            }
            f.cornerCount = 4;
            s.faces.push_back(f);
        }
    }
    const uint32_t top = uint32_t(levels.size() - 1);
    auto flat = [&](uint32_t level, bool reversed) {
        InputFace f = face(kTextureRoof);
        for (uint32_t k = 0; k < n; ++k) {
            const uint32_t i = reversed ? n - 1 - k : k;
            s.cornerVertex.push_back(vertex(level, i));
            s.cornerUV.push_back(uv(ring[i].x - ring[0].x, ring[i].y - ring[0].y));
        }
        f.cornerCount = n;
        s.faces.push_back(f);
    };
    flat(top, false);
    if (style.floor) flat(0, true);
}

// The real-city features of one building (SceneSpec::gableShare etc.), per edge of the ring as given
// (edge i runs from ring[i] to ring[i + 1]).
struct BuildingDetail {
    double base = 0;                  // ground height
    double ridge = 0;                 // gable ridge height above the eaves; 0 = flat roof
    std::vector<double> kinkOffset;   // per edge: metres the kink vertex lies outwards (0: straight)
    std::vector<double> kinkAt;       // per edge: where along it (0..1)
    bool floor = false;
};

// addPrism with the details: gable ends on edges 0 and 2 (the ridge joins their midpoints), kinks on any
// edge, a base height and a floor. Same conventions (corner order, winding, UVs) as addPrism.
void addDetailedPrism(InputScene& s, uint32_t building, std::vector<glm::dvec2> ring, double height,
                      const PrismStyle& style, BuildingDetail d, double offsetX, double offsetZ) {
    const uint32_t n = uint32_t(ring.size());
    d.kinkOffset.resize(n, 0.0);
    d.kinkAt.resize(n, 0.5);
    std::vector<bool> gableEnd(n, false);
    if (d.ridge > 0 && n == 4)
        gableEnd[0] = gableEnd[2] = true;
    if (shoelace(ring) > 0) {
        // Reversed ring: its edge k is the old edge n - 2 - k, run backwards.
        std::reverse(ring.begin(), ring.end());
        std::vector<double> offset(n), at(n);
        std::vector<bool> gable(n);
        for (uint32_t k = 0; k < n; ++k) {
            const uint32_t old = (2 * n - 2 - k) % n;
            offset[k] = d.kinkOffset[old];
            at[k] = 1.0 - d.kinkAt[old];
            gable[k] = gableEnd[old];
        }
        d.kinkOffset = offset;
        d.kinkAt = at;
        gableEnd = gable;
    }
    // The footprint with kink vertices; edge i's chain of footprint points.
    std::vector<glm::dvec2> foot;
    std::vector<std::vector<uint32_t>> chain(n);
    for (uint32_t i = 0; i < n; ++i) {
        chain[i].push_back(uint32_t(foot.size()));
        foot.push_back(ring[i]);
        if (d.kinkOffset[i] != 0) {
            const glm::dvec2 a = ring[i], b = ring[(i + 1) % n];
            const glm::dvec2 dir = glm::normalize(b - a);
            const glm::dvec2 outward(-dir.y, dir.x); // the wall normal (-dz, dx) points out (see addPrism)
            const glm::dvec2 k = a + (b - a) * d.kinkAt[i] + outward * d.kinkOffset[i];
            chain[i].push_back(uint32_t(foot.size()));
            foot.push_back({mm(k.x), mm(k.y)});
        }
    }
    const uint32_t m = uint32_t(foot.size());
    for (uint32_t i = 0; i < n; ++i)
        chain[i].push_back(uint32_t(chain[(i + 1) % n].front()));

    std::vector<double> levels{0.0};
    if (style.splitShop && height > style.shopHeight + 0.5) levels.push_back(style.shopHeight);
    levels.push_back(height);
    const uint32_t base = uint32_t(s.vertices.size());
    for (double y : levels)
        for (const glm::dvec2& p : foot) s.vertices.emplace_back(p.x + offsetX, mm(d.base + y), p.y + offsetZ);
    auto vertex = [&](uint32_t level, uint32_t f) { return base + level * m + f; };
    const uint32_t top = uint32_t(levels.size() - 1);
    const double ridgeY = height + d.ridge;
    std::vector<uint32_t> ridge(n, 0); // per gable-end edge: its ridge vertex
    std::vector<glm::dvec2> ridgeXZ(n);
    for (uint32_t i = 0; i < n; ++i)
        if (gableEnd[i]) {
            const glm::dvec2 mid = 0.5 * (ring[i] + ring[(i + 1) % n]);
            ridgeXZ[i] = {mm(mid.x), mm(mid.y)};
            ridge[i] = uint32_t(s.vertices.size());
            s.vertices.emplace_back(ridgeXZ[i].x + offsetX, mm(d.base + ridgeY), ridgeXZ[i].y + offsetZ);
        }
    const double tm = style.textureMetres;
    auto uv = [&](double u, double v) { return glm::dvec2(roundTo(u / tm, 1000.0), roundTo(v / tm, 1000.0)); };
    auto face = [&](int32_t texture) {
        InputFace f;
        f.firstCorner = uint32_t(s.cornerVertex.size());
        f.building = building;
        f.texture = texture;
        return f;
    };
    auto corner = [&](InputFace& f, uint32_t v, glm::dvec2 t) {
        s.cornerVertex.push_back(v);
        s.cornerUV.push_back(t);
        ++f.cornerCount;
    };
    for (uint32_t i = 0; i < n; ++i) {
        const glm::dvec2 a = ring[i];
        std::vector<double> along; // u of each chain point
        for (uint32_t f : chain[i]) along.push_back(glm::length(foot[f] - a));
        for (uint32_t l = 0; l + 1 < levels.size(); ++l) {
            InputFace f = face(style.splitShop && l == 0 && levels.size() == 3 ? kTextureShop : kTextureFacade);
            for (size_t k = 0; k < chain[i].size(); ++k) corner(f, vertex(l, chain[i][k]), uv(along[k], levels[l]));
            const size_t last = chain[i].size() - 1;
            if (l + 1 == top && gableEnd[i]) {
                corner(f, vertex(l + 1, chain[i][last]), uv(along[last], levels[l + 1]));
                corner(f, ridge[i], uv(glm::length(ridgeXZ[i] - a), ridgeY));
                corner(f, vertex(l + 1, chain[i][0]), uv(0, levels[l + 1]));
            } else {
                for (size_t k = chain[i].size(); k-- > 0;) corner(f, vertex(l + 1, chain[i][k]), uv(along[k], levels[l + 1]));
            }
            s.faces.push_back(f);
        }
    }
    auto roofUV = [&](const glm::dvec2& p) { return uv(p.x - ring[0].x, p.y - ring[0].y); };
    if (gableEnd[0]) {
        // Two slopes between the eaves (edges 1 and 3) and the ridge, as triangles (a lot is a trapezoid).
        for (uint32_t e : {1u, 3u}) {
            const uint32_t p = chain[e].front(), q = chain[e].back();
            const uint32_t rq = e == 1 ? 2 : 0, rp = e == 1 ? 0 : 2; // ridge ends next to q and p
            const uint32_t tri[2][3] = {{vertex(top, p), vertex(top, q), ridge[rq]}, {vertex(top, p), ridge[rq], ridge[rp]}};
            const glm::dvec2 xz[2][3] = {{foot[p], foot[q], ridgeXZ[rq]}, {foot[p], ridgeXZ[rq], ridgeXZ[rp]}};
            for (int t = 0; t < 2; ++t) {
                InputFace f = face(kTextureRoof);
                for (int k = 0; k < 3; ++k) corner(f, tri[t][k], roofUV(xz[t][k]));
                s.faces.push_back(f);
            }
        }
    } else {
        InputFace f = face(kTextureRoof);
        for (uint32_t k = 0; k < m; ++k) corner(f, vertex(top, k), roofUV(foot[k]));
        s.faces.push_back(f);
    }
    if (d.floor) {
        InputFace f = face(kTextureRoof);
        for (uint32_t k = m; k-- > 0;) corner(f, vertex(0, k), roofUV(foot[k]));
        s.faces.push_back(f);
    }
}

bool detailed(const SceneSpec& spec) {
    return spec.gableShare > 0 || spec.kinkShare > 0 || spec.floors || spec.terrainSlope != 0;
}

// Ground height at local (x, z) (before the offset): a slope along (cos 30, sin 30) plus gentle hills.
double groundAt(const SceneSpec& spec, double x, double z) {
    const double g = spec.terrainSlope;
    return g * (0.866 * x + 0.5 * z) + 150.0 * g * std::sin(x / 480.0) * std::sin(z / 610.0);
}

// Adds one building with the spec's details (or exactly as addPrism when none is asked for).
void addBuilding(const SceneSpec& spec, InputScene& s, uint32_t building, const std::vector<glm::dvec2>& ring,
                 double height, const PrismStyle& style, bool kinkable[4]) {
    if (!detailed(spec)) {
        addPrism(s, building, ring, height, style, spec.offsetX, spec.offsetZ);
        return;
    }
    Random r = streamFor(spec.seed, 20, building); // its own stream: the other choices stay as they were
    BuildingDetail d;
    d.floor = spec.floors;
    if (spec.terrainSlope != 0) {
        d.base = std::numeric_limits<double>::infinity();
        for (const glm::dvec2& p : ring) d.base = std::min(d.base, groundAt(spec, p.x, p.y));
    }
    if (r.uniform(0, 1) < spec.gableShare) d.ridge = roundTo(r.uniform(2.0, 5.0), 10.0);
    if (r.uniform(0, 1) < spec.kinkShare) {
        d.kinkOffset.assign(ring.size(), 0.0);
        d.kinkAt.assign(ring.size(), 0.5);
        for (std::size_t e = 0; e < ring.size() && e < 4; ++e)
            if (kinkable[e]) {
                d.kinkOffset[e] = (r.uniform(0, 1) < 0.5 ? -1.0 : 1.0) * r.uniform(0.005, 0.02);
                d.kinkAt[e] = r.uniform(0.3, 0.7);
            }
    }
    addDetailedPrism(s, building, ring, height, style, d, spec.offsetX, spec.offsetZ);
}

std::vector<glm::dvec2> rectangle(double x0, double z0, double x1, double z1) {
    return {{mm(x0), mm(z0)}, {mm(x1), mm(z0)}, {mm(x1), mm(z1)}, {mm(x0), mm(z1)}};
}

PrismStyle styleOf(const SceneSpec& spec) {
    PrismStyle st;
    st.shopHeight = spec.shopHeight;
    st.textureMetres = spec.textureMetres;
    return st;
}

void checkSpec(const SceneSpec& spec) {
    auto require = [](bool ok, const char* what) {
        if (!ok) throw Error(ExitCode::Usage, std::string("scene generator: ") + what);
    };
    require(spec.textureMetres > 0 && spec.shopHeight > 0, "texture metres and shop height must be positive");
    require(spec.boxSize > 0 && spec.streetWidth >= 0 && spec.boxesX > 0 && spec.boxesZ > 0, "bad box grid");
    require(spec.minHeight > 0 && spec.maxHeight >= spec.minHeight, "need 0 < min height <= max height");
    require(spec.blocks > 0 && spec.lotsPerSide > 0 && spec.avenueWidth >= 0, "bad block grid");
    require(spec.chamfer >= 0 && spec.blockSize > 2 * spec.chamfer / std::sqrt(2.0), "chamfer too large for the block");
    require(spec.lotDepth > 0, "lot depth must be positive");
    require(spec.gableShare >= 0 && spec.gableShare <= 1 && spec.kinkShare >= 0 && spec.kinkShare <= 1,
            "gable and kink shares must lie in 0..1");
    require(std::isfinite(spec.terrainSlope) && std::fabs(spec.terrainSlope) <= 1, "terrain slope must lie in -1..1");
    // Offsetting a chamfered square inwards shortens the chamfer by 2 * depth * tan(22.5 deg).
    require(spec.chamfer - 2 * spec.lotDepth * std::tan(std::numbers::pi / 8) > 0.5 &&
                spec.blockSize - 2 * spec.lotDepth > spec.chamfer,
            "lot depth too large for the block and chamfer (no courtyard left)");
    require(std::isfinite(spec.offsetX) && std::isfinite(spec.offsetZ) && std::fabs(spec.offsetX) < 1e8 &&
                std::fabs(spec.offsetZ) < 1e8,
            "offset out of range");
}

uint32_t eixampleLots(const SceneSpec& spec) { return 4 * spec.lotsPerSide + 4; }
constexpr uint32_t kBoxBlockSide = 4; // a box block is 4 x 4 boxes

bool isBoxBlock(const SceneSpec& spec, uint32_t block) {
    Random r = streamFor(spec.seed, 3, block);
    return r.uniform(0, 1) < spec.boxBlockShare;
}

// One Eixample-like block with its lower-left corner at (ox, oz): a chamfered square ring of lots around
// a courtyard, each lot a trapezoid between the street facade and the courtyard facade.
void eixampleBlock(const SceneSpec& spec, double ox, double oz, uint32_t firstBuilding, uint64_t blockId,
                   const std::function<void(const InputScene&)>& sink) {
    const double S = spec.blockSize, a = spec.chamfer / std::sqrt(2.0), D = spec.lotDepth;
    const std::vector<glm::dvec2> outer{{ox + a, oz},     {ox + S - a, oz}, {ox + S, oz + a}, {ox + S, oz + S - a},
                                        {ox + S - a, oz + S}, {ox + a, oz + S}, {ox, oz + S - a}, {ox, oz + a}};
    const std::size_t n = outer.size();
    // Inner ring: each vertex moved inwards so that every edge is offset by D (convex polygon offset).
    std::vector<glm::dvec2> inner(n);
    const double orient = shoelace(outer) > 0 ? 1.0 : -1.0;
    auto inwardNormal = [&](std::size_t i) {
        const glm::dvec2 d = glm::normalize(outer[(i + 1) % n] - outer[i]);
        return orient * glm::dvec2(-d.y, d.x);
    };
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec2 n1 = inwardNormal((i + n - 1) % n), n2 = inwardNormal(i);
        inner[i] = outer[i] + D * (n1 + n2) / (1.0 + glm::dot(n1, n2));
    }
    Random r = streamFor(spec.seed, 2, blockId);
    uint32_t building = firstBuilding;
    const PrismStyle style = styleOf(spec);
    InputScene lot;
    for (std::size_t e = 0; e < n; ++e) {
        const bool chamferEdge = (e % 2) == 1;
        const uint32_t lots = chamferEdge ? 1 : spec.lotsPerSide;
        // Lot widths vary by +-30 %; the cut positions are computed once per edge and shared by both
        // neighbours, so party walls coincide exactly.
        std::vector<double> t(lots + 1, 0.0);
        for (uint32_t k = 1; k <= lots; ++k) t[k] = t[k - 1] + r.uniform(0.7, 1.3);
        auto at = [&](const std::vector<glm::dvec2>& ring, double s) {
            const glm::dvec2 p = ring[e] + (ring[(e + 1) % n] - ring[e]) * s;
            return glm::dvec2(mm(p.x), mm(p.y));
        };
        for (uint32_t k = 0; k < lots; ++k) {
            const double s0 = t[k] / t[lots], s1 = t[k + 1] / t[lots];
            const double height = roundTo(r.uniform(14.0, 28.0), 2.0);
            lot = InputScene{};
            bool kinkable[4] = {true, false, true, false}; // street and courtyard facades; party walls stay straight
            addBuilding(spec, lot, building, {at(outer, s0), at(outer, s1), at(inner, s1), at(inner, s0)}, height,
                        style, kinkable);
            lot.buildingCount = building + 1;
            sink(lot);
            ++building;
        }
    }
}

void boxGrid(const SceneSpec& spec, double ox, double oz, uint32_t nx, uint32_t nz, double size, double gap,
             uint32_t firstBuilding, const std::function<void(const InputScene&)>& sink) {
    const PrismStyle style = styleOf(spec);
    InputScene box;
    for (uint32_t j = 0; j < nz; ++j)
        for (uint32_t i = 0; i < nx; ++i) {
            const uint32_t building = firstBuilding + j * nx + i;
            Random r = streamFor(spec.seed, 1, building);
            const double height = roundTo(r.uniform(spec.minHeight, spec.maxHeight), 2.0);
            const double x0 = ox + i * (size + gap), z0 = oz + j * (size + gap);
            box = InputScene{};
            bool kinkable[4] = {true, false, true, false}; // the two gable-end sides
            addBuilding(spec, box, building, rectangle(x0, z0, x0 + size, z0 + size), height, style, kinkable);
            box.buildingCount = building + 1;
            sink(box);
        }
}

uint32_t cityColumns(const SceneSpec& spec) { return uint32_t(std::ceil(std::sqrt(double(spec.blocks)))); }

} // namespace

SceneKind parseSceneKind(const std::string& name) {
    if (name == "cube") return SceneKind::Cube;
    if (name == "boxes") return SceneKind::Boxes;
    if (name == "eixample") return SceneKind::Eixample;
    if (name == "city") return SceneKind::City;
    throw Error(ExitCode::Usage, "unknown scene '" + name + "' (expected cube, boxes, eixample or city)");
}

const char* sceneKindName(SceneKind kind) {
    switch (kind) {
    case SceneKind::Cube: return "cube";
    case SceneKind::Boxes: return "boxes";
    case SceneKind::Eixample: return "eixample";
    case SceneKind::City: return "city";
    }
    return "?";
}

uint32_t countBuildings(const SceneSpec& spec) {
    checkSpec(spec);
    switch (spec.kind) {
    case SceneKind::Cube: return 1;
    case SceneKind::Boxes: return spec.boxesX * spec.boxesZ;
    case SceneKind::Eixample: return eixampleLots(spec);
    case SceneKind::City: {
        uint64_t total = 0;
        for (uint32_t b = 0; b < spec.blocks; ++b)
            total += isBoxBlock(spec, b) ? kBoxBlockSide * kBoxBlockSide : eixampleLots(spec);
        if (total > UINT32_MAX) throw Error(ExitCode::Usage, "scene generator: too many buildings");
        return uint32_t(total);
    }
    }
    return 0;
}

void generateBuildings(const SceneSpec& spec, const std::function<void(const InputScene&)>& sink) {
    checkSpec(spec);
    switch (spec.kind) {
    case SceneKind::Cube: {
        InputScene cube;
        PrismStyle style = styleOf(spec);
        style.splitShop = false; // the thesis' simplest scene: one plain closed cube
        style.floor = true;
        addPrism(cube, 0, rectangle(0, 0, 10, 10), 10.0, style, spec.offsetX, spec.offsetZ);
        cube.buildingCount = 1;
        sink(cube);
        return;
    }
    case SceneKind::Boxes:
        boxGrid(spec, 0, 0, spec.boxesX, spec.boxesZ, spec.boxSize, spec.streetWidth, 0, sink);
        return;
    case SceneKind::Eixample:
        eixampleBlock(spec, 0, 0, 0, 0, sink);
        return;
    case SceneKind::City: {
        const uint32_t columns = cityColumns(spec);
        const double pitch = spec.blockSize + spec.avenueWidth;
        const double gap = 6.0;
        const double boxSize = (spec.blockSize - (kBoxBlockSide - 1) * gap) / kBoxBlockSide;
        uint32_t building = 0;
        for (uint32_t b = 0; b < spec.blocks; ++b) {
            const double ox = (b % columns) * pitch, oz = (b / columns) * pitch;
            if (isBoxBlock(spec, b)) {
                boxGrid(spec, ox, oz, kBoxBlockSide, kBoxBlockSide, boxSize, gap, building, sink);
                building += kBoxBlockSide * kBoxBlockSide;
            } else {
                eixampleBlock(spec, ox, oz, building, b, sink);
                building += eixampleLots(spec);
            }
        }
        return;
    }
    }
}

InputScene generateScene(const SceneSpec& spec) {
    InputScene scene;
    scene.sourceName = std::string("citygen:") + sceneKindName(spec.kind);
    generateBuildings(spec, [&](const InputScene& b) {
        const uint32_t vertexBase = uint32_t(scene.vertices.size());
        const uint32_t cornerBase = uint32_t(scene.cornerVertex.size());
        scene.vertices.insert(scene.vertices.end(), b.vertices.begin(), b.vertices.end());
        for (uint32_t v : b.cornerVertex) scene.cornerVertex.push_back(vertexBase + v);
        scene.cornerUV.insert(scene.cornerUV.end(), b.cornerUV.begin(), b.cornerUV.end());
        for (InputFace f : b.faces) {
            f.firstCorner += cornerBase;
            scene.faces.push_back(f);
        }
        scene.buildingCount = std::max(scene.buildingCount, b.buildingCount);
    });
    return scene;
}

uint64_t countWallFaces(const InputScene& scene) {
    uint64_t walls = 0;
    for (const InputFace& f : scene.faces) {
        if (f.cornerCount < 3) continue;
        const glm::dvec3 nrm = glm::cross(scene.corner(f, 1) - scene.corner(f, 0), scene.corner(f, 2) - scene.corner(f, 0));
        const double len = glm::length(nrm);
        if (len > 0 && std::fabs(nrm.y) / len < 0.02) ++walls;
    }
    return walls;
}

} // namespace city
