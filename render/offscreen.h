// Headless rendering in one object: a context (EGL or OSMesa), the renderer, a render target,
// and the body meshes uploaded once; or, with Backend::CPU, the CPU rasteriser and no GL at all. Used by `marionette render`, the demo, tests and benches.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "render/context.h"
#include "render/render_target.h"
#include "render/renderer.h"
#include "render/soft_renderer.h"

namespace mar::render {

class OffscreenRenderer {
public:
    // backend: Auto (EGL, then OSMesa), EGL, OSMesa or CPU; Window is treated as Auto.
    Status init(Backend backend, int width, int height, int samples = 4, std::vector<std::string>* log = nullptr);
    Status resize(int width, int height, int samples = 4);
    Result<int> addMesh(const BodyMesh& mesh) { return ctx_ ? renderer_.addMesh(mesh) : soft_.addMesh(mesh); }
    Image render(const Scene& scene);
    // render() into dst at (ox, oy), clipped to dst; the CPU rasteriser writes there directly.
    void renderInto(const Scene& scene, Image& dst, int ox, int oy);
    // renderInto() for each scene at its origin; the CPU rasteriser draws on every core (tiles
    // are independent and disjoint), GL one after another.
    void renderTiles(const std::vector<Scene>& scenes, Image& dst, const std::vector<std::pair<int, int>>& origins);
    // The GL renderer and context (not started with Backend::CPU).
    Renderer& renderer() { return renderer_; }
    Context& context() { return *ctx_; }
    bool usesGL() const { return ctx_ != nullptr; }
    // The context's description, or the CPU rasteriser's name.
    std::string description() const;
    int width() const { return ctx_ ? target_.width() : width_; }
    int height() const { return ctx_ ? target_.height() : height_; }

private:
    std::unique_ptr<Context> ctx_;
    Renderer renderer_;
    RenderTarget target_;
    SoftRenderer soft_;
    bool cpu_ = false;
    int width_ = 0, height_ = 0;
};

}  // namespace mar::render
