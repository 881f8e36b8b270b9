// EGL surfaceless context (Mesa), loaded with dlopen; all drawing goes to framebuffer objects.
#include <dlfcn.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "render/context.h"
#include "render/gl_api.h"

#ifndef EGL_PLATFORM_SURFACELESS_MESA
#define EGL_PLATFORM_SURFACELESS_MESA 0x31DD
#endif

namespace mar::render {
namespace {

struct EGLLib {
    void* handle = nullptr;
    PFNEGLGETPROCADDRESSPROC getProc = nullptr;
    PFNEGLINITIALIZEPROC initialize = nullptr;
    PFNEGLTERMINATEPROC terminate = nullptr;
    PFNEGLCHOOSECONFIGPROC chooseConfig = nullptr;
    PFNEGLBINDAPIPROC bindApi = nullptr;
    PFNEGLCREATECONTEXTPROC createContext = nullptr;
    PFNEGLDESTROYCONTEXTPROC destroyContext = nullptr;
    PFNEGLMAKECURRENTPROC makeCurrent = nullptr;
    PFNEGLGETERRORPROC getError = nullptr;
    PFNEGLGETDISPLAYPROC getDisplay = nullptr;
    PFNEGLQUERYSTRINGPROC queryString = nullptr;
};

EGLLib* eglLib(std::string& why) {
    static EGLLib lib;
    if (lib.handle) return &lib;
    lib.handle = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
    if (!lib.handle) {
        why = "libEGL is not installed (Debian packages libegl1 and libegl-mesa0)";
        return nullptr;
    }
    auto sym = [&](const char* n) { return dlsym(lib.handle, n); };
    lib.getProc = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(sym("eglGetProcAddress"));
    lib.initialize = reinterpret_cast<PFNEGLINITIALIZEPROC>(sym("eglInitialize"));
    lib.terminate = reinterpret_cast<PFNEGLTERMINATEPROC>(sym("eglTerminate"));
    lib.chooseConfig = reinterpret_cast<PFNEGLCHOOSECONFIGPROC>(sym("eglChooseConfig"));
    lib.bindApi = reinterpret_cast<PFNEGLBINDAPIPROC>(sym("eglBindAPI"));
    lib.createContext = reinterpret_cast<PFNEGLCREATECONTEXTPROC>(sym("eglCreateContext"));
    lib.destroyContext = reinterpret_cast<PFNEGLDESTROYCONTEXTPROC>(sym("eglDestroyContext"));
    lib.makeCurrent = reinterpret_cast<PFNEGLMAKECURRENTPROC>(sym("eglMakeCurrent"));
    lib.getError = reinterpret_cast<PFNEGLGETERRORPROC>(sym("eglGetError"));
    lib.getDisplay = reinterpret_cast<PFNEGLGETDISPLAYPROC>(sym("eglGetDisplay"));
    lib.queryString = reinterpret_cast<PFNEGLQUERYSTRINGPROC>(sym("eglQueryString"));
    if (!lib.getProc || !lib.initialize || !lib.chooseConfig || !lib.bindApi || !lib.createContext ||
        !lib.makeCurrent || !lib.getError || !lib.getDisplay || !lib.queryString || !lib.destroyContext) {
        why = "libEGL is missing core entry points";
        dlclose(lib.handle);
        lib = {};
        return nullptr;
    }
    return &lib;
}

void* eglProc(const char* name) {
    std::string why;
    EGLLib* lib = eglLib(why);
    return lib ? reinterpret_cast<void*>(lib->getProc(name)) : nullptr;
}

class EGLCtx final : public Context {
public:
    EGLCtx(EGLLib* lib, EGLDisplay d, EGLContext c) : lib_(lib), dpy_(d), ctx_(c) {}
    ~EGLCtx() override {
        lib_->makeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        lib_->destroyContext(dpy_, ctx_);
    }
    Backend backend() const override { return Backend::EGL; }
    Status makeCurrent() override {
        if (!lib_->makeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_))
            return Status::error("eglMakeCurrent failed (surfaceless contexts unsupported?)");
        if (gl::currentLoader() != &eglProc) return gl::load(&eglProc);
        return Status::ok();
    }

private:
    EGLLib* lib_;
    EGLDisplay dpy_;
    EGLContext ctx_;
};

std::string eglErr(EGLLib* lib, const char* what) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%04x)", what, static_cast<unsigned>(lib->getError()));
    return buf;
}

}  // namespace

Result<std::unique_ptr<Context>> createEGLContext() {
    using R = Result<std::unique_ptr<Context>>;
    std::string why;
    EGLLib* lib = eglLib(why);
    if (!lib) return R::error(why);
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(lib->getProc("eglGetPlatformDisplayEXT"));
    EGLDisplay dpy = EGL_NO_DISPLAY;
    if (getPlatformDisplay) dpy = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (dpy == EGL_NO_DISPLAY) return R::error("no surfaceless EGL display (EGL_MESA_platform_surfaceless missing)");
    EGLint major = 0, minor = 0;
    if (!lib->initialize(dpy, &major, &minor)) return R::error(eglErr(lib, "eglInitialize"));
    // Surfaceless displays offer no window configs: ask for pbuffer-capable (or any) configs.
    const EGLint cfgAttr[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    const EGLint anyAttr[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig cfg = nullptr;
    EGLint n = 0;
    if ((!lib->chooseConfig(dpy, cfgAttr, &cfg, 1, &n) || n < 1) && (!lib->chooseConfig(dpy, anyAttr, &cfg, 1, &n) || n < 1))
        return R::error(eglErr(lib, "eglChooseConfig for desktop OpenGL"));
    if (!lib->bindApi(EGL_OPENGL_API)) return R::error(eglErr(lib, "eglBindAPI(OpenGL)"));
    const EGLint ctxAttr[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext ctx = lib->createContext(dpy, cfg, EGL_NO_CONTEXT, ctxAttr);
    if (ctx == EGL_NO_CONTEXT) return R::error(eglErr(lib, "eglCreateContext(GL 3.3 core)"));
    auto c = std::make_unique<EGLCtx>(lib, dpy, ctx);
    if (Status s = c->makeCurrent(); !s) return s;
    const char* r = reinterpret_cast<const char*>(gl::GetString(GL_RENDERER));
    const char* v = reinterpret_cast<const char*>(gl::GetString(GL_VERSION));
    c->setDescription(std::string("EGL surfaceless: ") + (r ? r : "?") + ", GL " + (v ? v : "?"));
    return std::unique_ptr<Context>(std::move(c));
}

}  // namespace mar::render
