// Editor input that does not depend on the frame rate (issue 15): the headless harness runs at a
// simulated 3 fps (each frame advances the clock 1/3 s) and events are spread across frames the
// way a slow software-GL machine receives them.
#include <doctest/doctest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <imgui.h>

#include "editor_support.h"
#include "ui/editor_harness.h"
#include "ui/editor_input.h"

using namespace mar;
using namespace mar::ui;

TEST_CASE("input queue: a tap inside one frame becomes a press frame and a release frame") {
    ImGuiContext* ctx = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    InputQueue q;
    q.key(0.00, GLFW_KEY_ENTER, true);
    q.key(0.01, GLFW_KEY_ENTER, false);
    q.mouseMove(0.00, 10, 10);
    q.mouseButton(0.02, 0, true);
    q.mouseButton(0.03, 0, false);
    q.mouseMove(0.04, 50, 50);
    q.apply(io);
    CHECK(io.KeysDown[GLFW_KEY_ENTER]);
    CHECK(io.MouseDown[0]);
    CHECK(io.MousePos.x == 10);  // the move after the press waits: the click lands where it was made
    q.apply(io);
    CHECK_FALSE(io.KeysDown[GLFW_KEY_ENTER]);
    CHECK_FALSE(io.MouseDown[0]);
    CHECK(io.MousePos.x == 10);
    q.apply(io);
    CHECK(io.MousePos.x == 50);
    CHECK(q.empty());
    ImGui::DestroyContext(ctx);
}

TEST_CASE("editor input at 3 fps: double-click creates a clip, a tap of Enter commits, ctrl+z held undoes once") {
    test::TestEditor h(1280, 720);
    EditorState& st = h.state();
    st.ensureLane();
    h.frame();
    TimelineView& tv = h.timeline();
    const float x = tv.xAt(1.0), y = tv.laneCenterY(0);

    // Double-click: the first click arrives in one frame, the second (0.2 s later on the event
    // clock, inside ImGui's 0.3 s) in the next; at 3 fps the frames are 0.33 s apart.
    InputQueue& q = h.events();
    q.mouseMove(h.now(), x, y);
    h.frame();
    const double t0 = h.now();
    q.mouseButton(t0, 0, true);
    q.mouseButton(t0 + 0.05, 0, false);
    h.frame();
    q.mouseButton(t0 + 0.20, 0, true);
    q.mouseButton(t0 + 0.25, 0, false);
    h.flush();
    h.frame();
    REQUIRE(st.doc.clips.size() == 1);
    const ClipId id = st.doc.clips.front().id;
    CHECK(st.doc.clips.front().prompt.empty());

    // Typed text and an Enter tap shorter than a frame, all in one frame's worth of events.
    const double t1 = h.now();
    for (char c : std::string("jump")) q.character(t1, static_cast<unsigned char>(c));
    q.key(t1 + 0.01, GLFW_KEY_ENTER, true);
    q.key(t1 + 0.03, GLFW_KEY_ENTER, false);
    h.flush();
    REQUIRE(st.doc.clip(id));
    CHECK(st.doc.clip(id)->prompt == "jump");
    CHECK(tv.editingClip == kNoId);

    // ctrl+z held across three frames (1 s, past ImGui's key-repeat delay) undoes one step.
    const size_t undo = st.history.undoCount();
    REQUIRE(undo >= 2);
    h.keyEvent(GLFW_KEY_LEFT_CONTROL, true);
    h.keyEvent(GLFW_KEY_Z, true);
    h.frame(3);
    h.keyEvent(GLFW_KEY_Z, false);
    h.keyEvent(GLFW_KEY_LEFT_CONTROL, false);
    h.flush();
    CHECK(st.history.undoCount() == undo - 1);
    CHECK(st.doc.clip(id)->prompt.empty());
}

TEST_CASE("editor input at 3 fps: + Clip, N and the menu add a clip at the playhead; Escape on its empty prompt removes it") {
    test::TestEditor h(1280, 720);
    EditorState& st = h.state();
    h.frame();
    REQUIRE(h.clickWidget("timeline.add_clip"));
    h.frame();
    REQUIRE(st.doc.lanes.size() == 1);  // the first clip creates its lane
    REQUIRE(st.doc.clips.size() == 1);
    CHECK(st.doc.clips.front().start == doctest::Approx(0.0));
    CHECK(h.timeline().editingClip == st.doc.clips.front().id);
    h.key(GLFW_KEY_ESCAPE);
    CHECK(st.doc.clips.empty());
    CHECK(h.timeline().editingClip == kNoId);

    // N at the playhead; the clip's prompt is typed and kept.
    h.key(GLFW_KEY_N);
    h.frame();
    REQUIRE(st.doc.clips.size() == 1);
    h.type("wave");
    h.key(GLFW_KEY_ENTER);
    CHECK(st.doc.clips.front().prompt == "wave");
    // N again with the playhead inside that clip: the new one starts at its end, never under it.
    st.playhead = 1.0;
    h.key(GLFW_KEY_N);
    h.frame();
    REQUIRE(st.doc.clips.size() == 2);
    CHECK(st.doc.clips.back().start == doctest::Approx(st.doc.clips.front().end()));
    h.key(GLFW_KEY_ESCAPE);
    CHECK(st.doc.clips.size() == 1);
}
