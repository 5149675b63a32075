// CityJSON 1.1 / 2.0 and CityJSONSeq through simdjson's DOM parser (chosen by measurement over
// nlohmann-json, see the README's dependency table and citybake-bench).
//
// Building: a `Building` city object and every `BuildingPart` whose `parents` chain leads to it are one
// scene building. Its LOD is chosen over the geometries of all of them together, so that a Building with
// an LOD1 block and LOD2 parts is not drawn twice.
#include "city/city_model_readers.h"
#include "city/error.h"

#include "building_attribute_text.h"
#include "input_text_scanner.h"

#include <nlohmann/json.hpp>
#include <simdjson.h>

#include <glm/geometric.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <unordered_map>

namespace city {

namespace {

namespace dom = simdjson::dom;

constexpr uint32_t kUnused = std::numeric_limits<uint32_t>::max();
constexpr double kMaxLod = 2.2; // the default picks the highest LOD up to this

// Where in the input an element is, for error messages: file, line (CityJSONSeq), and a JSON path.
class JsonPlace {
  public:
    JsonPlace(const std::string& file, std::size_t line) : file_(file), line_(line) {}

    void setObject(std::string_view id) {
        object_ = id;
        geometry_ = -1;
        indices_.clear();
    }
    void setGeometry(int g) {
        geometry_ = g;
        indices_.clear();
    }
    void push(std::size_t i) { indices_.push_back(i); }
    void pop() { indices_.pop_back(); }
    void setTop(std::size_t i) { indices_.back() = i; }

    // "file:line: CityObjects["id"].geometry[0].boundaries[2][0]: what" (field: the last path member).
    [[noreturn]] void fail(const std::string& what, const char* field = "boundaries") const {
        // Built with append: GCC 12's -Wrestrict misfires on "literal" + string.
        std::string path;
        auto indices = [&] {
            for (std::size_t i : indices_) {
                path += '[';
                path += std::to_string(i);
                path += ']';
            }
        };
        if (!object_.empty() || geometry_ >= 0) {
            path.append("CityObjects[\"").append(printable(object_)).append("\"]");
            if (geometry_ >= 0) {
                path.append(".geometry[").append(std::to_string(geometry_)).append("]");
                if (field && *field)
                    path.append(".").append(field);
            }
            indices();
        } else if (field && *field) {
            path.append(field);
            indices();
        }
        failAt(path.empty() ? what : path + ": " + what);
    }
    [[noreturn]] void failAt(const std::string& what) const {
        throw Error(ExitCode::Input, (line_ ? where(file_, line_) : file_) + ": " + what);
    }
    std::size_t line() const { return line_; }

    static std::string printable(std::string_view s) {
        std::string out(s.substr(0, 60));
        for (char& c : out)
            if (static_cast<unsigned char>(c) < 0x20 || c == '"' || c == '\\')
                c = '?';
        if (s.size() > 60)
            out += "...";
        return out;
    }

  private:
    const std::string& file_;
    std::size_t line_;
    std::string_view object_;
    int geometry_ = -1;
    std::vector<std::size_t> indices_;
};

// "line L, column C" of a malformed JSON text, found by nlohmann-json's parser (simdjson reports only the
// kind of error). Only runs on the error path.
std::string syntaxErrorPlace(std::string_view text, std::size_t lineOffset, std::size_t* lineOut) {
    try {
        const nlohmann::json parsed = nlohmann::json::parse(text.begin(), text.end());
        (void)parsed;
    } catch (const nlohmann::json::parse_error& e) {
        std::size_t byte = std::min<std::size_t>(e.byte ? e.byte - 1 : 0, text.size());
        std::size_t line = 1, column = 1;
        for (std::size_t i = 0; i < byte; ++i) {
            if (text[i] == '\n')
                ++line, column = 1;
            else
                ++column;
        }
        *lineOut = lineOffset ? lineOffset : line;
        std::string what = e.what();
        // "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error while parsing value
        // - ..."
        const std::size_t dash = what.find(" - ");
        if (dash != std::string::npos)
            what = what.substr(dash + 3);
        if (what.size() > 120)
            what = what.substr(0, 120) + "...";
        return "column " + std::to_string(column) + ": malformed JSON: " + what;
    } catch (const std::exception&) {
    }
    *lineOut = lineOffset;
    return "malformed JSON";
}

struct Transform {
    bool present = false;
    double scale[3] = {1, 1, 1};
    double translate[3] = {0, 0, 0};
};

struct Lod {
    std::string text;
    double value = -1;
};

bool parseLodText(std::string_view s, double& value) {
    std::string t(s);
    char* end = nullptr;
    errno = 0;
    value = std::strtod(t.c_str(), &end);
    return !t.empty() && end == t.c_str() + t.size() && errno == 0 && std::isfinite(value) && value >= 0;
}

SurfaceKind surfaceKindOf(std::string_view type) {
    if (type == "WallSurface" || type == "ClosureSurface")
        return SurfaceKind::Wall;
    if (type == "RoofSurface")
        return SurfaceKind::Roof;
    if (type == "GroundSurface")
        return SurfaceKind::Ground;
    return SurfaceKind::Unknown;
}

// Builds the scene from CityJSON objects: the whole file's CityObjects at once, or one CityJSONFeature at a
// time with its own vertex list.
class CityJsonSceneBuilder {
  public:
    CityJsonSceneBuilder(const std::string& file, const CityModelReadOptions& options,
                         CityModelReadReport& report)
        : file_(file), report_(report) {
        scene_.sourceName = file;
        if (!options.lod.empty()) {
            requested_.text = options.lod;
            if (!parseLodText(options.lod, requested_.value))
                throw Error(ExitCode::Usage,
                            "--lod must be a number such as 2 or 2.2, not '" + options.lod + "'");
        }
    }

    // The top-level object of a CityJSON file or of a CityJSONSeq's first line: type, version, transform.
    void readHeader(dom::element root, const JsonPlace& place, bool seq) {
        dom::object top;
        if (root.get_object().get(top))
            place.failAt("not a CityJSON object (the top level is not a JSON object)");
        std::string_view type, version;
        if (top["type"].get_string().get(type) || type != "CityJSON")
            place.failAt(seq ? "the first line is not a CityJSON header (\"type\": \"CityJSON\")"
                             : "not a CityJSON file (\"type\" is not \"CityJSON\")");
        if (top["version"].get_string().get(version))
            place.failAt("no \"version\" string");
        if (!(version.substr(0, 2) == "1." || version.substr(0, 2) == "2."))
            place.failAt("unsupported CityJSON version '" + JsonPlace::printable(version) +
                         "' (1.x and 2.0 are read)");
        report_.format = std::string(seq ? "CityJSONSeq " : "CityJSON ") + std::string(version);
        dom::element t;
        if (!top["transform"].get(t)) {
            JsonPlace p = place;
            readVec3(t["scale"], transform_.scale, p, "transform.scale");
            readVec3(t["translate"], transform_.translate, p, "transform.translate");
            for (double s : transform_.scale)
                if (!(s > 0))
                    place.failAt("transform.scale: not a positive number");
            transform_.present = true;
        }
        if (seq && !transform_.present)
            place.failAt("the CityJSONSeq header has no \"transform\" (required by CityJSON 2.0)");
    }

    // One set of city objects over one vertex list (the file's, or a feature's).
    void readObjects(dom::element root, JsonPlace& place) {
        dom::object top;
        if (root.get_object().get(top))
            place.failAt("not a JSON object");
        dom::object objects;
        if (top["CityObjects"].get_object().get(objects))
            place.failAt("no \"CityObjects\" object");
        dom::array vertexArray;
        if (top["vertices"].get_array().get(vertexArray))
            place.failAt("no \"vertices\" array");
        readVertices(vertexArray, place);

        // Group the objects into buildings: a Building and the BuildingParts below it, in file order.
        std::unordered_map<std::string_view, uint32_t> groupOf; // root building id -> group
        std::vector<std::vector<std::pair<std::string_view, dom::object>>> groups;
        std::vector<std::string_view> groupIds;
        objectById_.clear();
        for (dom::key_value_pair kv : objects) {
            dom::object object;
            if (!kv.value.get_object().get(object))
                objectById_.emplace(kv.key, object);
        }
        for (dom::key_value_pair kv : objects) {
            place.setObject(kv.key);
            dom::object object;
            if (kv.value.get_object().get(object))
                place.fail("not a JSON object", "");
            std::string_view type;
            if (object["type"].get_string().get(type))
                place.fail("no \"type\" string", "");
            std::string_view rootId;
            if (type == "Building") {
                rootId = kv.key;
            } else if (type == "BuildingPart") {
                rootId = rootBuilding(kv.key, place);
                ++report_.buildingParts;
            } else {
                ++report_.skippedTypes[std::string(type)];
                continue;
            }
            auto [it, inserted] = groupOf.try_emplace(rootId, uint32_t(groups.size()));
            if (inserted) {
                groups.emplace_back();
                groupIds.push_back(rootId);
            }
            groups[it->second].emplace_back(kv.key, object);
        }
        for (std::size_t g = 0; g < groups.size(); ++g)
            readBuilding(groupIds[g], groups[g], place);
    }

    InputScene finish() {
        scene_.buildingCount = uint32_t(report_.buildingIds.size());
        report_.buildings = scene_.buildingCount;
        return std::move(scene_);
    }

  private:
    static void readVec3(simdjson::simdjson_result<dom::element> e, double* out, JsonPlace& place,
                         const char* what) {
        dom::array a;
        if (e.get_array().get(a) || a.size() != 3)
            place.failAt(std::string(what) + ": not an array of 3 numbers");
        int k = 0;
        for (dom::element x : a) {
            if (x.get_double().get(out[k]) || !std::isfinite(out[k]) ||
                std::fabs(out[k]) > input_detail::kMaxCoordinate)
                place.failAt(std::string(what) + ": not an array of 3 finite numbers");
            ++k;
        }
    }

    void readVertices(dom::array vertexArray, JsonPlace& place) {
        vertices_.clear();
        vertices_.reserve(vertexArray.size());
        sceneIndex_.assign(vertexArray.size(), kUnused);
        std::size_t i = 0;
        for (dom::element v : vertexArray) {
            dom::array xyz;
            if (v.get_array().get(xyz) || xyz.size() != 3) {
                place.setObject({});
                place.push(i);
                place.fail("a vertex is an array of 3 numbers", "vertices");
            }
            double c[3];
            int k = 0;
            for (dom::element x : xyz) {
                const dom::element_type t = x.type();
                const bool integer = t == dom::element_type::INT64 || t == dom::element_type::UINT64;
                if (integer && !transform_.present) {
                    place.setObject({});
                    place.push(i);
                    place.fail("vertices are integers but the file has no \"transform\" to scale them",
                               "vertices");
                }
                double value = 0;
                if (x.get_double().get(value) || !std::isfinite(value)) {
                    place.setObject({});
                    place.push(i);
                    place.fail("a vertex coordinate is not a number", "vertices");
                }
                c[k] = transform_.present ? value * transform_.scale[k] + transform_.translate[k] : value;
                if (!(std::fabs(c[k]) <= input_detail::kMaxCoordinate)) {
                    place.setObject({});
                    place.push(i);
                    place.fail("coordinate beyond 1e9 m", "vertices");
                }
                ++k;
            }
            vertices_.emplace_back(c[0], c[2], c[1]); // (east, north, up) -> (east, up, north)
            ++i;
        }
    }

    // The Building a BuildingPart belongs to, through its `parents` (a part of a part is allowed). A part
    // whose parent is missing is a building of its own.
    std::string_view rootBuilding(std::string_view id, JsonPlace& place) {
        std::string_view current = id;
        for (int depth = 0; depth < 32; ++depth) {
            const auto found = objectById_.find(current);
            if (found == objectById_.end())
                return current;
            dom::object object = found->second;
            std::string_view type;
            if (object["type"].get_string().get(type))
                return current;
            if (type == "Building")
                return current;
            dom::array parents;
            std::string_view parent;
            if (object["parents"].get_array().get(parents) || parents.size() == 0 ||
                parents.at(0).get_string().get(parent))
                return current;
            if (!objectById_.count(parent))
                return current;
            current = parent;
        }
        place.fail("BuildingPart parents form a cycle", "parents");
    }

    static bool geometryLod(dom::object geometry, Lod& lod) {
        dom::element l;
        if (geometry["lod"].get(l))
            return false;
        std::string_view s;
        if (!l.get_string().get(s)) {
            lod.text = std::string(s);
            return parseLodText(s, lod.value);
        }
        double d;
        if (!l.get_double().get(d) && std::isfinite(d) && d >= 0) {
            lod.value = d;
            char buffer[32];
            std::snprintf(buffer, sizeof buffer, "%g", d);
            lod.text = buffer;
            return true;
        }
        return false;
    }

    static bool isSurfaceGeometry(std::string_view type) {
        return type == "MultiSurface" || type == "CompositeSurface" || type == "Solid" ||
               type == "MultiSolid" || type == "CompositeSolid";
    }

    // The attributes worth showing (buildings.json), from the standard CityJSON names where the Building
    // gives them (measuredHeight, roofType, yearOfConstruction), else from 3DBAG's own: the roof's top
    // less the ground (b3_h_dak_max - b3_h_maaiveld, both NAP heights), b3_dak_type and
    // oorspronkelijkbouwjaar. Other names are not read.
    static std::optional<double> number(dom::object attributes, std::string_view name) {
        double value = 0;
        int64_t whole = 0;
        if (!attributes[name].get_double().get(value) && std::isfinite(value))
            return value;
        if (!attributes[name].get_int64().get(whole))
            return double(whole);
        return std::nullopt;
    }

    static std::optional<std::string> text(dom::object attributes, std::string_view name) {
        std::string_view value;
        int64_t whole = 0;
        if (!attributes[name].get_string().get(value))
            return std::string(value);
        if (!attributes[name].get_int64().get(whole))
            return std::to_string(whole);
        return std::nullopt;
    }

    static std::optional<int64_t> year(dom::object attributes, std::string_view name) {
        int64_t whole = 0;
        std::string_view value;
        if (!attributes[name].get_int64().get(whole))
            return whole;
        if (!attributes[name].get_string().get(value))
            return input_detail::yearFromText(value);
        return std::nullopt;
    }

    static void readAttributes(dom::object object, Building& info) {
        dom::object attributes;
        if (object["attributes"].get_object().get(attributes))
            return;
        info.height = number(attributes, "measuredHeight");
        if (!info.height) {
            const std::optional<double> top = number(attributes, "b3_h_dak_max");
            const std::optional<double> ground = number(attributes, "b3_h_maaiveld");
            if (top && ground)
                info.height = *top - *ground;
        }
        info.roofType = text(attributes, "roofType").value_or(text(attributes, "b3_dak_type").value_or(""));
        info.year = year(attributes, "yearOfConstruction");
        if (!info.year)
            info.year = year(attributes, "oorspronkelijkbouwjaar");
    }

    void readBuilding(std::string_view id,
                      const std::vector<std::pair<std::string_view, dom::object>>& members,
                      JsonPlace& place) {
        // Pass 1: validate geometry types, count what is skipped, find the LOD.
        std::optional<Lod> chosen;
        for (const auto& [memberId, object] : members) {
            place.setObject(memberId);
            dom::array geometries;
            if (object["geometry"].get_array().get(geometries))
                continue;
            int g = 0;
            for (dom::element ge : geometries) {
                place.setGeometry(g++);
                dom::object geometry;
                std::string_view type;
                if (ge.get_object().get(geometry) || geometry["type"].get_string().get(type))
                    place.fail("a geometry is an object with a \"type\"", "");
                if (type == "GeometryInstance")
                    continue;
                if (type == "MultiPoint" || type == "MultiLineString")
                    continue;
                if (!isSurfaceGeometry(type))
                    place.fail("unknown geometry type '" + JsonPlace::printable(type) + "'", "type");
                Lod lod;
                if (!geometryLod(geometry, lod))
                    place.fail("no \"lod\" (a string such as \"2.2\", or a number)", "lod");
                const bool wanted =
                    requested_.value >= 0 ? lod.value == requested_.value : lod.value <= kMaxLod + 1e-9;
                if (wanted && (!chosen || lod.value > chosen->value))
                    chosen = lod;
            }
        }
        const uint32_t building = uint32_t(report_.buildingIds.size());
        report_.buildingIds.emplace_back(id);
        Building& info = scene_.buildings.emplace_back();
        info.id = std::string(id);
        for (const auto& [memberId, object] : members)
            if (memberId == id)
                readAttributes(object, info);
        if (!chosen)
            ++report_.buildingsWithoutGeometry;
        else
            ++report_.lodsUsed[chosen->text];

        // Pass 2: the faces of the chosen LOD; templates and points/lines are counted.
        for (const auto& [memberId, object] : members) {
            place.setObject(memberId);
            dom::array geometries;
            if (object["geometry"].get_array().get(geometries))
                continue;
            int g = 0;
            for (dom::element ge : geometries) {
                place.setGeometry(g++);
                dom::object geometry = ge.get_object().value_unsafe();
                std::string_view type = geometry["type"].get_string().value_unsafe();
                if (!isSurfaceGeometry(type)) {
                    if (type == "GeometryInstance")
                        ++report_.templatesSkipped;
                    ++report_.skippedGeometries[std::string(type)];
                    continue;
                }
                Lod lod;
                geometryLod(geometry, lod);
                if (!chosen || lod.value != chosen->value)
                    continue;
                readGeometry(geometry, type, building, place);
            }
        }
    }

    void readGeometry(dom::object geometry, std::string_view type, uint32_t building, JsonPlace& place) {
        dom::array boundaries;
        if (geometry["boundaries"].get_array().get(boundaries))
            place.fail("no \"boundaries\" array", "boundaries");
        // Nesting depth above the surfaces: MultiSurface 0, Solid 1 (shells), MultiSolid 2 (solids, shells).
        const int depth = (type == "MultiSurface" || type == "CompositeSurface") ? 0
                          : type == "Solid"                                      ? 1
                                                                                 : 2;
        semanticTypes_.clear();
        dom::element values;
        bool hasValues = false;
        dom::object semantics;
        if (!geometry["semantics"].get_object().get(semantics)) {
            dom::array surfaces;
            if (!semantics["surfaces"].get_array().get(surfaces))
                for (dom::element s : surfaces) {
                    std::string_view t;
                    semanticTypes_.push_back(s["type"].get_string().get(t) ? SurfaceKind::Unknown
                                                                           : surfaceKindOf(t));
                }
            hasValues = !semantics["values"].get(values) && !values.is_null();
        }
        place.push(0);
        readLevel(boundaries, depth, hasValues ? std::optional<dom::element>(values) : std::nullopt, building,
                  place);
        place.pop();
    }

    // One nesting level of boundaries (and the matching level of semantics.values).
    void readLevel(dom::array level, int depth, std::optional<dom::element> values, uint32_t building,
                   JsonPlace& place) {
        dom::array valueArray;
        const bool haveValueArray = values && !values->get_array().get(valueArray);
        std::size_t i = 0;
        for (dom::element e : level) {
            place.setTop(i);
            dom::array a;
            if (e.get_array().get(a))
                place.fail(depth > 0 ? "a shell or solid is an array" : "a surface is an array of rings");
            std::optional<dom::element> v;
            if (haveValueArray && i < valueArray.size())
                v = valueArray.at(i).value_unsafe();
            if (depth > 0) {
                place.push(0);
                readLevel(a, depth - 1, v, building, place);
                place.pop();
            } else {
                SurfaceKind kind = SurfaceKind::Unknown;
                int64_t s;
                if (v && !v->get_int64().get(s) && s >= 0 && uint64_t(s) < semanticTypes_.size())
                    kind = semanticTypes_[std::size_t(s)];
                readSurface(a, kind, building, place);
            }
            ++i;
        }
    }

    void readSurface(dom::array rings, SurfaceKind kind, uint32_t building, JsonPlace& place) {
        if (rings.size() == 0)
            place.fail("a surface has no rings");
        InputFace face;
        face.firstCorner = uint32_t(scene_.cornerVertex.size());
        face.building = building;
        face.surface = kind;
        face.sourceLine = uint32_t(std::min<std::size_t>(place.line(), std::numeric_limits<uint32_t>::max()));
        double holeArea = 0;
        std::size_t r = 0;
        place.push(0);
        for (dom::element ringElement : rings) {
            place.setTop(r);
            dom::array ring;
            if (ringElement.get_array().get(ring))
                place.fail("a ring is an array of vertex indices");
            if (ring.size() < 3)
                place.fail("a ring needs at least 3 vertices, this one has " + std::to_string(ring.size()));
            ringIndices_.clear();
            for (dom::element x : ring) {
                uint64_t index;
                if (x.get_uint64().get(index))
                    place.fail("a vertex index is not a non-negative integer");
                if (index >= vertices_.size())
                    place.fail("vertex index " + std::to_string(index) + " past the vertex list (" +
                               std::to_string(vertices_.size()) + " vertices)");
                ringIndices_.push_back(uint32_t(index));
            }
            if (r == 0) {
                // Reversed: the axis swap is a reflection (see city_model_readers.h).
                for (std::size_t k = ringIndices_.size(); k-- > 0;)
                    scene_.cornerVertex.push_back(sceneVertex(ringIndices_[k]));
            } else {
                ++report_.holes;
                holeArea += ringArea();
            }
            ++r;
        }
        place.pop();
        if (scene_.cornerVertex.size() > std::numeric_limits<uint32_t>::max() - 1024)
            place.failAt("too many face corners for one scene (more than 2^32)");
        face.cornerCount = uint32_t(scene_.cornerVertex.size() - face.firstCorner);
        scene_.faces.push_back(face);
        ++report_.surfaces[int(kind)];
        if (kind == SurfaceKind::Wall)
            report_.wallSurfaceArea +=
                std::max(0.0, polygonArea(scene_, face.firstCorner, face.cornerCount) - holeArea);
    }

    double ringArea() const {
        glm::dvec3 n(0);
        const glm::dvec3 o = vertices_[ringIndices_[0]];
        for (std::size_t k = 0; k < ringIndices_.size(); ++k) {
            const glm::dvec3 a = vertices_[ringIndices_[k]] - o,
                             b = vertices_[ringIndices_[(k + 1) % ringIndices_.size()]] - o;
            n += glm::cross(a, b);
        }
        return 0.5 * glm::length(n);
    }

    uint32_t sceneVertex(uint32_t local) {
        uint32_t& s = sceneIndex_[local];
        if (s == kUnused) {
            if (scene_.vertices.size() >= kUnused - 1)
                throw Error(ExitCode::Input, file_ + ": too many vertices (more than 2^32)");
            s = uint32_t(scene_.vertices.size());
            scene_.vertices.push_back(vertices_[local]);
        }
        return s;
    }

    const std::string& file_;
    CityModelReadReport& report_;
    InputScene scene_;
    Transform transform_;
    Lod requested_;
    std::unordered_map<std::string_view, dom::object> objectById_; // the current CityObjects
    std::vector<glm::dvec3> vertices_;                             // the current vertex list, scene axes
    std::vector<uint32_t> sceneIndex_; // per vertex of the current list: its scene index, kUnused until used
    std::vector<SurfaceKind> semanticTypes_;
    std::vector<uint32_t> ringIndices_;
};

[[noreturn]] void failSyntax(const std::string& file, std::string_view text, std::size_t line,
                             simdjson::error_code code) {
    std::size_t at = 0;
    std::string what = syntaxErrorPlace(text, line, &at);
    if (what == "malformed JSON")
        what += std::string(": ") + simdjson::error_message(code);
    throw Error(ExitCode::Input, (at ? where(file, at) : file) + ": " + what);
}

InputScene readWhole(const std::string& file, const std::string& data, const CityModelReadOptions& options,
                     CityModelReadReport& report) {
    CityJsonSceneBuilder builder(file, options, report);
    dom::parser parser;
    dom::element root;
    if (auto code = parser.parse(data.data(), data.size(), true).get(root))
        failSyntax(file, data, 0, code);
    JsonPlace place(file, 0);
    builder.readHeader(root, place, false);
    builder.readObjects(root, place);
    return builder.finish();
}

// Feeds CityJSONSeq lines to the builder: the first non-blank line is the header, every other one a feature.
class SeqReader {
  public:
    SeqReader(const std::string& file, const CityModelReadOptions& options, CityModelReadReport& report)
        : file_(file), report_(report), builder_(file, options, report) {}

    void line(std::string_view text, std::size_t lineNumber) {
        while (!text.empty() && (text.back() == '\r' || text.back() == ' ' || text.back() == '\t'))
            text.remove_suffix(1);
        if (text.empty())
            return;
        report_.largestRecordBytes = std::max<uint64_t>(report_.largestRecordBytes, text.size());
        dom::element root;
        if (auto code = parser_.parse(text.data(), text.size(), true).get(root))
            failSyntax(file_, text, lineNumber, code);
        report_.workingBytes =
            std::max<uint64_t>(report_.workingBytes, parser_.capacity() + lineBufferBytes_);
        JsonPlace place(file_, lineNumber);
        if (!haveHeader_) {
            builder_.readHeader(root, place, true);
            haveHeader_ = true;
            return;
        }
        std::string_view type;
        if (root["type"].get_string().get(type) || type != "CityJSONFeature")
            place.failAt(
                "not a CityJSONFeature (every line after the header is one: \"type\": \"CityJSONFeature\")");
        ++report_.features;
        builder_.readObjects(root, place);
    }

    void setLineBufferBytes(std::size_t bytes) { lineBufferBytes_ = bytes; }

    InputScene finish() {
        if (!haveHeader_)
            throw Error(ExitCode::Input, file_ + ": empty CityJSONSeq file (no header line)");
        return builder_.finish();
    }

  private:
    const std::string& file_;
    CityModelReadReport& report_;
    CityJsonSceneBuilder builder_;
    dom::parser parser_;
    std::size_t lineBufferBytes_ = 0; // what the caller holds the line in
    bool haveHeader_ = false;
};

void checkTextStart(const std::string& file, std::string_view data) {
    if (data.size() >= 3 && static_cast<unsigned char>(data[0]) == 0xEF &&
        static_cast<unsigned char>(data[1]) == 0xBB && static_cast<unsigned char>(data[2]) == 0xBF)
        throw Error(ExitCode::Input,
                    where(file, 1) + ": a UTF-8 byte-order mark (JSON text must not start with one)");
}

} // namespace

double polygonArea(const InputScene& scene, uint32_t firstCorner, uint32_t cornerCount) {
    if (cornerCount < 3)
        return 0;
    glm::dvec3 n(0);
    const glm::dvec3 o = scene.vertices[scene.cornerVertex[firstCorner]];
    for (uint32_t k = 0; k < cornerCount; ++k) {
        const glm::dvec3 a = scene.vertices[scene.cornerVertex[firstCorner + k]] - o;
        const glm::dvec3 b = scene.vertices[scene.cornerVertex[firstCorner + (k + 1) % cornerCount]] - o;
        n += glm::cross(a, b);
    }
    return 0.5 * glm::length(n);
}

InputScene readCityJsonBuffer(const std::string& fileName, const std::string& data, bool seq,
                              const CityModelReadOptions& options, CityModelReadReport& report) {
    report = CityModelReadReport{};
    checkTextStart(fileName, data);
    if (!seq)
        return readWhole(fileName, data, options, report);
    SeqReader reader(fileName, options, report);
    std::size_t start = 0, lineNumber = 0;
    while (start < data.size()) {
        std::size_t end = data.find('\n', start);
        if (end == std::string::npos)
            end = data.size();
        reader.line(std::string_view(data).substr(start, end - start), ++lineNumber);
        start = end + 1;
    }
    return reader.finish();
}

InputScene readCityJson(const std::filesystem::path& file, const CityModelReadOptions& options,
                        CityModelReadReport& report) {
    const std::string data = input_detail::readWholeFile(file);
    return readCityJsonBuffer(file.string(), data, false, options, report);
}

InputScene readCityJsonSeq(const std::filesystem::path& file, const CityModelReadOptions& options,
                           CityModelReadReport& report) {
    report = CityModelReadReport{};
    const std::string name = file.string();
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw Error(ExitCode::NoInput, name + ": " + std::strerror(EISDIR));
    errno = 0;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(name.c_str(), "rb"), &std::fclose);
    if (!f)
        throw Error(ExitCode::NoInput, name + ": " + std::strerror(errno ? errno : ENOENT));
    SeqReader reader(name, options, report);
    char* buffer = nullptr;
    std::size_t capacity = 0;
    std::unique_ptr<char, void (*)(void*)> owned(nullptr, &std::free);
    std::size_t lineNumber = 0;
    for (;;) {
        errno = 0;
        const ssize_t n = ::getline(&buffer, &capacity, f.get());
        owned.release();
        owned.reset(buffer);
        if (n < 0)
            break;
        ++lineNumber;
        std::string_view text(buffer, std::size_t(n));
        if (lineNumber == 1)
            checkTextStart(name, text);
        if (!text.empty() && text.back() == '\n')
            text.remove_suffix(1);
        reader.setLineBufferBytes(capacity);
        reader.line(text, lineNumber);
    }
    if (std::ferror(f.get()))
        throw Error(ExitCode::NoInput, name + ": " + std::strerror(errno ? errno : EIO));
    return reader.finish();
}

} // namespace city
