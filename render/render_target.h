// An offscreen framebuffer (colour + depth/stencil), optionally multisampled, with readback.
#pragma once
#include "render/image.h"

namespace mar::render {

class RenderTarget {
public:
    RenderTarget() = default;
    ~RenderTarget();
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;

    // (Re)creates the target; samples 0 or 1 = no MSAA. Needs a current context.
    Status create(int width, int height, int samples = 0);
    void bind() const;  // binds for drawing and sets the viewport
    // Resolves MSAA and reads the pixels back, top row first.
    Image read() const;
    int width() const { return w_; }
    int height() const { return h_; }
    void destroy();

private:
    int w_ = 0, h_ = 0, samples_ = 0;
    unsigned fbo_ = 0, color_ = 0, depth_ = 0;          // drawn into (MSAA when samples_ > 1)
    unsigned resolveFbo_ = 0, resolveColor_ = 0;        // single-sample copy for readback
};

}  // namespace mar::render
