// Headless rendering in one object: a context (EGL or OSMesa), the renderer, a render target,
// and the body meshes uploaded once. Used by `marionette render`, the demo, tests and benches.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "render/context.h"
#include "render/render_target.h"
#include "render/renderer.h"

namespace mar::render {

class OffscreenRenderer {
public:
    // backend: Auto (EGL, then OSMesa), EGL or OSMesa; Window is treated as Auto.
    Status init(Backend backend, int width, int height, int samples = 4, std::vector<std::string>* log = nullptr);
    Status resize(int width, int height, int samples = 4);
    Result<int> addMesh(const BodyMesh& mesh) { return renderer_.addMesh(mesh); }
    Image render(const Scene& scene);
    Renderer& renderer() { return renderer_; }
    Context& context() { return *ctx_; }
    int width() const { return target_.width(); }
    int height() const { return target_.height(); }

private:
    std::unique_ptr<Context> ctx_;
    Renderer renderer_;
    RenderTarget target_;
};

}  // namespace mar::render
