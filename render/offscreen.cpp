#include "render/offscreen.h"

#include <algorithm>
#include <atomic>
#include <thread>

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

void OffscreenRenderer::renderTiles(const std::vector<Scene>& scenes, Image& dst, const std::vector<std::pair<int, int>>& origins) {
    const size_t n = std::min(scenes.size(), origins.size());
    const size_t workers = cpu_ ? std::min<size_t>(n, std::max(1u, std::thread::hardware_concurrency())) : 1;
    if (workers <= 1) {
        for (size_t i = 0; i < n; ++i) renderInto(scenes[i], dst, origins[i].first, origins[i].second);
        return;
    }
    // Each extra worker draws with its own copy (meshes and scratch buffers); tiles never overlap.
    std::vector<SoftRenderer> extra(workers - 1, soft_);
    std::atomic<size_t> next{0};
    auto run = [&](SoftRenderer& sr) {
        for (size_t i; (i = next.fetch_add(1)) < n;) {
            const auto [ox, oy] = origins[i];
            sr.renderInto(scenes[i], width_, height_, dst, ox, oy);  // no-op for a tile that does not fit
        }
    };
    std::vector<std::thread> pool;
    for (auto& sr : extra) pool.emplace_back(run, std::ref(sr));
    run(soft_);
    for (auto& t : pool) t.join();
}

}  // namespace mar::render
