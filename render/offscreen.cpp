#include "render/offscreen.h"

#include "render/gl_api.h"

namespace mar::render {

Status OffscreenRenderer::init(Backend backend, int width, int height, int samples, std::vector<std::string>* log) {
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
    if (!ctx_) return Status::error("offscreen renderer is not initialised");
    if (Status s = ctx_->makeCurrent(); !s) return s;
    return target_.create(width, height, samples);
}

Image OffscreenRenderer::render(const Scene& scene) {
    if (!ctx_) return {};
    ctx_->makeCurrent();
    target_.bind();
    renderer_.render(scene, target_.width(), target_.height());
    return target_.read();
}

}  // namespace mar::render
