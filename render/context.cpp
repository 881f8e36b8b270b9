#include "render/context.h"

#include <cstdlib>

#include "render/gl_api.h"

namespace mar::render {

const char* backendName(Backend b) {
    switch (b) {
        case Backend::Auto: return "auto";
        case Backend::Window: return "window";
        case Backend::OSMesa: return "osmesa";
        case Backend::EGL: return "egl";
        case Backend::CPU: return "cpu";
    }
    return "?";
}

Result<Backend> parseBackend(std::string_view name) {
    if (name == "auto") return Backend::Auto;
    if (name == "window" || name == "glfw") return Backend::Window;
    if (name == "osmesa") return Backend::OSMesa;
    if (name == "egl") return Backend::EGL;
    if (name == "cpu") return Backend::CPU;
    return Result<Backend>::error("unknown backend '" + std::string(name) + "' (choose window, egl, osmesa, cpu or auto)");
}

Result<std::unique_ptr<Context>> createContext(const ContextOptions& opt, std::vector<std::string>* log) {
    std::vector<Backend> order;
    switch (opt.backend) {
        case Backend::Window: order = {Backend::Window, Backend::EGL, Backend::OSMesa}; break;
        case Backend::EGL: order = {Backend::EGL, Backend::OSMesa}; break;
        case Backend::OSMesa: order = {Backend::OSMesa, Backend::EGL}; break;
        case Backend::CPU:  // no GL context: callers that need one get the headless ones
        case Backend::Auto: {
            const char* disp = std::getenv("DISPLAY");
            const char* way = std::getenv("WAYLAND_DISPLAY");
            bool display = (disp && *disp) || (way && *way);
            if (display && !opt.headless && opt.backend == Backend::Auto) order.push_back(Backend::Window);
            order.push_back(Backend::EGL);
            order.push_back(Backend::OSMesa);
            break;
        }
    }
    std::string reasons;
    for (Backend b : order) {
        Result<std::unique_ptr<Context>> r = b == Backend::Window ? createWindowContext(opt)
                                           : b == Backend::EGL    ? createEGLContext()
                                                                  : createOSMesaContext();
        if (r) return r;
        std::string line = std::string(backendName(b)) + " backend cannot start: " + r.message();
        if (log) log->push_back(line);
        reasons += (reasons.empty() ? "" : "; ") + line;
    }
    return Result<std::unique_ptr<Context>>::error("no OpenGL context could be created (" + reasons + ")");
}

}  // namespace mar::render
