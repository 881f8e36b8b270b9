#include "render/render_target.h"

#include "render/gl_api.h"

namespace mar::render {

RenderTarget::~RenderTarget() { destroy(); }

void RenderTarget::destroy() {
    if (!gl::DeleteFramebuffers) return;
    if (fbo_) gl::DeleteFramebuffers(1, &fbo_);
    if (resolveFbo_) gl::DeleteFramebuffers(1, &resolveFbo_);
    if (color_) gl::DeleteRenderbuffers(1, &color_);
    if (depth_) gl::DeleteRenderbuffers(1, &depth_);
    if (resolveColor_) gl::DeleteRenderbuffers(1, &resolveColor_);
    if (texture_) gl::DeleteTextures(1, &texture_);
    fbo_ = resolveFbo_ = color_ = depth_ = resolveColor_ = texture_ = 0;
    w_ = h_ = 0;
}

namespace {
// MSAA only for renderbuffer colour; 0 = none.
int requested(int samples, RenderTarget::Color color) {
    return samples > 1 && color == RenderTarget::Color::Renderbuffer ? samples : 0;
}
}  // namespace

Status RenderTarget::resize(int width, int height, int samples, Color color) {
    if (fbo_ && width == w_ && height == h_ && color == colorKind_ && requested(samples, color) == requestedSamples_)
        return Status::ok();
    return create(width, height, samples, color);
}

Status RenderTarget::create(int width, int height, int samples, Color color) {
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
        return Status::error("render size must be between 1x1 and 16384x16384, got " + std::to_string(width) + "x" +
                             std::to_string(height));
    destroy();
    GLint maxSamples = 0;
    gl::GetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    requestedSamples_ = requested(samples, color);
    samples_ = requestedSamples_ > 1 ? std::min(requestedSamples_, static_cast<int>(maxSamples)) : 0;
    colorKind_ = color;
    w_ = width;
    h_ = height;
    auto storage = [&](unsigned rb, GLenum fmt) {
        gl::BindRenderbuffer(GL_RENDERBUFFER, rb);
        if (samples_ > 1) gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, fmt, w_, h_);
        else gl::RenderbufferStorage(GL_RENDERBUFFER, fmt, w_, h_);
    };
    gl::GenFramebuffers(1, &fbo_);
    if (color == Color::Texture) {
        gl::GenTextures(1, &texture_);
        gl::BindTexture(GL_TEXTURE_2D, texture_);
        gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w_, h_, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
        gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        gl::BindTexture(GL_TEXTURE_2D, 0);
    } else {
        gl::GenRenderbuffers(1, &color_);
        storage(color_, GL_RGBA8);
    }
    gl::GenRenderbuffers(1, &depth_);
    storage(depth_, GL_DEPTH24_STENCIL8);
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    if (texture_) gl::FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
    else gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (gl::CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        destroy();
        return Status::error("offscreen framebuffer is incomplete");
    }
    if (samples_ > 1) {
        gl::GenFramebuffers(1, &resolveFbo_);
        gl::GenRenderbuffers(1, &resolveColor_);
        gl::BindRenderbuffer(GL_RENDERBUFFER, resolveColor_);
        gl::RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w_, h_);
        gl::BindFramebuffer(GL_FRAMEBUFFER, resolveFbo_);
        gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolveColor_);
        if (gl::CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            destroy();
            return Status::error("offscreen resolve framebuffer is incomplete");
        }
    }
    bind();
    return Status::ok();
}

void RenderTarget::bind() const {
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl::Viewport(0, 0, w_, h_);
}

Image RenderTarget::read() const {
    Image img(w_, h_);
    if (!fbo_) return img;
    unsigned src = fbo_;
    if (samples_ > 1) {
        gl::BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
        gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolveFbo_);
        gl::BlitFramebuffer(0, 0, w_, h_, 0, 0, w_, h_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        src = resolveFbo_;
    }
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, src);
    gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
    std::vector<uint8_t> tmp(img.rgba.size());
    gl::ReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, tmp.data());
    size_t row = static_cast<size_t>(w_) * 4;
    for (int y = 0; y < h_; ++y)  // GL's origin is the bottom row
        std::copy(tmp.begin() + (h_ - 1 - y) * row, tmp.begin() + (h_ - y) * row, img.rgba.begin() + y * row);
    for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    return img;
}

}  // namespace mar::render
