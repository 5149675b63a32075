// Procedural test scenes (thesis chapter 5): a cube, a grid of boxes, an Eixample-like block and whole
// cities of them, generated deterministically from a seed, plus writers for OBJ and the Barcelona-style
// format (formats/BARCELONA.md).
//
// Conventions: metres, Y up, every face wound counter-clockwise seen from outside (the normal
// (v1-v0)x(v2-v0) points out of the building). Walls are vertical quads; each building's walls are split
// at SceneSpec::shopHeight into a shop part (texture kTextureShop) and an upper part (kTextureFacade),
// roofs are flat polygons (kTextureRoof). Per-corner UVs give one texture repeat per SceneSpec::textureMetres.
#pragma once

#include "city/input_scene.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace city {

enum class SceneKind { Cube, Boxes, Eixample, City };

// Parses "cube", "boxes", "eixample", "city"; throws Error(Usage) otherwise.
SceneKind parseSceneKind(const std::string& name);
const char* sceneKindName(SceneKind kind);

inline constexpr int32_t kTextureShop = 0;
inline constexpr int32_t kTextureFacade = 1;
inline constexpr int32_t kTextureRoof = 2;

struct SceneSpec {
    SceneKind kind = SceneKind::Cube;
    uint64_t seed = 1;
    double shopHeight = 4.0;     // metres: walls are split here into shop and upper part
    double textureMetres = 3.0;  // one texture repeat per this many metres (UVs)
    // boxes: a boxesX x boxesZ grid of boxes of boxSize metres with streets of streetWidth between them
    uint32_t boxesX = 10, boxesZ = 10;
    double boxSize = 20.0, streetWidth = 10.0;
    double minHeight = 8.0, maxHeight = 60.0; // box heights, uniform in [min, max]
    // eixample / city: blocks of blockSize metres with chamfered corners, streets of avenueWidth between
    uint32_t blocks = 100;        // city: number of blocks, on a near-square grid
    double blockSize = 113.3, chamfer = 20.0, avenueWidth = 20.0;
    double lotDepth = 20.0;       // distance from the street facade to the courtyard facade
    uint32_t lotsPerSide = 10;    // lots along each straight side of a block (plus one at each chamfer)
    double boxBlockShare = 0.25;  // city: share of blocks made of boxes instead of Eixample lots
    // Added to every x and z (a UTM-like placement, e.g. 447000, 5350000); kept exactly in double.
    double offsetX = 0.0, offsetZ = 0.0;
    // Real-city features (issue 5), all off by default so that the checked-in scenes stay as they are. With
    // any of them on, lots and boxes are built by the detailed builder (see generateBuildings).
    double gableShare = 0.0;   // share of buildings with a gable roof (ridge 2..5 m high; the two gable ends
                               // are non-rectangular walls: the street and courtyard facades of a lot)
    double kinkShare = 0.0;    // share of buildings whose street and courtyard facades bend by 5..20 mm at a
                               // footprint vertex part way along (one wall polygon across two segments)
    bool floors = false;       // a ground-facing floor polygon under every building
    double terrainSlope = 0.0; // ground rises by this many metres per metre (plus gentle hills); each
                               // building stands at the ground height of its lowest footprint corner
};

// How many buildings generateBuildings will produce for `spec` (cheap: no geometry).
uint32_t countBuildings(const SceneSpec& spec);

// Generates the scene one building at a time (with the real-city features: walls per footprint edge and
// storey, each one polygon, kinked ones with 6 corners and gable ends with 5 or 6; sloped roofs as
// triangles; floors facing down; everything lifted to the building's ground height): `sink` receives a scene holding exactly one building
// (its faces carry the building's global index, buildingCount = index + 1). Memory stays at one building.
void generateBuildings(const SceneSpec& spec, const std::function<void(const InputScene& building)>& sink);

// The whole scene in memory: the buildings of generateBuildings, concatenated in order.
InputScene generateScene(const SceneSpec& spec);

// Number of faces that are vertical walls (what the baker turns into segments), for reports.
uint64_t countWallFaces(const InputScene& scene);

struct SceneWriteOptions {
    std::filesystem::path obj;          // empty: no OBJ
    std::filesystem::path barcelona;    // empty: no Barcelona-style file
    bool triangulate = false;           // OBJ only: fan-triangulate every polygon (Barcelona keeps polygons)
    bool uvs = true;                    // write texture coordinates when the scene has them
    std::string comment;                // written as `#` lines at the top of every file
    std::vector<std::string> materialNames; // OBJ `usemtl` names by texture index (default "tex<N>")
};

// Streams scenes to OBJ and/or Barcelona-style files. Files are written under a temporary name and
// renamed only by finish(); a writer destroyed before finish() removes them. Write errors throw
// Error(Output, "<file>: <strerror>").
class SceneWriter {
public:
    explicit SceneWriter(const SceneWriteOptions& options);
    ~SceneWriter();
    SceneWriter(const SceneWriter&) = delete;
    SceneWriter& operator=(const SceneWriter&) = delete;

    // Appends a part of a scene: its vertices and faces. Face building indices are global; for the
    // Barcelona format every building must be complete within one part and parts must come in building order.
    void add(const InputScene& part);
    // Writes the remaining headers and renames the files into place.
    void finish();

    uint64_t facesWritten() const { return faces_; }

private:
    struct Output;
    void writeObjPart(const InputScene& part);
    void writeBarcelonaPart(const InputScene& part);

    SceneWriteOptions options_;
    Output* obj_ = nullptr;
    Output* bcn_ = nullptr;
    uint64_t objVertices_ = 0, objTexcoords_ = 0;
    int64_t objBuilding_ = -1, objTexture_ = -2;
    uint32_t bcnNextBuilding_ = 0;
    long bcnCountOffset_ = 0;
    uint64_t faces_ = 0;
    bool finished_ = false;
};

// Writes a whole scene (SceneWriter over one part).
void writeScene(const InputScene& scene, const SceneWriteOptions& options);

// Generates and writes without holding the scene in memory. Returns the number of wall faces written.
uint64_t generateAndWrite(const SceneSpec& spec, const SceneWriteOptions& options);

} // namespace city
