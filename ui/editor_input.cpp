#include "ui/editor_input.h"

#include <imgui.h>

#include <cfloat>
#include <cmath>

namespace mar::ui {

namespace {
// GLFW key codes (no GLFW include here: the harness builds without a window system).
constexpr int kLeftShift = 340, kLeftControl = 341, kLeftAlt = 342, kLeftSuper = 343;
constexpr int kRightShift = 344, kRightControl = 345, kRightAlt = 346, kRightSuper = 347;
bool printable(int key) { return key >= 32 && key < 256; }
}  // namespace

void InputQueue::mouseMove(double t, float x, float y) { events_.push_back({Kind::Move, t, x, y}); }
void InputQueue::mouseLeave(double t) { events_.push_back({Kind::Leave, t}); }
void InputQueue::mouseButton(double t, int button, bool down) {
    if (button < 0 || button >= kButtons) return;
    Event e{Kind::Button, t};
    e.code = button;
    e.down = down;
    events_.push_back(e);
}
void InputQueue::scroll(double t, float dx, float dy) { events_.push_back({Kind::Scroll, t, dx, dy}); }
void InputQueue::key(double t, int glfwKey, bool down) {
    if (glfwKey < 0 || glfwKey >= kKeys) return;
    Event e{Kind::Key, t};
    e.code = glfwKey;
    e.down = down;
    events_.push_back(e);
}
void InputQueue::character(double t, unsigned codepoint) {
    if (codepoint == 0) return;
    Event e{Kind::Char, t};
    e.code = static_cast<int>(codepoint);
    events_.push_back(e);
}

bool InputQueue::keyDown(int glfwKey) const { return glfwKey >= 0 && glfwKey < kKeys && keys_[glfwKey]; }

void InputQueue::apply(ImGuiIO& io) {
    const bool typing = io.WantTextInput;  // from the previous frame
    bool mouseStopped = false, keysStopped = false;
    bool buttonChanged = false, nonPrintableChanged = false;
    bool buttonTouched[kButtons] = {};
    bool keyTouched[kKeys] = {};
    for (int b = 0; b < kButtons; ++b) clickCount_[b] = 0;
    auto modifier = [&] {
        return keys_[kLeftControl] || keys_[kRightControl] || keys_[kLeftAlt] || keys_[kRightAlt] || keys_[kLeftSuper] ||
               keys_[kRightSuper];
    };
    for (auto it = events_.begin(); it != events_.end();) {
        Event& e = *it;
        bool take = false;
        if (isMouse(e.kind)) {
            if (!mouseStopped) {
                switch (e.kind) {
                    case Kind::Move:
                    case Kind::Leave:
                        take = !buttonChanged;
                        if (take && e.kind == Kind::Move) mx_ = e.x, my_ = e.y;
                        if (take && e.kind == Kind::Leave) mx_ = my_ = -FLT_MAX;
                        break;
                    case Kind::Button:
                        take = !buttonTouched[e.code];
                        if (take) {
                            buttonTouched[e.code] = buttonChanged = true;
                            if (e.down != buttons_[e.code] && e.down) {
                                const double dt = e.t - lastPressT_[e.code];
                                const float dx = mx_ - lastPressX_[e.code], dy = my_ - lastPressY_[e.code];
                                const float maxd = io.MouseDoubleClickMaxDist;
                                if (dt >= 0 && dt < io.MouseDoubleClickTime && dx * dx + dy * dy < maxd * maxd) {
                                    clickCount_[e.code] = lastCount_[e.code] + 1;
                                } else {
                                    clickCount_[e.code] = 1;
                                }
                                lastCount_[e.code] = clickCount_[e.code];
                                lastPressT_[e.code] = e.t;
                                lastPressX_[e.code] = mx_;
                                lastPressY_[e.code] = my_;
                            }
                            buttons_[e.code] = e.down;
                        }
                        break;
                    case Kind::Scroll:
                        take = true;
                        io.MouseWheelH += e.x;
                        io.MouseWheel += e.y;
                        break;
                    default: break;
                }
                if (!take) mouseStopped = true;
            }
        } else if (!keysStopped) {
            if (e.kind == Kind::Key) {
                if (typing && printable(e.code) && !modifier()) {
                    keys_[e.code] = e.down;  // the text field takes the character event instead
                    take = true;
                } else if (!keyTouched[e.code]) {
                    take = keyTouched[e.code] = true;
                    if (!printable(e.code) && e.down != keys_[e.code]) nonPrintableChanged = true;
                    keys_[e.code] = e.down;
                }
            } else {
                take = !nonPrintableChanged;  // text typed after Enter/Escape/Backspace waits for that key
                if (take) io.AddInputCharacter(static_cast<unsigned>(e.code));
            }
            if (!take) keysStopped = true;
        }
        it = take ? events_.erase(it) : std::next(it);
        if (mouseStopped && keysStopped) break;
    }
    io.MousePos = ImVec2(mx_, my_);
    for (int b = 0; b < kButtons; ++b) io.MouseDown[b] = buttons_[b];
    for (int k = 0; k < kKeys && k < static_cast<int>(IM_ARRAYSIZE(io.KeysDown)); ++k) io.KeysDown[k] = keys_[k];
    io.KeyCtrl = keys_[kLeftControl] || keys_[kRightControl];
    io.KeyShift = keys_[kLeftShift] || keys_[kRightShift];
    io.KeyAlt = keys_[kLeftAlt] || keys_[kRightAlt];
    io.KeySuper = keys_[kLeftSuper] || keys_[kRightSuper];
}

void InputQueue::afterNewFrame(ImGuiIO& io) {
    for (int b = 0; b < kButtons; ++b) {
        if (!io.MouseClicked[b] || clickCount_[b] == 0) continue;
        io.MouseClickedCount[b] = static_cast<ImU16>(clickCount_[b]);
        io.MouseClickedLastCount[b] = static_cast<ImU16>(clickCount_[b]);
        io.MouseDoubleClicked[b] = clickCount_[b] == 2;
    }
}

}  // namespace mar::ui
