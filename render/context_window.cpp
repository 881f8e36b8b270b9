// GLFW window context (GLX/Wayland through glvnd).
#include <GLFW/glfw3.h>

#include <cstdio>

#include "render/context.h"
#include "render/gl_api.h"

namespace mar::render {
namespace {

std::string g_glfwError;

void onGlfwError(int, const char* msg) { g_glfwError = msg ? msg : "unknown GLFW error"; }

void* glfwProc(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

class WindowCtx final : public Context {
public:
    explicit WindowCtx(GLFWwindow* w) : win_(w) {}
    ~WindowCtx() override {
        glfwDestroyWindow(win_);
        glfwTerminate();
    }
    Backend backend() const override { return Backend::Window; }
    Status makeCurrent() override {
        glfwMakeContextCurrent(win_);
        if (gl::currentLoader() != &glfwProc) return gl::load(&glfwProc);
        return Status::ok();
    }
    void swapBuffers() override { glfwSwapBuffers(win_); }
    GLFWwindow* window() override { return win_; }

private:
    GLFWwindow* win_;
};

}  // namespace

Result<std::unique_ptr<Context>> createWindowContext(const ContextOptions& opt) {
    using R = Result<std::unique_ptr<Context>>;
    glfwSetErrorCallback(onGlfwError);
    g_glfwError.clear();
    if (!glfwInit()) return R::error("GLFW cannot start" + (g_glfwError.empty() ? std::string() : ": " + g_glfwError));
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, opt.samples);
    glfwWindowHint(GLFW_VISIBLE, opt.visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
    GLFWwindow* w = glfwCreateWindow(opt.width, opt.height, opt.title.c_str(), nullptr, nullptr);
    if (!w) {
        std::string why = g_glfwError.empty() ? "window creation failed" : g_glfwError;
        glfwTerminate();
        return R::error("GLFW could not open a GL 3.3 core window: " + why);
    }
    auto c = std::make_unique<WindowCtx>(w);
    if (Status s = c->makeCurrent(); !s) return s;
    glfwSwapInterval(1);
    const char* r = reinterpret_cast<const char*>(gl::GetString(GL_RENDERER));
    const char* v = reinterpret_cast<const char*>(gl::GetString(GL_VERSION));
    c->setDescription(std::string("GLFW window: ") + (r ? r : "?") + ", GL " + (v ? v : "?"));
    return std::unique_ptr<Context>(std::move(c));
}

}  // namespace mar::render
