// Input file readers. Each returns a complete InputScene or throws city::Error naming file:line.
// No reader drops anything silently: vertices and faces come out exactly as the file defines them
// (invalid numbers and indices are errors); judging which faces are walls is WallExtractor's job.
#pragma once

#include "city/input_scene.h"

#include <filesystem>

namespace city {

// Barcelona-style text format (thesis 4.1.1); grammar in formats/BARCELONA.md.
InputScene readBarcelona(const std::filesystem::path& file);

// Wavefront OBJ through OpenMesh (PolyMesh, quads stay quads), after a strict pre-pass that reports
// malformed lines as file:line (OpenMesh itself skips bad `v` lines and shifts later indices).
InputScene readObj(const std::filesystem::path& file);

// Picks the reader by extension: .obj -> readObj, .bcn / .txt -> readBarcelona; anything else is an error.
InputScene readInput(const std::filesystem::path& file);

} // namespace city
