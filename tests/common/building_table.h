// The building table (buildings.json, format v3) of a baked city built by hand in a test (header-only,
// shared by the test folders).
#pragma once

#include "city/baked_city.h"

#include <cstdio>
#include <string>
#include <vector>

namespace city::test {

// One building per index the segments use, named "b<index>", all from `file`.
inline void addBuildingTable(BakedCity& city, const std::vector<Segment>& segments, const std::string& file) {
    city.buildingFiles = {file};
    city.buildings.clear();
    for (const Segment& segment : segments)
        while (city.buildings.size() <= segment.building) {
            char id[32]; // snprintf: GCC 12's -Wrestrict misfires on "b" + std::to_string here
            std::snprintf(id, sizeof id, "b%zu", city.buildings.size());
            city.buildings.emplace_back().id = id;
        }
}

} // namespace city::test
