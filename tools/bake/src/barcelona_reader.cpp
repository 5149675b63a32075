// Barcelona-style text format (thesis 4.1.1), strict, line by line over a memory buffer.
// The grammar, limits and an example are in formats/BARCELONA.md; keep the two in step.
#include "city/input_readers.h"

#include "input_text_scanner.h"

#include <limits>

namespace city {

namespace {

using input_detail::LineScanner;

constexpr int64_t kMaxBuildings = 1 << 24;
constexpr int64_t kMaxFacesPerBuilding = 10'000'000;
constexpr int64_t kMaxVerticesPerFace = 1000;
constexpr int64_t kMaxTexture = (1 << 24) - 1;

// Moves to the next line holding a token; false at the end of the file.
bool nextContentLine(LineScanner& in) {
    while (in.nextLine())
        if (!in.atEndOfLine()) return true;
    return false;
}

// The message is built only on failure: this runs once per line of multi-million-line files.
template <class Describe> void expectEndOfLine(LineScanner& in, Describe describe) {
    std::string_view extra = in.nextToken();
    if (!extra.empty()) in.failToken(extra, "trailing garbage after " + describe());
}

std::string faceName(int64_t face, int64_t building) {
    return "face " + std::to_string(face) + " of building " + std::to_string(building);
}

} // namespace

InputScene readBarcelona(const std::filesystem::path& file) {
    InputScene scene;
    scene.sourceName = file.string();
    const std::string data = input_detail::readWholeFile(file);
    LineScanner in(scene.sourceName, data);

    // A vertex line takes at least 10 bytes ("0 0 0 0 0\n"): never trust declared counts for reserving.
    const std::size_t cornerEstimate = data.size() / 24;
    scene.vertices.reserve(cornerEstimate);
    scene.cornerVertex.reserve(cornerEstimate);
    scene.cornerUV.reserve(cornerEstimate);
    scene.faces.reserve(cornerEstimate / 4);

    if (!nextContentLine(in)) in.fail("empty file: expected the number of buildings");
    const int64_t buildings = in.parseInteger(in.nextToken(), 0, kMaxBuildings, "building count");
    expectEndOfLine(in, [] { return std::string("the building count"); });
    scene.buildingCount = uint32_t(buildings);

    for (int64_t b = 0; b < buildings; ++b) {
        if (!nextContentLine(in))
            in.fail("truncated file: expected " + std::to_string(buildings) + " buildings, found " + std::to_string(b));
        const int64_t faces = in.parseInteger(in.nextToken(), 0, kMaxFacesPerBuilding, "face count");
        expectEndOfLine(in, [b] { return "the face count of building " + std::to_string(b); });
        scene.buildings.emplace_back().id = std::to_string(b); // the record number, from 0 as in messages

        for (int64_t f = 0; f < faces; ++f) {
            if (!nextContentLine(in))
                in.fail("truncated file: expected " + std::to_string(faces) + " faces for building " + std::to_string(b) +
                        ", found " + std::to_string(f));
            // Face header: primitive texture vertex-count.
            const std::string_view primTok = in.nextToken();
            const std::string_view texTok = in.nextToken();
            const std::string_view countTok = in.nextToken();
            if (countTok.empty())
                in.fail("expected 'primitive texture vertex-count' for " + faceName(f, b) + ", found " +
                        std::to_string(texTok.empty() ? 1 : 2) + " token(s)");
            const int64_t primitive = in.parseInteger(primTok, 0, kMaxVerticesPerFace, "primitive code");
            if (primitive == 1 || primitive == 2)
                in.failToken(primTok, "primitive code must be 0 (polygon), 3 (triangle), 4 (quad) or the corner count");
            const int64_t texture = in.parseInteger(texTok, -1, kMaxTexture, "texture index");
            const int64_t corners = in.parseInteger(countTok, 3, kMaxVerticesPerFace, "vertex count");
            if (primitive != 0 && primitive != corners)
                in.failToken(countTok, "vertex count does not match primitive " + std::to_string(primitive) + ": count");
            expectEndOfLine(in, [f, b] { return "the face header of " + faceName(f, b); });

            if (scene.cornerVertex.size() + std::size_t(corners) > std::numeric_limits<uint32_t>::max())
                in.fail("too many vertices for one scene (more than 2^32 corners)");
            InputFace face;
            face.firstCorner = uint32_t(scene.cornerVertex.size());
            face.cornerCount = uint32_t(corners);
            face.building = uint32_t(b);
            face.texture = int32_t(texture);
            face.sourceLine = uint32_t(std::min<std::size_t>(in.lineNumber(), std::numeric_limits<uint32_t>::max()));

            for (int64_t k = 0; k < corners; ++k) {
                if (!nextContentLine(in))
                    in.fail("truncated file: expected " + std::to_string(corners) + " vertices for " + faceName(f, b) +
                            ", found " + std::to_string(k));
                std::string_view tok[5];
                int n = 0;
                for (; n < 5; ++n) {
                    tok[n] = in.nextToken();
                    if (tok[n].empty()) break;
                }
                if (n < 5)
                    in.fail("expected 5 numbers 'x y z u v' for vertex " + std::to_string(k) + " of " + faceName(f, b) +
                            ", found " + std::to_string(n) + (n == 3 ? " (a face header? the previous face may be short)" : ""));
                const glm::dvec3 p(in.parseCoordinate(tok[0], "x coordinate"), in.parseCoordinate(tok[1], "y coordinate"),
                                   in.parseCoordinate(tok[2], "z coordinate"));
                const glm::dvec2 uv(in.parseCoordinate(tok[3], "u texture coordinate"),
                                    in.parseCoordinate(tok[4], "v texture coordinate"));
                expectEndOfLine(in, [] { return std::string("vertex 'x y z u v'"); });
                scene.cornerVertex.push_back(uint32_t(scene.vertices.size()));
                scene.vertices.push_back(p);
                scene.cornerUV.push_back(uv);
            }
            scene.faces.push_back(face);
        }
    }
    if (nextContentLine(in))
        in.failToken(in.nextToken(), "trailing data after the last of " + std::to_string(buildings) + " buildings:");
    return scene;
}

} // namespace city
