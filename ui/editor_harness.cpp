// [SECTION] index: construction | frame | gestures | composition wait | capture
#include "ui/editor_harness.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <thread>

#include "render/gl_api.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only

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
        io.DeltaTime = static_cast<float>(dt_);
        app_->frame(w_, h_, [this] { target_.bind(); });
        gl::Finish();
        now_ += dt_;
        lastFrameSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
}

void EditorHarness::flush() {
    if (!status_ || !app_) return;
    for (int guard = 0; guard < 1000 && !app_->input().empty(); ++guard) frame();
    frame();
}

// Events of one gesture are a few milliseconds apart on the simulated clock, all inside the
// frame that follows (as a slow machine receives them), so the queue spreads them over frames.
namespace {
constexpr double kEventGap = 0.004;
}

void EditorHarness::moveMouse(float x, float y) {
    if (!app_) return;
    mx_ = x;
    my_ = y;
    app_->input().mouseMove(now_, x, y);
    flush();
}

void EditorHarness::click(float x, float y, int button) {
    if (!app_) return;
    mx_ = x;
    my_ = y;
    InputQueue& q = app_->input();
    q.mouseMove(now_, x, y);
    q.mouseButton(now_ + kEventGap, button, true);
    q.mouseButton(now_ + 2 * kEventGap, button, false);
    flush();
}

void EditorHarness::doubleClick(float x, float y) {
    if (!app_) return;
    mx_ = x;
    my_ = y;
    InputQueue& q = app_->input();
    q.mouseMove(now_, x, y);
    for (int i = 0; i < 2; ++i) {
        q.mouseButton(now_ + (1 + 2 * i) * kEventGap, 0, true);
        q.mouseButton(now_ + (2 + 2 * i) * kEventGap, 0, false);
    }
    flush();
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
    if (!app_) return;
    InputQueue& q = app_->input();
    q.mouseMove(now_, x0, y0);
    q.mouseButton(now_, button, true);
    frame();
    steps = std::max(1, steps);
    for (int i = 1; i <= steps; ++i) {
        float t = static_cast<float>(i) / static_cast<float>(steps);
        mx_ = x0 + (x1 - x0) * t;
        my_ = y0 + (y1 - y0) * t;
        q.mouseMove(now_, mx_, my_);
        frame();
    }
    q.mouseButton(now_, button, false);
    flush();
}

void EditorHarness::scroll(float x, float y, float dy, bool ctrl) {
    if (!app_) return;
    mx_ = x;
    my_ = y;
    InputQueue& q = app_->input();
    q.mouseMove(now_, x, y);
    if (ctrl) q.key(now_, GLFW_KEY_LEFT_CONTROL, true);
    q.scroll(now_ + kEventGap, 0, dy);
    if (ctrl) q.key(now_ + 2 * kEventGap, GLFW_KEY_LEFT_CONTROL, false);
    flush();
}

void EditorHarness::type(const std::string& utf8) {
    if (!app_) return;
    // UTF-8 -> code points, one character event each.
    InputQueue& q = app_->input();
    double t = now_;
    for (size_t i = 0; i < utf8.size();) {
        unsigned char c = static_cast<unsigned char>(utf8[i]);
        unsigned cp = c;
        int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
        if (extra) cp = c & (0x3Fu >> extra);
        ++i;
        for (int k = 0; k < extra && i < utf8.size(); ++k, ++i) cp = (cp << 6) | (static_cast<unsigned char>(utf8[i]) & 0x3Fu);
        q.character(t, cp);
        t += kEventGap;
    }
    flush();
}

void EditorHarness::keyEvent(int glfwKey, bool down) {
    if (app_) app_->input().key(now_, glfwKey, down);
}

void EditorHarness::key(int glfwKey, bool ctrl, bool shift) {
    if (!app_) return;
    InputQueue& q = app_->input();
    double t = now_;
    if (ctrl) q.key(t, GLFW_KEY_LEFT_CONTROL, true);
    if (shift) q.key(t, GLFW_KEY_LEFT_SHIFT, true);
    q.key(t + kEventGap, glfwKey, true);
    q.key(t + 2 * kEventGap, glfwKey, false);
    if (shift) q.key(t + 3 * kEventGap, GLFW_KEY_LEFT_SHIFT, false);
    if (ctrl) q.key(t + 3 * kEventGap, GLFW_KEY_LEFT_CONTROL, false);
    flush();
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
