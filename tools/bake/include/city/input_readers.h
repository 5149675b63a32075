// Input file readers. Each returns a complete InputScene or throws city::Error naming file:line.
// No reader drops anything silently: vertices and faces come out exactly as the file defines them
// (invalid numbers and indices are errors); judging which faces are walls is WallExtractor's job.
#pragma once

#include "city/city_model_readers.h"
#include "city/input_scene.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace city {

// Barcelona-style text format (thesis 4.1.1); grammar in formats/BARCELONA.md.
InputScene readBarcelona(const std::filesystem::path& file);

// Wavefront OBJ through OpenMesh (PolyMesh, quads stay quads), after a strict pre-pass that reports
// malformed lines as file:line (OpenMesh itself skips bad `v` lines and shifts later indices).
InputScene readObj(const std::filesystem::path& file);

// What readObj saw besides the scene: statement counts from the strict pre-pass and how OpenMesh's own
// reading of the same file compared (OpenMesh may drop faces or duplicate vertices; the scene never does).
struct ObjReadReport {
    uint64_t vertexLines = 0, texcoordLines = 0, normalLines = 0, faceLines = 0;
    uint64_t ignoredStatements = 0;        // `l`, `p`, `s`, `mtllib`: valid OBJ, not used
    uint64_t facesWithRepeatedVertex = 0;  // kept in the scene (a degenerate face is WallExtractor's call)
    bool uvsDropped = false;               // some faces had `v/vt` corners and some not: the scene has no UVs
    bool openMeshChecked = false;          // false when ObjReadOptions::openMeshCheck was off
    uint64_t openMeshVertices = 0, openMeshFaces = 0;
    uint64_t openMeshDroppedFaces = 0;     // faces of the file OpenMesh did not create
    uint64_t openMeshAlteredFaces = 0;     // faces OpenMesh created with other corners than the file's
    uint64_t openMeshNonManifoldFaces = 0; // faces OpenMesh could only add by duplicating vertices (complex edges)
    uint64_t openMeshDuplicatedVertices = 0;
    std::string openMeshLog;               // OpenMesh's own messages (omerr/omlog/omout), captured, first 4 KB
};

struct ObjReadOptions {
    // Also read the file with OpenMesh (PolyMesh) and compare it face by face with the pre-pass. Costs about
    // as much time again as the pre-pass; the scene is the same either way.
    bool openMeshCheck = true;
};

// readObj with its report and options.
InputScene readObj(const std::filesystem::path& file, ObjReadReport& report, const ObjReadOptions& options = {});

// The OpenMesh cross-check of readObj on a thread of its own, so that it overlaps the pre-pass and the
// bake (OpenMesh reads about 8x slower than the pre-pass). The constructor starts OpenMesh reading `file`;
// finish() waits for it and compares its mesh with the pre-pass scene, filling the openMesh* fields of
// `report` exactly as readObj with ObjReadOptions::openMeshCheck does. Use it with openMeshCheck = false.
class ObjOpenMeshCheck {
public:
    explicit ObjOpenMeshCheck(const std::filesystem::path& file);
    ~ObjOpenMeshCheck(); // waits for the reading thread
    ObjOpenMeshCheck(const ObjOpenMeshCheck&) = delete;
    ObjOpenMeshCheck& operator=(const ObjOpenMeshCheck&) = delete;
    void finish(const InputScene& scene, ObjReadReport& report);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The input formats, told apart by file name: .obj; .bcn / .txt; .json / .city.json; .city.jsonl / .jsonl;
// .gml / .citygml (case-insensitive).
enum class InputFormat { Obj, Barcelona, CityJson, CityJsonSeq, CityGml, Unknown };
InputFormat inputFormatOf(const std::filesystem::path& file);

// Picks the reader by extension (inputFormatOf); an unknown extension is an error.
InputScene readInput(const std::filesystem::path& file);

// readInput with the OBJ reader's options; `objReport`, when given, receives readObj's report (it is
// left default for a Barcelona-style file).
InputScene readInput(const std::filesystem::path& file, const ObjReadOptions& objOptions, ObjReadReport* objReport = nullptr);

struct InputReadOptions {
    ObjReadOptions obj;
    CityModelReadOptions cityModel; // CityJSON, CityJSONSeq, CityGML
};
struct InputReadReport {
    InputFormat format = InputFormat::Unknown;
    ObjReadReport obj;              // filled for OBJ
    CityModelReadReport cityModel;  // filled for CityJSON, CityJSONSeq and CityGML
};

// readInput with every reader's options and reports.
InputScene readInput(const std::filesystem::path& file, const InputReadOptions& options, InputReadReport& report);

} // namespace city
