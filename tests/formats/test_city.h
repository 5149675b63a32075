// Small hand-built baked cities and file helpers for the formats tests.
#pragma once

#include "city/baked_io.h"
#include "city/error.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace city::test {

// A baked city built from segments and per-cell lists of segment ids. Derived fields (counts,
// maxSegmentsPerCell, cell heights, tallestWall, bounds) are computed here from the inputs, by the
// definitions in gpu_layout.h, independently of the code under test.
BakedCity buildCity(uint32_t cellsX, uint32_t cellsZ, const std::vector<Segment>& segments,
                    const std::vector<std::vector<uint32_t>>& cellLists,
                    std::vector<RoofTriangle> roofs = {});

// 3x2 cells, 4 segments (one a shop), one empty cell, UTM-sized origin, a 3x2-sample sloping terrain.
BakedCity smallCity();
// smallCity with two roof triangles (v3) listed in the cells they cover.
BakedCity roofedCity();
// One convex roof polygon (v6): a fan of two triangles, listed by its first.
BakedCity polygonRoofCity();

// A fresh empty folder under the build tree, named after the running test.
std::filesystem::path freshFolder(const std::string& suffix = "");

std::string readBytes(const std::filesystem::path& path);
void writeBytes(const std::filesystem::path& path, const std::string& bytes);

// Runs `f`, expects city::Error with `code` whose message contains `substring`.
void expectError(const std::function<void()>& f, ExitCode code, const std::string& substring = "");

void expectSameCity(const BakedCity& a, const BakedCity& b);

} // namespace city::test
