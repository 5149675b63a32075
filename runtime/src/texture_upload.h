// The column renderer's texture uploads: the baked city's integer textures, colour textures and arrays
// (mipmapped, bottom row first), the linear texel arrays that grow with the frame.
#pragma once

#include "city/baked_city.h"
#include "city/image.h"

#include <epoxy/gl.h>

#include <cstdint>
#include <vector>

namespace city {

// Anisotropic filtering where the driver has it (GL 4.6 core or GL_EXT/ARB_texture_filter_anisotropic),
// at most `limit` samples.
void setAnisotropy(GLuint texture, float limit);

// A texture of nearest-sampled integer texels (a 1x1 zero texture for an empty one). Throws
// city::Error(ExitCode::Runtime) naming `what` when it exceeds maxSize texels a side.
GLuint uploadIntegerTexture(const Texture& texture, GLenum internalFormat, GLenum format, const char* what, GLint maxSize);

// Every layer at the largest width and the largest height among them (a texture array's are one size).
std::vector<ImageRGBA8> resampledToLargest(std::vector<ImageRGBA8> layers);

// Repeating, mipmapped colour textures (layers all one size).
GLuint uploadColorArray(const std::vector<ImageRGBA8>& layers, GLenum internalFormat = GL_RGBA8);
GLuint uploadColor(const ImageRGBA8& image, bool repeat, GLenum internalFormat = GL_RGBA8);

// The empty-space distance field (R16UI).
GLuint uploadDistance(const std::vector<uint16_t>& distance, uint32_t width, uint32_t height);

// A linear array of `count` texels (CITY_LINEAR_ROW_TEXELS a row) as a 2D texture of at least that many;
// `texture` is recreated when it is too small (`rows`: its height).
void ensureLinearTexture(GLuint& texture, int& rows, size_t count, GLenum internalFormat, GLint maxSize);

} // namespace city
