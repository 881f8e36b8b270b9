#include "render/gl_api.h"

#include <string>

namespace mar::gl {

#define MAR_GL_DEFINE(type, name) type name = nullptr;
MAR_GL_FUNCTIONS(MAR_GL_DEFINE)
#undef MAR_GL_DEFINE

namespace {
ProcLoader g_loader = nullptr;
}

Status load(ProcLoader loader) {
    if (!loader) return Status::error("no OpenGL function loader");
    std::string missing;
#define MAR_GL_LOAD(type, name)                                              \
    name = reinterpret_cast<type>(loader("gl" #name));                       \
    if (!name && std::string(#name) != "BindSampler") missing += " gl" #name;
    MAR_GL_FUNCTIONS(MAR_GL_LOAD)
#undef MAR_GL_LOAD
    g_loader = loader;
    if (!missing.empty()) return Status::error("OpenGL functions missing:" + missing);
    return Status::ok();
}

ProcLoader currentLoader() { return g_loader; }

}  // namespace mar::gl
