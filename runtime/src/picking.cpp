#include "city/picking.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace city {

const char* spanClassName(uint32_t spanClass) {
    switch (spanClass) {
    case CITY_CLASS_GROUND:
        return "ground";
    case CITY_CLASS_WALL:
        return "wall";
    case CITY_CLASS_SHOP:
        return "shop";
    case CITY_CLASS_CEILING:
        return "ceiling";
    case CITY_CLASS_SKY:
        return "sky";
    case CITY_CLASS_ROOF:
        return "roof";
    default:
        return "unknown";
    }
}

std::optional<uint32_t> buildingOfSpan(const BakedCity& city, uint32_t info) {
    const uint32_t spanClass = info >> 24, id = info & 0xFFFFFFu;
    std::optional<uint32_t> building;
    switch (spanClass) {
    case CITY_CLASS_WALL:
    case CITY_CLASS_SHOP:
    case CITY_CLASS_CEILING: // a building's lid, drawn at its walls' top: the wall's building
        if (id < city.manifest.segmentCount) {
            building = readSegment(city.segments, id).building; // segment texel 2, channel B
        }
        break;
    case CITY_CLASS_ROOF: // a roof triangle (format v3): its building is texel 2, channel G
        if (id < city.manifest.roofCount) {
            building = readRoof(city.roofs, id).building;
        }
        break;
    default: // ground and sky belong to no building
        break;
    }
    if (building && *building >= city.buildings.size()) {
        return std::nullopt; // validateBakedCity refuses such a folder; a hand-made city may lack its table
    }
    return building;
}

namespace {

nlohmann::ordered_json buildingJson(const BakedCity& city, uint32_t index) {
    const Building& b = city.buildings[index];
    nlohmann::ordered_json j;
    j["index"] = index;
    j["id"] = b.id;
    j["file"] = b.file < city.buildingFiles.size() ? city.buildingFiles[b.file] : std::string();
    if (b.height) {
        j["height"] = *b.height;
    }
    if (!b.roofType.empty()) {
        j["roofType"] = b.roofType;
    }
    if (b.year) {
        j["year"] = *b.year;
    }
    return j;
}

} // namespace

std::string pickJson(const BakedCity& city, int x, int y, const PickedSpan& picked) {
    nlohmann::ordered_json j;
    j["pixel"] = {x, y};
    j["class"] = spanClassName(picked.spanClass());
    const std::optional<uint32_t> building = buildingOfSpan(city, picked.info);
    j["building"] = building ? buildingJson(city, *building) : nlohmann::ordered_json(nullptr);
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string pickNote(const BakedCity& city, const PickedSpan& picked) {
    const std::optional<uint32_t> building = buildingOfSpan(city, picked.info);
    if (!building) {
        return spanClassName(picked.spanClass());
    }
    const Building& b = city.buildings[*building];
    std::string note = "building ";
    if (b.id.empty()) {
        note += '#';
        note += std::to_string(*building);
    } else {
        note += b.id;
    }
    if (b.file < city.buildingFiles.size()) {
        note += " (";
        note += city.buildingFiles[b.file];
        note += ')';
    }
    if (b.height) {
        char text[32];
        std::snprintf(text, sizeof text, "%.1f", *b.height);
        note += ", ";
        note += text;
        note += " m";
    }
    if (!b.roofType.empty()) {
        note += ", roof ";
        note += b.roofType;
    }
    if (b.year) {
        note += ", ";
        note += std::to_string(*b.year);
    }
    return note;
}

} // namespace city
