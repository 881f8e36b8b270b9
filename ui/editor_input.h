// Input events queued with their timestamps and fed to ImGui so that nothing depends on the
// frame rate: a press and its release inside one frame become two frames (a tap is never
// lost), double-clicks are measured on the events' own timestamps (they register at 3 fps),
// and key repeat from the platform is ignored (ImGui repeats held keys itself where wanted).
//
// Two streams, each applied in order: mouse (position, buttons, wheel) and keyboard (keys,
// characters). Per frame a stream applies events until one would change a button or key that
// already changed this frame (or moves the pointer after a button change, or types a character
// after a non-printable key such as Enter changed): that event and the rest of its stream wait
// for the next frame. While a text field has focus, printable keys without ctrl/alt/super only
// deliver their characters, so typing costs no extra frames.
//
// Keys are GLFW key codes (io.KeyMap is set that way, ui/editor_app.cpp). No GLFW dependency:
// the window host and the headless harness push the same events.
#pragma once
#include <cstddef>
#include <deque>

struct ImGuiIO;

namespace mar::ui {

class InputQueue {
public:
    void mouseMove(double t, float x, float y);
    void mouseLeave(double t);  // the pointer left the window
    void mouseButton(double t, int button, bool down);
    void scroll(double t, float dx, float dy);
    void key(double t, int glfwKey, bool down);
    void character(double t, unsigned codepoint);

    bool empty() const { return events_.empty(); }
    size_t pending() const { return events_.size(); }
    bool keyDown(int glfwKey) const;

    // Before ImGui::NewFrame: writes the pointer, buttons, keys and modifiers for this frame.
    void apply(ImGuiIO& io);
    // After ImGui::NewFrame: click counts from event timestamps replace ImGui's frame-time ones.
    void afterNewFrame(ImGuiIO& io);

private:
    enum class Kind { Move, Leave, Button, Scroll, Key, Char };
    struct Event {
        Kind kind;
        double t;
        float x = 0, y = 0;
        int code = 0;
        bool down = false;
    };
    static bool isMouse(Kind k) { return k == Kind::Move || k == Kind::Leave || k == Kind::Button || k == Kind::Scroll; }
    std::deque<Event> events_;

    static constexpr int kButtons = 5;
    static constexpr int kKeys = 512;
    float mx_ = -1e30f, my_ = -1e30f;
    bool buttons_[kButtons] = {};
    bool keys_[kKeys] = {};
    double lastPressT_[kButtons] = {-1e9, -1e9, -1e9, -1e9, -1e9};
    float lastPressX_[kButtons] = {}, lastPressY_[kButtons] = {};
    int clickCount_[kButtons] = {};   // this frame's press: 1 single, 2 double, ...; 0 none
    int lastCount_[kButtons] = {};
};

}  // namespace mar::ui
