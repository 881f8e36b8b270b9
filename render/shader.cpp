#include "render/shader.h"

#include "render/gl_api.h"

namespace mar::render {
namespace {

Result<unsigned> compile(GLenum type, const char* name) {
    const char* src = embeddedShader(name);
    if (!src) return Result<unsigned>::error(std::string("shader '") + name + "' is not embedded");
    unsigned sh = gl::CreateShader(type);
    gl::ShaderSource(sh, 1, &src, nullptr);
    gl::CompileShader(sh);
    GLint ok = 0;
    gl::GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        gl::GetShaderInfoLog(sh, sizeof log, nullptr, log);
        gl::DeleteShader(sh);
        return Result<unsigned>::error(std::string("shader '") + name + "' does not compile: " + log);
    }
    return sh;
}

}  // namespace

Result<unsigned> buildProgram(const char* vertName, const char* fragName, const std::vector<const char*>& varyings) {
    auto vs = compile(GL_VERTEX_SHADER, vertName);
    if (!vs) return vs.status();
    auto fs = compile(GL_FRAGMENT_SHADER, fragName);
    if (!fs) {
        gl::DeleteShader(*vs);
        return fs.status();
    }
    unsigned prog = gl::CreateProgram();
    gl::AttachShader(prog, *vs);
    gl::AttachShader(prog, *fs);
    if (!varyings.empty())
        gl::TransformFeedbackVaryings(prog, static_cast<GLsizei>(varyings.size()), varyings.data(), GL_INTERLEAVED_ATTRIBS);
    gl::LinkProgram(prog);
    gl::DetachShader(prog, *vs);
    gl::DetachShader(prog, *fs);
    gl::DeleteShader(*vs);
    gl::DeleteShader(*fs);
    GLint ok = 0;
    gl::GetProgramiv(prog, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        gl::GetProgramInfoLog(prog, sizeof log, nullptr, log);
        gl::DeleteProgram(prog);
        return Result<unsigned>::error(std::string("program ") + vertName + "+" + fragName + " does not link: " + log);
    }
    return prog;
}

}  // namespace mar::render
