// OSMesa context, loaded with dlopen so its GL symbols never clash with libGL's.
#include <dlfcn.h>

#include <GL/osmesa.h>

#include <vector>

#include "render/context.h"
#include "render/gl_api.h"

namespace mar::render {
namespace {

using CreateAttribsFn = OSMesaContext (*)(const int*, OSMesaContext);
using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
using DestroyFn = void (*)(OSMesaContext);
using GetProcFn = OSMESAproc (*)(const char*);

struct OSMesaLib {
    void* handle = nullptr;
    CreateAttribsFn create = nullptr;
    MakeCurrentFn makeCurrent = nullptr;
    DestroyFn destroy = nullptr;
    GetProcFn getProc = nullptr;
};

OSMesaLib* osmesaLib(std::string& why) {
    static OSMesaLib lib;  // the shared library stays loaded for the process' lifetime
    if (lib.handle) return &lib;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
        lib.handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
        if (lib.handle) break;
    }
    if (!lib.handle) {
        why = "libOSMesa is not installed (Debian package libosmesa6)";
        return nullptr;
    }
    lib.create = reinterpret_cast<CreateAttribsFn>(dlsym(lib.handle, "OSMesaCreateContextAttribs"));
    lib.makeCurrent = reinterpret_cast<MakeCurrentFn>(dlsym(lib.handle, "OSMesaMakeCurrent"));
    lib.destroy = reinterpret_cast<DestroyFn>(dlsym(lib.handle, "OSMesaDestroyContext"));
    lib.getProc = reinterpret_cast<GetProcFn>(dlsym(lib.handle, "OSMesaGetProcAddress"));
    if (!lib.create || !lib.makeCurrent || !lib.destroy || !lib.getProc) {
        why = "libOSMesa lacks OSMesaCreateContextAttribs (Mesa too old)";
        dlclose(lib.handle);
        lib = {};
        return nullptr;
    }
    return &lib;
}

void* osmesaProc(const char* name) {
    std::string why;
    OSMesaLib* lib = osmesaLib(why);
    return lib ? reinterpret_cast<void*>(lib->getProc(name)) : nullptr;
}

class OSMesaCtx final : public Context {
public:
    OSMesaCtx(OSMesaLib* lib, OSMesaContext ctx) : lib_(lib), ctx_(ctx), buffer_(4 * 4 * 4) {}
    ~OSMesaCtx() override { lib_->destroy(ctx_); }
    Backend backend() const override { return Backend::OSMesa; }
    Status makeCurrent() override {
        // A tiny default buffer: all drawing goes to RenderTarget framebuffers.
        if (!lib_->makeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 4, 4))
            return Status::error("OSMesaMakeCurrent failed");
        if (gl::currentLoader() != &osmesaProc) return gl::load(&osmesaProc);
        return Status::ok();
    }

private:
    OSMesaLib* lib_;
    OSMesaContext ctx_;
    std::vector<unsigned char> buffer_;
};

}  // namespace

Result<std::unique_ptr<Context>> createOSMesaContext() {
    std::string why;
    OSMesaLib* lib = osmesaLib(why);
    if (!lib) return Result<std::unique_ptr<Context>>::error(why);
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                           OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    OSMesaContext ctx = lib->create(attribs, nullptr);
    if (!ctx) return Result<std::unique_ptr<Context>>::error("OSMesa could not create a GL 3.3 core context");
    auto c = std::make_unique<OSMesaCtx>(lib, ctx);
    if (Status s = c->makeCurrent(); !s) return s;
    const char* r = reinterpret_cast<const char*>(gl::GetString(GL_RENDERER));
    const char* v = reinterpret_cast<const char*>(gl::GetString(GL_VERSION));
    c->setDescription(std::string("OSMesa: ") + (r ? r : "?") + ", GL " + (v ? v : "?"));
    return std::unique_ptr<Context>(std::move(c));
}

}  // namespace mar::render
