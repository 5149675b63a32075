// buildings.json (format v3): the building table, the input's own names for the buildings whose walls
// and roofs the textures hold, with the attributes worth showing. Keys: formats/FORMAT.md "Buildings".
// Private to city_formats.
#pragma once

#include "city/baked_city.h"

#include <cstdint>
#include <filesystem>
#include <string>

namespace city::detail {

inline constexpr const char* kBuildingsFormatName = "citycolumns buildings";
// A whole city (85,576 buildings) needs about 8 MB; far more than any city, far less than memory.
inline constexpr uint64_t kMaxBuildingsBytes = uint64_t(1) << 30;

// What the manifest records of buildings.json.
struct BuildingsRecord {
    uint64_t count = 0;
    uint32_t crc32 = 0; // zlib CRC-32 of the file's bytes
};

// The file's text: deterministic (fixed key order, shortest round-trip numbers, one building a line),
// no trailing newline. Invalid UTF-8 in an id (an OBJ name, say) is replaced by U+FFFD.
std::string buildingsToJson(const BakedCity& city);
uint32_t textCrc32(const std::string& text);

// Parses `text` into city.buildingFiles / city.buildings, checking types, the format version and that it
// holds `expectedCount` buildings (the manifest's). Throws Error(Input, "<path>: <key>: <what>").
void parseBuildings(const std::string& text, const std::filesystem::path& path, uint64_t expectedCount,
                    BakedCity& city);

} // namespace city::detail
