// Wavefront OBJ: a strict pre-pass of our own, then OpenMesh 9.0 reading the same file as a PolyMesh,
// compared face by face.
//
// Design decision: the pre-pass is authoritative and the InputScene is built from it alone.
// OpenMesh's OBJ reader cannot be trusted to keep a file's faces (research/reliability.md section 2):
// it skips `v` lines it cannot parse (shifting every later index), drops faces with bad indices or
// repeated corners, and adds faces at complex edges (three walls sharing an edge, doubled faces, both
// normal in cities) only by duplicating their vertices. Building the scene from OpenMesh's mesh would
// therefore lose or rewire exactly the faces a city file is full of. So the pre-pass rejects every
// malformed line with file:line, builds the scene in file order, and OpenMesh is used for what it is
// good at: an independent second reading of the file whose topology (vertex handles, valences,
// non-manifold flags) we compare with ours. Every disagreement is counted in ObjReadReport, never
// silently resolved, and nothing the file defines is lost from the scene.
#include "city/input_readers.h"

#include "input_text_scanner.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>
#include <unordered_map>

namespace city {

namespace {

using input_detail::LineScanner;

constexpr uint32_t kNoIndex = std::numeric_limits<uint32_t>::max();

// Double-precision points so that OpenMesh keeps what it parsed (its OBJ reader may still parse floats).
struct DoubleTraits : public OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
    using TexCoord2D = OpenMesh::Vec2d;
    VertexAttributes(OpenMesh::Attributes::Status);
    FaceAttributes(OpenMesh::Attributes::Status);
};
using ObjPolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

// Everything the pre-pass collects beyond the scene itself.
struct PrePass {
    InputScene scene;
    std::vector<glm::dvec2> texcoords;  // the file's `vt` list
    std::vector<uint32_t> cornerTexcoord; // per corner: index into texcoords, kNoIndex when none
    std::vector<uint32_t> faceObject, faceGroup; // interned `o` / `g` names per face (kNoIndex: none yet)
    bool anyObject = false;
    uint64_t facesWithUV = 0;
};

// Interns group names; kNoIndex stands for "before any statement of this kind".
class NameTable {
public:
    uint32_t intern(std::string_view name) {
        auto [it, inserted] = ids_.try_emplace(std::string(name), uint32_t(ids_.size()));
        if (inserted) names_.emplace_back(name);
        return it->second;
    }
    uint32_t size() const { return uint32_t(ids_.size()); }
    const std::string& name(uint32_t id) const { return names_[id]; }

private:
    std::unordered_map<std::string, uint32_t> ids_;
    std::vector<std::string> names_; // by id
};

// Resolves one OBJ index (1-based, or negative relative to the current end) against `count` entries.
uint32_t resolveIndex(const LineScanner& in, std::string_view token, int64_t index, std::size_t count, const char* kind,
                      const char* plural) {
    if (index == 0) in.failToken(token, std::string(kind) + " index 0 is invalid (OBJ indices start at 1) in corner");
    int64_t resolved = index > 0 ? index - 1 : int64_t(count) + index;
    if (resolved < 0 || resolved >= int64_t(count))
        in.failToken(token, std::string(index < 0 ? "relative " : "") + kind + " index " + std::to_string(index) +
                                " out of range (" + std::to_string(count) + " " + plural + " defined so far) in corner");
    return uint32_t(resolved);
}

// Parses a signed integer prefix of [p, end) and advances p past it; fails the token otherwise.
int64_t parseIndexPrefix(const LineScanner& in, std::string_view token, const char*& p, const char* end) {
    int64_t value = 0;
    auto [ptr, ec] = std::from_chars(p, end, value, 10);
    if (ec == std::errc::result_out_of_range) in.failToken(token, "index out of range in face corner");
    if (ec != std::errc()) in.failToken(token, "unparsable face corner");
    p = ptr;
    return value;
}

void parseVertexNumbers(LineScanner& in, double* out, int minCount, int maxCount, const char* statement,
                        const char* const* names, int& count) {
    count = 0;
    for (;;) {
        std::string_view tok = in.nextToken();
        if (tok.empty()) break;
        if (count == maxCount) in.failToken(tok, std::string("trailing garbage after '") + statement + "' numbers:");
        out[count] = in.parseCoordinate(tok, names[count]);
        ++count;
    }
    if (count < minCount)
        in.fail(std::string("'") + statement + "' needs at least " + std::to_string(minCount) + " numbers, found " +
                std::to_string(count));
}

bool hasByteOrderMark(std::string_view data) {
    return data.size() >= 3 && static_cast<unsigned char>(data[0]) == 0xEF && static_cast<unsigned char>(data[1]) == 0xBB &&
           static_cast<unsigned char>(data[2]) == 0xBF;
}

// Does the file start with a byte-order mark or hold a `\` line continuation? OpenMesh's OBJ reader knows
// neither (it would skip the first statement and split the continued one), so then it reads a normalised
// copy. A streaming scan: far cheaper than either reading.
bool needsNormalisingForOpenMesh(const std::string& name) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(name.c_str(), "rb"), &std::fclose);
    if (!f) return false;
    std::vector<char> buffer(1 << 20);
    bool first = true;
    char previous = 0, beforePrevious = 0; // the last two bytes of the previous chunk
    std::size_t n;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), f.get())) > 0) {
        if (first && hasByteOrderMark(std::string_view(buffer.data(), n))) return true;
        first = false;
        for (std::size_t i = 0; i < n; ++i) {
            if (buffer[i] != '\n') continue;
            const char p1 = i >= 1 ? buffer[i - 1] : previous;
            const char p2 = i >= 2 ? buffer[i - 2] : i == 1 ? previous : beforePrevious;
            if (p1 == '\\' || (p1 == '\r' && p2 == '\\')) return true;
        }
        beforePrevious = n >= 2 ? buffer[n - 2] : previous;
        previous = buffer[n - 1];
    }
    return false;
}

// The file as OpenMesh can read it: no byte-order mark, continuation lines joined (with a space).
std::string normalisedForOpenMesh(const std::string& data) {
    std::string_view text = data;
    if (hasByteOrderMark(text)) text.remove_prefix(3);
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '\\') {
            if (i + 1 < text.size() && text[i + 1] == '\n') {
                out.push_back(' ');
                ++i;
                continue;
            }
            if (i + 2 < text.size() && text[i + 1] == '\r' && text[i + 2] == '\n') {
                out.push_back(' ');
                i += 2;
                continue;
            }
        }
        out.push_back(text[i]);
    }
    return out;
}

PrePass prePass(const std::string& name, const std::string& data, ObjReadReport& report) {
    PrePass pp;
    InputScene& scene = pp.scene;
    scene.sourceName = name;
    // Exporters (Windows tools) may start the file with a UTF-8 byte-order mark and break long lines with `\`.
    std::string_view text = data;
    if (hasByteOrderMark(text)) text.remove_prefix(3);
    LineScanner in(name, text);
    in.allowLineContinuations();
    NameTable objects, groups, materials;
    uint32_t currentObject = kNoIndex, currentGroup = kNoIndex;
    int32_t currentMaterial = -1;
    std::size_t normalCount = 0;

    const std::size_t estimate = data.size() / 32;
    scene.vertices.reserve(estimate);
    scene.faces.reserve(estimate / 2);
    scene.cornerVertex.reserve(estimate * 2);

    static const char* const kVNames[] = {"x coordinate", "y coordinate", "z coordinate", "w or red", "green", "blue"};
    static const char* const kVtNames[] = {"u texture coordinate", "v texture coordinate", "w texture coordinate"};
    static const char* const kVnNames[] = {"normal x", "normal y", "normal z"};

    while (in.nextLine()) {
        std::string_view key = in.nextToken();
        if (key.empty()) continue;
        if (key == "v") {
            double c[6];
            int n = 0;
            parseVertexNumbers(in, c, 3, 6, "v", kVNames, n);
            if (n == 5) in.fail("'v' takes 3 (x y z), 4 (x y z w) or 6 (x y z r g b) numbers, found 5");
            if (scene.vertices.size() >= std::numeric_limits<uint32_t>::max()) in.fail("too many vertices (more than 2^32)");
            scene.vertices.emplace_back(c[0], c[1], c[2]);
            ++report.vertexLines;
        } else if (key == "f") {
            const std::size_t first = scene.cornerVertex.size();
            int form = -1; // 0: v, 1: v/vt, 2: v//vn, 3: v/vt/vn
            for (;;) {
                std::string_view tok = in.nextToken();
                if (tok.empty()) break;
                const char* p = tok.data();
                const char* end = p + tok.size();
                int64_t ti = 0, ni = 0;
                bool hasT = false, hasN = false;
                const int64_t vi = parseIndexPrefix(in, tok, p, end);
                if (p < end && *p == '/') {
                    ++p;
                    if (p < end && *p != '/') {
                        ti = parseIndexPrefix(in, tok, p, end);
                        hasT = true;
                    }
                    if (p < end && *p == '/') {
                        ++p;
                        ni = parseIndexPrefix(in, tok, p, end);
                        hasN = true;
                    }
                    if (!hasT && !hasN) in.failToken(tok, "unparsable face corner");
                }
                if (p != end) in.failToken(tok, "unparsable face corner");
                const int thisForm = (hasT ? 1 : 0) + (hasN ? 2 : 0);
                if (form >= 0 && thisForm != form) in.failToken(tok, "face mixes corner forms (v, v/vt, v//vn, v/vt/vn) at corner");
                form = thisForm;
                const uint32_t v = resolveIndex(in, tok, vi, scene.vertices.size(), "vertex", "vertices");
                const uint32_t t = hasT ? resolveIndex(in, tok, ti, pp.texcoords.size(), "texture coordinate", "texture coordinates") : kNoIndex;
                if (hasN) resolveIndex(in, tok, ni, normalCount, "normal", "normals");
                if (scene.cornerVertex.size() >= std::numeric_limits<uint32_t>::max() - 1)
                    in.fail("too many face corners for one scene (more than 2^32)");
                scene.cornerVertex.push_back(v);
                pp.cornerTexcoord.push_back(t);
            }
            const std::size_t count = scene.cornerVertex.size() - first;
            if (count < 3) in.fail("face needs at least 3 vertices, found " + std::to_string(count));
            for (std::size_t a = first; a < scene.cornerVertex.size(); ++a)
                for (std::size_t b = a + 1; b < scene.cornerVertex.size(); ++b)
                    if (scene.cornerVertex[a] == scene.cornerVertex[b]) {
                        ++report.facesWithRepeatedVertex;
                        a = b = scene.cornerVertex.size(); // count the face once
                    }
            InputFace face;
            face.firstCorner = uint32_t(first);
            face.cornerCount = uint32_t(count);
            face.texture = currentMaterial;
            face.sourceLine = uint32_t(std::min<std::size_t>(in.lineNumber(), std::numeric_limits<uint32_t>::max()));
            scene.faces.push_back(face);
            pp.faceObject.push_back(currentObject);
            pp.faceGroup.push_back(currentGroup);
            if (form & 1) ++pp.facesWithUV;
            ++report.faceLines;
        } else if (key == "vt") {
            double c[3] = {0, 0, 0};
            int n = 0;
            parseVertexNumbers(in, c, 1, 3, "vt", kVtNames, n);
            if (pp.texcoords.size() >= std::numeric_limits<uint32_t>::max()) in.fail("too many texture coordinates (more than 2^32)");
            pp.texcoords.emplace_back(c[0], c[1]);
            ++report.texcoordLines;
        } else if (key == "vn") {
            double c[3];
            int n = 0;
            parseVertexNumbers(in, c, 3, 3, "vn", kVnNames, n);
            ++normalCount;
            ++report.normalLines;
        } else if (key == "o") {
            currentObject = objects.intern(in.rest());
            pp.anyObject = true;
        } else if (key == "g") {
            currentGroup = groups.intern(in.rest());
        } else if (key == "usemtl") {
            std::string_view material = in.rest();
            if (material.empty()) in.fail("'usemtl' needs a material name");
            currentMaterial = int32_t(materials.intern(material));
        } else if (key == "mtllib" || key == "s" || key == "l" || key == "p") {
            in.rest();
            ++report.ignoredStatements;
        } else {
            in.failToken(key, "unsupported OBJ statement");
        }
        if (!in.atEndOfLine()) in.failToken(in.nextToken(), "trailing garbage:");
    }

    // Buildings: the `o` objects when the file has any (then `g` only groups parts of a building),
    // otherwise the `g` groups; numbered in order of their first face. A file without either is one building.
    const std::vector<uint32_t>& key = pp.anyObject ? pp.faceObject : pp.faceGroup;
    // Each building's id is its `o` (or `g`) name as the file spells it; faces before the first one: "".
    const NameTable& names = pp.anyObject ? objects : groups;
    std::unordered_map<uint32_t, uint32_t> buildingOf;
    for (std::size_t i = 0; i < scene.faces.size(); ++i) {
        auto [it, inserted] = buildingOf.try_emplace(key[i], uint32_t(buildingOf.size()));
        scene.faces[i].building = it->second;
        if (inserted) scene.buildings.emplace_back().id = key[i] == kNoIndex ? std::string() : names.name(key[i]);
    }
    scene.buildingCount = uint32_t(buildingOf.size());

    // Per-corner UVs only when every face has them (the scene's UVs are all or nothing).
    if (pp.facesWithUV > 0 && pp.facesWithUV == scene.faces.size()) {
        scene.cornerUV.resize(scene.cornerVertex.size());
        for (std::size_t c = 0; c < scene.cornerVertex.size(); ++c) scene.cornerUV[c] = pp.texcoords[pp.cornerTexcoord[c]];
    } else if (pp.facesWithUV > 0) {
        report.uvsDropped = true;
    }
    return pp;
}

// Redirects OpenMesh's global log streams (omerr, omlog, omout) into a string for the lifetime of the
// object, by pointing the streams themselves at our buffer. OpenMesh's own connect()/disconnect() is not
// used: disconnect() leaks the target it removes, on every call. The streams are process-wide, so reads
// through OpenMesh are serialised.
class OpenMeshLogCapture {
public:
    OpenMeshLogCapture() : lock_(mutex()) {
        omerr().flush();
        omlog().flush();
        omout().flush();
        err_ = omerr().rdbuf(text_.rdbuf());
        log_ = omlog().rdbuf(text_.rdbuf());
        out_ = omout().rdbuf(text_.rdbuf());
    }
    ~OpenMeshLogCapture() {
        omerr().rdbuf(err_);
        omlog().rdbuf(log_);
        omout().rdbuf(out_);
    }
    OpenMeshLogCapture(const OpenMeshLogCapture&) = delete;
    OpenMeshLogCapture& operator=(const OpenMeshLogCapture&) = delete;

    std::string text() const { return text_.str(); }

private:
    static std::mutex& mutex() {
        static std::mutex m;
        return m;
    }
    std::lock_guard<std::mutex> lock_;
    std::ostringstream text_;
    std::streambuf* err_ = nullptr;
    std::streambuf* log_ = nullptr;
    std::streambuf* out_ = nullptr;
};

// Does OpenMesh's face `fh` have the corners of the file's face `f` (in cyclic order)? A corner matches
// by vertex handle, or, for a vertex OpenMesh duplicated at a complex edge, by position.
bool sameFace(const ObjPolyMesh& mesh, OpenMesh::FaceHandle fh, const InputScene& scene, const InputFace& f,
              std::vector<int>& handles) {
    handles.clear();
    for (auto vh : mesh.fv_range(fh)) handles.push_back(vh.idx());
    if (handles.size() != f.cornerCount) return false;
    const std::size_t n = handles.size();
    const int fileVertices = int(scene.vertices.size());
    auto cornerMatches = [&](std::size_t omCorner, uint32_t k) {
        const uint32_t expected = scene.cornerVertex[f.firstCorner + k];
        const int h = handles[omCorner];
        if (h == int(expected)) return true;
        if (h < fileVertices) return false;
        const auto p = mesh.point(OpenMesh::VertexHandle(h));
        const glm::dvec3& q = scene.vertices[expected];
        for (int a = 0; a < 3; ++a) // OpenMesh's OBJ reader parses floats: compare at float precision
            if (std::fabs(p[a] - q[a]) > 2e-7 * std::max(1.0, std::fabs(q[a]))) return false;
        return true;
    };
    for (std::size_t r = 0; r < n; ++r) {
        bool all = true;
        for (uint32_t k = 0; k < n && all; ++k) all = cornerMatches((r + k) % n, k);
        if (all) return true;
    }
    return false;
}

// OpenMesh's own reading of the file (the first half of the cross-check; needs nothing from the pre-pass).
struct OpenMeshReading {
    ObjPolyMesh mesh;
    bool ok = false;
    std::string log;
};

void readWithOpenMesh(const std::string& name, bool texcoords, OpenMeshReading& out) {
    out.mesh.request_vertex_status();
    out.mesh.request_face_status();
    OpenMesh::IO::Options opt;
    if (texcoords) {
        out.mesh.request_halfedge_texcoords2D();
        opt += OpenMesh::IO::Options::FaceTexCoord;
    }
    OpenMeshLogCapture capture;
    if (needsNormalisingForOpenMesh(name)) {
        std::istringstream normalised(normalisedForOpenMesh(input_detail::readWholeFile(name)));
        out.ok = OpenMesh::IO::read_mesh(out.mesh, normalised, ".obj", opt);
    } else {
        out.ok = OpenMesh::IO::read_mesh(out.mesh, name, opt);
    }
    out.log = capture.text().substr(0, 4096);
}

// The second half: OpenMesh's mesh against the pre-pass scene, face by face.
void compareWithOpenMesh(const OpenMeshReading& reading, const InputScene& scene, ObjReadReport& report) {
    const ObjPolyMesh& mesh = reading.mesh;
    const bool ok = reading.ok;
    report.openMeshLog = reading.log;
    report.openMeshChecked = true;
    report.openMeshVertices = mesh.n_vertices();
    report.openMeshFaces = mesh.n_faces();
    if (!ok) {
        // Our pre-pass accepted the file; OpenMesh did not. The scene stands, the report says so.
        report.openMeshDroppedFaces = scene.faces.size();
        return;
    }
    for (auto fh : mesh.faces())
        if (mesh.status(fh).fixed_nonmanifold()) ++report.openMeshNonManifoldFaces;
    if (mesh.n_vertices() > scene.vertices.size()) report.openMeshDuplicatedVertices = mesh.n_vertices() - scene.vertices.size();

    // Walk both face lists in file order. OpenMesh only ever drops faces or keeps them in order, so a
    // mismatch is either a run of dropped faces (found again within a short lookahead) or an altered face.
    constexpr std::size_t kLookahead = 16;
    std::vector<int> handles;
    std::size_t j = 0;
    const std::size_t fileFaces = scene.faces.size();
    for (auto fh : mesh.faces()) {
        if (j >= fileFaces) {
            ++report.openMeshAlteredFaces; // OpenMesh made more faces than the file has
            continue;
        }
        if (sameFace(mesh, fh, scene, scene.faces[j], handles)) {
            ++j;
            continue;
        }
        std::size_t skip = 1;
        while (skip <= kLookahead && j + skip < fileFaces && !sameFace(mesh, fh, scene, scene.faces[j + skip], handles)) ++skip;
        if (skip <= kLookahead && j + skip < fileFaces) {
            report.openMeshDroppedFaces += skip;
            j += skip + 1;
        } else {
            ++report.openMeshAlteredFaces;
            ++j;
        }
    }
    if (j < fileFaces) report.openMeshDroppedFaces += fileFaces - j;
}

} // namespace

InputScene readObj(const std::filesystem::path& file, ObjReadReport& report, const ObjReadOptions& options) {
    report = ObjReadReport{};
    const std::string name = file.string();
    PrePass pp;
    {
        const std::string data = input_detail::readWholeFile(file);
        pp = prePass(name, data, report);
    }
    if (options.openMeshCheck) {
        OpenMeshReading reading;
        readWithOpenMesh(name, pp.facesWithUV > 0, reading);
        compareWithOpenMesh(reading, pp.scene, report);
    }
    return std::move(pp.scene);
}

// Does the file have any `vt` line? (Decides whether OpenMesh must keep per-corner texture coordinates
// before the pre-pass has told us; a plain scan, far cheaper than either reading.)
static bool fileHasTexcoords(const std::filesystem::path& file) {
    std::FILE* f = std::fopen(file.c_str(), "rb");
    if (!f) return false;
    std::vector<char> buffer(1 << 20);
    char previous = '\n';
    bool found = false;
    size_t n;
    while (!found && (n = std::fread(buffer.data(), 1, buffer.size() - 2, f)) > 0) {
        for (size_t i = 0; i + 2 < n && !found; ++i)
            found = (i == 0 ? previous : buffer[i - 1]) == '\n' && buffer[i] == 'v' && buffer[i + 1] == 't' &&
                    (buffer[i + 2] == ' ' || buffer[i + 2] == '\t');
        previous = buffer[n - 1];
    }
    std::fclose(f);
    return found;
}

struct ObjOpenMeshCheck::Impl {
    std::string name;
    OpenMeshReading reading;
    std::exception_ptr failure;
    std::thread thread;
};

ObjOpenMeshCheck::ObjOpenMeshCheck(const std::filesystem::path& file) : impl_(std::make_unique<Impl>()) {
    impl_->name = file.string();
    Impl* impl = impl_.get();
    impl_->thread = std::thread([impl, file] {
        try {
            readWithOpenMesh(impl->name, fileHasTexcoords(file), impl->reading);
        } catch (...) {
            impl->failure = std::current_exception();
        }
    });
}

ObjOpenMeshCheck::~ObjOpenMeshCheck() {
    if (impl_ && impl_->thread.joinable()) impl_->thread.join();
}

void ObjOpenMeshCheck::finish(const InputScene& scene, ObjReadReport& report) {
    if (impl_->thread.joinable()) impl_->thread.join();
    if (impl_->failure) std::rethrow_exception(impl_->failure);
    compareWithOpenMesh(impl_->reading, scene, report);
    impl_->reading = OpenMeshReading{}; // free the mesh now
}

InputScene readObj(const std::filesystem::path& file) {
    ObjReadReport report;
    return readObj(file, report);
}

} // namespace city
