// An offscreen framebuffer (colour + depth/stencil), optionally multisampled or with a sampleable
// colour texture, with readback.
#pragma once
#include "render/image.h"

namespace mar::render {

class RenderTarget {
public:
    RenderTarget() = default;
    ~RenderTarget();
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;

    // Where the colour goes: a renderbuffer (read back with read()), or a texture that can also
    // be sampled (colorTexture(), linear filtering, clamped edges; e.g. shown as an ImGui image).
    enum class Color { Renderbuffer, Texture };
    // (Re)creates the target; samples 0 or 1 = no MSAA. Texture targets are single-sample
    // (`samples` is ignored). Needs a current context.
    Status create(int width, int height, int samples = 0, Color color = Color::Renderbuffer);
    // create() unless the target already exists with this size and these options (per-frame
    // callers: a window's view that changes size now and then). Binds only when it creates.
    Status resize(int width, int height, int samples = 0, Color color = Color::Renderbuffer);
    void bind() const;  // binds for drawing and sets the viewport
    // Resolves MSAA and reads the pixels back, top row first.
    Image read() const;
    int width() const { return w_; }
    int height() const { return h_; }
    unsigned colorTexture() const { return texture_; }  // 0 unless created with Color::Texture
    void destroy();

private:
    int w_ = 0, h_ = 0, samples_ = 0, requestedSamples_ = 0;
    Color colorKind_ = Color::Renderbuffer;
    unsigned fbo_ = 0, color_ = 0, depth_ = 0;          // drawn into (MSAA when samples_ > 1)
    unsigned texture_ = 0;                              // the colour instead of color_ (Color::Texture)
    unsigned resolveFbo_ = 0, resolveColor_ = 0;        // single-sample copy for readback
};

}  // namespace mar::render
