// Readers for published 3D city models: CityJSON (1.1, 2.0), CityJSONSeq and CityGML 2.0. Each returns an
// InputScene of the buildings' surfaces with their semantics (InputFace::surface) and one scene building per
// input building (a Building with all its BuildingParts), or throws city::Error(Input) naming the file and
// the place (line, or a JSON path such as CityObjects["id"].geometry[0].boundaries[2]).
//
// Axes: the files are z up (x east, y north, z height); the scene is y up like the Linz OBJ
// (x east, y up, z north). A file point (x, y, z) becomes the scene point (x, z, y), in double precision.
// That swap is a reflection, so every ring's corners are also reversed: a face whose outward normal points
// one way in the file still has its outward normal (by the right-hand rule on its corners) pointing the
// same way in the scene.
#pragma once

#include "city/input_scene.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace city {

struct CityModelReadOptions {
    // The level of detail to read ("1.2", "2.2", "2", ...; compared as numbers). Empty: per building, the
    // highest one it has up to 2.2. A building without the requested LOD is skipped (and counted).
    std::string lod;
};

// What a city-model reader read and what it left out.
struct CityModelReadReport {
    std::string format;                           // e.g. "CityJSON 2.0", "CityJSONSeq 2.0", "CityGML"
    uint64_t buildings = 0;                       // scene buildings (a Building with its parts)
    uint64_t buildingParts = 0;                   // BuildingParts read as part of their Building
    uint64_t features = 0;                        // CityJSONSeq: CityJSONFeature lines
    uint64_t buildingsWithoutGeometry = 0;        // no surfaces at the chosen (or requested) LOD
    std::map<std::string, uint64_t> lodsUsed;     // LOD as the file spells it -> buildings read at it
    std::map<std::string, uint64_t> skippedTypes; // non-building city objects, by type
    std::map<std::string, uint64_t>
        skippedGeometries;               // geometries not read: "GeometryInstance" (templates), points, lines
    uint64_t templatesSkipped = 0;       // GeometryInstance geometries (templates are not read)
    uint64_t holes = 0;                  // inner rings: the outer ring is kept, the holes are not
    uint64_t surfaces[4] = {0, 0, 0, 0}; // faces per SurfaceKind (Unknown, Wall, Roof, Ground)
    double wallSurfaceArea = 0;          // m2 of WallSurface/ClosureSurface faces (outer ring less holes)
    uint64_t largestRecordBytes = 0;     // CityJSONSeq: the longest line
    uint64_t workingBytes = 0; // CityJSONSeq: the most the reader held besides the scene (line + parse)
    std::vector<std::string> buildingIds; // per scene building: the id as the input spells it
};

// CityJSON 1.1 / 2.0 (`.json`, `.city.json`), the whole file at once (simdjson).
InputScene readCityJson(const std::filesystem::path& file, const CityModelReadOptions& options,
                        CityModelReadReport& report);

// CityJSONSeq (`.city.jsonl`): a CityJSON header line, then one CityJSONFeature per line, read one line at a
// time (the reader's memory besides the scene is one line and its parse).
InputScene readCityJsonSeq(const std::filesystem::path& file, const CityModelReadOptions& options,
                           CityModelReadReport& report);

// The CityJSON parser on a buffer already in memory (what the fuzz target and the benchmark call).
// `seq`: the buffer is CityJSONSeq text.
InputScene readCityJsonBuffer(const std::string& fileName, const std::string& data, bool seq,
                              const CityModelReadOptions& options, CityModelReadReport& report);

// CityGML 2.0 (`.gml`, `.citygml`) through libcitygml.
InputScene readCityGml(const std::filesystem::path& file, const CityModelReadOptions& options,
                       CityModelReadReport& report);

// Unsigned polygon area (m2) of corners [first, first + count) of `scene` (Newell's method).
double polygonArea(const InputScene& scene, uint32_t firstCorner, uint32_t cornerCount);

} // namespace city
