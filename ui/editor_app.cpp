// [SECTION] index: EditorApp (init, frame, layout) | window host | screenshot
#include "ui/editor_app.h"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>

#include <algorithm>
#include <cstdio>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "core/body/mannequin.h"
#include "core/body/smpl_model.h"
#include "render/context.h"
#include "render/gl_api.h"
#include "ui/editor_app_impl.h"
#include "ui/editor_harness.h"

namespace mar::ui {

// [SECTION] EditorApp

EditorApp::EditorApp(EditorOptions opt) : state_(std::make_unique<EditorState>(std::move(opt))), impl_(std::make_unique<Impl>()) {}

EditorApp::~EditorApp() {
    if (imgui_) {
        ImGui::SetCurrentContext(imgui_);
        impl_->gui.shutdown();
        impl_.reset();  // the 3D renderer's and the view's GL objects go while the context is current
        ImGui::DestroyContext(imgui_);
        imgui_ = nullptr;
    }
}

namespace {
void applyFontAndStyle(float scale);
}

Status EditorApp::init(float contentScale) {
    if (!(contentScale > 0.25f && contentScale < 8.0f)) contentScale = 1.0f;
    impl_->contentScale = contentScale;
    imgui_ = ImGui::CreateContext();
    ImGui::SetCurrentContext(imgui_);
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // the layout is computed from the window size every frame
    io.LogFilename = nullptr;
    // Key indices are GLFW key codes, as the GLFW backend sets them; the harness uses the same.
    io.KeyMap[ImGuiKey_Tab] = GLFW_KEY_TAB;
    io.KeyMap[ImGuiKey_LeftArrow] = GLFW_KEY_LEFT;
    io.KeyMap[ImGuiKey_RightArrow] = GLFW_KEY_RIGHT;
    io.KeyMap[ImGuiKey_UpArrow] = GLFW_KEY_UP;
    io.KeyMap[ImGuiKey_DownArrow] = GLFW_KEY_DOWN;
    io.KeyMap[ImGuiKey_PageUp] = GLFW_KEY_PAGE_UP;
    io.KeyMap[ImGuiKey_PageDown] = GLFW_KEY_PAGE_DOWN;
    io.KeyMap[ImGuiKey_Home] = GLFW_KEY_HOME;
    io.KeyMap[ImGuiKey_End] = GLFW_KEY_END;
    io.KeyMap[ImGuiKey_Insert] = GLFW_KEY_INSERT;
    io.KeyMap[ImGuiKey_Delete] = GLFW_KEY_DELETE;
    io.KeyMap[ImGuiKey_Backspace] = GLFW_KEY_BACKSPACE;
    io.KeyMap[ImGuiKey_Space] = GLFW_KEY_SPACE;
    io.KeyMap[ImGuiKey_Enter] = GLFW_KEY_ENTER;
    io.KeyMap[ImGuiKey_Escape] = GLFW_KEY_ESCAPE;
    io.KeyMap[ImGuiKey_KeyPadEnter] = GLFW_KEY_KP_ENTER;
    io.KeyMap[ImGuiKey_A] = GLFW_KEY_A;
    io.KeyMap[ImGuiKey_C] = GLFW_KEY_C;
    io.KeyMap[ImGuiKey_V] = GLFW_KEY_V;
    io.KeyMap[ImGuiKey_X] = GLFW_KEY_X;
    io.KeyMap[ImGuiKey_Y] = GLFW_KEY_Y;
    io.KeyMap[ImGuiKey_Z] = GLFW_KEY_Z;

    applyFontAndStyle(contentScale);
    timeline_.laneHeight *= contentScale;
    timeline_.headerWidth *= contentScale;
    timeline_.rulerHeight *= contentScale;
    timeline_.pixelsPerSecond = std::clamp(timeline_.pixelsPerSecond * contentScale, 5.0, 1000.0);

    if (Status s = impl_->gui.init(); !s) return s;
    if (Status s = impl_->renderer.init(); !s) return s;
    impl_->mesh = buildMannequin();
    auto h = impl_->renderer.addMesh(impl_->mesh);
    if (!h) return h.status();
    impl_->meshHandle = *h;
    return Status::ok();
}

namespace {

void applyFontAndStyle(float scale) {
    ImGuiIO& io = ImGui::GetIO();
    io.Fonts->Clear();
    ImFontConfig cfg;
    cfg.SizePixels = 13.0f * scale;
    io.Fonts->AddFontDefault(&cfg);
    ImGui::GetStyle() = ImGuiStyle();
    ImGui::StyleColorsDark();
    ImGuiStyle& style = ImGui::GetStyle();
    style.WindowRounding = 0;
    style.FrameRounding = 3;
    style.WindowBorderSize = 1;
    style.ScaleAllSizes(scale);
}

}  // namespace

void EditorApp::setContentScale(float scale) {
    if (!imgui_ || !(scale > 0.25f && scale < 8.0f) || scale == impl_->contentScale) return;
    ImGui::SetCurrentContext(imgui_);
    const float ratio = scale / impl_->contentScale;
    impl_->contentScale = scale;
    applyFontAndStyle(scale);
    impl_->gui.reloadFonts();
    timeline_.laneHeight *= ratio;
    timeline_.headerWidth *= ratio;
    timeline_.rulerHeight *= ratio;
    timeline_.pixelsPerSecond = std::clamp(timeline_.pixelsPerSecond * ratio, 5.0, 1000.0);
}

float EditorApp::contentScale() const { return impl_->contentScale; }
size_t EditorApp::bodyVertexCount() const { return impl_->mesh.positions.size(); }

bool EditorApp::importSmpl(const std::filesystem::path& npz) {
    EditorState& st = *state_;
    auto model = loadSmplModel(npz);
    if (!model) {
        st.error("Cannot import the SMPL body " + npz.string() + ": " + model.message());
        return false;
    }
    auto h = impl_->renderer.addMesh(model->mesh);
    if (!h) {
        st.error("Cannot use the SMPL body " + npz.string() + ": " + h.message());
        return false;
    }
    impl_->mesh = std::move(model->mesh);
    impl_->meshHandle = *h;
    st.info("Body: SMPL model " + npz.filename().string() + " (" + std::to_string(impl_->mesh.positions.size()) + " vertices)");
    return true;
}

bool EditorApp::exportPngFrame(const std::filesystem::path& png, int width, int height) {
    EditorState& st = *state_;
    width = std::clamp(width, 16, 8192);
    height = std::clamp(height, 16, 8192);
    render::Image img = renderViewportImage(width, height);
    Status s = img.width ? render::writePng(png, img) : Status::error("could not render the viewport");
    if (!s) {
        st.error("Cannot write " + png.string() + ": " + s.message());
        return false;
    }
    st.notify(Message::Level::Info, "Wrote " + fullPath(png) + " (" + std::to_string(width) + "x" + std::to_string(height) + ")");
    return true;
}

namespace {

// Frames [a, b) of the composition covered by the whole timeline or one clip.
bool frameSpan(const EditorState& st, ClipId clip, int& a, int& b) {
    const timeline::Composition* comp = st.composition();
    // An empty timeline composes to a single rest frame: there is nothing to export.
    if (st.doc.clips.empty() || !comp || comp->motion.numFrames() == 0) return false;
    const int n = comp->motion.numFrames();
    a = 0;
    b = n;
    if (clip == kNoId) return true;
    const timeline::Clip* c = st.doc.clip(clip);
    if (!c) return false;
    const double fps = comp->motion.fps > 0 ? comp->motion.fps : 30.0;
    a = std::clamp(static_cast<int>(std::lround(c->start * fps)), 0, n - 1);
    b = std::clamp(static_cast<int>(std::lround(c->end() * fps)), a + 1, n);
    return true;
}

}  // namespace

bool EditorApp::exportPngSequence(const std::filesystem::path& folder, int width, int height, ClipId clip) {
    EditorState& st = *state_;
    int a = 0, b = 0;
    if (!frameSpan(st, clip, a, b)) {
        st.error("PNG sequence: the timeline is empty or not composed yet, or the clip no longer exists");
        return false;
    }
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (!std::filesystem::is_directory(folder, ec)) {
        st.error("PNG sequence: cannot create the folder " + folder.string());
        return false;
    }
    width = std::clamp(width, 16, 8192);
    height = std::clamp(height, 16, 8192);
    const render::OrbitCamera keep = st.camera;
    for (int f = a; f < b; ++f) {
        render::Image img = renderViewportImage(width, height, f);
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05d.png", f - a);
        Status s = img.width ? render::writePng(folder / name, img) : Status::error("could not render the viewport");
        if (!s) {
            st.camera = keep;
            st.error("PNG sequence: cannot write " + (folder / name).string() + ": " + s.message());
            return false;
        }
    }
    st.camera = keep;
    st.notify(Message::Level::Info, "Wrote " + std::to_string(b - a) + " frames into " + fullPath(folder));
    return true;
}

bool EditorApp::exportContactSheet(const std::filesystem::path& png, int width, int height, int count, ClipId clip) {
    EditorState& st = *state_;
    int a = 0, b = 0;
    if (!frameSpan(st, clip, a, b)) {
        st.error("Contact sheet: the timeline is empty or not composed yet, or the clip no longer exists");
        return false;
    }
    width = std::clamp(width, 16, 4096);
    height = std::clamp(height, 16, 4096);
    count = std::clamp(count, 1, std::min(64, b - a));
    const render::OrbitCamera keep = st.camera;
    std::vector<render::Image> tiles;
    for (int i = 0; i < count; ++i) {
        int f = count == 1 ? a : a + static_cast<int>(std::lround(static_cast<double>(i) * (b - 1 - a) / (count - 1)));
        tiles.push_back(renderViewportImage(width, height, f));
        if (tiles.back().width == 0) {
            st.camera = keep;
            st.error("Contact sheet: could not render the viewport");
            return false;
        }
    }
    st.camera = keep;
    render::Image sheet = render::tile(tiles, std::min(4, count));
    if (Status s = render::writePng(png, sheet); !s) {
        st.error("Cannot write " + png.string() + ": " + s.message());
        return false;
    }
    st.notify(Message::Level::Info, "Wrote a contact sheet of " + std::to_string(count) + " frames to " + fullPath(png));
    return true;
}

bool EditorApp::wantsFrames() const {
    const EditorState& st = *state_;
    return st.playing || st.generating() || !input_.empty() || st.toastSeconds > 0;
}

void EditorApp::requestQuit() {
    if (state_->dirty()) {
        impl_->afterConfirm = AfterConfirm::Quit;
        impl_->openConfirm = true;
    } else {
        quit_ = true;
    }
}

void EditorApp::frame(int fbWidth, int fbHeight, const std::function<void()>& bindTarget) {
    ImGui::SetCurrentContext(imgui_);
    ImGuiIO& io = ImGui::GetIO();
    if (!(io.DeltaTime > 0)) io.DeltaTime = 1.0f / 60.0f;
    state_->update(io.DeltaTime);
    timeline_.widgets.clear();
    input_.apply(io);
    ImGui::NewFrame();
    input_.afterNewFrame(io);
    shortcuts();
    menuBar();

    const float W = io.DisplaySize.x, H = io.DisplaySize.y;
    const float top = ImGui::GetFrameHeight();
    const float s = impl_->contentScale;
    // Panel sizes: the splitters' values when dragged, else sizes that fit the lanes; both are
    // clamped every frame so a small window (640x400) keeps the lanes, the transport and the
    // inspector usable.
    const float laneRows = static_cast<float>(std::clamp(static_cast<int>(state_->doc.lanes.size()), 1, 5));
    // Title bar, padding, toolbar, ruler and the lanes.
    const float fitLanes = ImGui::GetFrameHeight() + 2.0f * ImGui::GetStyle().WindowPadding.y +
                           static_cast<float>(std::max(1, timeline_.toolbarLines)) * ImGui::GetFrameHeightWithSpacing() +
                           timeline_.rulerHeight + laneRows * timeline_.laneHeight + 6.0f * s;
    const float minMid = std::min(H * 0.33f, 150.0f * s);  // the 3D view and the transport
    float timelineH = impl_->timelineH > 0 ? impl_->timelineH : std::clamp(std::max(H * 0.34f, fitLanes), 150.0f * s, 420.0f * s);
    timelineH = std::clamp(timelineH, std::min(80.0f * s, H * 0.3f), std::max(60.0f, H - top - minMid));
    float rightW = impl_->rightW > 0 ? impl_->rightW : std::clamp(W * 0.30f, 260.0f * s, 520.0f * s);
    rightW = std::clamp(rightW, std::min(180.0f * s, W * 0.3f), std::max(120.0f, W * 0.6f));
    const float midH = std::max(50.0f, H - top - timelineH);
    const float viewW = std::max(50.0f, W - rightW);
    const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;
    // The four panels tile the window, so they draw no background of their own (alpha 0: ImGui
    // skips the quad but keeps the border; NoBackground would drop the border): the clear is
    // their background colour (below). On software GL every full-window layer costs ~10 ms.
    auto panelBackground = [] { ImGui::SetNextWindowBgAlpha(0.0f); };

    ImGui::SetNextWindowPos(ImVec2(0, top));
    ImGui::SetNextWindowSize(ImVec2(viewW, midH));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(2, 2));
    panelBackground();
    if (ImGui::Begin("Viewport", nullptr, fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) viewportPanel();
    ImGui::End();
    ImGui::PopStyleVar();

    ImGui::SetNextWindowPos(ImVec2(viewW, top));
    ImGui::SetNextWindowSize(ImVec2(W - viewW, midH * 0.58f));
    panelBackground();
    if (ImGui::Begin("Inspector", nullptr, fixed)) inspectorPanel();
    ImGui::End();

    ImGui::SetNextWindowPos(ImVec2(viewW, top + midH * 0.58f));
    ImGui::SetNextWindowSize(ImVec2(W - viewW, midH * 0.42f));
    panelBackground();
    if (ImGui::Begin("##side", nullptr, fixed | ImGuiWindowFlags_NoTitleBar)) {
        if (ImGui::BeginTabBar("##sidetabs")) {
            if (ImGui::BeginTabItem("Edit & versions")) {
                versionsPanel();
                ImGui::EndTabItem();
            }
            size_t problems = state_->issues().size();
            for (const auto& m : state_->messages) problems += m.level == Message::Level::Error;
            std::string label = problems ? "Messages (" + std::to_string(problems) + ")###msgs" : std::string("Messages###msgs");
            if (ImGui::BeginTabItem(label.c_str())) {
                messagesPanel();
                ImGui::EndTabItem();
            }
            ImGui::EndTabBar();
        }
    }
    ImGui::End();

    ImGui::SetNextWindowPos(ImVec2(0, top + midH));
    ImGui::SetNextWindowSize(ImVec2(W, H - top - midH));
    panelBackground();
    if (ImGui::Begin("Timeline", nullptr, fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) drawTimeline(*state_, timeline_);
    ImGui::End();

    splitters(W, top, midH, viewW);
    modals();
    toastAndStatus();
    ImGui::Render();
    bindTarget();
    gl::Viewport(0, 0, fbWidth, fbHeight);
    // The panels' WindowBg as it looked blended over the old clear colour (0.1, 0.1, 0.11).
    const ImVec4 bg = ImGui::GetStyleColorVec4(ImGuiCol_WindowBg);
    gl::ClearColor(bg.x * bg.w + 0.1f * (1 - bg.w), bg.y * bg.w + 0.1f * (1 - bg.w), bg.z * bg.w + 0.11f * (1 - bg.w), 1.0f);
    gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    impl_->gui.render(ImGui::GetDrawData(), fbWidth, fbHeight);
}

// The two splitters: between the 3D view / side panels and the timeline, and between the 3D
// view and the side panels. Thin windows above the panels, dragged with the left button.
void EditorApp::splitters(float W, float top, float midH, float viewW) {
    const float s = impl_->contentScale, t = 6.0f * s;
    const ImGuiWindowFlags f = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove |
                               ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
    const float H = ImGui::GetIO().DisplaySize.y;
    auto one = [&](const char* id, ImVec2 pos, ImVec2 size, bool horizontal) {
        ImGui::SetNextWindowPos(pos);
        ImGui::SetNextWindowSize(size);
        ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
        ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, ImVec2(1, 1));
        if (ImGui::Begin(id, nullptr, f)) {
            ImGui::InvisibleButton("##bar", size);
            timeline_.noteWidget(std::string("split.") + (horizontal ? "timeline" : "side"));
            const bool hot = ImGui::IsItemHovered() || ImGui::IsItemActive();
            if (hot) ImGui::SetMouseCursor(horizontal ? ImGuiMouseCursor_ResizeNS : ImGuiMouseCursor_ResizeEW);
            if (ImGui::IsItemActive()) {
                const ImVec2 m = ImGui::GetIO().MousePos;
                if (horizontal) impl_->timelineH = std::max(1.0f, H - m.y);
                else impl_->rightW = std::max(1.0f, W - m.x);
            }
            if (hot) {
                ImDrawList* dl = ImGui::GetWindowDrawList();
                dl->AddRectFilled(pos, ImVec2(pos.x + size.x, pos.y + size.y), IM_COL32(110, 150, 230, 120));
            }
        }
        ImGui::End();
        ImGui::PopStyleVar(2);
    };
    one("##split_timeline", ImVec2(0, top + midH - t * 0.5f), ImVec2(W, t), true);
    one("##split_side", ImVec2(viewW - t * 0.5f, top), ImVec2(t, midH - t * 0.5f), false);
}

// [SECTION] window host

namespace {
double gLastEvent = 0;  // glfwGetTime() of the last window event
// The app behind a window, for GLFW's callbacks; every callback counts as activity.
EditorApp& appOf(GLFWwindow* w) {
    gLastEvent = glfwGetTime();
    return *static_cast<EditorApp*>(glfwGetWindowUserPointer(w));
}
}  // namespace

int runEditor(const std::optional<std::filesystem::path>& project, const EditorWindowOptions& wo) {
    render::ContextOptions co;
    co.backend = render::Backend::Window;
    co.width = std::clamp(wo.width, 320, 8192);
    co.height = std::clamp(wo.height, 240, 8192);
    co.title = "Marionette";
    auto ctx = render::createWindowContext(co);
    if (!ctx) {
        std::fprintf(stderr, "marionette: cannot open the editor window: %s (headless: marionette --screenshot out.png)\n",
                     ctx.message().c_str());
        return 1;
    }
    GLFWwindow* win = (*ctx)->window();
    float xs = 1, ys = 1;
    glfwGetWindowContentScale(win, &xs, &ys);
    EditorApp app;
    if (Status s = app.init(std::max(xs, ys)); !s) {
        std::fprintf(stderr, "marionette: %s\n", s.message().c_str());
        return 1;
    }
    // Input comes from GLFW's callbacks into the app's InputQueue with event timestamps (never
    // sampled once per frame); the backend keeps only clipboard, cursor shapes and focus.
    ImGui_ImplGlfw_InitForOpenGL(win, false);
    glfwSetWindowUserPointer(win, &app);
    glfwSetCursorPosCallback(win, [](GLFWwindow* w, double x, double y) {
        appOf(w).input().mouseMove(glfwGetTime(), static_cast<float>(x), static_cast<float>(y));
    });
    glfwSetCursorEnterCallback(win, [](GLFWwindow* w, int entered) {
        ImGui_ImplGlfw_CursorEnterCallback(w, entered);
        if (!entered) appOf(w).input().mouseLeave(glfwGetTime());
    });
    glfwSetWindowFocusCallback(win, [](GLFWwindow* w, int focused) {
        appOf(w);
        ImGui_ImplGlfw_WindowFocusCallback(w, focused);
    });
    glfwSetMouseButtonCallback(win, [](GLFWwindow* w, int button, int action, int) {
        if (action == GLFW_PRESS || action == GLFW_RELEASE) appOf(w).input().mouseButton(glfwGetTime(), button, action == GLFW_PRESS);
    });
    glfwSetScrollCallback(win, [](GLFWwindow* w, double dx, double dy) {
        appOf(w).input().scroll(glfwGetTime(), static_cast<float>(dx), static_cast<float>(dy));
    });
    glfwSetKeyCallback(win, [](GLFWwindow* w, int key, int, int action, int) {
        // GLFW_REPEAT is dropped: ImGui repeats held keys itself where a widget wants it.
        if (action == GLFW_PRESS || action == GLFW_RELEASE) appOf(w).input().key(glfwGetTime(), key, action == GLFW_PRESS);
    });
    glfwSetCharCallback(win, [](GLFWwindow* w, unsigned c) { appOf(w).input().character(glfwGetTime(), c); });
    glfwSetWindowRefreshCallback(win, [](GLFWwindow* w) { appOf(w); });
    glfwSetFramebufferSizeCallback(win, [](GLFWwindow* w, int, int) { appOf(w); });
    // Moving the window to a monitor with another scale: fonts and sizes are rebuilt between frames.
    static float pendingScale = 0;
    glfwSetWindowContentScaleCallback(win, [](GLFWwindow*, float x, float y) { pendingScale = std::max(x, y); });
    if (project) app.state().open(*project);
    else {
        // First start: a lane to put clips on is there (not an undo step, not a change).
        timeline::Document d;
        d.name = "untitled";
        app.state().currentLane = timeline::addLane(d, "Lane 1").id;
        app.state().replaceDocument(std::move(d), {});
    }
    if (!project && !wo.demoPrompt.empty()) {
        LaneId lane = app.state().ensureLane();
        app.state().execute(std::make_unique<timeline::AddClip>(lane, 0.0, 4.0, wo.demoPrompt));
        if (!app.state().doc.clips.empty()) app.state().select(app.state().doc.clips.back().id, false);
    }
    const double t0 = glfwGetTime();
    bool lastDirty = !app.state().dirty();
    std::string lastName;
    double lastFrame = glfwGetTime();
    uint64_t drawnRevision = ~0ull;
    while (!app.quitConfirmed()) {
        // Idle costs nothing: while nothing plays, composes or animates and no input is queued,
        // sleep until an event (or a timeout for autosave and toasts). ImGui settles hover and
        // focus within a few frames after an event, so those frames are drawn too.
        const double now = glfwGetTime();
        const bool busy = app.wantsFrames() || now - gLastEvent < 0.25 || drawnRevision != app.state().history.revision();
        if (busy) glfwPollEvents();
        else glfwWaitEventsTimeout(0.5);
        if (glfwWindowShouldClose(win)) {
            glfwSetWindowShouldClose(win, GLFW_FALSE);
            app.requestQuit();
        }
        int fbw = 0, fbh = 0;
        glfwGetFramebufferSize(win, &fbw, &fbh);
        if (fbw <= 0 || fbh <= 0) {  // minimised
            glfwWaitEventsTimeout(0.1);
            continue;
        }
        if (pendingScale > 0) {
            app.setContentScale(pendingScale);
            pendingScale = 0;
        }
        ImGui_ImplGlfw_NewFrame();  // display size, delta time, cursor shape (its mouse state is replaced by the queue)
        {
            const double t = glfwGetTime();
            ImGui::SetCurrentContext(app.imgui());
            ImGui::GetIO().DeltaTime = static_cast<float>(std::clamp(t - lastFrame, 1e-4, 0.5));
            lastFrame = t;
        }
        drawnRevision = app.state().history.revision();
        app.frame(fbw, fbh, [] { gl::BindFramebuffer(GL_FRAMEBUFFER, 0); });
        if (wo.quitAfter > 0 && glfwGetTime() - t0 > wo.quitAfter) {
            if (!wo.screenshot.empty()) {
                render::Image img(fbw, fbh);
                std::vector<uint8_t> tmp(img.rgba.size());
                gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
                gl::ReadBuffer(GL_BACK);
                gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
                gl::ReadPixels(0, 0, fbw, fbh, GL_RGBA, GL_UNSIGNED_BYTE, tmp.data());
                const size_t row = static_cast<size_t>(fbw) * 4;
                for (int y = 0; y < fbh; ++y)
                    std::copy_n(tmp.begin() + static_cast<std::ptrdiff_t>((fbh - 1 - y) * row), row,
                                img.rgba.begin() + static_cast<std::ptrdiff_t>(y * row));
                if (Status s = render::writePng(wo.screenshot, img); !s) std::fprintf(stderr, "marionette: %s\n", s.message().c_str());
            }
            break;
        }
        (*ctx)->swapBuffers();
        std::string name = app.state().projectPath.empty() ? "untitled" : app.state().projectPath.filename().string();
        if (app.state().dirty() != lastDirty || name != lastName) {
            lastDirty = app.state().dirty();
            lastName = name;
            glfwSetWindowTitle(win, ("Marionette - " + name + (lastDirty ? " *" : "")).c_str());
        }
    }
    ImGui_ImplGlfw_Shutdown();
    return 0;
}

// [SECTION] screenshot

namespace {

timeline::Document demoDocument() {
    timeline::Document d;
    d.name = "demo";
    LaneId la = timeline::addLane(d, "Body").id;  // ids at once: addLane may reallocate the lanes
    timeline::Lane& b = timeline::addLane(d, "Arms");
    b.color = 0xF5A04CFFu;
    LaneId lb = b.id;
    timeline::addClip(d, la, 0.0, 3.0, "walk forward");
    timeline::addClip(d, la, 3.0, 2.5, "sit down");
    timeline::addClip(d, lb, 1.0, 2.5, "wave with the right hand");
    return d;
}

}  // namespace

int runEditorScreenshot(const std::filesystem::path& out, int width, int height, const std::optional<std::filesystem::path>& project) {
    if (width < 64 || height < 64 || width > 8192 || height > 8192) {
        std::fprintf(stderr, "marionette: --size must be between 64x64 and 8192x8192 (got %dx%d)\n", width, height);
        return 1;
    }
    EditorHarness h(width, height);
    if (!h.status()) {
        std::fprintf(stderr, "marionette: no headless GL context: %s\n", h.status().message().c_str());
        return 1;
    }
    EditorState& st = h.state();
    if (project) {
        if (!st.open(*project)) {
            std::fprintf(stderr, "marionette: %s\n", st.messages.empty() ? "cannot open the project" : st.messages.back().text.c_str());
            return 1;
        }
    } else {
        st.replaceDocument(demoDocument(), {});
    }
    if (!st.doc.clips.empty()) st.select(st.doc.clips.back().id, false);
    if (!h.waitForComposition(120.0)) {
        std::fprintf(stderr, "marionette: the composition did not finish in 120 s\n");
        return 1;
    }
    st.playhead = std::min(2.0, st.duration() * 0.4);
    st.frameRequest = true;
    h.frame(3);
    if (Status s = h.screenshot(out); !s) {
        std::fprintf(stderr, "marionette: %s\n", s.message().c_str());
        return 1;
    }
    std::printf("wrote %s (%dx%d)\n", out.string().c_str(), width, height);
    return 0;
}

}  // namespace mar::ui
