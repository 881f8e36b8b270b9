// OpenGL 3.3 core contexts: a GLFW window, OSMesa (software, offscreen) and EGL surfaceless
// (offscreen). Headless contexts have no default framebuffer worth using: render into a
// RenderTarget (render/render_target.h). Creating a context loads the GL function table.
#pragma once
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/util/result.h"

struct GLFWwindow;

namespace mar::render {

// CPU is no GL context: OffscreenRenderer draws with SoftRenderer (render/soft_renderer.h).
enum class Backend { Auto, Window, OSMesa, EGL, CPU };
const char* backendName(Backend b);
// "window"/"glfw", "osmesa", "egl", "cpu", "auto"; unknown names give an error listing the choices.
Result<Backend> parseBackend(std::string_view name);

class Context {
public:
    virtual ~Context() = default;
    virtual Backend backend() const = 0;
    // Makes this context current and points the GL function table at it.
    virtual Status makeCurrent() = 0;
    virtual void swapBuffers() {}
    virtual GLFWwindow* window() { return nullptr; }
    // GL_RENDERER / GL_VERSION strings, for logs and benchmarks.
    std::string description() const { return description_; }
    void setDescription(std::string d) { description_ = std::move(d); }

protected:
    std::string description_;
};

struct ContextOptions {
    Backend backend = Backend::Auto;  // Auto: window when a display exists, else EGL, else OSMesa
    bool headless = false;            // Auto never picks the window when true
    int width = 1280, height = 720;   // window size (headless contexts size their render targets)
    std::string title = "Marionette";
    int samples = 4;                  // window MSAA
    bool visible = true;
};

// Tries the requested backend; when it cannot start, logs why to `log` and tries the next one
// (window -> EGL -> OSMesa; an explicit headless backend falls back to the other headless one).
// Fails only when none starts, with every reason in the message.
Result<std::unique_ptr<Context>> createContext(const ContextOptions& opt, std::vector<std::string>* log = nullptr);

// The individual backends (used by createContext and by tests that want one in particular).
Result<std::unique_ptr<Context>> createOSMesaContext();
Result<std::unique_ptr<Context>> createEGLContext();
Result<std::unique_ptr<Context>> createWindowContext(const ContextOptions& opt);

}  // namespace mar::render
