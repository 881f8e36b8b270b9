// EditorHarness: the editor's real frame loop (EditorApp::frame) run headlessly, with synthetic
// input, for tests, screenshots and benchmarks.
//
// Contract:
//  - It owns its GL context (EGL, else OSMesa; Backend::Window is treated as Auto), a render
//    target of the harness size and the EditorApp. status() is false when any of these failed
//    to start; every call is then a no-op and capture() returns an empty image.
//  - Coordinates are pixels from the top-left corner of the width x height frame (clamped to
//    64..8192). Input goes through the app's InputQueue like the window's: each gesture pushes
//    timestamped events (on a simulated clock) and runs frames until they are all applied, so a
//    test sees the result of its input after the call returns. Frames advance the clock by
//    1/frameRate (default 60; setFrameRate(3) simulates a slow software-GL machine).
//  - events() and now() give tests the raw queue for events spread across frames.
//  - Keys are GLFW key codes, as in the window host (ui/editor_app.h).
//  - Not thread-safe; the context is current on the constructing thread.
#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "render/context.h"
#include "render/image.h"
#include "render/render_target.h"
#include "ui/editor_app.h"

namespace mar::ui {

class EditorHarness {
public:
    EditorHarness(int width = 1280, int height = 720, EditorOptions opt = defaultOptions(),
                  render::Backend backend = render::Backend::Auto);
    ~EditorHarness();
    static EditorOptions defaultOptions();  // autosave off

    const Status& status() const { return status_; }  // false when no headless GL context started
    void frame(int n = 1);
    void moveMouse(float x, float y);
    void click(float x, float y, int button = 0);
    void doubleClick(float x, float y);
    // Clicks the centre of a named widget (TimelineView::widgets); false when it was not drawn.
    bool clickWidget(const std::string& name);
    // Presses (down) or releases a key without running frames (tests spreading events).
    void keyEvent(int glfwKey, bool down);
    void drag(float x0, float y0, float x1, float y1, int steps = 10, int button = 0);
    void scroll(float x, float y, float dy, bool ctrl = false);
    void type(const std::string& utf8);
    void key(int glfwKey, bool ctrl = false, bool shift = false);
    // Runs frames until the composition matches the document (false on timeout).
    bool waitForComposition(double timeoutSeconds = 60.0);
    render::Image capture();  // the last frame, top row first
    Status screenshot(const std::filesystem::path& path);

    EditorState& state() { return app_->state(); }
    TimelineView& timeline() { return app_->timeline(); }
    EditorApp& app() { return *app_; }
    double frameSeconds() const { return lastFrameSeconds_; }
    void setFrameRate(double fps) { dt_ = fps > 0.5 && fps < 1000 ? 1.0 / fps : dt_; }
    double now() const { return now_; }  // the simulated clock, seconds
    InputQueue& events() { return app_->input(); }
    void flush();  // frames until every queued event is applied, then one more
private:
    int w_, h_;
    Status status_;
    std::unique_ptr<render::Context> ctx_;
    render::RenderTarget target_;
    std::unique_ptr<EditorApp> app_;
    float mx_ = -1, my_ = -1;
    double now_ = 1.0, dt_ = 1.0 / 60.0;
    double lastFrameSeconds_ = 0;
};

}  // namespace mar::ui
