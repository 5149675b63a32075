// The ground layout from the walls: nearest-wall ids propagated over a raster (a vector distance
// transform with exact point-to-segment distances), then the width across each texel by sphere tracing
// away from its nearest wall to the wall opposite.
#include "city/ground_layout.h"

#include "city/gpu_layout.h"

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace city {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
constexpr float kPi = 3.14159265358979f;

struct WallLine {
    glm::vec2 a, b;
};

std::vector<WallLine> readSegments(const BakedCity& city)
{
    const Texture& t = city.segments;
    std::vector<WallLine> segments;
    if (t.texels.empty() || t.channels != 4) {
        return segments;
    }
    const uint64_t perRow = t.height <= 1 ? uint64_t(t.width / CITY_SEGMENT_TEXELS) : uint64_t(CITY_ROW_SEGMENTS);
    const uint64_t capacity = perRow * t.height;
    const uint64_t count = std::min<uint64_t>(city.manifest.segmentCount ? city.manifest.segmentCount : capacity, capacity);
    segments.reserve(size_t(count));
    for (uint64_t s = 0; s < count; ++s) {
        const uint32_t x = uint32_t(CITY_SEGMENT_TEXELS * (s % perRow)), y = uint32_t(s / perRow);
        segments.push_back({{bitsFloat(t.at(x, y, 0)), bitsFloat(t.at(x, y, 1))}, {bitsFloat(t.at(x, y, 2)), bitsFloat(t.at(x, y, 3))}});
    }
    return segments;
}

glm::vec2 nearestPoint(const WallLine& s, glm::vec2 p)
{
    const glm::vec2 ab = s.b - s.a;
    const float len2 = glm::dot(ab, ab);
    const float u = len2 > 0 ? std::clamp(glm::dot(p - s.a, ab) / len2, 0.0f, 1.0f) : 0.0f;
    return s.a + u * ab;
}

float distanceTo(const WallLine& s, glm::vec2 p) { return glm::length(p - nearestPoint(s, p)); }

uint8_t quantize(float value) { return uint8_t(std::clamp(std::lround(value / kGroundUnit), 0L, 255L)); }

} // namespace

GroundLayout makeGroundLayout(const BakedCity& city, size_t maxTexels)
{
    GroundLayout layout;
    const GridSpec& grid = city.manifest.grid;
    const std::vector<WallLine> segments = readSegments(city);
    const float extentX = float(grid.cellsX) * grid.cellSize, extentZ = float(grid.cellsZ) * grid.cellSize;
    if (segments.empty() || !(extentX > 0) || !(extentZ > 0)) {
        return layout; // one open texel: plain ground everywhere
    }
    float texel = std::max(1.0f, std::sqrt(extentX * extentZ / float(std::max<size_t>(maxTexels, 1))));
    texel = std::ceil(texel * 8.0f) / 8.0f;
    while (size_t(std::ceil(extentX / texel)) * size_t(std::ceil(extentZ / texel)) > maxTexels) {
        texel += 0.125f;
    }
    const uint32_t w = uint32_t(std::ceil(extentX / texel)), h = uint32_t(std::ceil(extentZ / texel));
    layout.originX = grid.originX;
    layout.originZ = grid.originZ;
    layout.texel = texel;
    layout.width = w;
    layout.height = h;
    const auto centre = [&](uint32_t i, uint32_t j) {
        return glm::vec2(layout.originX + (float(i) + 0.5f) * texel, layout.originZ + (float(j) + 0.5f) * texel);
    };

    // Seeds: each texel a wall passes through gets that wall (the nearer when several do).
    std::vector<uint32_t> nearest(size_t(w) * h, kNone);
    for (uint32_t id = 0; id < uint32_t(segments.size()); ++id) {
        const WallLine& s = segments[id];
        const int steps = 1 + int(std::ceil(glm::length(s.b - s.a) / (0.5f * texel)));
        for (int k = 0; k <= steps; ++k) {
            const glm::vec2 p = s.a + (s.b - s.a) * (float(k) / float(steps));
            const long i = long(std::floor((p.x - layout.originX) / texel)), j = long(std::floor((p.y - layout.originZ) / texel));
            if (i < 0 || j < 0 || i >= long(w) || j >= long(h)) {
                continue;
            }
            uint32_t& here = nearest[size_t(j) * w + size_t(i)];
            const glm::vec2 c = centre(uint32_t(i), uint32_t(j));
            if (here == kNone || distanceTo(s, c) < distanceTo(segments[here], c)) {
                here = id;
            }
        }
    }
    // Two raster passes over the 8 neighbours: a texel takes a neighbour's wall when that is nearer.
    const auto relax = [&](uint32_t i, uint32_t j, int di, int dj) {
        const long ni = long(i) + di, nj = long(j) + dj;
        if (ni < 0 || nj < 0 || ni >= long(w) || nj >= long(h)) {
            return;
        }
        const uint32_t candidate = nearest[size_t(nj) * w + size_t(ni)];
        uint32_t& here = nearest[size_t(j) * w + i];
        if (candidate == kNone || candidate == here) {
            return;
        }
        const glm::vec2 c = centre(i, j);
        if (here == kNone || distanceTo(segments[candidate], c) < distanceTo(segments[here], c)) {
            here = candidate;
        }
    };
    for (uint32_t j = 0; j < h; ++j) {
        for (uint32_t i = 0; i < w; ++i) {
            relax(i, j, -1, 0), relax(i, j, -1, -1), relax(i, j, 0, -1), relax(i, j, 1, -1);
        }
        for (uint32_t i = w; i-- > 0;) {
            relax(i, j, 1, 0);
        }
    }
    for (uint32_t j = h; j-- > 0;) {
        for (uint32_t i = w; i-- > 0;) {
            relax(i, j, 1, 0), relax(i, j, 1, 1), relax(i, j, 0, 1), relax(i, j, -1, 1);
        }
        for (uint32_t i = 0; i < w; ++i) {
            relax(i, j, -1, 0);
        }
    }

    // The distance to the walls at any point, through the nearest-wall raster.
    const auto wallDistance = [&](glm::vec2 p, float* out) {
        const long i = long(std::floor((p.x - layout.originX) / texel)), j = long(std::floor((p.y - layout.originZ) / texel));
        if (i < 0 || j < 0 || i >= long(w) || j >= long(h)) {
            return false;
        }
        const uint32_t id = nearest[size_t(j) * w + size_t(i)];
        *out = id == kNone ? std::numeric_limits<float>::infinity() : distanceTo(segments[id], p);
        return true;
    };
    layout.rgba.assign(size_t(w) * h * 4, 0);
    const float hitDistance = std::min(0.5f, 0.25f * texel);
    for (uint32_t j = 0; j < h; ++j) {
        for (uint32_t i = 0; i < w; ++i) {
            uint8_t* out = &layout.rgba[(size_t(j) * w + i) * 4];
            const uint32_t id = nearest[size_t(j) * w + i];
            const glm::vec2 c = centre(i, j);
            out[3] = 255;
            out[0] = 255;
            if (id == kNone) {
                continue;
            }
            const WallLine& s = segments[id];
            const glm::vec2 q = nearestPoint(s, c);
            const float d = glm::length(c - q);
            glm::vec2 n = d > 1e-4f ? (c - q) / d : glm::vec2(-(s.b.y - s.a.y), s.b.x - s.a.x);
            n = glm::length(n) > 0 ? glm::normalize(n) : glm::vec2(1, 0);
            float angle = std::atan2(n.x, -n.y); // the direction along the wall: n turned by -90 degrees
            if (angle < 0) {
                angle += kPi;
            }
            if (angle >= kPi) {
                angle -= kPi;
            }
            out[1] = uint8_t(std::min(255L, std::lround(angle / kPi * 256.0f) % 256));
            // Sphere tracing from c along dir to the next wall: the distance, or infinity past the open width.
            const auto across = [&](glm::vec2 dir, float start) {
                float travelled = 0, here = d;
                for (int step = 0; step < 64 && start + travelled <= kGroundOpenWidth; ++step) {
                    travelled += std::max(here, 0.5f * texel);
                    if (!wallDistance(c + dir * travelled, &here)) {
                        break;
                    }
                    if (here < hitDistance) {
                        return start + travelled + here;
                    }
                }
                return std::numeric_limits<float>::infinity();
            };
            float width = std::numeric_limits<float>::infinity();
            const glm::vec2 ab = s.b - s.a;
            const bool corner = d > 1e-3f && std::abs(glm::dot(c - q, ab)) > 1e-3f * glm::length(ab);
            if (d < 64.0f) {
                // Away from the nearest wall to the one opposite; past a wall's end (a street corner) also
                // square to the wall, or a crossing would measure its diagonal and count as open ground.
                width = across(n, d);
                if (corner && glm::length(ab) > 0) {
                    glm::vec2 square = glm::normalize(glm::vec2(-ab.y, ab.x));
                    square = glm::dot(square, c - q) >= 0 ? square : -square;
                    width = std::min(width, across(square, glm::dot(c - s.a, square)));
                }
            }
            bool crossing = false;
            if (!(width <= kGroundOpenWidth) && d < 20.0f) {
                // Nothing opposite: open land, or a crossing / T-junction whose far side is a street. Walls
                // within 40 m in two or more other directions (of 8, not toward the nearest wall) make it a
                // street; lone buildings in open land keep their grass.
                int hits = 0;
                float nearestHit = std::numeric_limits<float>::infinity();
                for (int k = 0; k < 8; ++k) {
                    const float a = float(k) * (kPi / 4.0f);
                    const glm::vec2 dir(std::cos(a), std::sin(a));
                    if (glm::dot(dir, -n) > 0.7f) {
                        continue;
                    }
                    float travelled = 0, here = d;
                    for (int step = 0; step < 48 && travelled <= 40.0f; ++step) {
                        travelled += std::max(here, 0.5f * texel);
                        if (!wallDistance(c + dir * travelled, &here)) {
                            break;
                        }
                        if (here < hitDistance) {
                            const glm::vec2 p = c + dir * travelled;
                            const long hi = long(std::floor((p.x - layout.originX) / texel)), hj = long(std::floor((p.y - layout.originZ) / texel));
                            if (nearest[size_t(hj) * w + size_t(hi)] != id) { // the nearest wall itself does not count
                                ++hits;
                                nearestHit = std::min(nearestHit, travelled + here);
                            }
                            break;
                        }
                    }
                }
                if (hits >= 2) {
                    width = std::clamp(d + nearestHit, 2.0f * d, kGroundOpenWidth);
                    crossing = true;
                }
            }
            out[2] = corner || crossing ? 1 : 0;
            if (width <= kGroundOpenWidth) {
                const float side = std::abs(n.x) >= std::abs(n.y) ? (n.x >= 0 ? 1.0f : -1.0f) : (n.y >= 0 ? 1.0f : -1.0f);
                const float v = std::clamp((d - 0.5f * width) * side, -31.75f, 31.75f);
                out[0] = uint8_t(128 + std::lround(v / kGroundUnit));
                out[3] = uint8_t(std::min(254L, std::lround(width / kGroundUnit)));
            } else {
                out[0] = quantize(d);
            }
        }
    }
    return layout;
}

GroundSample sampleGroundLayout(const GroundLayout& layout, float x, float z)
{
    GroundSample sample;
    const float gx = (x - layout.originX) / layout.texel - 0.5f, gz = (z - layout.originZ) / layout.texel - 0.5f;
    if (gx < -0.5f || gz < -0.5f || gx > float(layout.width) - 0.5f || gz > float(layout.height) - 0.5f) {
        return sample;
    }
    const long i0 = long(std::floor(gx)), j0 = long(std::floor(gz));
    const float fx = gx - float(i0), fz = gz - float(j0);
    const auto texel = [&](long i, long j) {
        i = std::clamp(i, 0L, long(layout.width) - 1);
        j = std::clamp(j, 0L, long(layout.height) - 1);
        return &layout.rgba[(size_t(j) * layout.width + size_t(i)) * 4];
    };
    const uint8_t* t[4] = {texel(i0, j0), texel(i0 + 1, j0), texel(i0, j0 + 1), texel(i0 + 1, j0 + 1)};
    const float wt[4] = {(1 - fx) * (1 - fz), fx * (1 - fz), (1 - fx) * fz, fx * fz};
    // Open or street: the side the bilinear weights favour (a smooth boundary, not the texel grid), then
    // the bilinear mean of that side's texels alone.
    float openWeight = 0;
    for (int k = 0; k < 4; ++k) {
        openWeight += t[k][3] == 255 ? wt[k] : 0.0f;
    }
    sample.open = openWeight >= 0.5f;
    float r = 0, a = 0, sum = 0, best = -1;
    for (int k = 0; k < 4; ++k) {
        if ((t[k][3] == 255) == sample.open) {
            r += wt[k] * float(t[k][0]);
            a += wt[k] * float(t[k][3]);
            sum += wt[k];
            if (wt[k] > best) {
                best = wt[k];
                sample.angle = float(t[k][1]) / 256.0f * kPi;
                sample.corner = t[k][2] != 0;
            }
        }
    }
    r /= sum;
    a /= sum;
    if (sample.open) {
        sample.distance = r * kGroundUnit;
    } else {
        sample.width = a * kGroundUnit;
        sample.centre = (r - 128.0f) * kGroundUnit;
        sample.distance = std::max(0.0f, 0.5f * sample.width - std::abs(sample.centre));
    }
    return sample;
}

GroundKind classifyGround(const GroundSample& s, float along)
{
    if (s.open) {
        return s.distance < 2.5f ? GroundKind::Pavement : s.distance < 5.0f ? GroundKind::Earth : GroundKind::Grass;
    }
    if (s.width < 6.0f) {
        return GroundKind::Pavement;
    }
    const float pavement = std::clamp(0.15f * s.width, 1.5f, 4.0f);
    if (s.distance < pavement) {
        return GroundKind::Pavement;
    }
    if (s.distance < pavement + 0.15f) {
        return GroundKind::Kerb;
    }
    const float dash = along / 6.0f - std::floor(along / 6.0f);
    if (s.width >= 9.0f && !s.corner && std::abs(s.centre) < 0.075f && dash < 0.5f) {
        return GroundKind::Marking;
    }
    return GroundKind::Roadway;
}

} // namespace city
