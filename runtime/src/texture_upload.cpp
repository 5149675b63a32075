// The column renderer's texture uploads (texture_upload.h).
#include "texture_upload.h"

#include "city/error.h"
#include "city/gpu_layout.h"

#include <algorithm>
#include <string>

namespace city {
namespace {

int mipLevels(int width, int height)
{
    int levels = 1;
    for (int size = std::max(width, height); size > 1; size /= 2) {
        ++levels;
    }
    return levels;
}

// Image rows are stored top first; textures get the bottom row first so that t = 0 is the image bottom.
std::vector<uint8_t> bottomUp(const ImageRGBA8& image)
{
    std::vector<uint8_t> rows(image.pixels.size());
    const size_t row = size_t(image.width) * 4;
    for (int y = 0; y < image.height; ++y) {
        std::copy_n(image.pixels.data() + size_t(image.height - 1 - y) * row, row, rows.data() + size_t(y) * row);
    }
    return rows;
}

// A single-level texture of nearest-sampled texels (integer textures are incomplete otherwise).
GLuint nearestTexture(GLenum internalFormat, uint32_t width, uint32_t height)
{
    GLuint name = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &name);
    glTextureStorage2D(name, 1, internalFormat, GLsizei(width), GLsizei(height));
    glTextureParameteri(name, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(name, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return name;
}

} // namespace

void setAnisotropy(GLuint texture, float limit)
{
    if (limit <= 1.0f) {
        return;
    }
    if (epoxy_gl_version() < 46 && !epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic") &&
        !epoxy_has_gl_extension("GL_ARB_texture_filter_anisotropic")) {
        return;
    }
    GLfloat most = 1.0f;
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &most);
    glTextureParameterf(texture, GL_TEXTURE_MAX_ANISOTROPY, std::min(most, limit));
}

GLuint uploadIntegerTexture(const Texture& texture, GLenum internalFormat, GLenum format, const char* what, GLint maxSize)
{
    uint32_t width = texture.width, height = texture.height;
    std::vector<uint32_t> empty;
    const uint32_t* data = texture.texels.data();
    if (width == 0 || height == 0) { // an empty scene still gets a valid 1x1 texture
        width = height = 1;
        empty.assign(texture.channels == 0 ? 4 : texture.channels, 0);
        data = empty.data();
    }
    if (width > uint32_t(maxSize) || height > uint32_t(maxSize)) {
        throw Error(ExitCode::Runtime, std::string("the ") + what + " texture is " + std::to_string(width) + "x" +
                                           std::to_string(height) + " texels but this GPU allows at most " +
                                           std::to_string(maxSize) + " per side (GL_MAX_TEXTURE_SIZE)");
    }
    const GLuint name = nearestTexture(internalFormat, width, height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(name, 0, 0, 0, GLsizei(width), GLsizei(height), format, GL_UNSIGNED_INT, data);
    return name;
}

std::vector<ImageRGBA8> resampledToLargest(std::vector<ImageRGBA8> layers)
{
    int width = 0, height = 0;
    for (const ImageRGBA8& layer : layers) {
        width = std::max(width, layer.width);
        height = std::max(height, layer.height);
    }
    for (ImageRGBA8& layer : layers) {
        if (layer.width != width || layer.height != height) {
            layer = resampled(layer, width, height);
        }
    }
    return layers;
}

GLuint uploadColorArray(const std::vector<ImageRGBA8>& layers, GLenum internalFormat)
{
    const int width = layers.front().width, height = layers.front().height;
    GLuint name = 0;
    glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &name);
    glTextureStorage3D(name, mipLevels(width, height), internalFormat, width, height, GLsizei(layers.size()));
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (size_t i = 0; i < layers.size(); ++i) {
        const std::vector<uint8_t> rows = bottomUp(layers[i]);
        glTextureSubImage3D(name, 0, 0, 0, GLint(i), width, height, 1, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
    }
    glGenerateTextureMipmap(name);
    glTextureParameteri(name, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(name, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(name, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTextureParameteri(name, GL_TEXTURE_WRAP_T, GL_REPEAT);
    return name;
}

GLuint uploadColor(const ImageRGBA8& image, bool repeat, GLenum internalFormat)
{
    GLuint name = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &name);
    glTextureStorage2D(name, mipLevels(image.width, image.height), internalFormat, image.width, image.height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const std::vector<uint8_t> rows = bottomUp(image);
    glTextureSubImage2D(name, 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
    glGenerateTextureMipmap(name);
    glTextureParameteri(name, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(name, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(name, GL_TEXTURE_WRAP_S, repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE);
    glTextureParameteri(name, GL_TEXTURE_WRAP_T, repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE);
    return name;
}

GLuint uploadDistance(const std::vector<uint16_t>& distance, uint32_t width, uint32_t height)
{
    const GLuint name = nearestTexture(GL_R16UI, width, height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
    glTextureSubImage2D(name, 0, 0, 0, GLsizei(width), GLsizei(height), GL_RED_INTEGER, GL_UNSIGNED_SHORT, distance.data());
    return name;
}

void ensureLinearTexture(GLuint& texture, int& rows, size_t count, GLenum internalFormat, GLint maxSize)
{
    const size_t needed = std::max<size_t>(1, (count + CITY_LINEAR_ROW_TEXELS - 1) / CITY_LINEAR_ROW_TEXELS);
    if (needed > size_t(maxSize)) {
        throw Error(ExitCode::Runtime, "column renderer: " + std::to_string(count) + " texels do not fit a " +
                                           std::to_string(CITY_LINEAR_ROW_TEXELS) + "-wide texture of at most " +
                                           std::to_string(maxSize) + " rows (GL_MAX_TEXTURE_SIZE)");
    }
    if (texture == 0 || size_t(rows) < needed) {
        glDeleteTextures(1, &texture);
        rows = int(std::max(needed, size_t(rows) * 2));
        rows = std::min(rows, maxSize);
        glCreateTextures(GL_TEXTURE_2D, 1, &texture);
        glTextureStorage2D(texture, 1, internalFormat, CITY_LINEAR_ROW_TEXELS, rows);
        glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    }
}
} // namespace city
