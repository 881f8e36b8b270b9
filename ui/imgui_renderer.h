// Draws Dear ImGui's ImDrawData through the project's GL function table (render/gl_api.h), so the
// editor looks the same in a GLFW window, under EGL and under OSMesa. (Debian's prebuilt OpenGL3
// backend loads GL through libGL/GLX and fails under OSMesa; DESIGN §7.)
// GL 3.3 core: one program, one VAO/VBO/EBO, the font atlas texture, scissor per command.
#pragma once
#include "core/util/result.h"

struct ImDrawData;

namespace mar::ui {

class ImGuiGlRenderer {
public:
    ImGuiGlRenderer() = default;
    ~ImGuiGlRenderer();
    ImGuiGlRenderer(const ImGuiGlRenderer&) = delete;
    ImGuiGlRenderer& operator=(const ImGuiGlRenderer&) = delete;

    // Needs a current GL context and a current ImGui context (uploads its font atlas and sets
    // its texture id; sets ImGuiBackendFlags_RendererHasVtxOffset).
    Status init();
    // Rebuilds the font texture (after the atlas changed, e.g. a DPI change).
    void reloadFonts();
    // Draws into the bound framebuffer of size fbWidth x fbHeight (pixels). Leaves blending and
    // scissoring enabled state restored to off.
    void render(const ImDrawData* data, int fbWidth, int fbHeight);
    void shutdown();

private:
    bool ready_ = false;
    unsigned prog_ = 0, vao_ = 0, vbo_ = 0, ebo_ = 0, font_ = 0;
    int locProj_ = -1, locTex_ = -1;
};

}  // namespace mar::ui
