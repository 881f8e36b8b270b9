#include "ui/viewer.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>

#include "render/context.h"
#include "render/gl_api.h"
#include "render/motion_view.h"
#include "render/render_target.h"

namespace mar::ui {
namespace {

// Input state shared with the GLFW callbacks through the window user pointer.
struct ViewerState {
    render::OrbitCamera cam;
    bool playing = true;
    bool skeleton = false;
    bool dragging = false, panning = false;
    double lastX = 0, lastY = 0;
    double time = 0;
    int stepRequest = 0;
    bool frameRequest = false;
};

ViewerState* stateOf(GLFWwindow* w) { return static_cast<ViewerState*>(glfwGetWindowUserPointer(w)); }

void onKey(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    ViewerState* s = stateOf(w);
    switch (key) {
        case GLFW_KEY_SPACE: s->playing = !s->playing; break;
        case GLFW_KEY_RIGHT: s->stepRequest += 1; s->playing = false; break;
        case GLFW_KEY_LEFT: s->stepRequest -= 1; s->playing = false; break;
        case GLFW_KEY_HOME: s->time = 0; break;
        case GLFW_KEY_K: s->skeleton = !s->skeleton; break;
        case GLFW_KEY_F: s->frameRequest = true; break;
        case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, GLFW_TRUE); break;
        default: break;
    }
}

void onButton(GLFWwindow* w, int button, int action, int) {
    ViewerState* s = stateOf(w);
    glfwGetCursorPos(w, &s->lastX, &s->lastY);
    if (button == GLFW_MOUSE_BUTTON_LEFT) s->dragging = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_RIGHT || button == GLFW_MOUSE_BUTTON_MIDDLE) s->panning = action == GLFW_PRESS;
}

void onCursor(GLFWwindow* w, double x, double y) {
    ViewerState* s = stateOf(w);
    double dx = x - s->lastX, dy = y - s->lastY;
    s->lastX = x;
    s->lastY = y;
    if (s->dragging) s->cam.orbit(static_cast<float>(-dx) * 0.008f, static_cast<float>(dy) * 0.008f);
    if (s->panning) s->cam.pan(static_cast<float>(dx) * 0.0015f, static_cast<float>(dy) * 0.0015f);
}

void onScroll(GLFWwindow* w, double, double dy) { stateOf(w)->cam.zoom(dy > 0 ? 0.9f : 1.1f); }

}  // namespace

int runViewer(const BodyMesh& body, const Motion& motion, const ViewerOptions& opt) {
    render::ContextOptions co;
    co.backend = render::Backend::Window;
    co.width = opt.width;
    co.height = opt.height;
    co.title = "Marionette";
    auto ctx = render::createWindowContext(co);
    if (!ctx) {
        std::fprintf(stderr, "marionette: %s\n", ctx.message().c_str());
        return 1;
    }
    render::Renderer renderer;
    if (Status s = renderer.init(); !s) {
        std::fprintf(stderr, "marionette: %s\n", s.message().c_str());
        return 1;
    }
    auto handle = renderer.addMesh(body);
    if (!handle) {
        std::fprintf(stderr, "marionette: %s\n", handle.message().c_str());
        return 1;
    }
    GLFWwindow* win = (*ctx)->window();
    ViewerState st;
    st.skeleton = opt.skeleton;
    render::ViewOptions vo;
    st.cam = render::cameraFor(motion, 0, static_cast<float>(opt.width) / opt.height, vo);
    glfwSetWindowUserPointer(win, &st);
    glfwSetKeyCallback(win, onKey);
    glfwSetMouseButtonCallback(win, onButton);
    glfwSetCursorPosCallback(win, onCursor);
    glfwSetScrollCallback(win, onScroll);

    double start = glfwGetTime(), last = start;
    const float dur = std::max(motion.duration(), 1.0f / motion.fps);
    int shownFrame = -1;
    bool wasPlaying = !st.playing;
    while (!glfwWindowShouldClose(win)) {
        glfwPollEvents();
        double now = glfwGetTime();
        if (st.playing) st.time += now - last;
        last = now;
        if (st.stepRequest) {
            st.time += st.stepRequest / motion.fps;
            st.stepRequest = 0;
        }
        while (st.time >= dur) st.time -= dur;
        while (st.time < 0) st.time += dur;
        int fbw = 0, fbh = 0;
        glfwGetFramebufferSize(win, &fbw, &fbh);
        if (fbw <= 0 || fbh <= 0) continue;  // minimised
        int f = std::clamp(static_cast<int>(st.time * motion.fps), 0, motion.numFrames() - 1);
        float aspect = static_cast<float>(fbw) / fbh;
        if (st.frameRequest) {
            st.cam = render::cameraFor(motion, f, aspect, vo);
            st.frameRequest = false;
        }
        render::Scene scene;
        scene.camera = st.cam;
        scene.bodies.push_back(render::bodyAt(body, *handle, motion, f));
        scene.skeleton = st.skeleton;
        gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
        renderer.render(scene, fbw, fbh);
        if (f != shownFrame || st.playing != wasPlaying) {
            char title[160];
            std::snprintf(title, sizeof title, "Marionette - frame %d/%d  %.2f s  %s  (space play/pause, arrows step, drag orbit, F frame, K skeleton)",
                          f, motion.numFrames() - 1, f / motion.fps, st.playing ? "playing" : "paused");
            glfwSetWindowTitle(win, title);
            shownFrame = f;
            wasPlaying = st.playing;
        }
        if (opt.maxSeconds > 0 && now - start > opt.maxSeconds) {
            if (!opt.screenshot.empty()) {
                render::Image img(fbw, fbh);
                std::vector<uint8_t> tmp(img.rgba.size());
                gl::ReadBuffer(GL_BACK);
                gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
                gl::ReadPixels(0, 0, fbw, fbh, GL_RGBA, GL_UNSIGNED_BYTE, tmp.data());
                for (int y = 0; y < fbh; ++y)
                    std::copy(tmp.begin() + (fbh - 1 - y) * fbw * 4, tmp.begin() + (fbh - y) * fbw * 4, img.rgba.begin() + y * fbw * 4);
                render::writePng(opt.screenshot, img);
            }
            glfwSetWindowShouldClose(win, GLFW_TRUE);
        }
        (*ctx)->swapBuffers();
    }
    return 0;
}

}  // namespace mar::ui
