// Headless editor tests: the real frame loop driven by synthetic input (ui/editor_app.h), checked
// on the document state and on pixels. Each writes a screenshot into test::outputDir().
#include <doctest/doctest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <string>

#include "core/timeline/project_json.h"
#include "support.h"
#include "ui/editor_app.h"

using namespace mar;
using namespace mar::ui;

namespace {

// Standard deviation of the luminance: a blank or uniform frame is ~0.
double pixelStdDev(const render::Image& img) {
    if (img.width == 0) return 0;
    double sum = 0, sum2 = 0;
    size_t n = static_cast<size_t>(img.width) * img.height;
    for (size_t i = 0; i < n; ++i) {
        double l = 0.3 * img.rgba[i * 4] + 0.59 * img.rgba[i * 4 + 1] + 0.11 * img.rgba[i * 4 + 2];
        sum += l;
        sum2 += l * l;
    }
    double m = sum / n;
    return std::sqrt(std::max(0.0, sum2 / n - m * m));
}

std::string shot(const char* name) { return (test::outputDir() / name).string(); }

// Creates a lane through the timeline's "+ Lane" button equivalent and a clip by double-click.
ClipId createClipByDoubleClick(EditorHarness& h, int laneIndex, double atSeconds, const std::string& prompt) {
    TimelineView& tv = h.timeline();
    size_t before = h.state().doc.clips.size();
    h.doubleClick(tv.xAt(atSeconds), tv.laneCenterY(laneIndex));
    if (h.state().doc.clips.size() != before + 1) return kNoId;
    ClipId id = h.state().doc.clips.back().id;
    h.type(prompt);
    h.key(GLFW_KEY_ENTER);
    return id;
}

}  // namespace

TEST_CASE("editor: invalid inputs are rejected or survived") {
    // Screenshot sizes out of range are refused with a non-zero exit.
    CHECK(runEditorScreenshot(test::outputDir() / "never.png", 10, 10) != 0);
    CHECK(runEditorScreenshot(test::outputDir() / "never.png", 100000, 720) != 0);
    // A project that does not exist: non-zero, nothing crashes.
    CHECK(runEditorScreenshot(test::outputDir() / "never.png", 320, 240, test::outputDir() / "does-not-exist.json") != 0);

    EditorHarness h(960, 600);
    REQUIRE_MESSAGE(h.status(), h.status().message());
    EditorState& st = h.state();
    // Opening a broken file keeps the document and reports the reason.
    st.replaceDocument(timeline::Document{}, {});
    timeline::addLane(st.doc, "kept");
    CHECK_FALSE(st.open(test::outputDir() / "does-not-exist.json"));
    CHECK(st.doc.lanes.size() == 1);
    REQUIRE_FALSE(st.messages.empty());
    CHECK(st.messages.back().level == Message::Level::Error);
    // Saving into a folder that does not exist fails visibly and keeps the document.
    CHECK_FALSE(st.save(test::outputDir() / "no-such-dir" / "x" / "p.json"));
    CHECK(st.messages.back().level == Message::Level::Error);
    CHECK(st.doc.lanes.size() == 1);
    // Exporting before anything is composed, importing garbage.
    CHECK_FALSE(st.importMotion(test::outputDir() / "missing.bvh"));
    h.frame(3);
}

TEST_CASE("editor: create a lane and a clip by double-click, type a prompt, it is generated") {
    EditorHarness h(1280, 720);
    REQUIRE_MESSAGE(h.status(), h.status().message());
    EditorState& st = h.state();
    CHECK(st.doc.lanes.empty());
    TimelineView& tv = h.timeline();
    REQUIRE(tv.tracksW > 0);
    REQUIRE(h.clickWidget("timeline.add_lane"));
    REQUIRE(st.doc.lanes.size() == 1);
    CHECK(st.history.canUndo());

    ClipId id = createClipByDoubleClick(h, 0, 1.0, "walk forward");
    REQUIRE(id != kNoId);
    const timeline::Clip* c = st.doc.clip(id);
    REQUIRE(c);
    CHECK(c->prompt == "walk forward");
    CHECK(c->start == doctest::Approx(1.0).epsilon(0.02));
    REQUIRE(h.waitForComposition());
    const timeline::ClipResult* r = st.composition()->result(id);
    REQUIRE(r);
    CHECK(r->ok);
    CHECK_FALSE(r->fallback);
    CHECK(st.composition()->motion.numFrames() > 60);
    // The walk moves the body forward: the pelvis travels.
    const Motion& m = st.composition()->motion;
    CHECK(glm::length(m.frames.back().root - m.frames.front().root) > 1.0f);

    st.playhead = 2.5;
    h.frame(2);
    render::Image img = h.capture();
    CHECK(pixelStdDev(img) > 10.0);
    CHECK(h.screenshot(shot("editor_clip_created.png")));
}

TEST_CASE("editor: drag a clip, undo and redo") {
    EditorHarness h(1280, 720);
    REQUIRE_MESSAGE(h.status(), h.status().message());
    EditorState& st = h.state();
    st.ensureLane();
    h.frame();
    ClipId id = createClipByDoubleClick(h, 0, 0.5, "wave with the right hand");
    REQUIRE(id != kNoId);
    REQUIRE(h.waitForComposition());
    TimelineView& tv = h.timeline();
    const double before = st.doc.clip(id)->start;
    const size_t undoSteps = st.history.undoCount();
    float y = tv.laneCenterY(0);
    float x0 = tv.xAt(before + 1.0);
    h.drag(x0, y, x0 + static_cast<float>(2.0 * tv.pixelsPerSecond), y, 12);
    const double after = st.doc.clip(id)->start;
    CHECK(after == doctest::Approx(before + 2.0).epsilon(0.03));
    // Snapped to frames.
    CHECK(std::fabs(after * 30.0 - std::round(after * 30.0)) < 1e-6);
    // The whole drag is one undo step.
    CHECK(st.history.undoCount() == undoSteps + 1);
    h.key(GLFW_KEY_Z, true);
    CHECK(st.doc.clip(id)->start == doctest::Approx(before));
    h.key(GLFW_KEY_Z, true, true);
    CHECK(st.doc.clip(id)->start == doctest::Approx(after));
    h.key(GLFW_KEY_Z, true);
    h.key(GLFW_KEY_Y, true);
    CHECK(st.doc.clip(id)->start == doctest::Approx(after));
    REQUIRE(h.waitForComposition());
    CHECK(h.screenshot(shot("editor_drag.png")));
}

TEST_CASE("editor: apply an edit and switch versions") {
    EditorHarness h(1280, 720);
    REQUIRE_MESSAGE(h.status(), h.status().message());
    EditorState& st = h.state();
    st.ensureLane();
    h.frame();
    ClipId id = createClipByDoubleClick(h, 0, 0.0, "walk forward");
    REQUIRE(id != kNoId);
    st.select(id, false);
    h.frame(2);
    REQUIRE(h.clickWidget("edit.text"));
    h.frame();
    h.type("faster");
    h.key(GLFW_KEY_ENTER);
    bool typed = st.doc.clip(id)->versions.size() == 2;
    REQUIRE(typed);
    const timeline::Clip* c = st.doc.clip(id);
    CHECK(c->versions[1].editText == "faster");
    CHECK(c->versions[1].parent == c->versions[0].id);
    CHECK(c->currentVersion == c->versions[1].id);
    // Switch back to the root by clicking it in the version history (first row).
    h.frame();
    REQUIRE(h.clickWidget("versions.0"));
    CHECK(st.doc.clip(id)->currentVersion == st.doc.clip(id)->versions[0].id);
    CHECK(st.doc.clip(id)->versions.size() == 2);
    // Undo switches back to the edited version.
    h.key(GLFW_KEY_Z, true);
    CHECK(st.doc.clip(id)->currentVersion == st.doc.clip(id)->versions[1].id);
    REQUIRE(h.waitForComposition());
    CHECK(h.screenshot(shot("editor_versions.png")));
}

TEST_CASE("editor: save, reload and compare; long and odd prompts do not crash") {
    EditorHarness h(1280, 720);
    REQUIRE_MESSAGE(h.status(), h.status().message());
    EditorState& st = h.state();
    st.ensureLane();
    h.frame();
    ClipId a = createClipByDoubleClick(h, 0, 0.0, "walk forward then sit down");
    REQUIRE(a != kNoId);
    // 10,000 characters typed into the inline editor.
    std::string longPrompt;
    while (longPrompt.size() < 10000) longPrompt += "wave with the right hand ";
    longPrompt.resize(10000);
    ClipId b = createClipByDoubleClick(h, 0, 8.0, longPrompt);
    REQUIRE(b != kNoId);
    CHECK(st.doc.clip(b)->prompt.size() == 10000);
    // Control characters and Unicode set directly (typing filters control characters).
    CHECK(st.execute(timeline::setPrompt(b, std::string("jump\x01\x02\x1b[31m \xe2\x9c\x8b h\xc3\xa9llo\tsit\n\x7f", 26))));
    st.select(b, false);
    REQUIRE(h.waitForComposition());
    h.frame(3);
    CHECK(pixelStdDev(h.capture()) > 10.0);
    CHECK(h.screenshot(shot("editor_odd_prompts.png")));

    auto path = test::outputDir() / "editor_project.json";
    REQUIRE(st.save(path));
    CHECK_FALSE(st.dirty());
    timeline::Document saved = st.doc;
    st.newDocument();
    CHECK(st.doc.clips.empty());
    REQUIRE(st.open(path));
    CHECK(st.doc == saved);
    CHECK_FALSE(st.dirty());
}

TEST_CASE("editor: headless screenshot of the whole editor is not blank") {
    auto out = test::outputDir() / "editor_screenshot.png";
    REQUIRE(runEditorScreenshot(out, 1280, 720) == 0);
    auto img = render::readPng(out);
    REQUIRE(img);
    CHECK(img->width == 1280);
    CHECK(pixelStdDev(*img) > 10.0);
}

TEST_CASE("editor state: autosave, recovery and stale compositions") {
    EditorOptions opt;
    opt.stateDir = test::outputDir() / "editor_state";
    opt.autosaveInterval = 0.0;
    std::error_code ec;
    std::filesystem::remove_all(opt.stateDir, ec);
    {
        EditorState st(opt);
        CHECK_FALSE(st.recoveryAvailable());
        LaneId lane = st.ensureLane();
        REQUIRE(lane != kNoId);
        REQUIRE(st.execute(std::make_unique<timeline::AddClip>(lane, 0.0, 2.0, "jump")));
        CHECK(st.dirty());
        st.update(0.1);
        CHECK(std::filesystem::exists(st.autosavePath()));
        // A command that fails leaves the document and reports why.
        size_t clips = st.doc.clips.size();
        CHECK_FALSE(st.execute(std::make_unique<timeline::MoveClip>(st.doc.clips[0].id, -5.0)));
        CHECK(st.doc.clips.size() == clips);
        CHECK(st.messages.back().level == Message::Level::Error);
    }
    {
        EditorState st(opt);
        REQUIRE(st.recoveryAvailable());
        REQUIRE(st.recover());
        CHECK(st.doc.clips.size() == 1);
        CHECK(st.dirty());
        st.discardRecovery();
        CHECK_FALSE(st.recoveryAvailable());
    }
    {
        // Every edit bumps the revision; only the composition of the newest one is kept.
        EditorState st(EditorHarness::defaultOptions());
        LaneId lane = st.ensureLane();
        REQUIRE(st.execute(std::make_unique<timeline::AddClip>(lane, 0.0, 2.0, "walk forward")));
        st.update(0.0);
        REQUIRE(st.execute(timeline::setPrompt(st.doc.clips[0].id, "sit down")));
        for (int i = 0; i < 20000 && !st.upToDate(); ++i) {
            st.update(0.0);
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        REQUIRE(st.upToDate());
        CHECK(st.compositionRevision() == st.history.revision());
        // The result belongs to "sit down": the pelvis goes down by more than 0.2 m.
        const Motion& m = st.composition()->motion;
        CHECK(m.frames.front().root.y - m.frames.back().root.y > 0.2f);
    }
}
