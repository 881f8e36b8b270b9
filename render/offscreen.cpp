#include "render/offscreen.h"

#include <algorithm>

#include "render/gl_api.h"

namespace mar::render {

Status OffscreenRenderer::init(Backend backend, int width, int height, int samples, std::vector<std::string>* log) {
    if (backend == Backend::CPU) {
        cpu_ = true;
        return resize(width, height, samples);
    }
    ContextOptions opt;
    opt.backend = backend == Backend::Window ? Backend::Auto : backend;
    opt.headless = true;
    auto ctx = createContext(opt, log);
    if (!ctx) return ctx.status();
    ctx_ = std::move(*ctx);
    if (Status s = renderer_.init(); !s) return s;
    return resize(width, height, samples);
}

Status OffscreenRenderer::resize(int width, int height, int samples) {
    if (cpu_) {
        if (width <= 0 || height <= 0) return Status::error("render size must be positive");
        width_ = width, height_ = height;  // single-sampled: edges are smoothed afterwards (render/antialias.h)
        return Status::ok();
    }
    if (!ctx_) return Status::error("offscreen renderer is not initialised");
    if (Status s = ctx_->makeCurrent(); !s) return s;
    return target_.create(width, height, samples);
}

std::string OffscreenRenderer::description() const {
    if (cpu_) return "CPU rasteriser";
    return ctx_ ? ctx_->description() : "not initialised";
}

Image OffscreenRenderer::render(const Scene& scene) {
    if (cpu_) return soft_.render(scene, width_, height_);
    if (!ctx_) return {};
    ctx_->makeCurrent();
    target_.bind();
    renderer_.render(scene, target_.width(), target_.height());
    return target_.read();
}

void OffscreenRenderer::renderInto(const Scene& scene, Image& dst, int ox, int oy) {
    if (cpu_ && ox >= 0 && oy >= 0 && ox + width_ <= dst.width && oy + height_ <= dst.height) {
        soft_.renderInto(scene, width_, height_, dst, ox, oy);
        return;
    }
    if (ox < 0 || oy < 0) return;
    Image t = render(scene);
    for (int y = 0; y < t.height && oy + y < dst.height; ++y)
        if (ox < dst.width)
            std::copy(t.pixel(0, y), t.pixel(0, y) + std::min(t.width, dst.width - ox) * 4, dst.pixel(ox, oy + y));
}

}  // namespace mar::render
