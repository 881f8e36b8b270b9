// The Marionette editor (DESIGN §1, §6): menu bar, 3D viewport with playback bar, timeline,
// inspector, edit box + version history, messages. One frame loop serves three hosts:
//  - runEditor: a GLFW window (input from GLFW's event callbacks through InputQueue, drawing
//    through ImGuiGlRenderer; it waits for events while nothing changes);
//  - EditorHarness (ui/editor_harness.h): headless with synthetic input, for tests and benches;
//  - runEditorScreenshot: one headless frame of the whole editor written as a PNG.
// Keyboard indices are GLFW key codes in every host (io.KeyMap is set the way the GLFW backend
// sets it), so the harness and the window share the shortcut code.
#pragma once
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "render/image.h"
#include "ui/editor_input.h"
#include "ui/editor_state.h"
#include "ui/editor_timeline.h"

struct ImGuiContext;

namespace mar::ui {

class EditorApp {
public:
    explicit EditorApp(EditorOptions opt = {});
    ~EditorApp();
    EditorApp(const EditorApp&) = delete;
    EditorApp& operator=(const EditorApp&) = delete;

    // Needs a current GL 3.3 core context. Creates this editor's ImGui context (made current),
    // fonts at `contentScale` (high-DPI), the renderers and the body mesh.
    Status init(float contentScale = 1.0f);
    // One frame. The host has set ImGuiIO's DisplaySize and DeltaTime and pushed its input
    // events into input() (applied here, one state change per button/key per frame);
    // `bindTarget` binds the framebuffer to draw the UI into (fbWidth x fbHeight pixels).
    void frame(int fbWidth, int fbHeight, const std::function<void()>& bindTarget);

    EditorState& state() { return *state_; }
    TimelineView& timeline() { return timeline_; }
    ImGuiContext* imgui() { return imgui_; }
    InputQueue& input() { return input_; }

    // Quitting: requestQuit asks about unsaved changes first; quitConfirmed() turns true once
    // the user chose (save succeeded or discard).
    void requestQuit();
    // True while frames must keep coming: playing, composing, input queued, a toast showing.
    bool wantsFrames() const;
    bool quitConfirmed() const { return quit_; }

    // Screen rectangles of the last frame (tests): the 3D viewport image.
    float viewportX = 0, viewportY = 0, viewportW = 0, viewportH = 0;
    // Renders the current scene at any size (File > Export PNG, screenshots of the viewport);
    // `frame` >= 0 renders that composition frame instead of the playhead's.
    render::Image renderViewportImage(int width, int height, int frame = -1);

    // File menu actions, also driven directly by tests. Failures become messages (never throw).
    // Sizes are clamped to 16..8192 pixels. `clip` = kNoId: the whole timeline, else that clip's span.
    bool importSmpl(const std::filesystem::path& npz);  // replaces the drawn body
    bool exportPngFrame(const std::filesystem::path& png, int width, int height);
    // One PNG per composed frame (frame_00000.png, ...) into `folder` (created when missing).
    bool exportPngSequence(const std::filesystem::path& folder, int width, int height, ClipId clip = kNoId);
    // Up to `count` evenly spaced frames tiled 4 per row, each tile width x height.
    bool exportContactSheet(const std::filesystem::path& png, int width, int height, int count = 8, ClipId clip = kNoId);
    // Applies a new window content scale (fonts rebuilt, style sizes rescaled).
    void setContentScale(float scale);
    float contentScale() const;
    // Number of vertices of the drawn body (the mannequin, or an imported SMPL model).
    size_t bodyVertexCount() const;

    struct Impl;  // editor_app_impl.h

private:
    void shortcuts();
    void menuBar();
    void viewportPanel();
    void playbackBar();
    void inspectorPanel();
    void versionsPanel();
    void messagesPanel();
    void modals();
    void runFileAction();
    // Saves to p, or first asks (modal) when the project has validation errors; false when not saved now.
    bool saveChecked(const std::filesystem::path& p);
    void toastAndStatus();
    void splitters(float W, float top, float midH, float viewW);

    std::unique_ptr<EditorState> state_;
    TimelineView timeline_;
    InputQueue input_;
    ImGuiContext* imgui_ = nullptr;
    std::unique_ptr<Impl> impl_;
    bool quit_ = false;
    uint64_t gestureCounter_ = 0;  // one undo step per slider drag
};

// Opens the editor in a window (optionally with a project). Returns the exit code; without a
// display it prints why and returns 1 (use --screenshot for the headless path).
struct EditorWindowOptions {
    int width = 1600, height = 900;
    double quitAfter = 0;               // > 0: close after this many seconds (smoke tests), without asking
    std::filesystem::path screenshot;   // with quitAfter: the last window frame as PNG
    std::string demoPrompt;             // when set (and no project), starts with one clip of this prompt
};
int runEditor(const std::optional<std::filesystem::path>& project = std::nullopt, const EditorWindowOptions& wo = {});

// Headless: renders the whole editor (after the composition is ready) into a PNG.
// With no project a small demo timeline is shown. Returns 0 or prints a one-line reason and 1.
int runEditorScreenshot(const std::filesystem::path& out, int width, int height,
                        const std::optional<std::filesystem::path>& project = std::nullopt);

}  // namespace mar::ui
