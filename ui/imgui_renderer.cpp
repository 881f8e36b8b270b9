#include "ui/imgui_renderer.h"

#include <imgui.h>

#include <cstdint>
#include <string>

#include "render/gl_api.h"

namespace mar::ui {
namespace {

const char* kVert = R"(#version 330 core
layout(location = 0) in vec2 aPos;
layout(location = 1) in vec2 aUV;
layout(location = 2) in vec4 aColor;
uniform mat4 uProj;
out vec2 vUV;
out vec4 vColor;
void main() {
    vUV = aUV;
    vColor = aColor;
    gl_Position = uProj * vec4(aPos, 0.0, 1.0);
}
)";

// ImGui's vertex colours and the font atlas are sRGB-encoded already: no conversion.
const char* kFrag = R"(#version 330 core
in vec2 vUV;
in vec4 vColor;
uniform sampler2D uTex;
out vec4 fragColor;
void main() { fragColor = vColor * texture(uTex, vUV); }
)";

Result<unsigned> compile(GLenum type, const char* src) {
    GLuint s = gl::CreateShader(type);
    gl::ShaderSource(s, 1, &src, nullptr);
    gl::CompileShader(s);
    GLint ok = 0;
    gl::GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024] = {};
        gl::GetShaderInfoLog(s, sizeof log, nullptr, log);
        gl::DeleteShader(s);
        return Status::error(std::string("ImGui shader does not compile: ") + log);
    }
    return s;
}

}  // namespace

ImGuiGlRenderer::~ImGuiGlRenderer() { shutdown(); }

Status ImGuiGlRenderer::init() {
    shutdown();
    auto vs = compile(GL_VERTEX_SHADER, kVert);
    if (!vs) return vs.status();
    auto fs = compile(GL_FRAGMENT_SHADER, kFrag);
    if (!fs) {
        gl::DeleteShader(*vs);
        return fs.status();
    }
    prog_ = gl::CreateProgram();
    gl::AttachShader(prog_, *vs);
    gl::AttachShader(prog_, *fs);
    gl::LinkProgram(prog_);
    gl::DeleteShader(*vs);
    gl::DeleteShader(*fs);
    GLint ok = 0;
    gl::GetProgramiv(prog_, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[1024] = {};
        gl::GetProgramInfoLog(prog_, sizeof log, nullptr, log);
        shutdown();
        return Status::error(std::string("ImGui shader does not link: ") + log);
    }
    locProj_ = gl::GetUniformLocation(prog_, "uProj");
    locTex_ = gl::GetUniformLocation(prog_, "uTex");

    gl::GenVertexArrays(1, &vao_);
    gl::GenBuffers(1, &vbo_);
    gl::GenBuffers(1, &ebo_);
    gl::BindVertexArray(vao_);
    gl::BindBuffer(GL_ARRAY_BUFFER, vbo_);
    gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);
    gl::EnableVertexAttribArray(0);
    gl::EnableVertexAttribArray(1);
    gl::EnableVertexAttribArray(2);
    gl::VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(ImDrawVert), reinterpret_cast<void*>(offsetof(ImDrawVert, pos)));
    gl::VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(ImDrawVert), reinterpret_cast<void*>(offsetof(ImDrawVert, uv)));
    gl::VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(ImDrawVert), reinterpret_cast<void*>(offsetof(ImDrawVert, col)));
    gl::BindVertexArray(0);

    ImGui::GetIO().BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
    ImGui::GetIO().BackendRendererName = "marionette_gl_api";
    ready_ = true;
    reloadFonts();
    return Status::ok();
}

void ImGuiGlRenderer::reloadFonts() {
    if (!ready_) return;
    ImGuiIO& io = ImGui::GetIO();
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    if (font_) gl::DeleteTextures(1, &font_);
    gl::GenTextures(1, &font_);
    gl::BindTexture(GL_TEXTURE_2D, font_);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    gl::BindTexture(GL_TEXTURE_2D, 0);
    io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(font_)));
}

void ImGuiGlRenderer::render(const ImDrawData* data, int fbWidth, int fbHeight) {
    if (!ready_ || !data || fbWidth <= 0 || fbHeight <= 0 || data->DisplaySize.x <= 0 || data->DisplaySize.y <= 0) return;
    gl::Viewport(0, 0, fbWidth, fbHeight);
    gl::Enable(GL_BLEND);
    gl::BlendEquation(GL_FUNC_ADD);
    gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl::Disable(GL_CULL_FACE);
    gl::Disable(GL_DEPTH_TEST);
    gl::Disable(GL_STENCIL_TEST);
    gl::Enable(GL_SCISSOR_TEST);
    gl::PolygonMode(GL_FRONT_AND_BACK, GL_FILL);

    const float L = data->DisplayPos.x, R = data->DisplayPos.x + data->DisplaySize.x;
    const float T = data->DisplayPos.y, B = data->DisplayPos.y + data->DisplaySize.y;
    const float proj[16] = {2.0f / (R - L), 0, 0, 0, 0, 2.0f / (T - B), 0, 0, 0, 0, -1.0f, 0,
                            (R + L) / (L - R), (T + B) / (B - T), 0, 1.0f};
    gl::UseProgram(prog_);
    gl::Uniform1i(locTex_, 0);
    gl::UniformMatrix4fv(locProj_, 1, GL_FALSE, proj);
    gl::BindSampler(0, 0);
    gl::ActiveTexture(GL_TEXTURE0);
    gl::BindVertexArray(vao_);
    gl::BindBuffer(GL_ARRAY_BUFFER, vbo_);
    gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);

    const ImVec2 scale(fbWidth / data->DisplaySize.x, fbHeight / data->DisplaySize.y);
    const ImVec2 off = data->DisplayPos;
    for (int n = 0; n < data->CmdListsCount; ++n) {
        const ImDrawList* list = data->CmdLists[n];
        gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(list->VtxBuffer.Size) * sizeof(ImDrawVert), list->VtxBuffer.Data, GL_STREAM_DRAW);
        gl::BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(list->IdxBuffer.Size) * sizeof(ImDrawIdx), list->IdxBuffer.Data, GL_STREAM_DRAW);
        for (const ImDrawCmd& cmd : list->CmdBuffer) {
            if (cmd.UserCallback) {
                // ImDrawCallback_ResetRenderState is the only callback the editor could emit.
                if (cmd.UserCallback != ImDrawCallback_ResetRenderState) cmd.UserCallback(list, &cmd);
                continue;
            }
            float x0 = (cmd.ClipRect.x - off.x) * scale.x, y0 = (cmd.ClipRect.y - off.y) * scale.y;
            float x1 = (cmd.ClipRect.z - off.x) * scale.x, y1 = (cmd.ClipRect.w - off.y) * scale.y;
            if (x1 <= x0 || y1 <= y0 || x1 <= 0 || y1 <= 0 || x0 >= fbWidth || y0 >= fbHeight) continue;
            gl::Scissor(static_cast<GLint>(x0), static_cast<GLint>(fbHeight - y1), static_cast<GLsizei>(x1 - x0),
                        static_cast<GLsizei>(y1 - y0));
            gl::BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<intptr_t>(cmd.GetTexID())));
            gl::DrawElementsBaseVertex(GL_TRIANGLES, static_cast<GLsizei>(cmd.ElemCount),
                                       sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                                       reinterpret_cast<void*>(static_cast<uintptr_t>(cmd.IdxOffset) * sizeof(ImDrawIdx)),
                                       static_cast<GLint>(cmd.VtxOffset));
        }
    }
    gl::BindVertexArray(0);
    gl::UseProgram(0);
    gl::Disable(GL_SCISSOR_TEST);
    gl::Disable(GL_BLEND);
}

void ImGuiGlRenderer::shutdown() {
    if (!ready_) return;
    if (font_) gl::DeleteTextures(1, &font_);
    if (vbo_) gl::DeleteBuffers(1, &vbo_);
    if (ebo_) gl::DeleteBuffers(1, &ebo_);
    if (vao_) gl::DeleteVertexArrays(1, &vao_);
    if (prog_) gl::DeleteProgram(prog_);
    font_ = vbo_ = ebo_ = vao_ = prog_ = 0;
    if (ImGui::GetCurrentContext()) ImGui::GetIO().Fonts->SetTexID(nullptr);
    ready_ = false;
}

}  // namespace mar::ui
