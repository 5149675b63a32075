// The textures of the textured view: facades and shops (texture arrays, thesis 4.1.1), the ground /
// street texture and a sky gradient. Either generated procedurally (deterministic, the default) or
// loaded from a folder of PNGs.
#pragma once

#include "city/image.h"

#include <filesystem>
#include <vector>

namespace city {

struct TextureSet {
    std::vector<ImageRGBA8> facades; // all the same size; segment texture layer % count picks one
    std::vector<ImageRGBA8> shops;   // all the size of the facades (one texture array holds both)
    ImageRGBA8 ground;               // tiles the ground plane and (tinted) the roofs of the classic look
    ImageRGBA8 sky;                  // x: azimuth (0..1 around), y: elevation, TOP row = zenith
    // The natural look's materials, CITY_MATERIAL_* order (gpu_layout.h): the ground's (ground_layout.h:
    // pavement, roadway, earth, grass), then roof tiles and gravel, all the same size. Always procedural
    // (a texture folder supplies the rest).
    std::vector<ImageRGBA8> groundMaterials;
};

// CITY_FACADE_TEXTURES facades with windows, CITY_SHOP_TEXTURES shop fronts, a street texture and a sky
// gradient; the same pixels on every run and machine (integer hashing only).
TextureSet makeProceduralTextures();

// Loads facade_00.png, facade_01.png, ... and shop_00.png, ... (consecutive numbers from 00, at least
// one of each, all of one kind the same size), ground.png and sky.png from `folder`.
// Throws city::Error(ExitCode::NoInput) for a missing file, ExitCode::Input for a bad one.
TextureSet loadTextureSet(const std::filesystem::path& folder);

} // namespace city
