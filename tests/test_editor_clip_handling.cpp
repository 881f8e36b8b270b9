// Clips like an NLA editor (issue 15): a prompt change starts a new version, new clips take the
// prompt's natural duration, alt-drag time-scales, blend handles on the clip ends; and a layout
// with splitters that keeps lanes and transport usable at 640x400. UI gestures at 3 fps.
#include <doctest/doctest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <filesystem>

#include "core/timeline/project_json.h"
#include "editor_support.h"
#include "support.h"
#include "ui/editor_harness.h"

using namespace mar;
using namespace mar::ui;

TEST_CASE("prompt change: a new version whose edits start over; switching back restores the old prompt") {
    timeline::Document d;
    timeline::History hist(d);
    LaneId lane = timeline::addLane(d, "Body").id;
    const ClipId c = timeline::addClip(d, lane, 0.0, 3.0, "").id;
    REQUIRE(hist.execute(std::make_unique<timeline::ChangePrompt>(c, "walk forward")));
    CHECK(d.clip(c)->versions.size() == 1);  // the first prompt of an empty clip is just set
    REQUIRE(hist.execute(std::make_unique<timeline::AddVersion>(c, "faster")));
    const VersionId edited = d.clip(c)->currentVersion;
    auto cmd = std::make_unique<timeline::ChangePrompt>(c, "jump");
    auto* raw = cmd.get();
    REQUIRE(hist.execute(std::move(cmd)));
    const timeline::Clip* k = d.clip(c);
    REQUIRE(k->versions.size() == 3);
    CHECK(k->prompt == "jump");
    CHECK(k->currentVersion == raw->createdId());
    CHECK(k->current()->parent == edited);  // history: it came after the edit
    CHECK(k->current()->prompt == "jump");
    CHECK(k->versions.front().prompt == "walk forward");
    CHECK(timeline::validate(d).empty());
    // The composer does not apply "faster" to "jump": it composes like a fresh "jump" clip.
    timeline::Document fresh;
    LaneId fl = timeline::addLane(fresh, "Body").id;
    timeline::addClip(fresh, fl, 0.0, 3.0, "jump");
    timeline::Composer comp;
    const Motion a = comp.compose(d).motion, b = comp.compose(fresh).motion;
    REQUIRE(a.numFrames() == b.numFrames());
    float worst = 0;
    for (int f = 0; f < a.numFrames(); ++f) worst = std::max(worst, glm::length(a.frames[f].root - b.frames[f].root));
    CHECK(worst < 1e-4f);
    // Switching back to the edit brings "walk forward" back; undo returns to "jump".
    REQUIRE(hist.execute(std::make_unique<timeline::SetCurrentVersion>(c, edited)));
    CHECK(d.clip(c)->prompt == "walk forward");
    hist.undo();
    CHECK(d.clip(c)->prompt == "jump");
    hist.undo();
    CHECK(d.clip(c)->versions.size() == 2);
    CHECK(d.clip(c)->prompt == "walk forward");
    CHECK(d.clip(c)->versions.front().prompt.empty());
    hist.redo();
    // Saved and loaded with its prompts.
    const auto path = test::outputDir() / "reprompt.json";
    REQUIRE(timeline::saveProject(d, path));
    auto back = timeline::loadProject(path);
    REQUIRE(back);
    CHECK(*back == d);
}

TEST_CASE("deleting a re-prompt version: its children keep the prompt they were made with") {
    timeline::Document d;
    timeline::History hist(d);
    LaneId lane = timeline::addLane(d, "Body").id;
    const ClipId c = timeline::addClip(d, lane, 0.0, 3.0, "walk forward").id;
    REQUIRE(hist.execute(std::make_unique<timeline::AddVersion>(c, "faster")));
    REQUIRE(hist.execute(std::make_unique<timeline::ChangePrompt>(c, "jump")));
    const VersionId reprompt = d.clip(c)->currentVersion;
    REQUIRE(hist.execute(std::make_unique<timeline::AddVersion>(c, "higher")));
    const VersionId child = d.clip(c)->currentVersion;
    const timeline::Document before = d;
    REQUIRE(d.clip(c)->promptOf(child) == "jump");
    REQUIRE(hist.execute(std::make_unique<timeline::DeleteVersion>(c, reprompt)));
    CHECK(d.clip(c)->version(child)->parent != reprompt);
    CHECK(d.clip(c)->promptOf(child) == "jump");  // not "walk forward" with "faster" under it
    CHECK(timeline::validate(d).empty());
    // It composes as "jump" then "higher", as before the deletion.
    timeline::Document fresh;
    LaneId fl = timeline::addLane(fresh, "Body").id;
    const ClipId fc = timeline::addClip(fresh, fl, 0.0, 3.0, "jump").id;
    timeline::History fh(fresh);
    REQUIRE(fh.execute(std::make_unique<timeline::AddVersion>(fc, "higher")));
    timeline::Composer comp;
    const Motion a = comp.compose(d).motion, b = comp.compose(fresh).motion;
    REQUIRE(a.numFrames() == b.numFrames());
    float worst = 0;
    for (int f = 0; f < a.numFrames(); ++f) worst = std::max(worst, glm::length(a.frames[f].root - b.frames[f].root));
    CHECK(worst < 1e-4f);
    hist.undo();
    CHECK(d == before);
}

TEST_CASE("new clips take the prompt's natural duration, up to the next clip") {
    test::TestEditor h(1280, 720);
    EditorState& st = h.state();
    const double natural = timeline::naturalDuration("walk forward then sit down");
    CHECK(natural > 3.5);  // more than the old fixed 3 s
    CHECK(timeline::naturalDuration("jump") < natural);
    h.key(GLFW_KEY_N);
    h.frame();
    h.type("walk forward then sit down");
    h.key(GLFW_KEY_ENTER);
    REQUIRE(st.doc.clips.size() == 1);
    CHECK(st.doc.clips[0].duration == doctest::Approx(natural));
    CHECK(st.doc.clips[0].versions.size() == 1);
    st.undo();  // prompt and duration are one step
    CHECK(st.doc.clips[0].prompt.empty());
    CHECK(st.doc.clips[0].duration == doctest::Approx(3.0));
    st.redo();
    // A clip in front of the next one is cut at that clip's start.
    LaneId lane = st.doc.clips[0].lane;
    st.execute(std::make_unique<timeline::AddClip>(lane, natural + 1.0, 2.0, "jump"));
    st.playhead = natural;
    h.key(GLFW_KEY_N);
    h.frame();
    h.type("walk forward then sit down");
    h.key(GLFW_KEY_ENTER);
    REQUIRE(st.doc.clips.size() == 3);
    CHECK(st.doc.clips[2].duration == doctest::Approx(1.0));
}

TEST_CASE("resizing keeps the speed; alt-drag time-scales; blend handles drag at 3 fps") {
    test::TestEditor h(1280, 720);
    EditorState& st = h.state();
    LaneId lane = st.ensureLane();
    st.execute(std::make_unique<timeline::AddClip>(lane, 0.0, 2.0, "wave"));
    const ClipId id = st.doc.clips[0].id;
    st.select(id, false);
    h.frame(2);
    TimelineView& tv = h.timeline();
    const float y = tv.laneCenterY(0) + 8;
    // A plain drag of the end edge: longer, same speed.
    h.drag(tv.xAt(2.0) - 2, y, tv.xAt(3.0) - 2, y, 6);
    CHECK(st.doc.clip(id)->duration == doctest::Approx(3.0).epsilon(0.02));
    CHECK(st.doc.clip(id)->speed == doctest::Approx(1.0));
    // Alt-drag back to 1.5 s: the content is time-scaled (speed x2), one undo step.
    const size_t undo = st.history.undoCount();
    h.keyEvent(GLFW_KEY_LEFT_ALT, true);
    h.drag(tv.xAt(3.0) - 2, y, tv.xAt(1.5) - 2, y, 6);
    h.keyEvent(GLFW_KEY_LEFT_ALT, false);
    h.flush();
    const double d = st.doc.clip(id)->duration;
    CHECK(d == doctest::Approx(1.5).epsilon(0.03));
    CHECK(st.doc.clip(id)->speed == doctest::Approx(3.0 / d).epsilon(0.01));
    CHECK(st.history.undoCount() == undo + 1);
    st.undo();
    CHECK(st.doc.clip(id)->speed == doctest::Approx(1.0));
    CHECK(st.doc.clip(id)->duration == doctest::Approx(3.0).epsilon(0.02));

    // Blend handles: knobs on the top edge, dragged there; the inspector values follow.
    h.frame();
    auto& w = tv.widgets;
    const std::string in = "clip." + std::to_string(id) + ".blend_in", out = "clip." + std::to_string(id) + ".blend_out";
    REQUIRE(w.count(in) == 1);
    REQUIRE(w.count(out) == 1);
    auto ki = w[in];
    const float kx = ki[0] + ki[2] * 0.5f, ky = ki[1] + ki[3] * 0.5f;
    h.drag(kx, ky, tv.xAt(1.0), ky, 6);
    CHECK(st.doc.clip(id)->transitionIn == doctest::Approx(1.0).epsilon(0.05));
    CHECK(st.doc.clip(id)->duration == doctest::Approx(3.0).epsilon(0.02));  // not a resize
    auto ko = w[out];
    const float ox = ko[0] + ko[2] * 0.5f, oy = ko[1] + ko[3] * 0.5f;
    h.drag(ox, oy, tv.xAt(st.doc.clip(id)->end() - 1.25), oy, 6);
    CHECK(st.doc.clip(id)->blendOverlap == doctest::Approx(1.25).epsilon(0.05));
    CHECK(st.doc.clip(id)->start == doctest::Approx(0.0));
}

TEST_CASE("layout at 640x400: three lanes and the transport fit; the splitters resize the panels") {
    test::TestEditor h(640, 400);
    timeline::Document d;
    for (const char* n : {"Body", "Arms", "Head"}) timeline::addLane(d, n);
    timeline::addClip(d, d.lanes[0].id, 0.0, 2.0, "walk forward");
    h.load(std::move(d));
    TimelineView& tv = h.timeline();
    auto& w = tv.widgets;
    CHECK(tv.laneCenterY(2) + tv.laneHeight * 0.5f <= tv.tracksY + tv.tracksH + 1.0f);  // the third lane is whole
    REQUIRE(w.count("transport.play") == 1);
    auto play = w["transport.play"];
    CHECK(play[1] + play[3] <= tv.tracksY - tv.rulerHeight);  // above the timeline
    CHECK(h.app().viewportH > 60);
    CHECK(h.app().viewportW > 250);

    REQUIRE(w.count("split.timeline") == 1);
    auto sp = w["split.timeline"];
    const float before = tv.tracksH;
    h.drag(sp[0] + 300, sp[1] + sp[3] * 0.5f, sp[0] + 300, sp[1] + sp[3] * 0.5f + 40, 4);  // down: a shorter timeline
    h.frame();
    CHECK(tv.tracksH < before - 30);
    CHECK(tv.tracksH > 0);
    // Dragged to the top: clamped, the 3D view and the transport stay.
    sp = w["split.timeline"];
    h.drag(sp[0] + 300, sp[1] + sp[3] * 0.5f, sp[0] + 300, 2, 4);
    h.frame();
    REQUIRE(w.count("transport.play") == 1);
    play = w["transport.play"];
    CHECK(play[1] > 20);
    CHECK(play[1] + play[3] < tv.tracksY);
    CHECK(h.app().viewportH > 40);
    // The side splitter: a wider inspector, a narrower 3D view.
    REQUIRE(w.count("split.side") == 1);
    auto ss = w["split.side"];
    const float vw = h.app().viewportW;
    h.drag(ss[0] + ss[2] * 0.5f, ss[1] + 40, ss[0] + ss[2] * 0.5f - 60, ss[1] + 40, 4);
    h.frame();
    CHECK(h.app().viewportW < vw - 40);
}

TEST_CASE("hold before the start: the inspector sets it at 3 fps, undoable; the walk joins without a pop") {
    test::TestEditor h(1280, 720);
    EditorState& st = h.state();
    timeline::Document d;  // a sit on the second lane, then after a gap a walk on the first
    LaneId body = timeline::addLane(d, "Body").id;
    LaneId arms = timeline::addLane(d, "Arms").id;
    timeline::addClip(d, arms, 0.0, 2.0, "sit down");
    const ClipId walk = timeline::addClip(d, body, 2.5, 3.5, "walk forward").id;
    h.load(std::move(d), walk);
    h.scroll(1000, 200, -40.0f);  // the inspector's last rows
    h.frame(2);
    REQUIRE(h.clickWidget("inspector.extend_before.none"));
    CHECK(st.doc.clip(walk)->extendBefore == timeline::ExtendBefore::None);
    CHECK(st.history.undoLabel() == "Set hold before start");
    auto largest = test::largestJointStep;
    REQUIRE(h.waitForComposition());
    const int start = 75, leg = static_cast<int>(Part::LeftLeg);
    REQUIRE(st.composition()->motion.numFrames() >= 180);
    CHECK(st.composition()->owner[start - 10][leg] == kNoId);  // none: the old behaviour
    const float atStartNone = largest(st.composition()->motion, 55, start + 15);
    st.undo();  // back to auto: hold, as the walk's lane has nothing before it
    CHECK(st.doc.clip(walk)->extendBefore == timeline::ExtendBefore::Auto);
    REQUIRE(h.waitForComposition());
    const Motion& m = st.composition()->motion;
    REQUIRE(m.numFrames() >= 180);
    CHECK(st.composition()->owner[start - 10][leg] == walk);
    const float own = largest(m, start + 15, 178), atStart = largest(m, 55, start + 15);
    MESSAGE("walk's own largest one-frame move " << own << " m; from the sit's end through its start: held " << atStart << " m, none "
                                                 << atStartNone << " m");
    CHECK(atStart < own);
    // Saved with the project.
    REQUIRE(h.clickWidget("inspector.extend_before.hold"));
    const auto path = test::outputDir() / "hold_first.json";
    REQUIRE(st.save(path));
    auto back = timeline::loadProject(path);
    REQUIRE(back);
    CHECK(back->clip(walk)->extendBefore == timeline::ExtendBefore::HoldFirst);
}
