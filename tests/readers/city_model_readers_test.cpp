// CityJSON, CityJSONSeq and CityGML readers: axes and handedness, semantics, LOD choice, what is skipped,
// the shared real samples, and malformed input. Also the OBJ exporter quirks (byte-order mark, `\` lines).
#include "city/bake.h"
#include "city/batch_bake.h"
#include "city/city_model_readers.h"
#include "city/error.h"
#include "city/input_readers.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace city;

namespace {

const fs::path kCityJson = fs::path(CITY_SHARED_DIR) / "data" / "cityjson";
const fs::path kCityGml = fs::path(CITY_SHARED_DIR) / "data" / "citygml";

class TempDir {
  public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = fs::temp_directory_path() / ("city_models_" + std::to_string(::getpid()) + "_" +
                                             info->test_suite_name() + "_" + info->name());
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    fs::path write(const std::string& name, const std::string& content) const {
        const fs::path p = path_ / name;
        std::ofstream(p, std::ios::binary) << content;
        return p;
    }
    const fs::path& path() const { return path_; }

  private:
    fs::path path_;
};

template <class Read> std::string errorOf(Read read, ExitCode code = ExitCode::Input) {
    try {
        read();
    } catch (const Error& e) {
        EXPECT_EQ(int(e.code()), int(code)) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error";
    return {};
}

// A box building as CityJSON surfaces: 8 integer vertices (scaled by `scale`), rings counter-clockwise
// seen from outside in the file's right-handed (x east, y north, z up) axes.
struct BoxJson {
    std::string vertices; // "[x,y,z],..." 8 vertices
    std::string surfaces; // six surfaces, each "[[a,b,c,d]]", first index `base`
};

BoxJson boxJson(long x0, long y0, long x1, long y1, long h, int base) {
    BoxJson b;
    const long xs[2] = {x0, x1}, ys[2] = {y0, y1}, zs[2] = {0, h};
    std::ostringstream v;
    for (int k = 0; k < 8; ++k) // index = (z * 2 + y) * 2 + x
        v << (k ? "," : "") << "[" << xs[k & 1] << "," << ys[(k >> 1) & 1] << "," << zs[k >> 2] << "]";
    b.vertices = v.str();
    auto i = [&](int x, int y, int z) { return std::to_string(base + (z * 2 + y) * 2 + x); };
    auto quad = [&](std::string a, std::string bb, std::string c, std::string d) {
        return "[[" + a + "," + bb + "," + c + "," + d + "]]";
    };
    b.surfaces = quad(i(0, 0, 0), i(0, 1, 0), i(1, 1, 0), i(1, 0, 0)) + "," + // ground, facing down
                 quad(i(0, 0, 1), i(1, 0, 1), i(1, 1, 1), i(0, 1, 1)) + "," + // roof, facing up
                 quad(i(0, 0, 0), i(1, 0, 0), i(1, 0, 1), i(0, 0, 1)) +
                 "," + // south wall (y = y0), facing -y
                 quad(i(1, 0, 0), i(1, 1, 0), i(1, 1, 1), i(1, 0, 1)) + "," + // east wall, facing +x
                 quad(i(1, 1, 0), i(0, 1, 0), i(0, 1, 1), i(1, 1, 1)) + "," + // north wall, facing +y
                 quad(i(0, 1, 0), i(0, 0, 0), i(0, 0, 1), i(0, 1, 1));        // west wall, facing -x
    return b;
}

const char* kBoxSemantics =
    R"("semantics":{"surfaces":[{"type":"GroundSurface"},{"type":"RoofSurface"},{"type":"WallSurface"}],"values":[0,1,2,2,2,2]})";

// Two box buildings: "A" at the origin corner, "B" north-east of it; metres with scale 0.001.
std::string twoBoxesCityJson(double tx, double ty) {
    const BoxJson a = boxJson(0, 0, 10000, 8000, 12000, 0), b = boxJson(30000, 40000, 36000, 46000, 20000, 8);
    std::ostringstream s;
    s.precision(17);
    s << R"({"type":"CityJSON","version":"2.0","transform":{"scale":[0.001,0.001,0.001],"translate":[)" << tx
      << "," << ty << R"(,5.5]},"CityObjects":{)"
      << R"("A":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2.2","boundaries":[)"
      << a.surfaces << "]," << kBoxSemantics << "}]},"
      << R"("B":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2.2","boundaries":[)"
      << b.surfaces << "]," << kBoxSemantics << "}]}},"
      << R"("vertices":[)" << a.vertices << "," << b.vertices << "]}";
    return s.str();
}

// The same two boxes as CityGML 2.0 (gml:id "A" and "B", WallSurface / RoofSurface / GroundSurface
// boundedBy surfaces, lod2MultiSurface), translated by (tx, ty); B has measuredHeight, roofType and
// yearOfConstruction. Rings counter-clockwise seen from outside, z up.
std::string twoBoxesCityGml(double tx, double ty) {
    std::ostringstream s;
    s.precision(17);
    const auto ring = [&](std::initializer_list<glm::dvec3> corners) {
        s << "<gml:Polygon><gml:exterior><gml:LinearRing><gml:posList>";
        for (int pass = 0; pass < 2; ++pass)
            for (const glm::dvec3& c : corners) {
                s << c.x + tx << ' ' << c.y + ty << ' ' << c.z + 5.5 << ' ';
                if (pass == 1)
                    break; // closed: the first corner again
            }
        s << "</gml:posList></gml:LinearRing></gml:exterior></gml:Polygon>";
    };
    const auto surface = [&](const char* type, std::initializer_list<glm::dvec3> corners) {
        s << "<bldg:boundedBy><bldg:" << type << "><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember>";
        ring(corners);
        s << "</gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></bldg:" << type << "></bldg:boundedBy>";
    };
    const auto box = [&](const char* id, double x0, double y0, double x1, double y1, double z1, const char* attributes) {
        s << "<cityObjectMember><bldg:Building gml:id=\"" << id << "\">" << attributes;
        const double z0 = 0;
        surface("WallSurface", {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}}); // south, -y
        surface("WallSurface", {{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}}); // east, +x
        surface("WallSurface", {{x1, y1, z0}, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}}); // north, +y
        surface("WallSurface", {{x0, y1, z0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}}); // west, -x
        surface("RoofSurface", {{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}});
        surface("GroundSurface", {{x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}, {x0, y0, z0}});
        s << "</bldg:Building></cityObjectMember>";
    };
    s << R"(<?xml version="1.0" encoding="UTF-8"?>)"
      << R"(<CityModel xmlns="http://www.opengis.net/citygml/2.0" xmlns:bldg="http://www.opengis.net/citygml/building/2.0" )"
      << R"(xmlns:gml="http://www.opengis.net/gml">)";
    box("A", 0, 0, 10, 8, 12, "");
    box("B", 30, 40, 36, 46, 20,
        "<bldg:yearOfConstruction>1932</bldg:yearOfConstruction><bldg:roofType>1000</bldg:roofType>"
        "<bldg:measuredHeight uom=\"urn:adv:uom:m\">20.5</bldg:measuredHeight>");
    s << "</CityModel>";
    return s.str();
}

glm::dvec3 faceNormal(const InputScene& s, const InputFace& f) {
    glm::dvec3 n(0);
    for (uint32_t k = 0; k < f.cornerCount; ++k)
        n += glm::cross(s.corner(f, k), s.corner(f, (k + 1) % f.cornerCount));
    return n;
}

glm::dvec3 faceCentre(const InputScene& s, const InputFace& f) {
    glm::dvec3 c(0);
    for (uint32_t k = 0; k < f.cornerCount; ++k)
        c += s.corner(f, k);
    return c / double(f.cornerCount);
}

glm::dvec3 buildingCentre(const InputScene& s, uint32_t building) {
    glm::dvec3 c(0);
    double n = 0;
    for (const InputFace& f : s.faces)
        if (f.building == building)
            c += faceCentre(s, f), n += 1;
    return c / n;
}

InputScene readJsonText(const TempDir& dir, const std::string& name, const std::string& text,
                        CityModelReadReport& report, const CityModelReadOptions& options = {}) {
    const fs::path p = dir.write(name, text);
    return name.find(".jsonl") != std::string::npos ? readCityJsonSeq(p, options, report)
                                                    : readCityJson(p, options, report);
}

} // namespace

// ---------------------------------------------------------------- axes, handedness, semantics

TEST(CityJson, FileZUpBecomesSceneYUpWithTheTransformApplied) {
    TempDir dir;
    CityModelReadReport report;
    const InputScene s = readJsonText(dir, "two.city.json", twoBoxesCityJson(100.25, 200.5), report);
    ASSERT_EQ(s.faces.size(), 12u);
    EXPECT_EQ(s.buildingCount, 2u);
    EXPECT_EQ(report.format, "CityJSON 2.0");
    ASSERT_EQ(report.buildingIds, (std::vector<std::string>{"A", "B"}));
    // The file's (x, y, z) = (36, 46, 20) m of B's top corner (before the translation) is the scene's (x, z,
    // y).
    bool found = false;
    for (const glm::dvec3& v : s.vertices)
        found |= v.x == 36.0 + 100.25 && v.y == 20.0 + 5.5 && v.z == 46.0 + 200.5;
    EXPECT_TRUE(found);
    for (const InputFace& f : s.faces) {
        const glm::dvec3 n = glm::normalize(faceNormal(s, f));
        const glm::dvec3 out = faceCentre(s, f) - buildingCentre(s, f.building);
        EXPECT_GT(glm::dot(n, out), 0.0) << "face normals stay outward after the axis swap";
        if (f.surface == SurfaceKind::Roof) {
            EXPECT_GT(n.y, 0.99);
        } else if (f.surface == SurfaceKind::Ground) {
            EXPECT_LT(n.y, -0.99);
        } else {
            EXPECT_EQ(int(f.surface), int(SurfaceKind::Wall));
            EXPECT_LT(std::fabs(n.y), 1e-9);
        }
    }
    EXPECT_EQ(report.surfaces[int(SurfaceKind::Wall)], 8u);
    EXPECT_EQ(report.surfaces[int(SurfaceKind::Roof)], 2u);
    EXPECT_EQ(report.surfaces[int(SurfaceKind::Ground)], 2u);
    // Walls: A 2 * (10 + 8) * 12 m2, B 2 * (6 + 6) * 20 m2.
    EXPECT_NEAR(report.wallSurfaceArea, 2 * 18 * 12 + 2 * 12 * 20, 1e-6);
}

// East is +x and north is +z in the scene, like the Linz OBJ: B, north-east of A in the file, stays so.
TEST(CityJson, ABuildingNorthEastOfAnotherStaysNorthEast) {
    TempDir dir;
    CityModelReadReport report;
    const InputScene s = readJsonText(dir, "two.json", twoBoxesCityJson(0, 0), report);
    const glm::dvec3 a = buildingCentre(s, 0), b = buildingCentre(s, 1);
    EXPECT_GT(b.x, a.x); // east
    EXPECT_GT(b.z, a.z); // north
    // A camera at yaw 90 looks along +z, i.e. north (the README's camera convention), as in Linz.
}

// Zurich-sized coordinates (EPSG:2056): the walls come out exactly as for the same scene at the origin.
TEST(CityJson, SwissCoordinatesBakeAsPreciselyAsAtTheOrigin) {
    TempDir dir;
    CityModelReadReport r1, r2;
    const InputScene far = readJsonText(dir, "far.json", twoBoxesCityJson(2677116.375, 1241839.025), r1);
    const InputScene home = readJsonText(dir, "home.json", twoBoxesCityJson(0.375, 0.025), r2);
    ASSERT_EQ(far.vertices.size(), home.vertices.size());
    for (std::size_t i = 0; i < far.vertices.size(); ++i) {
        EXPECT_NEAR(far.vertices[i].x - 2677116.0, home.vertices[i].x, 1e-9);
        EXPECT_NEAR(far.vertices[i].z - 1241839.0, home.vertices[i].z, 1e-9);
    }
    BakeReport b1, b2;
    const BakedCity c1 = bakeScene(far, BakeOptions{}, b1), c2 = bakeScene(home, BakeOptions{}, b2);
    EXPECT_DOUBLE_EQ(c1.manifest.origin[0], 2677116.0);
    EXPECT_DOUBLE_EQ(c1.manifest.origin[2], 1241839.0);
    EXPECT_EQ(c1.segments.texels, c2.segments.texels) << "local segments identical to the bit";
}

// Berlin-sized coordinates (EPSG:25833, x ~ 390 km, north ~ 5.82 Mm) through the CityGML reader: the baked
// walls are those of the same scene at the origin, to the bit (issue 13: the same test as the UTM one).
TEST(CityGml, BerlinCoordinatesBakeAsPreciselyAsAtTheOrigin) {
    TempDir dir;
    CityModelReadReport r1, r2;
    const InputScene far = readCityGml(dir.write("far.gml", twoBoxesCityGml(390123.375, 5820456.025)), {}, r1);
    const InputScene home = readCityGml(dir.write("home.gml", twoBoxesCityGml(0.375, 0.025)), {}, r2);
    ASSERT_EQ(far.vertices.size(), home.vertices.size());
    ASSERT_EQ(far.faces.size(), 12u);
    for (std::size_t i = 0; i < far.vertices.size(); ++i) {
        EXPECT_NEAR(far.vertices[i].x - 390123.0, home.vertices[i].x, 1e-9);
        EXPECT_NEAR(far.vertices[i].z - 5820456.0, home.vertices[i].z, 1e-9);
        EXPECT_EQ(far.vertices[i].y, home.vertices[i].y);
    }
    BakeReport b1, b2;
    const BakedCity c1 = bakeScene(far, BakeOptions{}, b1), c2 = bakeScene(home, BakeOptions{}, b2);
    EXPECT_DOUBLE_EQ(c1.manifest.origin[0], 390123.0);
    EXPECT_DOUBLE_EQ(c1.manifest.origin[2], 5820456.0);
    EXPECT_EQ(c1.manifest.segmentCount, 8u);
    EXPECT_EQ(c1.segments.texels, c2.segments.texels) << "local segments identical to the bit";
    EXPECT_EQ(c1.grid.texels, c2.grid.texels);
}

// Building identity (issue 13): every reader names its buildings as the input does and keeps the
// attributes worth showing; each baked wall keeps its building's index.
TEST(CityGml, GmlIdsAndAttributesFillTheBuildingTable) {
    TempDir dir;
    CityModelReadReport r;
    const InputScene s = readCityGml(dir.write("two.gml", twoBoxesCityGml(0, 0)), {}, r);
    ASSERT_EQ(s.buildings.size(), 2u);
    EXPECT_EQ(s.buildings[0].id, "A");
    EXPECT_EQ(s.buildings[1].id, "B");
    EXPECT_FALSE(s.buildings[0].height);
    EXPECT_EQ(s.buildings[0].roofType, "");
    EXPECT_EQ(s.buildings[1].height, 20.5);
    EXPECT_EQ(s.buildings[1].roofType, "1000");
    EXPECT_EQ(s.buildings[1].year, 1932);
    BakeReport b;
    const BakedCity city = bakeScene(s, BakeOptions{}, b);
    EXPECT_EQ(city.buildingFiles, std::vector<std::string>{"two.gml"});
    ASSERT_EQ(city.buildings.size(), 2u);
    EXPECT_EQ(city.buildings[1].year, 1932);
    for (uint32_t i = 0; i < city.manifest.segmentCount; ++i) {
        const Segment seg = readSegment(city.segments, i);
        EXPECT_EQ(seg.building, (seg.x0 + seg.x1) / 2 < 20 ? 0u : 1u) << "A lies west of x = 20, B east";
    }
    // The shared Berlin sample: its gml:ids and bldg:roofType (libcitygml spells it "bldg:rooftype").
    CityModelReadReport rb;
    const InputScene berlin = readCityGml(kCityGml / "berlin_open_data_sample_data.citygml", {}, rb);
    ASSERT_EQ(berlin.buildings.size(), 61u);
    EXPECT_EQ(berlin.buildings[0].id, "BLDG_0003000e002837e8");
    EXPECT_EQ(berlin.buildings[0].roofType, "1130");
    for (size_t i = 0; i < berlin.buildings.size(); ++i)
        EXPECT_EQ(berlin.buildings[i].id, rb.buildingIds[i]);
}

TEST(CityJson, KeysAndAttributesFillTheBuildingTable) {
    TempDir dir;
    CityModelReadReport r;
    const InputScene s = readJsonText(dir, "two.city.json", twoBoxesCityJson(0, 0), r);
    ASSERT_EQ(s.buildings.size(), 2u);
    EXPECT_EQ(s.buildings[0].id, "A");
    EXPECT_EQ(s.buildings[1].id, "B");
    // The Hague sample: the Building's own key (its BuildingParts join it) and its roofType.
    CityModelReadReport rh;
    const InputScene hague = readCityJson(kCityJson / "DH_01_subs.city.json", {}, rh);
    ASSERT_EQ(hague.buildings.size(), rh.buildingIds.size());
    bool found = false;
    for (const Building& b : hague.buildings) {
        EXPECT_EQ(b.id.rfind("GUID_", 0), 0u) << b.id;
        if (b.id == "GUID_3D7D60B9-8F3A-4D3B-A3E5-CD9B5565A5B2") {
            found = true;
            EXPECT_EQ(b.roofType, "1030");
        }
    }
    EXPECT_TRUE(found);
    // Attributes by their CityJSON names, numbers or strings.
    std::string text = twoBoxesCityJson(0, 0);
    const std::string key = R"("B":{"type":"Building",)";
    text.insert(text.find(key) + key.size(),
                R"("attributes":{"measuredHeight":20.5,"roofType":1000,"yearOfConstruction":"1932"},)");
    const InputScene t = readJsonText(dir, "attributes.city.json", text, r);
    ASSERT_EQ(t.buildings.size(), 2u);
    EXPECT_EQ(t.buildings[1].height, 20.5);
    EXPECT_EQ(t.buildings[1].roofType, "1000");
    EXPECT_EQ(t.buildings[1].year, 1932);
    EXPECT_FALSE(t.buildings[0].height);
    // CityJSONSeq: the feature's building keys.
    CityModelReadReport rs;
    const InputScene seq = readCityJsonSeq(kCityJson / "3dbag_small.city.jsonl", {}, rs);
    ASSERT_EQ(seq.buildings.size(), 3u);
    EXPECT_EQ(seq.buildings[0].id, "NL.IMBAG.Pand.0503100000012869");
    // 3DBAG's own names: height = b3_h_dak_max (roof top, NAP) - b3_h_maaiveld (ground, NAP), roof type
    // b3_dak_type, year oorspronkelijkbouwjaar (values as the sample file spells them).
    ASSERT_TRUE(seq.buildings[0].height);
    EXPECT_NEAR(*seq.buildings[0].height, 3.25 - 0.47600001096725464, 1e-9);
    EXPECT_EQ(seq.buildings[0].roofType, "horizontal");
    EXPECT_EQ(seq.buildings[0].year, 1994);
    EXPECT_EQ(seq.buildings[2].roofType, "slanted");
    EXPECT_EQ(seq.buildings[2].year, 2000);
    // The standard name wins where a file gives both.
    std::string both = twoBoxesCityJson(0, 0);
    both.insert(both.find(key) + key.size(),
                R"("attributes":{"measuredHeight":20.5,"b3_h_dak_max":30,"b3_h_maaiveld":1,"roofType":"1000",)"
                R"("b3_dak_type":"slanted","yearOfConstruction":1932,"oorspronkelijkbouwjaar":1990},)");
    const InputScene u = readJsonText(dir, "both.city.json", both, r);
    ASSERT_EQ(u.buildings.size(), 2u);
    EXPECT_EQ(u.buildings[1].height, 20.5);
    EXPECT_EQ(u.buildings[1].roofType, "1000");
    EXPECT_EQ(u.buildings[1].year, 1932);
}

TEST(CityJson, SolidsMultiSolidsCompositeSurfacesHolesTemplatesAndSkippedTypes) {
    TempDir dir;
    const BoxJson a = boxJson(0, 0, 10, 10, 10, 0);
    const std::string text =
        std::string(
            R"({"type":"CityJSON","version":"1.1","transform":{"scale":[1,1,1],"translate":[0,0,0]},)") +
        R"("CityObjects":{)"
        R"("s":{"type":"Building","geometry":[{"type":"Solid","lod":"2.2","boundaries":[[)" +
        a.surfaces +
        R"(]],"semantics":{"surfaces":[{"type":"WallSurface"}],"values":[[null,null,0,0,0,0]]}}]},)"
        R"("m":{"type":"Building","geometry":[{"type":"MultiSolid","lod":"2","boundaries":[[[)" +
        a.surfaces +
        R"(]]]},{"type":"GeometryInstance","template":0,"boundaries":[0],"transformationMatrix":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]}]},)"
        R"("c":{"type":"Building","geometry":[{"type":"CompositeSurface","lod":"1","boundaries":[[[0,1,5,4],[0,1,5]]]}]},)"
        R"("t":{"type":"SolitaryVegetationObject"},"r":{"type":"Road"},"r2":{"type":"Road"}},)"
        R"("vertices":[)" +
        a.vertices + "]}";
    CityModelReadReport report;
    const InputScene s = readJsonText(dir, "forms.json", text, report);
    EXPECT_EQ(s.buildingCount, 3u);
    EXPECT_EQ(s.faces.size(), 6u + 6u + 1u);
    EXPECT_EQ(report.holes, 1u);
    EXPECT_EQ(report.templatesSkipped, 1u);
    EXPECT_EQ(report.skippedTypes.at("Road"), 2u);
    EXPECT_EQ(report.skippedTypes.at("SolitaryVegetationObject"), 1u);
    EXPECT_EQ(report.surfaces[int(SurfaceKind::Wall)], 4u);
    EXPECT_EQ(report.lodsUsed.at("2.2"), 1u);
    EXPECT_EQ(report.lodsUsed.at("2"), 1u);
    EXPECT_EQ(report.lodsUsed.at("1"), 1u);
    // Only the used vertices are in the scene, each once.
    EXPECT_EQ(s.vertices.size(), 8u);
}

TEST(CityJson, PartsJoinTheirBuildingAndTheLodIsChosenPerBuilding) {
    TempDir dir;
    const BoxJson a = boxJson(0, 0, 10, 10, 10, 0);
    auto multi = [&](const char* lod) {
        return std::string(R"({"type":"MultiSurface","lod":")") + lod + R"(","boundaries":[)" + a.surfaces +
               "]}";
    };
    const std::string text =
        std::string(
            R"({"type":"CityJSON","version":"2.0","transform":{"scale":[1,1,1],"translate":[0,0,0]},)") +
        R"("CityObjects":{)"
        R"("p1":{"type":"BuildingPart","parents":["b"],"geometry":[)" +
        multi("2.2") + "," + multi("1.2") + "]}," +
        R"("b":{"type":"Building","children":["p1","p2"],"geometry":[)" + multi("1.2") + "," + multi("3.0") +
        "]}," + R"("p2":{"type":"BuildingPart","parents":["b"],"geometry":[)" + multi("2.2") +
        "]}},"
        R"("vertices":[)" +
        a.vertices + "]}";
    CityModelReadReport report;
    InputScene s = readJsonText(dir, "parts.json", text, report);
    EXPECT_EQ(s.buildingCount, 1u);
    EXPECT_EQ(report.buildingParts, 2u);
    EXPECT_EQ(report.buildingIds, std::vector<std::string>{"b"});
    EXPECT_EQ(s.faces.size(), 12u)
        << "the two parts at LOD 2.2; not LOD 3.0, not the building's LOD 1.2 block";
    EXPECT_EQ(report.lodsUsed.at("2.2"), 1u);
    CityModelReadOptions lod12;
    lod12.lod = "1.2";
    s = readJsonText(dir, "parts.json", text, report, lod12);
    EXPECT_EQ(s.faces.size(), 12u) << "the building's and p1's LOD 1.2";
    EXPECT_EQ(report.lodsUsed.at("1.2"), 1u);
    CityModelReadOptions lod3;
    lod3.lod = "3";
    s = readJsonText(dir, "parts.json", text, report, lod3);
    EXPECT_EQ(s.faces.size(), 6u);
    CityModelReadOptions lod0;
    lod0.lod = "0";
    s = readJsonText(dir, "parts.json", text, report, lod0);
    EXPECT_EQ(s.faces.size(), 0u);
    EXPECT_EQ(report.buildingsWithoutGeometry, 1u);
}

// ---------------------------------------------------------------- CityJSONSeq

std::string seqText(int features) {
    std::ostringstream s;
    s << R"({"type":"CityJSON","version":"2.0","transform":{"scale":[0.01,0.01,0.01],"translate":[85000,446000,0]},"CityObjects":{},"vertices":[]})"
      << "\n";
    for (int i = 0; i < features; ++i) {
        const long x = (i % 100) * 2000, y = (i / 100) * 2000;
        const BoxJson b = boxJson(x, y, x + 1000, y + 1000, 900 + i % 7, 0);
        s << R"({"type":"CityJSONFeature","id":"f)" << i << R"(","CityObjects":{"f)" << i
          << R"(":{"type":"Building","children":["f)" << i << R"(-0"]},"f)" << i
          << R"(-0":{"type":"BuildingPart","parents":["f)" << i
          << R"("],"geometry":[{"type":"Solid","lod":"2.2","boundaries":[[)" << b.surfaces << "]],"
          << kBoxSemantics << R"(}]}},"vertices":[)" << b.vertices << "]}\n";
    }
    return s.str();
}

TEST(CityJsonSeq, FeaturesReadLineByLineWithTheirLinesAndLocalVertices) {
    TempDir dir;
    CityModelReadReport report;
    std::string text = seqText(3);
    // Solid semantics are nested one level deeper: [[...]].
    for (std::size_t at; (at = text.find("\"values\":[0,1,2,2,2,2]")) != std::string::npos;)
        text.replace(at, 22, "\"values\":[[0,1,2,2,2,2]]");
    const InputScene s = readJsonText(dir, "three.city.jsonl", text, report);
    EXPECT_EQ(report.format, "CityJSONSeq 2.0");
    EXPECT_EQ(report.features, 3u);
    EXPECT_EQ(s.buildingCount, 3u);
    EXPECT_EQ(report.buildingIds[2], "f2");
    ASSERT_EQ(s.faces.size(), 18u);
    EXPECT_EQ(s.faces[0].sourceLine, 2u);
    EXPECT_EQ(s.faces[17].sourceLine, 4u);
    EXPECT_EQ(s.faces[17].building, 2u);
    EXPECT_EQ(report.surfaces[int(SurfaceKind::Wall)], 12u);
    // Feature 2's vertex 1 is (x + 10 m, y, 0) of its own list, translated.
    EXPECT_EQ(s.vertices.size(), 24u);
    const double x = 85000 + 40.0, z = 446000;
    bool found = false;
    for (const glm::dvec3& v : s.vertices)
        found |= std::fabs(v.x - (x + 10)) < 1e-9 && v.y == 0 && std::fabs(v.z - z) < 1e-9;
    EXPECT_TRUE(found);
}

// The reader holds one line at a time: its working memory is the longest line, whatever the feature count.
TEST(CityJsonSeq, WorkingMemoryIsOneFeatureWhateverTheFeatureCount) {
    TempDir dir;
    CityModelReadReport small, large;
    const InputScene a = readJsonText(dir, "a.city.jsonl", seqText(70), small);
    const InputScene b = readJsonText(dir, "b.city.jsonl", seqText(7000), large);
    EXPECT_EQ(b.faces.size(), 100 * a.faces.size());
    // Lines differ a little in length (ids, coordinates); the reader's memory follows the longest line only.
    EXPECT_LT(large.largestRecordBytes, 2000u);
    EXPECT_GT(large.workingBytes, large.largestRecordBytes);
    EXPECT_LT(large.workingBytes, 2 * small.workingBytes);
    EXPECT_LT(large.workingBytes, 1u << 20);
    EXPECT_GT(fs::file_size(dir.path() / "b.city.jsonl"), 4 * large.workingBytes);
}

// ---------------------------------------------------------------- malformed input

TEST(CityJsonMalformed, OneLineErrorsNamingFileAndPlace) {
    TempDir dir;
    const BoxJson a = boxJson(0, 0, 10, 10, 10, 0);
    auto file = [&](const std::string& objects, const std::string& vertices = "", bool transform = true) {
        return std::string(R"({"type":"CityJSON","version":"2.0",)") +
               (transform ? R"("transform":{"scale":[1,1,1],"translate":[0,0,0]},)" : "") +
               R"("CityObjects":{)" + objects + R"(},"vertices":[)" +
               (vertices.empty() ? a.vertices : vertices) + "]}";
    };
    CityModelReadReport r;
    struct Case {
        std::string name, text, expected;
    };
    const Case cases[] = {
        {"syntax.json", "{\"type\":\"CityJSON\",\n\"version\":\"2.0\",\n\"CityObjects\":{]\n}",
         "syntax.json:3: column"},
        {"index.json",
         file(
             R"("id":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2","boundaries":[[[0,1,2]],[[0,1,2]],[[0,1,99]]]}]})"),
         R"(index.json: CityObjects["id"].geometry[0].boundaries[2][0]: vertex index 99 past the vertex list (8 vertices))"},
        {"ring.json",
         file(
             R"("id":{"type":"Building","geometry":[{"type":"Solid","lod":"2","boundaries":[[[[0,1,2]],[[0,1]]]]}]})"),
         R"(ring.json: CityObjects["id"].geometry[0].boundaries[0][1][0]: a ring needs at least 3 vertices, this one has 2)"},
        {"type.json",
         file(R"("id":{"type":"Building","geometry":[{"type":"Polyhedron","lod":"2","boundaries":[]}]})"),
         R"(type.json: CityObjects["id"].geometry[0].type: unknown geometry type 'Polyhedron')"},
        {"notransform.json", file(R"("id":{"type":"Building"})", "", false),
         "notransform.json: vertices[0]: vertices are integers but the file has no \"transform\""},
        {"negative.json",
         file(
             R"("id":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2","boundaries":[[[0,1,-2]]]}]})"),
         R"(CityObjects["id"].geometry[0].boundaries[0][0]: a vertex index is not a non-negative integer)"},
        {"notcity.json", R"({"type":"FeatureCollection","features":[]})",
         "notcity.json: not a CityJSON file"},
        {"bom.json", "\xEF\xBB\xBF{}", "bom.json:1: a UTF-8 byte-order mark"},
    };
    for (const Case& c : cases) {
        const std::string e = errorOf([&] { readJsonText(dir, c.name, c.text, r); });
        EXPECT_NE(e.find(c.expected), std::string::npos) << c.name << ": " << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
    // Real (non-integer) vertices without a transform are accepted (CityJSON 1.0 style).
    EXPECT_NO_THROW(
        readJsonText(dir, "floats.json", file(R"("id":{"type":"Building"})", "[0.5,1.5,2.5]", false), r));
}

TEST(CityJsonMalformed, SeqLinesThatAreNotFeaturesOrNotJson) {
    TempDir dir;
    CityModelReadReport r;
    const std::string header = seqText(1);
    std::string e = errorOf([&] {
        readJsonText(dir, "x.city.jsonl",
                     header + R"({"type":"CityJSON","CityObjects":{}})"
                              "\n",
                     r);
    });
    EXPECT_NE(e.find("x.city.jsonl:3: not a CityJSONFeature"), std::string::npos) << e;
    e = errorOf([&] { readJsonText(dir, "y.city.jsonl", header + "{\"type\":\"CityJSONFeature\",,}\n", r); });
    EXPECT_NE(e.find("y.city.jsonl:3: column 27: malformed JSON"), std::string::npos) << e;
    e = errorOf([&] { readJsonText(dir, "z.city.jsonl", seqText(2).substr(seqText(2).find('\n') + 1), r); });
    EXPECT_NE(e.find("z.city.jsonl:1: the first line is not a CityJSON header"), std::string::npos) << e;
    e = errorOf([&] { readJsonText(dir, "e.city.jsonl", "", r); });
    EXPECT_NE(e.find("empty CityJSONSeq"), std::string::npos) << e;
}

// ---------------------------------------------------------------- the shared real samples

struct Sample {
    const char* file;
    uint64_t buildings;
};

class SharedSample : public ::testing::TestWithParam<Sample> {};

// Every shared sample reads with semantics and bakes; the walls represent >= 95 % of its WallSurface area.
TEST_P(SharedSample, BakesWithItsWallSurfacesRepresented) {
    const Sample sample = GetParam();
    const fs::path file =
        (std::string(sample.file).find("gml") != std::string::npos ? kCityGml : kCityJson) / sample.file;
    InputReadReport read;
    const InputScene scene = readInput(file, InputReadOptions{}, read);
    const CityModelReadReport& r = read.cityModel;
    EXPECT_EQ(r.buildings, sample.buildings);
    EXPECT_GT(r.surfaces[int(SurfaceKind::Wall)], 0u);
    EXPECT_GT(r.surfaces[int(SurfaceKind::Roof)], 0u);
    EXPECT_GT(r.wallSurfaceArea, 0.0);
    BakeReport bake;
    const BakedCity city = bakeScene(scene, BakeOptions{}, bake);
    const double share = bake.coverage.coveredArea / r.wallSurfaceArea;
    std::printf(
        "%s: %s, %llu buildings, %zu faces, walls %llu, WallSurface %.1f m2, represented %.1f m2 (%.2f %%)\n",
        sample.file, r.format.c_str(), (unsigned long long)r.buildings, scene.faces.size(),
        (unsigned long long)bake.wallsKept, r.wallSurfaceArea, bake.coverage.coveredArea, 100 * share);
    // No upper bound: b1's gable ends are vertical RoofSurfaces, which the extractor (judging by normals
    // until it honours InputFace::surface) makes walls too, so its share is 112 %.
    EXPECT_GE(share, 0.95);
}

INSTANTIATE_TEST_SUITE_P(
    Samples, SharedSample,
    ::testing::Values(Sample{"zurich_subset_lod2.json", 49}, Sample{"rotterdam_subset.json", 16},
                      Sample{"DH_01_subs.city.json", 4}, Sample{"3dbag_small.city.jsonl", 3},
                      Sample{"berlin_open_data_sample_data.citygml", 61}, Sample{"b1_lod2_cs_w_sem.gml", 1}),
    [](const auto& p) {
        std::string n = p.param.file;
        for (char& c : n)
            if (!std::isalnum(static_cast<unsigned char>(c)))
                c = '_';
        return n;
    });

TEST(CityGml, BerlinKeepsGmlIdsAndSurfaceKinds) {
    CityModelReadReport r;
    const InputScene s = readCityGml(kCityGml / "berlin_open_data_sample_data.citygml", {}, r);
    ASSERT_EQ(r.buildingIds.size(), 61u);
    for (const std::string& id : r.buildingIds)
        EXPECT_FALSE(id.empty());
    EXPECT_GT(r.surfaces[int(SurfaceKind::Ground)], 0u);
    // Berlin is EPSG:25833: x ~ 390 km east, z (north) ~ 5.82 Mm, heights (y) a few tens of metres.
    for (const glm::dvec3& v : s.vertices) {
        EXPECT_GT(v.x, 3.0e5);
        EXPECT_LT(v.x, 5.0e5);
        EXPECT_GT(v.z, 5.7e6);
        EXPECT_LT(v.z, 5.9e6);
        EXPECT_LT(std::fabs(v.y), 500.0);
    }
}

TEST(CityGml, MalformedXmlIsAnInputError) {
    TempDir dir;
    CityModelReadReport r;
    const fs::path p = dir.write("bad.gml", "<?xml version=\"1.0\"?>\n<core:CityModel "
                                            "xmlns:core=\"http://www.opengis.net/citygml/2.0\">\n<oops>\n");
    const std::string e = errorOf([&] { readCityGml(p, {}, r); });
    EXPECT_NE(e.find("bad.gml"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

// ---------------------------------------------------------------- OBJ as exporters write it

TEST(ObjExporters, ByteOrderMarkAndLineContinuationsReadLikeThePlainFile) {
    TempDir dir;
    const std::string plain = "v 0 0 0\nv 4 0 0\nv 4 3 0\nv 0 3 0\no wall\nf 1 2 3 4\n";
    const std::string quirky =
        "\xEF\xBB\xBFv 0 0 0\nv 4 \\\n 0 0\r\nv 4 3 0\nv 0 3 0\no wall\nf 1 2 \\\r\n3 4\n";
    ObjReadReport a, b;
    const InputScene sa = readObj(dir.write("plain.obj", plain), a),
                     sb = readObj(dir.write("quirky.obj", quirky), b);
    ASSERT_EQ(sb.faces.size(), 1u);
    EXPECT_EQ(sa.vertices, sb.vertices);
    EXPECT_EQ(sa.cornerVertex, sb.cornerVertex);
    EXPECT_EQ(b.vertexLines, 4u);
    // OpenMesh reads a normalised copy, so its cross-check agrees.
    EXPECT_TRUE(b.openMeshChecked);
    EXPECT_EQ(b.openMeshFaces, 1u);
    EXPECT_EQ(b.openMeshDroppedFaces, 0u);
    EXPECT_EQ(b.openMeshAlteredFaces, 0u);
    // Errors after a continued line still name the physical line.
    const std::string e = errorOf([&] { readObj(dir.write("late.obj", "v 0 \\\n0 0\nv nan 0 0\n")); });
    EXPECT_NE(e.find("late.obj:3:"), std::string::npos) << e;
}

// ---------------------------------------------------------------- faults

TEST(StagingFolders, ABakeRemovesTheStagingFoldersOfKilledBakes) {
    TempDir dir;
    const pid_t child = ::fork();
    if (child == 0)
        ::_exit(0);
    ASSERT_GT(child, 0);
    ::waitpid(child, nullptr, 0); // now a pid no process has
    const fs::path stale = dir.path() / (".old_city.tmp-" + std::to_string(child));
    const fs::path alive = dir.path() / (".other.tmp-" + std::to_string(::getppid()));
    fs::create_directories(stale / "sub");
    std::ofstream(stale / "grid.bin") << "half written";
    fs::create_directories(alive);
    const BoxJson a = boxJson(0, 0, 10, 10, 10, 0);
    const fs::path input = dir.write(
        "box.json",
        std::string(
            R"({"type":"CityJSON","version":"2.0","transform":{"scale":[1,1,1],"translate":[0,0,0]},)") +
            R"("CityObjects":{"b":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2","boundaries":[)" +
            a.surfaces + "]," + kBoxSemantics + R"(}]}},"vertices":[)" + a.vertices + "]}");
    BatchOptions o;
    o.inputs = {input};
    o.output = dir.path() / "out";
    o.quiet = true;
    std::ostringstream out, err;
    EXPECT_EQ(runBatch(o, out, err), 0) << err.str();
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_TRUE(fs::exists(alive)) << "a staging folder whose process runs is not touched";
    EXPECT_NE(err.str().find("removed " + stale.string() + ", left by a bake that was killed mid-write"),
              std::string::npos)
        << err.str();
    EXPECT_NE(out.str().find("CityJSON 2.0: 1 buildings"), std::string::npos) << out.str();
    EXPECT_NE(out.str().find("WallSurface area 400.00 m2"), std::string::npos) << out.str();
}
