// [SECTION] index: construction | frame | gestures | composition wait | capture
#include "ui/editor_harness.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <thread>

#include "render/gl_api.h"

namespace mar::ui {

EditorOptions EditorHarness::defaultOptions() {
    EditorOptions o;
    o.autosave = false;
    return o;
}

EditorHarness::EditorHarness(int width, int height, EditorOptions opt, render::Backend backend)
    : w_(std::clamp(width, 64, 8192)), h_(std::clamp(height, 64, 8192)) {
    render::ContextOptions co;
    co.backend = backend == render::Backend::Window ? render::Backend::Auto : backend;
    co.headless = true;
    co.width = w_;
    co.height = h_;
    std::vector<std::string> log;
    auto ctx = render::createContext(co, &log);
    if (!ctx) {
        status_ = ctx.status();
        return;
    }
    ctx_ = std::move(*ctx);
    if (Status s = target_.create(w_, h_, 0); !s) {
        status_ = s;
        return;
    }
    app_ = std::make_unique<EditorApp>(std::move(opt));
    if (Status s = app_->init(1.0f); !s) {
        status_ = s;
        return;
    }
    frame();
}

EditorHarness::~EditorHarness() {
    if (ctx_) (void)ctx_->makeCurrent();
    app_.reset();
    target_.destroy();
}

void EditorHarness::frame(int n) {
    if (!status_ || !app_) return;
    for (int i = 0; i < n; ++i) {
        auto t0 = std::chrono::steady_clock::now();
        ImGui::SetCurrentContext(app_->imgui());
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(static_cast<float>(w_), static_cast<float>(h_));
        io.DisplayFramebufferScale = ImVec2(1, 1);
        io.DeltaTime = 1.0f / 60.0f;
        io.MousePos = mx_ < 0 ? ImVec2(-FLT_MAX, -FLT_MAX) : ImVec2(mx_, my_);
        for (int b = 0; b < 3; ++b) io.MouseDown[b] = down_[b];
        io.KeyCtrl = ctrl_;
        io.KeyShift = shift_;
        for (bool& k : io.KeysDown) k = false;
        if (pressedKey_ >= 0 && pressedKey_ < static_cast<int>(IM_ARRAYSIZE(io.KeysDown))) io.KeysDown[pressedKey_] = true;
        app_->frame(w_, h_, [this] { target_.bind(); });
        gl::Finish();
        lastFrameSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ImGui::GetIO().MouseWheel = 0;
    }
}

void EditorHarness::moveMouse(float x, float y) {
    mx_ = x;
    my_ = y;
    frame();
}

void EditorHarness::click(float x, float y, int button) {
    moveMouse(x, y);
    down_[button] = true;
    frame();
    down_[button] = false;
    frame();
}

void EditorHarness::doubleClick(float x, float y) {
    moveMouse(x, y);
    for (int i = 0; i < 2; ++i) {
        down_[0] = true;
        frame();
        down_[0] = false;
        frame();
    }
    frame();  // an inline editor opened by the double-click takes its focus
}

bool EditorHarness::clickWidget(const std::string& name) {
    if (!app_) return false;
    auto& w = app_->timeline().widgets;
    auto it = w.find(name);
    if (it == w.end()) return false;
    auto r = it->second;
    click(r[0] + r[2] * 0.5f, r[1] + r[3] * 0.5f);
    return true;
}

void EditorHarness::drag(float x0, float y0, float x1, float y1, int steps, int button) {
    moveMouse(x0, y0);
    down_[button] = true;
    frame();
    steps = std::max(1, steps);
    for (int i = 1; i <= steps; ++i) {
        float t = static_cast<float>(i) / static_cast<float>(steps);
        mx_ = x0 + (x1 - x0) * t;
        my_ = y0 + (y1 - y0) * t;
        frame();
    }
    down_[button] = false;
    frame();
}

void EditorHarness::scroll(float x, float y, float dy, bool ctrl) {
    mx_ = x;
    my_ = y;
    ctrl_ = ctrl;
    if (app_) {
        ImGui::SetCurrentContext(app_->imgui());
        ImGui::GetIO().MouseWheel = dy;
    }
    frame();
    ctrl_ = false;
}

void EditorHarness::type(const std::string& utf8) {
    if (!app_) return;
    ImGui::SetCurrentContext(app_->imgui());
    ImGui::GetIO().AddInputCharactersUTF8(utf8.c_str());
    frame();
}

void EditorHarness::key(int glfwKey, bool ctrl, bool shift) {
    ctrl_ = ctrl;
    shift_ = shift;
    pressedKey_ = glfwKey;
    frame();
    pressedKey_ = -1;
    frame();
    ctrl_ = shift_ = false;
}

bool EditorHarness::waitForComposition(double timeoutSeconds) {
    if (!app_) return false;
    auto t0 = std::chrono::steady_clock::now();
    for (;;) {
        frame();
        if (app_->state().upToDate()) {
            frame();  // draw once with the result
            return true;
        }
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeoutSeconds) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
}

render::Image EditorHarness::capture() {
    if (!status_ || !app_) return {};
    return target_.read();
}

Status EditorHarness::screenshot(const std::filesystem::path& path) {
    if (!status_) return status_;
    render::Image img = capture();
    return render::writePng(path, img);
}

}  // namespace mar::ui
