// Framebuffer with colour (attachment 0, RGBA8), a fragment counter (attachment 1, R32F, additive
// blending, every fragment shader writes 1.0 to location 1) and 32-bit float depth.
#include "city/render_target.h"

#include "city/error.h"
#include "gl_debug.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace city {

struct RenderTarget::Impl {
    int width = 0, height = 0;
    GLuint framebuffer = 0;
    GLuint color = 0, counter = 0, depth = 0;
};

RenderTarget::RenderTarget(int width, int height) : impl_(std::make_unique<Impl>())
{
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    if (width <= 0 || height <= 0 || width > maxSize || height > maxSize) {
        throw Error(ExitCode::Usage, "render target " + std::to_string(width) + "x" + std::to_string(height) +
                                         " is outside 1.." + std::to_string(maxSize) + " per side");
    }
    Impl& s = *impl_;
    s.width = width;
    s.height = height;
    glCreateRenderbuffers(1, &s.color);
    glNamedRenderbufferStorage(s.color, GL_RGBA8, width, height);
    glCreateRenderbuffers(1, &s.counter);
    glNamedRenderbufferStorage(s.counter, GL_R32F, width, height);
    glCreateRenderbuffers(1, &s.depth);
    glNamedRenderbufferStorage(s.depth, GL_DEPTH_COMPONENT32F, width, height);
    glCreateFramebuffers(1, &s.framebuffer);
    glNamedFramebufferRenderbuffer(s.framebuffer, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, s.color);
    glNamedFramebufferRenderbuffer(s.framebuffer, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, s.counter);
    glNamedFramebufferRenderbuffer(s.framebuffer, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, s.depth);
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(s.framebuffer, 2, buffers);
    const GLenum status = glCheckNamedFramebufferStatus(s.framebuffer, GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        throw Error(ExitCode::Runtime, "render target framebuffer incomplete (status " + std::to_string(status) + ")");
    }
    checkGl("render target creation");
}

RenderTarget::~RenderTarget()
{
    glDeleteFramebuffers(1, &impl_->framebuffer);
    const GLuint buffers[3] = {impl_->color, impl_->counter, impl_->depth};
    glDeleteRenderbuffers(3, buffers);
}

int RenderTarget::width() const { return impl_->width; }
int RenderTarget::height() const { return impl_->height; }
unsigned RenderTarget::framebuffer() const { return impl_->framebuffer; }

void RenderTarget::bind()
{
    const Impl& s = *impl_;
    glBindFramebuffer(GL_FRAMEBUFFER, s.framebuffer);
    glViewport(0, 0, s.width, s.height);
    // Blending is context state: colour is written as is, the counter accumulates 1.0 per fragment.
    glDisablei(GL_BLEND, 0);
    glEnablei(GL_BLEND, 1);
    glBlendFunci(1, GL_ONE, GL_ONE);
    glBlendEquationi(1, GL_FUNC_ADD);
    glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glDisable(GL_SCISSOR_TEST);
    const GLfloat black[4] = {0, 0, 0, 1};
    const GLfloat zero[4] = {0, 0, 0, 0};
    const GLfloat one = 1.0f;
    glClearNamedFramebufferfv(s.framebuffer, GL_COLOR, 0, black);
    glClearNamedFramebufferfv(s.framebuffer, GL_COLOR, 1, zero);
    glClearNamedFramebufferfv(s.framebuffer, GL_DEPTH, 0, &one);
    checkGl("render target bind");
}

ImageRGBA8 RenderTarget::readColor() const
{
    const Impl& s = *impl_;
    ImageRGBA8 image;
    image.width = s.width;
    image.height = s.height;
    std::vector<uint8_t> bottomUp(size_t(s.width) * size_t(s.height) * 4);
    glFinish();
    glNamedFramebufferReadBuffer(s.framebuffer, GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, s.framebuffer);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, s.width, s.height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    checkGl("reading the colour buffer");
    image.pixels.resize(bottomUp.size());
    const size_t row = size_t(s.width) * 4;
    for (int y = 0; y < s.height; ++y) {
        std::copy_n(bottomUp.data() + size_t(s.height - 1 - y) * row, row, image.pixels.data() + size_t(y) * row);
    }
    return image;
}

std::vector<float> RenderTarget::readDepth() const
{
    const Impl& s = *impl_;
    std::vector<float> bottomUp(size_t(s.width) * size_t(s.height));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, s.framebuffer);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, s.width, s.height, GL_DEPTH_COMPONENT, GL_FLOAT, bottomUp.data());
    checkGl("reading the depth buffer");
    std::vector<float> depth(bottomUp.size());
    const size_t row = size_t(s.width);
    for (int y = 0; y < s.height; ++y) {
        std::copy_n(bottomUp.data() + size_t(s.height - 1 - y) * row, row, depth.data() + size_t(y) * row);
    }
    return depth;
}

uint64_t RenderTarget::countFragments(std::vector<uint32_t>* perPixel) const
{
    const Impl& s = *impl_;
    std::vector<float> counts(size_t(s.width) * size_t(s.height));
    glNamedFramebufferReadBuffer(s.framebuffer, GL_COLOR_ATTACHMENT1);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, s.framebuffer);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, s.width, s.height, GL_RED, GL_FLOAT, counts.data());
    glNamedFramebufferReadBuffer(s.framebuffer, GL_COLOR_ATTACHMENT0);
    checkGl("reading the fragment counter");
    uint64_t total = 0;
    if (perPixel != nullptr) {
        perPixel->assign(counts.size(), 0);
    }
    const size_t row = size_t(s.width);
    for (size_t i = 0; i < counts.size(); ++i) {
        // Sums of 1.0 are exact integers in float32 far beyond any real overdraw.
        const auto count = static_cast<uint32_t>(std::lround(counts[i]));
        total += count;
        if (perPixel != nullptr) {
            const size_t y = i / row, x = i % row;
            (*perPixel)[(size_t(s.height) - 1 - y) * row + x] = count; // top row first
        }
    }
    return total;
}

} // namespace city
