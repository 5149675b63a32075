#include "city/image_compare.h"
#include "city/error.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace city {

int classOfColor(uint32_t rgb) {
    for (size_t c = 0; c < kClassColors.size(); ++c)
        if (kClassColors[c] == rgb)
            return int(c);
    return -1;
}

namespace {

std::vector<uint32_t> colors(const ImageRGBA8& image) {
    std::vector<uint32_t> out(size_t(image.width) * size_t(image.height));
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            out[size_t(y) * size_t(image.width) + size_t(x)] = image.rgb(x, y);
    return out;
}

// True where the 3x3 neighbourhood of pixel i in `c` holds `rgb`.
bool neighbourhoodHolds(const std::vector<uint32_t>& c, int w, int h, size_t i, uint32_t rgb) {
    const int x = int(i % size_t(w)), y = int(i / size_t(w));
    for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, h - 1); ++ny)
        for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, w - 1); ++nx)
            if (c[size_t(ny) * size_t(w) + size_t(nx)] == rgb)
                return true;
    return false;
}

bool isSurface(int cls) { return cls == CITY_CLASS_WALL || cls == CITY_CLASS_SHOP || cls == CITY_CLASS_CEILING; }
bool isOpen(int cls) { return cls == CITY_CLASS_GROUND || cls == CITY_CLASS_SKY; }

void checkSizes(const ImageRGBA8& test, const ImageRGBA8& reference) {
    if (test.width != reference.width || test.height != reference.height)
        throw Error(ExitCode::Runtime, "cannot compare a " + std::to_string(test.width) + "x" + std::to_string(test.height) +
                                           " image with a " + std::to_string(reference.width) + "x" +
                                           std::to_string(reference.height) + " one");
}

// Per pixel: 0 same, 1 edge difference, 2 interior difference, 3 see-through, 4 unclassified colour.
std::vector<uint8_t> classify(const ImageRGBA8& test, const ImageRGBA8& reference, ImageComparison* summary) {
    checkSizes(test, reference);
    const int w = test.width, h = test.height;
    const std::vector<uint32_t> ct = colors(test), cr = colors(reference);
    std::vector<uint8_t> kind(ct.size(), 0);
    ImageComparison s;
    s.width = w;
    s.height = h;
    s.pixels = ct.size();
    for (size_t i = 0; i < ct.size(); ++i) {
        const int kt = classOfColor(ct[i]), kr = classOfColor(cr[i]);
        if (kt < 0)
            ++s.unclassifiedTest;
        if (kr < 0)
            ++s.unclassifiedReference;
        if (ct[i] == cr[i])
            continue;
        ++s.differing;
        if (kt < 0 || kr < 0)
            kind[i] = 4;
        if (neighbourhoodHolds(cr, w, h, i, ct[i])) {
            ++s.edge;
            if (!kind[i])
                kind[i] = 1;
            continue;
        }
        ++s.interior;
        if (kt >= 0 && kr >= 0) {
            ++s.confusion[size_t(kr)][size_t(kt)];
            kind[i] = 2;
            if (isOpen(kt) && isSurface(kr)) {
                ++s.seeThrough;
                kind[i] = 3;
                if (s.seeThroughAt.size() < 8)
                    s.seeThroughAt.push_back({int(i % size_t(w)), int(i / size_t(w))});
            }
        }
    }
    if (summary)
        *summary = s;
    return kind;
}

} // namespace

ImageComparison compareClassImages(const ImageRGBA8& test, const ImageRGBA8& reference) {
    ImageComparison s;
    classify(test, reference, &s);
    return s;
}

ImageRGBA8 shopsAsWalls(const ImageRGBA8& image) {
    ImageRGBA8 out = image;
    for (size_t i = 0; i + 3 < out.pixels.size(); i += 4) {
        uint8_t* p = out.pixels.data() + i;
        if ((uint32_t(p[0]) << 16 | uint32_t(p[1]) << 8 | p[2]) == CITY_COLOR_SHOP) {
            p[0] = uint8_t(CITY_COLOR_WALL >> 16);
            p[1] = uint8_t((CITY_COLOR_WALL >> 8) & 255);
            p[2] = uint8_t(CITY_COLOR_WALL & 255);
        }
    }
    return out;
}

ImageRGBA8 diffImage(const ImageRGBA8& test, const ImageRGBA8& reference) {
    const std::vector<uint8_t> kind = classify(test, reference, nullptr);
    ImageRGBA8 out;
    out.width = test.width;
    out.height = test.height;
    out.pixels.resize(reference.pixels.size());
    static constexpr uint32_t kKindColor[5] = {0, 0x808080u, 0xFF0000u, 0xFF00FFu, 0xFFFFFFu};
    for (size_t i = 0; i < kind.size(); ++i) {
        uint8_t* p = out.pixels.data() + 4 * i;
        if (kind[i] == 0) {
            for (int c = 0; c < 3; ++c)
                p[c] = uint8_t(reference.pixels[4 * i + size_t(c)] / 4);
        } else {
            const uint32_t rgb = kKindColor[kind[i]];
            p[0] = uint8_t(rgb >> 16);
            p[1] = uint8_t(rgb >> 8);
            p[2] = uint8_t(rgb);
        }
        p[3] = 255;
    }
    return out;
}

std::string describe(const ImageComparison& s) {
    const double n = s.pixels ? double(s.pixels) : 1.0;
    char line[256];
    std::snprintf(line, sizeof line,
                  "differing %.3f%% (edge %.3f%%, interior %.3f%% = %llu px), see-through %llu, unclassified %llu/%llu",
                  100.0 * double(s.differing) / n, 100.0 * double(s.edge) / n, 100.0 * double(s.interior) / n,
                  static_cast<unsigned long long>(s.interior), static_cast<unsigned long long>(s.seeThrough),
                  static_cast<unsigned long long>(s.unclassifiedTest),
                  static_cast<unsigned long long>(s.unclassifiedReference));
    std::string out = line;
    if (!s.seeThroughAt.empty()) {
        out += ", see-through at";
        for (const auto& p : s.seeThroughAt)
            out += " (" + std::to_string(p[0]) + "," + std::to_string(p[1]) + ")";
    }
    return out;
}

void writeComparisonPng(const ImageRGBA8& test, const ImageRGBA8& reference, const std::filesystem::path& file) {
    checkSizes(test, reference);
    const ImageRGBA8 diff = diffImage(test, reference);
    const int w = test.width, h = test.height, gap = 4;
    ImageRGBA8 out;
    out.width = 3 * w + 2 * gap;
    out.height = h;
    out.pixels.assign(size_t(out.width) * size_t(h) * 4, 255); // white gaps
    const ImageRGBA8* panels[3] = {&test, &reference, &diff};
    for (int k = 0; k < 3; ++k)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const uint8_t* src = panels[k]->pixels.data() + 4 * (size_t(y) * size_t(w) + size_t(x));
                uint8_t* dst = out.pixels.data() + 4 * (size_t(y) * size_t(out.width) + size_t(k * (w + gap) + x));
                for (int c = 0; c < 4; ++c)
                    dst[c] = src[c];
            }
    writePng(out, file);
}

} // namespace city
