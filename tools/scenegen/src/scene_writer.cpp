// SceneWriter: OBJ and Barcelona-style output, streamed through a buffer, written under a temporary name.
#include "city/scene_generator.h"

#include "city/error.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <map>
#include <numeric>
#include <unistd.h>

namespace city {

// One output file: a buffered FILE* on "<path>.tmp-<pid>", renamed onto <path> by commit().
struct SceneWriter::Output {
    std::filesystem::path path, temp;
    std::FILE* file = nullptr;
    std::string buffer;

    explicit Output(const std::filesystem::path& p) : path(p) {
        temp = p;
        temp += ".tmp-" + std::to_string(::getpid());
        file = std::fopen(temp.c_str(), "wb");
        if (!file) fail();
        buffer.reserve(1 << 20);
    }
    ~Output() {
        if (file) {
            std::fclose(file);
            std::error_code ec;
            std::filesystem::remove(temp, ec);
        }
    }
    [[noreturn]] void fail() const { throw Error(ExitCode::Output, path.string() + ": " + std::strerror(errno ? errno : EIO)); }

    void flush() {
        if (!buffer.empty() && std::fwrite(buffer.data(), 1, buffer.size(), file) != buffer.size()) fail();
        buffer.clear();
    }
    void put(std::string_view s) {
        buffer.append(s);
        if (buffer.size() >= (1 << 20)) flush();
    }
    void put(char c) { buffer.push_back(c); }
    // Shortest text that reads back as exactly the same double.
    void number(double v) {
        char tmp[32];
        auto [end, ec] = std::to_chars(tmp, tmp + sizeof tmp, v);
        buffer.append(tmp, end);
    }
    void integer(uint64_t v) {
        char tmp[24];
        auto [end, ec] = std::to_chars(tmp, tmp + sizeof tmp, v);
        buffer.append(tmp, end);
    }
    long offset() {
        flush();
        long o = std::ftell(file);
        if (o < 0) fail();
        return o;
    }
    void commit() {
        flush();
        if (std::fflush(file) != 0 || ::fsync(::fileno(file)) != 0) fail();
        std::FILE* f = file;
        file = nullptr;
        if (std::fclose(f) != 0) {
            std::filesystem::remove(temp);
            fail();
        }
        std::error_code ec;
        std::filesystem::rename(temp, path, ec);
        if (ec) {
            std::filesystem::remove(temp);
            throw Error(ExitCode::Output, path.string() + ": " + ec.message());
        }
    }
};

namespace {

void writeComment(std::string& out, const std::string& comment) {
    std::size_t start = 0;
    while (start <= comment.size() && !comment.empty()) {
        std::size_t end = comment.find('\n', start);
        if (end == std::string::npos) end = comment.size();
        out += "# ";
        out.append(comment, start, end - start);
        out += '\n';
        start = end + 1;
    }
}

std::string materialName(const SceneWriteOptions& o, int32_t texture) {
    if (texture >= 0 && std::size_t(texture) < o.materialNames.size()) return o.materialNames[std::size_t(texture)];
    return "tex" + std::to_string(texture);
}

} // namespace

SceneWriter::SceneWriter(const SceneWriteOptions& options) : options_(options) {
    if (options_.materialNames.empty()) options_.materialNames = {"shop", "facade", "roof"};
    try {
        if (!options_.obj.empty()) {
            obj_ = new Output(options_.obj);
            writeComment(obj_->buffer, options_.comment);
            // List the materials in index order once, so that a reader numbering `usemtl` names by first
            // appearance gets back the same texture indices.
            for (std::size_t i = 0; i < options_.materialNames.size(); ++i) obj_->put("usemtl " + options_.materialNames[i] + "\n");
        }
        if (!options_.barcelona.empty()) {
            bcn_ = new Output(options_.barcelona);
            writeComment(bcn_->buffer, options_.comment);
            bcn_->put("# Barcelona-style city (formats/BARCELONA.md): buildings; per building its faces;\n"
                      "# per face 'primitive texture vertex-count', then 'x y z u v' per vertex\n");
            bcnCountOffset_ = bcn_->offset();
            bcn_->put("         0\n"); // the building count, patched by finish()
        }
    } catch (...) {
        delete obj_;
        delete bcn_;
        throw;
    }
}

SceneWriter::~SceneWriter() {
    delete obj_;
    delete bcn_;
}

void SceneWriter::add(const InputScene& part) {
    if (obj_) writeObjPart(part);
    if (bcn_) writeBarcelonaPart(part);
    faces_ += part.faces.size();
}

void SceneWriter::writeObjPart(const InputScene& part) {
    Output& o = *obj_;
    const bool uvs = options_.uvs && part.hasUVs();
    for (const glm::dvec3& v : part.vertices) {
        o.put("v ");
        o.number(v.x);
        o.put(' ');
        o.number(v.y);
        o.put(' ');
        o.number(v.z);
        o.put('\n');
    }
    // Texture coordinates deduplicated within the part (walls repeat the same few values).
    std::vector<uint32_t> cornerTexcoord;
    uint32_t texcoords = 0;
    if (uvs) {
        std::map<std::pair<double, double>, uint32_t> unique;
        cornerTexcoord.resize(part.cornerUV.size());
        for (std::size_t c = 0; c < part.cornerUV.size(); ++c) {
            const glm::dvec2& t = part.cornerUV[c];
            auto [it, inserted] = unique.try_emplace({t.x, t.y}, texcoords);
            if (inserted) {
                ++texcoords;
                o.put("vt ");
                o.number(t.x);
                o.put(' ');
                o.number(t.y);
                o.put('\n');
            }
            cornerTexcoord[c] = it->second;
        }
    }
    auto corner = [&](uint32_t c) {
        o.put(' ');
        o.integer(objVertices_ + part.cornerVertex[c] + 1);
        if (uvs) {
            o.put('/');
            o.integer(objTexcoords_ + cornerTexcoord[c] + 1);
        }
    };
    for (const InputFace& f : part.faces) {
        if (int64_t(f.building) != objBuilding_) {
            o.put("o b");
            o.integer(f.building);
            o.put('\n');
            objBuilding_ = f.building;
        }
        if (f.texture != objTexture_ && f.texture >= 0) {
            o.put("usemtl " + materialName(options_, f.texture) + "\n");
            objTexture_ = f.texture;
        }
        if (options_.triangulate && f.cornerCount > 3) {
            for (uint32_t k = 1; k + 1 < f.cornerCount; ++k) {
                o.put('f');
                corner(f.firstCorner);
                corner(f.firstCorner + k);
                corner(f.firstCorner + k + 1);
                o.put('\n');
            }
        } else {
            o.put('f');
            for (uint32_t k = 0; k < f.cornerCount; ++k) corner(f.firstCorner + k);
            o.put('\n');
        }
        if (o.buffer.size() >= (1 << 20)) o.flush();
    }
    objVertices_ += part.vertices.size();
    objTexcoords_ += texcoords;
}

void SceneWriter::writeBarcelonaPart(const InputScene& part) {
    Output& o = *bcn_;
    // Faces grouped by building, file order kept within a building.
    std::vector<uint32_t> order(part.faces.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(),
                     [&](uint32_t a, uint32_t b) { return part.faces[a].building < part.faces[b].building; });
    const bool uvs = options_.uvs && part.hasUVs();
    for (std::size_t i = 0; i < order.size();) {
        const uint32_t building = part.faces[order[i]].building;
        if (building < bcnNextBuilding_)
            throw Error(ExitCode::Runtime, "SceneWriter: building " + std::to_string(building) +
                                               " added after building " + std::to_string(bcnNextBuilding_ - 1));
        for (; bcnNextBuilding_ < building; ++bcnNextBuilding_) o.put("0\n");
        std::size_t end = i;
        while (end < order.size() && part.faces[order[end]].building == building) ++end;
        o.integer(end - i);
        o.put('\n');
        for (; i < end; ++i) {
            const InputFace& f = part.faces[order[i]];
            o.integer(f.cornerCount == 3 || f.cornerCount == 4 ? f.cornerCount : 0);
            o.put(' ');
            if (f.texture < 0) o.put("-1");
            else o.integer(uint64_t(f.texture));
            o.put(' ');
            o.integer(f.cornerCount);
            o.put('\n');
            for (uint32_t k = 0; k < f.cornerCount; ++k) {
                const glm::dvec3& v = part.corner(f, k);
                o.number(v.x);
                o.put(' ');
                o.number(v.y);
                o.put(' ');
                o.number(v.z);
                o.put(' ');
                if (uvs) {
                    o.number(part.cornerUV[f.firstCorner + k].x);
                    o.put(' ');
                    o.number(part.cornerUV[f.firstCorner + k].y);
                } else {
                    o.put("0 0");
                }
                o.put('\n');
            }
            if (o.buffer.size() >= (1 << 20)) o.flush();
        }
        bcnNextBuilding_ = building + 1;
    }
    // Buildings the part declares but that have no faces.
    for (; bcnNextBuilding_ < part.buildingCount; ++bcnNextBuilding_) o.put("0\n");
}

void SceneWriter::finish() {
    if (finished_) return;
    if (bcn_) {
        bcn_->flush();
        char count[16];
        std::snprintf(count, sizeof count, "%10u", bcnNextBuilding_);
        if (std::fseek(bcn_->file, bcnCountOffset_, SEEK_SET) != 0 || std::fwrite(count, 1, 10, bcn_->file) != 10)
            bcn_->fail();
        if (std::fseek(bcn_->file, 0, SEEK_END) != 0) bcn_->fail();
        bcn_->commit();
    }
    if (obj_) obj_->commit();
    finished_ = true;
}

void writeScene(const InputScene& scene, const SceneWriteOptions& options) {
    SceneWriter writer(options);
    writer.add(scene);
    writer.finish();
}

uint64_t generateAndWrite(const SceneSpec& spec, const SceneWriteOptions& options) {
    SceneWriter writer(options);
    uint64_t walls = 0;
    generateBuildings(spec, [&](const InputScene& building) {
        writer.add(building);
        walls += countWallFaces(building);
    });
    writer.finish();
    return walls;
}

} // namespace city
