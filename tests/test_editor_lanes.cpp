// Lanes and the timeline for animators (issue 15): distinct lane colours, lane lock, clip
// rename, a frame-number ruler, a playback range and markers; bake to keys; the compare ghost
// overlapping the body. UI gestures at a simulated 3 fps.
#include <doctest/doctest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <set>
#include <thread>

#include "core/body/mannequin.h"
#include "core/timeline/project_json.h"
#include "editor_support.h"
#include "support.h"
#include "ui/editor_harness.h"
#include "ui/viewport_scene.h"

using namespace mar;
using namespace mar::ui;

TEST_CASE("lanes: distinct colours; lock stops every change; rename, frames ruler, range and markers at 3 fps") {
    timeline::Document d0;
    std::set<uint32_t> colors;
    for (int i = 0; i < 6; ++i) colors.insert(timeline::addLane(d0, "L").color);
    CHECK(colors.size() == 6);
    timeline::History hist(d0);
    auto add = std::make_unique<timeline::AddLane>("L7");
    auto* raw = add.get();
    REQUIRE(hist.execute(std::move(add)));
    CHECK(colors.count(d0.lane(raw->createdId())->color) == 0);

    test::TestEditor h(1280, 720);
    EditorState& st = h.state();
    timeline::Document d;
    for (const char* n : {"Body", "Arms", "Head"}) timeline::addLane(d, n);
    const ClipId id = timeline::addClip(d, d.lanes[0].id, 0.0, 2.0, "walk forward").id;
    h.load(std::move(d), id);
    TimelineView& tv = h.timeline();

    // Lock lane 1: no move, no new clip, no delete, no prompt change.
    REQUIRE(h.clickWidget("lane.0.lock"));
    REQUIRE(st.doc.lanes[0].locked);
    const timeline::Document locked = st.doc;
    const float y = tv.laneCenterY(0);
    h.drag(tv.xAt(1.0), y, tv.xAt(2.0), y, 5);
    h.doubleClick(tv.xAt(4.0), y);
    st.select(id, false);
    h.key(GLFW_KEY_DELETE);
    st.playhead = 5.0;
    st.currentLane = st.doc.lanes[0].id;
    h.key(GLFW_KEY_N);
    commitPrompt(st, id, "jump");
    CHECK(st.doc == locked);
    CHECK(st.status.level == Message::Level::Warning);
    CHECK(st.status.text.find("locked") != std::string::npos);
    REQUIRE(h.clickWidget("lane.0.lock"));
    CHECK_FALSE(st.doc.lanes[0].locked);
    h.drag(tv.xAt(1.0), y, tv.xAt(2.0), y, 5);
    CHECK(st.doc.clip(id)->start == doctest::Approx(1.0).epsilon(0.05));

    // Rename in the inspector: the name shows in the clip's human name and is saved.
    st.select(id, false);
    h.frame();
    REQUIRE(h.clickWidget("inspector.name"));
    h.type("hero walk");
    h.key(GLFW_KEY_ENTER);
    h.frame();
    CHECK(st.doc.clip(id)->name == "hero walk");
    CHECK(clipName(st.doc, *st.doc.clip(id)).find("hero walk") != std::string::npos);

    // Frame-number ruler.
    CHECK_FALSE(tv.rulerFrames);
    REQUIRE(h.clickWidget("timeline.frames"));
    CHECK(tv.rulerFrames);

    // Playback range: I and O at the playhead; playing loops inside it.
    h.frame();  // the inspector field lets go of the keyboard
    st.selection.clear();
    st.playhead = 1.0;
    h.key(GLFW_KEY_I);
    st.playhead = 2.0;
    h.key(GLFW_KEY_O);
    CHECK(st.doc.rangeIn == doctest::Approx(1.0));
    CHECK(st.doc.rangeOut == doctest::Approx(2.0));
    st.playhead = 0.2;
    st.playing = true;
    for (int i = 0; i < 12; ++i) {
        h.frame();
        CHECK(st.playhead >= 1.0 - 1e-9);
        CHECK(st.playhead <= 2.0 + 1e-9);
    }
    st.playing = false;

    // Markers: M at the playhead, a click on the flag jumps there, undo removes it.
    st.playhead = 0.5;
    h.key(GLFW_KEY_M);
    REQUIRE(st.doc.markers.size() == 1);
    CHECK(st.doc.markers[0].time == doctest::Approx(0.5));
    h.frame();
    st.playhead = 2.5;
    REQUIRE(h.clickWidget("marker.0"));
    CHECK(st.playhead == doctest::Approx(0.5));
    // A double-click on the flag renames it; Enter commits (one undo step).
    h.frame(20);  // past the double-click time of the click above
    {
        auto r = tv.widgets.at("marker.0");
        h.doubleClick(r[0] + r[2] * 0.5f, r[1] + r[3] * 0.5f);
    }
    CHECK(tv.renamingMarker == 0);
    h.type("chorus");
    h.key(GLFW_KEY_ENTER);
    h.frame();
    REQUIRE(st.doc.markers.size() == 1);
    CHECK(st.doc.markers[0].name == "chorus");
    CHECK(tv.renamingMarker == -1);

    // Lock, name and markers survive a save.
    st.execute(std::make_unique<timeline::SetLaneFlag>(st.doc.lanes[1].id, timeline::LaneFlag::Lock, true));
    const auto path = test::outputDir() / "lanes_markers.json";
    REQUIRE(timeline::saveProject(st.doc, path));
    auto back = timeline::loadProject(path);
    REQUIRE(back);
    CHECK(*back == st.doc);
    CHECK(back->rangeIn == doctest::Approx(1.0));  // the playback range is saved with the project
    CHECK(back->rangeOut == doctest::Approx(2.0));
    CHECK(back->markers[0].name == "chorus");
    st.undo();  // lock
    st.undo();  // rename
    st.undo();  // add
    CHECK(st.doc.markers.empty());
    st.undo();  // out
    st.undo();  // in
    CHECK_FALSE(st.hasRange());
    // A project without "range" (older files) loads with no range.
    REQUIRE(timeline::saveProject(st.doc, path));
    auto old = timeline::loadProject(path);
    REQUIRE(old);
    CHECK(old->rangeIn < 0);
    CHECK(old->rangeOut < 0);
}

namespace {
bool settle(EditorState& st, bool compare) {
    for (int i = 0; i < 60000; ++i) {
        st.update(0.0);
        if (st.upToDate() && (!compare || st.compareReady())) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}
}  // namespace

TEST_CASE("compare with parent: the parent's ghost overlaps the body, not beside it") {
    EditorOptions o;
    o.autosave = false;
    EditorState st(o);
    LaneId lane = st.ensureLane();
    REQUIRE(st.execute(std::make_unique<timeline::AddClip>(lane, 0.0, 4.0, "walk forward")));
    const ClipId id = st.doc.clips[0].id;
    REQUIRE(st.execute(std::make_unique<timeline::AddVersion>(id, "faster", 1.0f)));
    st.compareClip = id;
    REQUIRE(settle(st, true));
    const BodyMesh mesh = buildMannequin();
    float worst = 0;
    for (double t : {1.0, 2.0, 3.0, 3.8}) {
        st.playhead = t;
        render::Scene s = buildScene(st, SceneInputs{&mesh, 1, nullptr});
        REQUIRE(s.bodies.size() == 2);
        vec3 a = s.bodies[0].joints[0], b = s.bodies[1].joints[0];
        worst = std::max(worst, std::hypot(a.x - b.x, a.z - b.z));
    }
    CHECK(worst < 0.01f);
}

TEST_CASE("bake to keys: the composed motion becomes the clip's source; edits and exports use it") {
    EditorOptions o;
    o.autosave = false;
    EditorState st(o);
    LaneId lane = st.ensureLane();
    REQUIRE(st.execute(std::make_unique<timeline::AddClip>(lane, 0.0, 2.0, "wave with the right hand")));
    const ClipId id = st.doc.clips[0].id;
    REQUIRE(st.execute(timeline::setSpeed(id, 1.5)));
    REQUIRE(st.execute(std::make_unique<timeline::AddVersion>(id, "higher", 1.0f)));
    REQUIRE(settle(st, false));
    const Motion before = st.exportedMotion(id);
    REQUIRE(before.numFrames() > 10);
    const size_t undo = st.history.undoCount();
    REQUIRE(bakeToKeys(st, id));
    CHECK(st.history.undoCount() == undo + 1);  // one step
    const timeline::Clip* c = st.doc.clip(id);
    REQUIRE(c->current()->source);
    CHECK(c->current()->parent != kNoId);  // history kept: the generated versions stay
    CHECK(c->speed == doctest::Approx(1.0));
    CHECK(c->partsOverride.has_value());
    CHECK(timeline::validate(st.doc).empty());
    REQUIRE(settle(st, false));
    const Motion after = st.exportedMotion(id);
    REQUIRE(after.numFrames() == before.numFrames());
    float worst = 0;
    for (int f = 0; f < after.numFrames(); ++f)
        for (int j = 0; j < kNumJoints; ++j)
            worst = std::max(worst, std::fabs(std::fabs(glm::dot(after.frames[f].rot[j], before.frames[f].rot[j])) - 1.0f));
    CHECK(worst < 1e-3f);  // the same motion, now as keys
    const timeline::Composition* comp = st.composition();
    REQUIRE(comp->result(id));
    CHECK(comp->result(id)->model.empty());  // "(imported)": no model made it
    // A text edit applies on top of the keys.
    REQUIRE(st.execute(std::make_unique<timeline::AddVersion>(id, "slower", 1.0f)));
    REQUIRE(settle(st, false));
    CHECK(st.exportedMotion(id).numFrames() == before.numFrames());
    st.undo();
    st.undo();
    CHECK_FALSE(st.doc.clip(id)->current()->source);
    CHECK(st.doc.clip(id)->speed == doctest::Approx(1.5));
}
