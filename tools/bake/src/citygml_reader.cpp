// CityGML 2.0 through libcitygml 2.4 (Debian's libcitygml-dev), polygons untesselated with their rings.
//
// libcitygml puts a building's bldg:boundedBy surfaces (WallSurface, RoofSurface, ...) as child city
// objects of the building, and marks their geometries GT_Wall / GT_Roof / ...; a surface's kind is taken
// from the nearest enclosing surface object, else from the geometry's own type. BuildingParts are children
// too, so a root Building with everything below it is one scene building, named by its gml:id.
// libcitygml reports malformed XML through its logger (with Xerces' line and column) and returns null.
#include "city/city_model_readers.h"
#include "city/error.h"

#include "building_attribute_text.h"

#include <citygml/citygml.h>
#include <citygml/citygmllogger.h>
#include <citygml/citymodel.h>
#include <citygml/cityobject.h>
#include <citygml/geometry.h>
#include <citygml/linearring.h>
#include <citygml/polygon.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <unordered_map>

namespace city {

namespace {

using citygml::CityObject;
using COT = citygml::CityObject::CityObjectsType;
using GT = citygml::Geometry::GeometryType;

// Keeps the first error libcitygml logs (its messages name the line and column Xerces stopped at).
class FirstErrorLogger final : public citygml::CityGMLLogger {
  public:
    FirstErrorLogger() : CityGMLLogger(LOGLEVEL::LL_ERROR) {}
    void log(LOGLEVEL level, const std::string& message, const char*, int) const override {
        std::lock_guard lock(mutex_);
        if (level == LOGLEVEL::LL_ERROR && first_.empty())
            first_ = message;
    }
    std::string first() const {
        std::lock_guard lock(mutex_);
        return first_;
    }

  private:
    mutable std::mutex mutex_;
    mutable std::string first_;
};

std::string oneLine(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r' || c == '\t')
            c = ' ';
    while (!s.empty() && s.back() == ' ')
        s.pop_back();
    return s.size() > 300 ? s.substr(0, 300) + "..." : s;
}

std::optional<SurfaceKind> kindOfObject(COT type) {
    switch (type) {
    case COT::COT_WallSurface:
    case COT::COT_ClosureSurface:
        return SurfaceKind::Wall;
    case COT::COT_RoofSurface:
        return SurfaceKind::Roof;
    case COT::COT_GroundSurface:
        return SurfaceKind::Ground;
    default:
        return std::nullopt;
    }
}

SurfaceKind kindOfGeometry(GT type) {
    switch (type) {
    case GT::GT_Wall:
    case GT::GT_Closure:
        return SurfaceKind::Wall;
    case GT::GT_Roof:
        return SurfaceKind::Roof;
    case GT::GT_Ground:
        return SurfaceKind::Ground;
    default:
        return SurfaceKind::Unknown;
    }
}

class CityGmlSceneBuilder {
  public:
    CityGmlSceneBuilder(const std::string& file, const CityModelReadOptions& options,
                        CityModelReadReport& report)
        : file_(file), report_(report) {
        scene_.sourceName = file;
        if (!options.lod.empty()) {
            char* end = nullptr;
            const double lod = std::strtod(options.lod.c_str(), &end);
            if (end != options.lod.c_str() + options.lod.size() || !(lod >= 0) || lod != std::floor(lod) ||
                lod > 4)
                throw Error(ExitCode::Usage,
                            "--lod for CityGML must be a whole number 0 to 4, not '" + options.lod + "'");
            requested_ = int(lod);
        }
    }

    // The id and the attributes worth showing (buildings.json): bldg:measuredHeight, bldg:roofType and
    // bldg:yearOfConstruction where the Building gives them (libcitygml keeps them as attributes).
    static Building buildingInfo(const CityObject& building) {
        Building info;
        info.id = building.getId();
        const auto& attributes = building.getAttributes();
        // libcitygml 2.4 names them in lower case with their prefix ("bldg:rooftype"): compare so.
        const auto text = [&](std::string name) -> std::string {
            for (char& c : name)
                c = char(std::tolower(static_cast<unsigned char>(c)));
            for (const std::string& key : {name, "bldg:" + name}) {
                const auto it = attributes.find(key);
                if (it != attributes.end())
                    return it->second.asString();
            }
            return "";
        };
        const std::string height = text("measuredHeight");
        char* end = nullptr;
        const double h = std::strtod(height.c_str(), &end);
        if (!height.empty() && end == height.c_str() + height.size() && std::isfinite(h))
            info.height = h;
        info.roofType = text("roofType");
        info.year = input_detail::yearFromText(text("yearOfConstruction"));
        return info;
    }

    void readBuilding(const CityObject& building) {
        std::set<unsigned> lods;
        collectLods(building, lods);
        std::optional<unsigned> chosen;
        for (unsigned lod : lods)
            if (requested_ ? int(lod) == *requested_ : lod <= 2)
                chosen = lod; // the set is ordered: keep the highest
        const uint32_t index = uint32_t(report_.buildingIds.size());
        report_.buildingIds.push_back(building.getId());
        scene_.buildings.push_back(buildingInfo(building));
        if (!chosen) {
            ++report_.buildingsWithoutGeometry;
            return;
        }
        ++report_.lodsUsed[std::to_string(*chosen)];
        polygons_.clear();
        polygonIndex_.clear();
        readObject(building, std::nullopt, *chosen);
        for (const BuildingPolygon& p : polygons_)
            readPolygon(*p.polygon, p.kind, index, p.geometryId);
    }

    InputScene finish() {
        scene_.buildingCount = uint32_t(report_.buildingIds.size());
        report_.buildings = scene_.buildingCount;
        return std::move(scene_);
    }

  private:
    static void collectLods(const citygml::Geometry& g, std::set<unsigned>& lods) {
        if (g.getPolygonsCount() > 0)
            lods.insert(g.getLOD());
        for (unsigned i = 0; i < g.getGeometriesCount(); ++i)
            collectLods(g.getGeometry(i), lods);
    }
    static void collectLods(const CityObject& o, std::set<unsigned>& lods) {
        for (unsigned i = 0; i < o.getGeometriesCount(); ++i)
            collectLods(o.getGeometry(i), lods);
        for (unsigned i = 0; i < o.getChildCityObjectsCount(); ++i)
            collectLods(o.getChildCityObject(i), lods);
    }

    // A polygon of the building at the chosen LOD, once: an xlink:href (a solid made of the boundedBy
    // surfaces' polygons) gives libcitygml's geometries the same polygon object again. It keeps the kind of
    // the surface that classifies it.
    struct BuildingPolygon {
        const citygml::Polygon* polygon;
        SurfaceKind kind;
        std::string geometryId;
    };

    void readObject(const CityObject& o, std::optional<SurfaceKind> enclosing, unsigned lod) {
        if (o.getType() == COT::COT_BuildingPart)
            ++report_.buildingParts;
        if (const auto own = kindOfObject(o.getType()))
            enclosing = own;
        if (o.getImplicitGeometryCount() > 0) {
            report_.templatesSkipped += o.getImplicitGeometryCount();
            report_.skippedGeometries["ImplicitGeometry"] += o.getImplicitGeometryCount();
        }
        for (unsigned i = 0; i < o.getGeometriesCount(); ++i)
            readGeometry(o.getGeometry(i), enclosing, lod);
        for (unsigned i = 0; i < o.getChildCityObjectsCount(); ++i)
            readObject(o.getChildCityObject(i), enclosing, lod);
    }

    void readGeometry(const citygml::Geometry& g, std::optional<SurfaceKind> enclosing, unsigned lod) {
        const SurfaceKind kind = enclosing ? *enclosing : kindOfGeometry(g.getType());
        if (g.getLOD() == lod)
            for (unsigned i = 0; i < g.getPolygonsCount(); ++i) {
                const citygml::Polygon* polygon = g.getPolygon(i).get();
                auto [it, inserted] = polygonIndex_.try_emplace(polygon, polygons_.size());
                if (inserted) {
                    polygons_.push_back({polygon, kind, g.getId()});
                    continue;
                }
                ++report_.skippedGeometries["repeated polygon (xlink)"];
                if (polygons_[it->second].kind == SurfaceKind::Unknown)
                    polygons_[it->second].kind = kind;
            }
        for (unsigned i = 0; i < g.getGeometriesCount(); ++i)
            readGeometry(g.getGeometry(i), enclosing, lod);
    }

    void readPolygon(const citygml::Polygon& polygon, SurfaceKind kind, uint32_t building,
                     const std::string& geometryId) {
        const auto outer = polygon.exteriorRing();
        auto fail = [&](const std::string& what) {
            throw Error(ExitCode::Input,
                        file_ + ": building '" + report_.buildingIds[building] + "', polygon '" +
                            (polygon.getId().empty() ? geometryId : polygon.getId()) + "': " + what);
        };
        if (!outer)
            fail("a polygon without an exterior ring");
        std::vector<TVec3d> ring = outer->getVertices();
        if (ring.size() >= 2 && ring.front() == ring.back())
            ring.pop_back(); // gml:LinearRing repeats its first point
        if (ring.size() < 3)
            fail("a ring needs at least 3 vertices, this one has " + std::to_string(ring.size()));
        InputFace face;
        face.firstCorner = uint32_t(scene_.cornerVertex.size());
        face.cornerCount = uint32_t(ring.size());
        face.building = building;
        face.surface = kind;
        // Reversed: the axis swap is a reflection (see city_model_readers.h).
        for (std::size_t k = ring.size(); k-- > 0;) {
            const TVec3d& p = ring[k];
            for (double c : {p.x, p.y, p.z})
                if (!std::isfinite(c) || std::fabs(c) > 1e9)
                    fail("a coordinate is not a finite number within 1e9 m");
            if (scene_.vertices.size() >= std::numeric_limits<uint32_t>::max() - 1)
                fail("too many vertices (more than 2^32)");
            scene_.cornerVertex.push_back(uint32_t(scene_.vertices.size()));
            scene_.vertices.emplace_back(p.x, p.z, p.y); // (east, north, up) -> (east, up, north)
        }
        scene_.faces.push_back(face);
        ++report_.surfaces[int(kind)];
        double holeArea = 0;
        for (const auto& inner : polygon.interiorRings()) {
            ++report_.holes;
            if (kind == SurfaceKind::Wall)
                holeArea += ringArea(inner->getVertices());
        }
        if (kind == SurfaceKind::Wall)
            report_.wallSurfaceArea +=
                std::max(0.0, polygonArea(scene_, face.firstCorner, face.cornerCount) - holeArea);
    }

    static double ringArea(const std::vector<TVec3d>& ring) {
        if (ring.size() < 3)
            return 0;
        double nx = 0, ny = 0, nz = 0;
        const TVec3d o = ring[0];
        for (std::size_t k = 0; k < ring.size(); ++k) {
            const TVec3d a = ring[k] - o, b = ring[(k + 1) % ring.size()] - o;
            nx += a.y * b.z - a.z * b.y, ny += a.z * b.x - a.x * b.z, nz += a.x * b.y - a.y * b.x;
        }
        return 0.5 * std::sqrt(nx * nx + ny * ny + nz * nz);
    }

    const std::string& file_;
    CityModelReadReport& report_;
    InputScene scene_;
    std::optional<int> requested_;
    std::vector<BuildingPolygon> polygons_;
    std::unordered_map<const citygml::Polygon*, std::size_t> polygonIndex_;
};

// Where libcitygml's parse got to before Xerces gave up: libcitygml's trace messages name the line and
// column of every element it starts ("... at  line 4, column 16"). Read again only on the error path.
class PlaceLogger final : public citygml::CityGMLLogger {
  public:
    PlaceLogger() : CityGMLLogger(LOGLEVEL::LL_TRACE) {}
    void log(LOGLEVEL, const std::string& message, const char*, int) const override {
        const std::size_t at = message.rfind(" line ");
        if (at != std::string::npos)
            last_ = message.substr(at + 1);
    }
    std::string last() const { return last_; }

  private:
    mutable std::string last_;
};

std::string lastGoodPlace(const std::filesystem::path& file, const citygml::ParserParams& params) {
    std::ifstream in(file, std::ios::binary);
    auto logger = std::make_shared<PlaceLogger>();
    try {
        (void)citygml::load(in, params, logger);
    } catch (...) {
    }
    const std::string last = oneLine(logger->last());
    return last.empty() ? std::string() : " after " + last;
}

} // namespace

InputScene readCityGml(const std::filesystem::path& file, const CityModelReadOptions& options,
                       CityModelReadReport& report) {
    report = CityModelReadReport{};
    const std::string name = file.string();
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw Error(ExitCode::NoInput, name + ": " + std::strerror(EISDIR));
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw Error(ExitCode::NoInput, name + ": " + std::strerror(errno ? errno : ENOENT));
    CityGmlSceneBuilder builder(name, options, report);

    citygml::ParserParams params;
    params.tesselate = false;   // keep polygons as the file has them (the extractor wants whole wall faces)
    params.keepVertices = true; // and their rings
    params.optimize = false;
    params.pruneEmptyObjects = false;
    auto logger = std::make_shared<FirstErrorLogger>();
    std::shared_ptr<const citygml::CityModel> model;
    try {
        model = citygml::load(in, params, logger);
    } catch (const std::exception& e) {
        throw Error(ExitCode::Input, name + ": CityGML: " + e.what());
    } catch (...) { // Xerces' SAXParseException (not a std::exception, and libcitygml does not log it)
        const std::string why = oneLine(logger->first());
        throw Error(ExitCode::Input, name + ": malformed XML" + lastGoodPlace(file, params) +
                                         (why.empty() ? std::string() : ": " + why));
    }
    if (!model) {
        std::string why = oneLine(logger->first());
        if (why.empty())
            why = "not a CityGML file (libcitygml read no city model)";
        throw Error(ExitCode::Input, name + ": " + why);
    }
    report.format = "CityGML";
    for (const CityObject* o : model->getRootCityObjects()) {
        if (o->getType() == COT::COT_Building || o->getType() == COT::COT_BuildingPart)
            builder.readBuilding(*o);
        else
            ++report.skippedTypes[o->getTypeAsString()];
    }
    return builder.finish();
}

} // namespace city
