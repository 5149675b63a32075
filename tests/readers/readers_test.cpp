// Input readers (Barcelona-style, OBJ through OpenMesh) and the scene generator / writers.
#include "city/error.h"
#include "city/input_readers.h"
#include "city/scene_generator.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using namespace city;

namespace {

const fs::path kData = fs::path(CITY_SOURCE_DIR) / "data";
const fs::path kLinz = fs::path(CITY_SHARED_DIR) / "data" / "linz" / "linz_a_00_10.obj";

// A fresh folder per test under the system temp dir, removed afterwards.
class TempDir {
public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = fs::temp_directory_path() /
                ("city_readers_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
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

// Same faces, corners (positions, UVs), buildings and textures, bit for bit.
void expectSameCorners(const InputScene& a, const InputScene& b) {
    ASSERT_EQ(a.faces.size(), b.faces.size());
    ASSERT_EQ(a.hasUVs(), b.hasUVs());
    EXPECT_EQ(a.buildingCount, b.buildingCount);
    for (std::size_t i = 0; i < a.faces.size(); ++i) {
        const InputFace &fa = a.faces[i], &fb = b.faces[i];
        ASSERT_EQ(fa.cornerCount, fb.cornerCount) << "face " << i;
        EXPECT_EQ(fa.building, fb.building) << "face " << i;
        EXPECT_EQ(fa.texture, fb.texture) << "face " << i;
        for (uint32_t k = 0; k < fa.cornerCount; ++k) {
            const glm::dvec3 &pa = a.corner(fa, k), &pb = b.corner(fb, k);
            ASSERT_TRUE(pa.x == pb.x && pa.y == pb.y && pa.z == pb.z) << "face " << i << " corner " << k;
            if (a.hasUVs()) {
                const glm::dvec2 &ua = a.cornerUV[fa.firstCorner + k], &ub = b.cornerUV[fb.firstCorner + k];
                ASSERT_TRUE(ua.x == ub.x && ua.y == ub.y) << "face " << i << " corner " << k;
            }
        }
    }
}

// Runs `read` and checks it throws city::Error with `code` and a message containing every `parts`.
template <class Read>
void expectError(Read read, ExitCode code, std::initializer_list<std::string> parts) {
    try {
        read();
        ADD_FAILURE() << "no error; expected one containing '" << *parts.begin() << "'";
    } catch (const Error& e) {
        EXPECT_EQ(int(e.code()), int(code)) << e.what();
        for (const std::string& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message: " << e.what() << "\nmissing: " << part;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type: " << e.what();
    }
}

SceneSpec specOf(SceneKind kind) {
    SceneSpec s;
    s.kind = kind;
    return s;
}

} // namespace

// ---------------------------------------------------------------- checked-in data files

TEST(DataFiles, BarcelonaCounts) {
    struct Case { const char* file; uint32_t buildings; std::size_t faces; std::size_t corners; };
    for (const Case& c : {Case{"cube.bcn", 1, 6, 24}, Case{"boxes.bcn", 100, 900, 3600}, Case{"eixample.bcn", 44, 396, 1584}}) {
        const InputScene s = readBarcelona(kData / c.file);
        EXPECT_EQ(s.buildingCount, c.buildings) << c.file;
        EXPECT_EQ(s.faces.size(), c.faces) << c.file;
        EXPECT_EQ(s.cornerVertex.size(), c.corners) << c.file;
        EXPECT_EQ(s.vertices.size(), c.corners) << c.file; // one vertex per corner in this format
        EXPECT_TRUE(s.hasUVs()) << c.file;
        for (const InputFace& f : s.faces) EXPECT_GT(f.sourceLine, 0u);
        // The building table names each record by its number, from 0 (as the reader's messages do).
        ASSERT_EQ(s.buildings.size(), c.buildings) << c.file;
        EXPECT_EQ(s.buildings.back().id, std::to_string(c.buildings - 1)) << c.file;
    }
}

TEST(DataFiles, ObjCounts) {
    struct Case { const char* file; uint32_t buildings; std::size_t faces; std::size_t vertices; };
    for (const Case& c : {Case{"cube.obj", 1, 6, 8}, Case{"boxes.obj", 100, 900, 1200}, Case{"eixample.obj", 44, 396, 528}}) {
        ObjReadReport report;
        const InputScene s = readObj(kData / c.file, report);
        EXPECT_EQ(s.buildingCount, c.buildings) << c.file;
        EXPECT_EQ(s.faces.size(), c.faces) << c.file;
        EXPECT_EQ(s.vertices.size(), c.vertices) << c.file;
        EXPECT_TRUE(s.hasUVs()) << c.file;
        // OpenMesh read the same file and agrees face by face (these scenes are clean manifolds per building).
        EXPECT_TRUE(report.openMeshChecked);
        EXPECT_EQ(report.openMeshFaces, c.faces) << c.file << "\n" << report.openMeshLog;
        EXPECT_EQ(report.openMeshDroppedFaces, 0u) << c.file;
        EXPECT_EQ(report.openMeshAlteredFaces, 0u) << c.file;
        EXPECT_EQ(report.openMeshNonManifoldFaces, 0u) << c.file;
    }
}

TEST(DataFiles, BothFormatsHoldTheSameScene) {
    for (const char* name : {"cube", "boxes", "eixample"}) {
        expectSameCorners(readBarcelona(kData / (std::string(name) + ".bcn")), readObj(kData / (std::string(name) + ".obj")));
        // ... and it is what citygen generates today (data/README.md has the command).
        expectSameCorners(generateScene(specOf(parseSceneKind(name))), readInput(kData / (std::string(name) + ".obj")));
    }
}

// The example in formats/BARCELONA.md parses, and is the checked-in cube.
TEST(DataFiles, FormatDocumentExampleIsTheCube) {
    std::ifstream doc(fs::path(CITY_SOURCE_DIR) / "formats" / "BARCELONA.md");
    std::stringstream text;
    text << doc.rdbuf();
    const std::string md = text.str();
    const std::size_t example = md.find("## Example");
    ASSERT_NE(example, std::string::npos);
    const std::size_t open = md.find("```\n", example);
    const std::size_t close = md.find("```", open + 4);
    ASSERT_NE(close, std::string::npos);
    TempDir dir;
    const InputScene fromDoc = readBarcelona(dir.write("doc.bcn", md.substr(open + 4, close - open - 4)));
    expectSameCorners(readBarcelona(kData / "cube.bcn"), fromDoc);
}

// ---------------------------------------------------------------- generator

TEST(Generator, WrittenThenReadEqualsGenerated) {
    TempDir dir;
    for (SceneKind kind : {SceneKind::Cube, SceneKind::Boxes, SceneKind::Eixample, SceneKind::City}) {
        SceneSpec spec = specOf(kind);
        spec.blocks = 6;
        spec.seed = 7;
        const InputScene generated = generateScene(spec);
        SceneWriteOptions out;
        out.obj = dir.path() / "s.obj";
        out.barcelona = dir.path() / "s.bcn";
        writeScene(generated, out);
        const InputScene obj = readObj(out.obj);
        expectSameCorners(generated, obj);
        EXPECT_TRUE(obj.vertices == generated.vertices); // OBJ keeps the shared vertices and their order
        EXPECT_TRUE(obj.cornerVertex == generated.cornerVertex);
        expectSameCorners(generated, readBarcelona(out.barcelona));
        // The streaming writer (what citygen uses: one building at a time) gives the same scene.
        SceneWriteOptions streamed = out;
        streamed.obj = dir.path() / "t.obj";
        streamed.barcelona = dir.path() / "t.bcn";
        generateAndWrite(spec, streamed);
        const InputScene streamedObj = readObj(streamed.obj);
        expectSameCorners(generated, streamedObj);
        EXPECT_TRUE(streamedObj.vertices == generated.vertices);
        expectSameCorners(generated, readBarcelona(streamed.barcelona));
    }
    // Nothing but the outputs is left (no temporary files).
    std::size_t files = 0;
    for ([[maybe_unused]] auto& e : fs::directory_iterator(dir.path())) ++files;
    EXPECT_EQ(files, 4u);
}

TEST(Generator, TriangulatedObjKeepsEveryCorner) {
    TempDir dir;
    SceneSpec spec = specOf(SceneKind::Eixample);
    const InputScene generated = generateScene(spec);
    SceneWriteOptions out;
    out.obj = dir.path() / "tri.obj";
    out.triangulate = true;
    writeScene(generated, out);
    const InputScene tri = readObj(out.obj);
    std::size_t expected = 0;
    for (const InputFace& f : generated.faces) expected += f.cornerCount - 2;
    EXPECT_EQ(tri.faces.size(), expected);
    for (const InputFace& f : tri.faces) EXPECT_EQ(f.cornerCount, 3u);
    EXPECT_EQ(tri.buildingCount, generated.buildingCount);
}

TEST(Generator, UtmCoordinatesKeptExactlyInDouble) {
    TempDir dir;
    SceneSpec spec = specOf(SceneKind::Eixample);
    spec.offsetX = 447000;
    spec.offsetZ = 5350000;
    const InputScene generated = generateScene(spec);
    SceneSpec local = spec;
    local.offsetX = local.offsetZ = 0;
    const InputScene origin = generateScene(local);
    ASSERT_EQ(generated.vertices.size(), origin.vertices.size());
    for (std::size_t i = 0; i < origin.vertices.size(); ++i) {
        EXPECT_EQ(generated.vertices[i].x, origin.vertices[i].x + 447000.0);
        EXPECT_EQ(generated.vertices[i].z, origin.vertices[i].z + 5350000.0);
    }
    SceneWriteOptions out;
    out.obj = dir.path() / "utm.obj";
    out.barcelona = dir.path() / "utm.bcn";
    writeScene(generated, out);
    expectSameCorners(generated, readObj(out.obj));
    expectSameCorners(generated, readBarcelona(out.barcelona));
    // A coordinate float32 cannot hold survives the round trip bit for bit.
    const fs::path p = dir.write("one.obj", "v 447013.141 0 5350000.001\nv 447014 0 5350000\nv 447014 1 5350000\nf 1 2 3\n");
    const InputScene one = readObj(p);
    EXPECT_EQ(one.vertices[0].x, 447013.141);
    EXPECT_EQ(one.vertices[0].z, 5350000.001);
    EXPECT_NE(double(float(one.vertices[0].z)), one.vertices[0].z);
}

TEST(Generator, DeterministicFromSeed) {
    SceneSpec a = specOf(SceneKind::City);
    a.blocks = 4;
    const InputScene s1 = generateScene(a), s2 = generateScene(a);
    EXPECT_TRUE(s1.vertices == s2.vertices);
    a.seed = 2;
    EXPECT_FALSE(generateScene(a).vertices == s1.vertices);
    EXPECT_EQ(countBuildings(a), generateScene(a).buildingCount);
}

// Every wall's normal (v1-v0)x(v2-v0) points away from its building, every roof up.
TEST(Generator, FacesWoundCounterClockwiseFromOutside) {
    SceneSpec spec = specOf(SceneKind::City);
    spec.blocks = 4;
    spec.boxBlockShare = 0.5;
    for (SceneKind kind : {SceneKind::Cube, SceneKind::Boxes, SceneKind::Eixample, SceneKind::City}) {
        spec.kind = kind;
        const InputScene s = generateScene(spec);
        std::vector<glm::dvec3> centre(s.buildingCount, glm::dvec3(0));
        std::vector<double> count(s.buildingCount, 0);
        for (const InputFace& f : s.faces)
            for (uint32_t k = 0; k < f.cornerCount; ++k) {
                centre[f.building] += s.corner(f, k);
                count[f.building] += 1;
            }
        std::size_t walls = 0, roofs = 0, floors = 0;
        for (const InputFace& f : s.faces) {
            const glm::dvec3 n = glm::cross(s.corner(f, 1) - s.corner(f, 0), s.corner(f, 2) - s.corner(f, 0));
            const glm::dvec3 c = centre[f.building] / count[f.building];
            glm::dvec3 mid(0);
            for (uint32_t k = 0; k < f.cornerCount; ++k) mid += s.corner(f, k) / double(f.cornerCount);
            if (std::fabs(n.y) < 1e-9 * glm::length(n)) {
                ++walls;
                EXPECT_GT(glm::dot(glm::dvec2(n.x, n.z), glm::dvec2(mid.x - c.x, mid.z - c.z)), 0) << sceneKindName(kind);
            } else if (n.y > 0) {
                ++roofs;
                EXPECT_GT(mid.y, c.y);
            } else {
                ++floors;
                EXPECT_LT(mid.y, c.y);
            }
        }
        EXPECT_EQ(walls, countWallFaces(s));
        EXPECT_EQ(roofs, s.buildingCount) << sceneKindName(kind);
        EXPECT_EQ(floors, kind == SceneKind::Cube ? 1u : 0u);
    }
}

TEST(Generator, ShopAndUpperParts) {
    const InputScene s = generateScene(specOf(SceneKind::Boxes));
    std::size_t shops = 0, uppers = 0;
    for (const InputFace& f : s.faces) {
        double ymin = 1e30, ymax = -1e30;
        for (uint32_t k = 0; k < f.cornerCount; ++k) {
            ymin = std::min(ymin, s.corner(f, k).y);
            ymax = std::max(ymax, s.corner(f, k).y);
        }
        if (f.texture == kTextureShop) {
            ++shops;
            EXPECT_EQ(ymin, 0.0);
            EXPECT_EQ(ymax, 4.0);
        } else if (f.texture == kTextureFacade) {
            ++uppers;
            EXPECT_EQ(ymin, 4.0);
        }
    }
    EXPECT_EQ(shops, 400u);
    EXPECT_EQ(uppers, 400u);
}

TEST(Generator, BenchmarkCityHasAMillionWalls) {
    // The documented benchmark command: citygen city --blocks 3400 (streamed, nothing held in memory).
    SceneSpec spec = specOf(SceneKind::City);
    spec.blocks = 3400;
    uint64_t walls = 0, buildings = 0;
    generateBuildings(spec, [&](const InputScene& b) {
        walls += countWallFaces(b);
        ++buildings;
    });
    EXPECT_GE(walls, 1'000'000u);
    EXPECT_EQ(buildings, countBuildings(spec));
}

namespace {
glm::dvec3 newellNormal(const InputScene& s, const InputFace& f) {
    glm::dvec3 n(0);
    const glm::dvec3 o = s.corner(f, 0);
    for (uint32_t k = 0; k < f.cornerCount; ++k) {
        const glm::dvec3 a = s.corner(f, k) - o, b = s.corner(f, (k + 1) % f.cornerCount) - o;
        n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    return n;
}
} // namespace

// The whole-city stand-in's features: gable ends (non-rectangular walls), kinked walls (one polygon over
// two footprint segments a few mm apart), floors facing down, bases on a sloping ground.
TEST(Generator, GablesKinksFloorsAndSlopedGround) {
    SceneSpec spec = specOf(SceneKind::City);
    spec.blocks = 6;
    spec.boxBlockShare = 0.5;
    spec.gableShare = 1;
    spec.kinkShare = 1;
    spec.floors = true;
    spec.terrainSlope = 0.05;
    const InputScene s = generateScene(spec);
    std::vector<glm::dvec3> centre(s.buildingCount, glm::dvec3(0));
    std::vector<double> count(s.buildingCount, 0), lowest(s.buildingCount, 1e30), floorY(s.buildingCount, -1e30);
    for (const InputFace& f : s.faces)
        for (uint32_t k = 0; k < f.cornerCount; ++k) {
            centre[f.building] += s.corner(f, k);
            count[f.building] += 1;
            lowest[f.building] = std::min(lowest[f.building], s.corner(f, k).y);
        }
    std::size_t gableEnds = 0, kinked = 0, floors = 0, roofs = 0;
    double baseLo = 1e30, baseHi = -1e30;
    for (const InputFace& f : s.faces) {
        const glm::dvec3 n = newellNormal(s, f);
        const glm::dvec3 c = centre[f.building] / count[f.building];
        glm::dvec3 mid(0);
        for (uint32_t k = 0; k < f.cornerCount; ++k) mid += s.corner(f, k) / double(f.cornerCount);
        if (std::fabs(n.y) < 0.02 * glm::length(n)) { // kinked walls bend by millimetres
            EXPECT_GT(glm::dot(glm::dvec2(n.x, n.z), glm::dvec2(mid.x - c.x, mid.z - c.z)), 0); // outwards
            double ymax = -1e30;
            std::size_t atTop = 0;
            for (uint32_t k = 0; k < f.cornerCount; ++k) ymax = std::max(ymax, s.corner(f, k).y);
            for (uint32_t k = 0; k < f.cornerCount; ++k) atTop += s.corner(f, k).y == ymax;
            gableEnds += atTop == 1; // one corner above the others: the ridge
            if (f.cornerCount == 6 && atTop != 1) {
                // bottom a, kink, b: the kink lies 5..20 mm off the line a-b
                const glm::dvec3 a = s.corner(f, 0), k = s.corner(f, 1), b = s.corner(f, 2);
                const glm::dvec2 ab = glm::normalize(glm::dvec2(b.x - a.x, b.z - a.z));
                const double off = std::fabs(ab.x * (k.z - a.z) - ab.y * (k.x - a.x));
                EXPECT_GE(off, 0.004);
                EXPECT_LE(off, 0.021);
                ++kinked;
            }
        } else if (n.y > 0) {
            ++roofs;
            EXPECT_GT(mid.y, c.y);
        } else {
            ++floors;
            EXPECT_LT(n.y, -0.99 * glm::length(n));
            for (uint32_t k = 0; k < f.cornerCount; ++k) EXPECT_EQ(s.corner(f, k).y, lowest[f.building]);
            floorY[f.building] = mid.y;
        }
    }
    for (uint32_t b = 0; b < s.buildingCount; ++b) {
        EXPECT_DOUBLE_EQ(floorY[b], lowest[b]) << "building " << b << " has one floor at its base";
        baseLo = std::min(baseLo, lowest[b]);
        baseHi = std::max(baseHi, lowest[b]);
    }
    EXPECT_EQ(floors, s.buildingCount);
    EXPECT_EQ(roofs, 4 * s.buildingCount); // two slopes of two triangles each
    EXPECT_EQ(gableEnds, 2 * s.buildingCount);
    EXPECT_GT(kinked, s.buildingCount / 2);
    EXPECT_GT(baseHi - baseLo, 10.0); // the ground slopes
}

// The documented whole-city stand-in (issue 5): at least 60,000 buildings and about 2.5 million triangles.
TEST(Generator, ScaleCityHasSixtyThousandBuildingsAndTwoAndAHalfMillionTriangles) {
    SceneSpec spec = specOf(SceneKind::City);
    spec.blocks = 2300;
    spec.gableShare = 0.7;
    spec.kinkShare = 0.7;
    spec.floors = true;
    spec.terrainSlope = 0.02;
    uint64_t triangles = 0, buildings = 0;
    generateBuildings(spec, [&](const InputScene& b) {
        for (const InputFace& f : b.faces) triangles += f.cornerCount - 2; // as --triangulate writes them
        ++buildings;
    });
    EXPECT_GE(buildings, 60'000u);
    EXPECT_GE(triangles, 2'400'000u);
    EXPECT_LE(triangles, 2'700'000u);
}

TEST(Generator, WriterReportsUnwritableOutput) {
    SceneWriteOptions out;
    out.obj = "/nonexistent-dir/x.obj";
    expectError([&] { writeScene(generateScene(specOf(SceneKind::Cube)), out); }, ExitCode::Output,
                {"/nonexistent-dir/x.obj", "No such file or directory"});
    EXPECT_THROW(parseSceneKind("tower"), Error);
}

// ---------------------------------------------------------------- Linz tile (real data)

TEST(Linz, TileCountsAndExactCoordinates) {
    ObjReadReport report;
    const InputScene s = readObj(kLinz, report);
    EXPECT_EQ(s.vertices.size(), 650u);
    EXPECT_EQ(s.faces.size(), 1179u);
    EXPECT_EQ(s.buildingCount, 32u);
    EXPECT_FALSE(s.hasUVs());
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const glm::dvec3& v : s.vertices) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    // The README's bounding box, exactly as the decimal literals (float would be off by up to 0.25 m).
    EXPECT_EQ(lo, glm::dvec3(444118.693, 256.247, 5350680.628));
    EXPECT_EQ(hi, glm::dvec3(444335.112, 316.406, 5350833.661));
    for (const InputFace& f : s.faces) {
        EXPECT_EQ(f.cornerCount, 3u);
        EXPECT_EQ(f.texture, -1);
    }
    EXPECT_EQ(s.faces.front().building, 0u);
    EXPECT_EQ(s.faces.back().building, 31u);
    // OpenMesh saw the tile too; whatever it did with the non-manifold buildings, our scene kept all faces.
    EXPECT_TRUE(report.openMeshChecked);
    EXPECT_EQ(report.vertexLines, 650u);
    EXPECT_EQ(report.faceLines, 1179u);
    EXPECT_EQ(report.openMeshFaces + report.openMeshDroppedFaces, 1179u) << report.openMeshLog;
    EXPECT_EQ(report.openMeshVertices, 650u + report.openMeshDuplicatedVertices);
}

// ---------------------------------------------------------------- OpenMesh cross-check

TEST(ObjOpenMesh, ComplexEdgesAndRepeatedCornersAreKeptAndReported) {
    TempDir dir;
    // Face 2 repeats face 1 (a doubled wall); face 3 shares the edge 1-2 with both (three faces on one edge);
    // face 4 repeats a corner: OpenMesh drops it or turns it into a triangle, we keep it as written.
    const fs::path p = dir.write("complex.obj",
                                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\n"
                                 "f 1 2 3 4\nf 1 2 3 4\nf 2 1 5 6\nf 1 2 2 3\n");
    ObjReadReport report;
    const InputScene s = readObj(p, report);
    ASSERT_EQ(s.faces.size(), 4u);
    EXPECT_EQ(s.vertices.size(), 6u);
    EXPECT_EQ(s.faces[3].cornerCount, 4u);
    EXPECT_EQ(s.faces[3].sourceLine, 10u);
    EXPECT_EQ(report.facesWithRepeatedVertex, 1u);
    EXPECT_GE(report.openMeshNonManifoldFaces, 1u) << report.openMeshLog;
    EXPECT_GT(report.openMeshDuplicatedVertices, 0u);
    EXPECT_GE(report.openMeshDroppedFaces + report.openMeshAlteredFaces, 1u) << report.openMeshLog;
    EXPECT_FALSE(report.openMeshLog.empty());
}

// ObjOpenMeshCheck (OpenMesh on its own thread, compared afterwards) reports exactly what readObj's in-line
// check does: on complex edges and repeated corners, on per-corner UVs, and on the Linz tile.
TEST(ObjOpenMesh, CheckOnItsOwnThreadReportsTheSame) {
    TempDir dir;
    const fs::path complex = dir.write("complex.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\n"
                                                      "f 1 2 3 4\nf 1 2 3 4\nf 2 1 5 6\nf 1 2 2 3\n");
    const fs::path uvs = dir.write("uvs.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/3\n");
    for (const fs::path& file : {complex, uvs, kLinz}) {
        ObjReadReport inLine, beside;
        const InputScene a = readObj(file, inLine);
        ObjOpenMeshCheck check(file); // starts reading now
        ObjReadOptions noCheck;
        noCheck.openMeshCheck = false;
        const InputScene b = readObj(file, beside, noCheck);
        EXPECT_FALSE(beside.openMeshChecked);
        check.finish(b, beside);
        EXPECT_TRUE(beside.openMeshChecked) << file;
        EXPECT_EQ(beside.openMeshVertices, inLine.openMeshVertices) << file;
        EXPECT_EQ(beside.openMeshFaces, inLine.openMeshFaces) << file;
        EXPECT_EQ(beside.openMeshDroppedFaces, inLine.openMeshDroppedFaces) << file;
        EXPECT_EQ(beside.openMeshAlteredFaces, inLine.openMeshAlteredFaces) << file;
        EXPECT_EQ(beside.openMeshNonManifoldFaces, inLine.openMeshNonManifoldFaces) << file;
        EXPECT_EQ(beside.openMeshDuplicatedVertices, inLine.openMeshDuplicatedVertices) << file;
        EXPECT_EQ(beside.openMeshLog, inLine.openMeshLog) << file;
        EXPECT_EQ(a.faces.size(), b.faces.size());
    }
    ObjReadReport report;
    { ObjOpenMeshCheck abandoned(complex); } // destroyed unfinished: waits for its thread, no leak or crash
    EXPECT_FALSE(report.openMeshChecked);
}

TEST(ObjOpenMesh, GroupsMaterialsAndUVs) {
    TempDir dir;
    const fs::path p = dir.write("groups.obj",
                                 "mtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                 "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                                 "f 1/1/1 2/2/1 3/3/1\n"       // before any group: building 0
                                 "g wall\nusemtl brick\ns off\nf -4/-4 -3/-3 -2/-2 -1/-1\n"
                                 "g roof\nusemtl tiles\nf 1/4 3/2 4/1\n"
                                 "g wall\nf 2/1 3/1 4/1 # back to the first group\n");
    ObjReadReport report;
    const InputScene s = readObj(p, report);
    ASSERT_EQ(s.faces.size(), 4u);
    EXPECT_EQ(s.buildingCount, 3u);
    EXPECT_EQ(s.faces[0].building, 0u);
    EXPECT_EQ(s.faces[1].building, 1u);
    EXPECT_EQ(s.faces[2].building, 2u);
    EXPECT_EQ(s.faces[3].building, 1u);
    EXPECT_EQ(s.faces[0].texture, -1);
    EXPECT_EQ(s.faces[1].texture, 0);
    EXPECT_EQ(s.faces[2].texture, 1);
    ASSERT_TRUE(s.hasUVs());
    EXPECT_EQ(s.cornerUV[s.faces[2].firstCorner], glm::dvec2(0, 1)); // per corner, not per vertex
    EXPECT_EQ(s.cornerUV[s.faces[3].firstCorner + 2], glm::dvec2(0, 0));
    EXPECT_EQ(s.cornerVertex[s.faces[1].firstCorner], 0u); // -4 of 4 vertices
    EXPECT_EQ(report.ignoredStatements, 2u);             // mtllib, s
    // Building ids (buildings.json): the `g` names as written; faces before the first group: "".
    ASSERT_EQ(s.buildings.size(), 3u);
    EXPECT_EQ(s.buildings[0].id, "");
    EXPECT_EQ(s.buildings[1].id, "wall");
    EXPECT_EQ(s.buildings[2].id, "roof");
    // `o` objects, when present, are the buildings and `g` only groups their parts.
    const fs::path q = dir.write("objects.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\no A\ng a\nf 1 2 3\ng b\nf 1 2 3\no B\nf 1 2 3\n");
    const InputScene t = readObj(q);
    EXPECT_EQ(t.buildingCount, 2u);
    EXPECT_EQ(t.faces[1].building, 0u);
    EXPECT_EQ(t.faces[2].building, 1u);
    ASSERT_EQ(t.buildings.size(), 2u);
    EXPECT_EQ(t.buildings[0].id, "A"); // the `o` names, not the `g` parts
    EXPECT_EQ(t.buildings[1].id, "B");
    const InputScene spaced = readObj(dir.write("spaced.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\no Haus 12 (Nord)\nf 1 2 3\n"));
    ASSERT_EQ(spaced.buildings.size(), 1u);
    EXPECT_EQ(spaced.buildings[0].id, "Haus 12 (Nord)"); // the rest of the line, as the file spells it
    // No groups at all: one building.
    EXPECT_EQ(readObj(dir.write("plain.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n")).buildingCount, 1u);
}

// ---------------------------------------------------------------- malformed input

struct BadCase {
    const char* name;
    const char* file;     // file name (extension picks the reader)
    const char* content;
    const char* where;    // expected "file:line" suffix
    const char* message;  // expected substring
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class MalformedInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(MalformedInput, RejectedWithFileLineAndReason) {
    const BadCase& c = GetParam();
    TempDir dir;
    const fs::path p = dir.write(c.file, std::string(c.content, std::strlen(c.content)));
    const std::string where = *c.where ? p.string() + ":" + c.where + ": " : p.string() + ": ";
    expectError([&] { readInput(p); }, ExitCode::Input, {where, c.message});
}

#define BCN_CUBE_FACE "4 1 4\n0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n"

INSTANTIATE_TEST_SUITE_P(
    Barcelona, MalformedInput,
    ::testing::Values(
        BadCase{"empty", "a.bcn", "", "", "empty file: expected the number of buildings"},
        BadCase{"truncatedBuildings", "a.bcn", "2\n1\n" BCN_CUBE_FACE, "7", "expected 2 buildings, found 1"},
        BadCase{"truncatedFaces", "a.bcn", "1\n3\n" BCN_CUBE_FACE, "7", "expected 3 faces for building 0, found 1"},
        BadCase{"truncatedVertices", "a.bcn", "1\n1\n4 1 4\n0 0 0 0 0\n1 0 0 1 0\n", "5", "expected 4 vertices for face 0 of building 0, found 2"},
        BadCase{"tooFewNumbers", "a.bcn", "1\n1\n4 1 4\n0 0 0 0 0\n1 0 0 1\n1 1 0 1 1\n0 1 0 0 1\n", "5", "expected 5 numbers"},
        BadCase{"countMismatch", "a.bcn", "1\n1\n4 1 3\n0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n", "3", "does not match primitive 4"},
        BadCase{"negativeCount", "a.bcn", "-1\n", "1", "building count out of range"},
        BadCase{"absurdCount", "a.bcn", "1\n99999999999\n", "2", "face count out of range"},
        BadCase{"twoVertices", "a.bcn", "1\n1\n0 0 2\n0 0 0 0 0\n1 0 0 1 0\n", "3", "vertex count out of range"},
        BadCase{"badToken", "a.bcn", "1\n1\n4 1 4\n0 0 0 0 0\n1 0 0x 1 0\n1 1 0 1 1\n0 1 0 0 1\n", "5", "unparsable z coordinate '0x' (column 5)"},
        BadCase{"badTexture", "a.bcn", "1\n1\n4 brick 4\n", "3", "unparsable texture index 'brick' (column 3)"},
        BadCase{"nan", "a.bcn", "1\n1\n4 1 4\nnan 0 0 0 0\n", "4", "x coordinate is not a finite number 'nan' (column 1)"},
        BadCase{"inf", "a.bcn", "1\n1\n4 1 4\n0 -inf 0 0 0\n", "4", "y coordinate is not a finite number '-inf' (column 3)"},
        BadCase{"huge", "a.bcn", "1\n1\n4 1 4\n0 0 1e39 0 0\n", "4", "z coordinate out of range (|value| > 1e9) '1e39'"},
        BadCase{"overflow", "a.bcn", "1\n1\n4 1 4\n0 0 0 1e400 0\n", "4", "u texture coordinate out of range '1e400'"},
        BadCase{"trailingOnLine", "a.bcn", "1\n1\n4 1 4\n0 0 0 0 0 7\n", "4", "trailing garbage after vertex 'x y z u v' '7' (column 11)"},
        BadCase{"trailingData", "a.bcn", "1\n1\n" BCN_CUBE_FACE "\n5\n", "9", "trailing data after the last of 1 buildings"},
        BadCase{"binaryJunk", "a.txt", "1\n\x7f" "ELF\x02\x01\x01\x00\x00", "2", "binary data: control byte 0x02"},
        BadCase{"pngJunk", "a.bcn", "\x89PNG\r\n\x1a\n\x00\x00", "1", "unparsable building count '?PNG' (column 1)"}),
    [](const auto& param) { return std::string(param.param.name); });

INSTANTIATE_TEST_SUITE_P(
    Obj, MalformedInput,
    ::testing::Values(
        BadCase{"vNan", "a.obj", "v 0 0 0\nv nan 0 0\nv 1 1 0\nf 1 2 3\n", "2", "x coordinate is not a finite number 'nan' (column 3)"},
        BadCase{"vInf", "a.obj", "v 0 inf 0\n", "1", "y coordinate is not a finite number 'inf'"},
        BadCase{"v1e39", "a.obj", "v 0 0 0\nv 0 0 1e39\n", "2", "z coordinate out of range (|value| > 1e9) '1e39'"},
        BadCase{"vTooFew", "a.obj", "v 1 0\n", "1", "'v' needs at least 3 numbers, found 2"},
        BadCase{"vTooMany", "a.obj", "v 1 0 0 1 0.5 0.5 9\n", "1", "trailing garbage after 'v' numbers: '9'"},
        BadCase{"vBadToken", "a.obj", "v 1 0 0,5\n", "1", "unparsable z coordinate '0,5' (column 7)"},
        BadCase{"vtNan", "a.obj", "vt nan 1\n", "1", "u texture coordinate is not a finite number"},
        BadCase{"index0", "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n", "4", "vertex index 0 is invalid (OBJ indices start at 1) in corner '0' (column 3)"},
        BadCase{"outOfRange", "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 4\n", "4", "vertex index 4 out of range (3 vertices defined so far) in corner '4' (column 7)"},
        BadCase{"forwardReference", "a.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 1 1 0\n", "3", "vertex index 3 out of range"},
        BadCase{"negativeRelative", "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf -1 -2 -4\n", "4", "relative vertex index -4 out of range"},
        BadCase{"hugeIndex", "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 99999999999999999999\n", "4", "out of range"},
        BadCase{"twoCorners", "a.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "3", "face needs at least 3 vertices, found 2"},
        BadCase{"badCorner", "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 x\n", "4", "unparsable face corner 'x' (column 7)"},
        BadCase{"badCornerSlash", "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3/\n", "4", "unparsable face corner '3/'"},
        BadCase{"texcoordOutOfRange", "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/2\n", "5", "texture coordinate index 2 out of range"},
        BadCase{"normalOutOfRange", "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1//1 2//1 3//1\n", "4", "normal index 1 out of range"},
        BadCase{"mixedForms", "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2 3\n", "5", "face mixes corner forms"},
        BadCase{"unknownStatement", "a.obj", "v 0 0 0\nvp 1 2\n", "2", "unsupported OBJ statement 'vp'"},
        BadCase{"binaryJunk", "a.obj", "\x7f" "ELF\x02\x01\x01\x00\x00", "1", "binary data: control byte 0x02 (column 5)"},
        BadCase{"pngJunk", "a.obj", "\x89PNG\r\n\x1a\n\x00\x00", "1", "unsupported OBJ statement '?PNG'"},
        BadCase{"textJunk", "a.obj", "hello world\n", "1", "unsupported OBJ statement 'hello'"}),
    [](const auto& param) { return std::string(param.param.name); });

TEST(Malformed, EmptyObjIsAValidSceneWithNoFaces) {
    TempDir dir;
    for (const char* content : {"", "# only a comment\n\n", "o empty\n"}) {
        const InputScene s = readObj(dir.write("e.obj", content));
        EXPECT_TRUE(s.faces.empty());
        EXPECT_EQ(s.buildingCount, 0u);
    }
}

TEST(Malformed, ZeroBuildingsIsAValidBarcelonaParse) {
    TempDir dir;
    const InputScene s = readBarcelona(dir.write("e.bcn", "# nothing yet\n0\n"));
    EXPECT_TRUE(s.faces.empty());
    EXPECT_EQ(s.buildingCount, 0u);
}

// Every truncation at a line boundary of a valid file is an error, never a shorter valid scene.
TEST(Malformed, EveryBarcelonaTruncationFails) {
    TempDir dir;
    std::ifstream f(kData / "cube.bcn");
    std::vector<std::string> lines;
    for (std::string line; std::getline(f, line);) lines.push_back(line);
    ASSERT_GT(lines.size(), 20u);
    std::string prefix;
    std::size_t checked = 0;
    for (std::size_t n = 0; n + 1 < lines.size(); ++n) {
        prefix += lines[n] + "\n";
        if (lines[n].empty() || lines[n][0] == '#') continue;
        const fs::path p = dir.write("t.bcn", prefix);
        expectError([&] { readBarcelona(p); }, ExitCode::Input, {"t.bcn:", "truncated file"});
        ++checked;
    }
    EXPECT_GT(checked, 20u);
    EXPECT_NO_THROW(readBarcelona(dir.write("t.bcn", prefix + lines.back() + "\n")));
}

TEST(Malformed, MissingFileAndUnknownExtension) {
    TempDir dir;
    for (const char* name : {"missing.obj", "missing.bcn", "missing.ply"})
        expectError([&] { readInput(dir.path() / name); }, ExitCode::NoInput, {name, "No such file or directory"});
    expectError([&] { readObj(dir.path()); }, ExitCode::NoInput, {"Is a directory"});
    const fs::path ply = dir.write("x.ply", "ply\n");
    expectError([&] { readInput(ply); }, ExitCode::Input, {"x.ply", "unknown input format '.ply'"});
    ObjReadReport report;
    ObjReadOptions fast;
    fast.openMeshCheck = false;
    EXPECT_EQ(readInput(kData / "cube.obj", fast, &report).faces.size(), 6u);
    EXPECT_FALSE(report.openMeshChecked);
    EXPECT_EQ(report.faceLines, 6u);
    // The extension match ignores case.
    EXPECT_EQ(readInput(dir.write("X.OBJ", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n")).faces.size(), 1u);
}

// ---------------------------------------------------------------- speed (reported, loosely bounded)

TEST(Speed, ParseThroughput) {
    TempDir dir;
    SceneSpec spec = specOf(SceneKind::City);
    spec.blocks = 100; // ~30k walls, ~4 MB per file
    SceneWriteOptions out;
    out.obj = dir.path() / "c.obj";
    out.barcelona = dir.path() / "c.bcn";
    generateAndWrite(spec, out);
    auto time = [](auto&& f) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    const double mbB = double(fs::file_size(out.barcelona)) / 1e6, mbO = double(fs::file_size(out.obj)) / 1e6;
    InputScene s;
    const double tB = time([&] { s = readBarcelona(out.barcelona); });
    ObjReadReport report;
    ObjReadOptions noOpenMesh;
    noOpenMesh.openMeshCheck = false;
    const double tO = time([&] { s = readObj(out.obj, report, noOpenMesh); });
    const double tM = time([&] { s = readObj(out.obj, report); });
    std::printf("barcelona %.1f MB/s, obj pre-pass %.1f MB/s, obj with OpenMesh check %.1f MB/s (%zu faces)\n", mbB / tB,
                mbO / tO, mbO / tM, s.faces.size());
    EXPECT_EQ(report.openMeshDroppedFaces, 0u);
    EXPECT_EQ(report.openMeshAlteredFaces, 0u);
    // Generous floors (sanitizer builds are slow); the point is "no iostream per token".
    EXPECT_GT(mbB / tB, 5.0);
    EXPECT_GT(mbO / tO, 5.0);
}
