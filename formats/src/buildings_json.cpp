#include "buildings_json.h"

#include "city/error.h"

#include <zlib.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace city::detail {

namespace {

using ordered = nlohmann::ordered_json;
using json = nlohmann::json;

std::string dump(const ordered& j) {
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

} // namespace

std::string buildingsToJson(const BakedCity& city) {
    ordered head;
    head["format"] = kBuildingsFormatName;
    head["formatVersion"] = CITY_FORMAT_VERSION;
    head["files"] = city.buildingFiles;
    head["count"] = city.buildings.size();
    std::string text = dump(head);
    text.pop_back(); // the closing brace: the buildings follow, one a line
    text += ",\"buildings\":[";
    for (size_t i = 0; i < city.buildings.size(); ++i) {
        const Building& b = city.buildings[i];
        ordered o;
        o["id"] = b.id;
        o["file"] = b.file;
        if (b.height)
            o["height"] = *b.height;
        if (!b.roofType.empty())
            o["roofType"] = b.roofType;
        if (b.year)
            o["year"] = *b.year;
        text += i == 0 ? "\n" : ",\n";
        text += dump(o);
    }
    text += "\n]}";
    return text;
}

uint32_t textCrc32(const std::string& text) {
    uLong crc = crc32(0L, Z_NULL, 0);
    const auto* p = reinterpret_cast<const Bytef*>(text.data());
    for (size_t left = text.size(); left > 0;) {
        const uInt n = uInt(std::min<size_t>(left, 1u << 30));
        crc = crc32(crc, p, n);
        p += n;
        left -= n;
    }
    return uint32_t(crc);
}

void parseBuildings(const std::string& text, const std::filesystem::path& path, uint64_t expectedCount,
                    BakedCity& city) {
    const auto fail = [&](const std::string& key, const std::string& what) {
        throw Error(ExitCode::Input, path.string() + ": " + key + ": " + what);
    };
    json j;
    try {
        j = json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw Error(ExitCode::Input, path.string() + ": not valid JSON (" + e.what() + ")");
    }
    if (!j.is_object())
        fail("(top level)", "must be a JSON object");
    const auto at = [&](const json& object, const std::string& key, const char* name) -> const json& {
        const auto it = object.find(name);
        if (it == object.end())
            fail(key.empty() ? name : key + "." + name, "missing");
        return *it;
    };
    const auto index = [&](const json& v, const std::string& key, uint64_t limit, const std::string& what) {
        if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<int64_t>() >= 0))
            fail(key, "must be a non-negative integer (" + v.dump() + ")");
        const uint64_t x = v.get<uint64_t>();
        if (x >= limit)
            fail(key, std::to_string(x) + " is not below " + what + " (" + std::to_string(limit) + ")");
        return x;
    };
    const json& format = at(j, "", "format");
    if (!format.is_string() || format.get<std::string>() != kBuildingsFormatName)
        fail("format", "is not \"" + std::string(kBuildingsFormatName) + "\"");
    const json& version = at(j, "", "formatVersion");
    if (!version.is_number_integer() || version.get<int64_t>() != CITY_FORMAT_VERSION)
        throw Error(ExitCode::Input, path.string() + ": file v" + version.dump() +
                                         ", this program supports v" + std::to_string(CITY_FORMAT_VERSION) +
                                         ": re-bake");
    const json& files = at(j, "", "files");
    if (!files.is_array())
        fail("files", "must be an array of file names");
    std::vector<std::string> fileNames;
    for (size_t i = 0; i < files.size(); ++i) {
        if (!files[i].is_string())
            fail("files[" + std::to_string(i) + "]", "must be a string (" + files[i].dump() + ")");
        fileNames.push_back(files[i].get<std::string>());
    }
    const uint64_t count = index(at(j, "", "count"), "count", std::numeric_limits<uint64_t>::max(), "2^64");
    if (count != expectedCount)
        fail("count",
             std::to_string(count) + " buildings, the manifest records " + std::to_string(expectedCount));
    const json& list = at(j, "", "buildings");
    if (!list.is_array())
        fail("buildings", "must be an array");
    if (list.size() != count)
        fail("buildings",
             "holds " + std::to_string(list.size()) + " buildings, count says " + std::to_string(count));
    std::vector<Building> buildings(list.size());
    for (size_t i = 0; i < list.size(); ++i) {
        const std::string key = "buildings[" + std::to_string(i) + "]";
        const json& o = list[i];
        if (!o.is_object())
            fail(key, "must be a JSON object");
        Building& b = buildings[i];
        const json& id = at(o, key, "id");
        if (!id.is_string())
            fail(key + ".id", "must be a string (" + id.dump() + ")");
        b.id = id.get<std::string>();
        b.file = uint32_t(index(at(o, key, "file"), key + ".file", fileNames.size(), "the number of files"));
        if (const auto it = o.find("height"); it != o.end()) {
            if (!it->is_number() || !std::isfinite(it->get<double>()))
                fail(key + ".height", "must be a finite number (" + it->dump() + ")");
            b.height = it->get<double>();
        }
        if (const auto it = o.find("roofType"); it != o.end()) {
            if (!it->is_string())
                fail(key + ".roofType", "must be a string (" + it->dump() + ")");
            b.roofType = it->get<std::string>();
        }
        if (const auto it = o.find("year"); it != o.end()) {
            if (!it->is_number_integer())
                fail(key + ".year", "must be an integer (" + it->dump() + ")");
            b.year = it->get<int64_t>();
        }
    }
    city.buildingFiles = std::move(fileNames);
    city.buildings = std::move(buildings);
}

} // namespace city::detail
