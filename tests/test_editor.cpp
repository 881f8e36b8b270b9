// Headless editor tests: the real frame loop driven by synthetic input (ui/editor_harness.h), checked
// on the document state and on pixels. Each writes a screenshot into test::outputDir().
#include <doctest/doctest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>
#include <string>

#include "core/body/mannequin.h"
#include "core/io/motion_file.h"
#include "core/format/npz.h"
#include "core/timeline/project_json.h"
#include "editor_support.h"
#include "support.h"
#include "ui/editor_harness.h"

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

    test::TestEditor h(960, 600, 60.0);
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
    test::TestEditor h(1280, 720, 60.0);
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
    test::TestEditor h(1280, 720, 60.0);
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
    test::TestEditor h(1280, 720, 60.0);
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
    test::TestEditor h(1280, 720, 60.0);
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

// ---- File menu, overlays, input (issue: recent/import/export, source vs edit, focus, DPI) ----

namespace {

size_t countPixels(const render::Image& img, bool (*pred)(const uint8_t*)) {
    size_t n = 0;
    for (size_t i = 0; i + 3 < img.rgba.size(); i += 4) n += pred(&img.rgba[i]);
    return n;
}
bool reddish(const uint8_t* p) { return p[0] > 120 && p[0] > p[1] + 50 && p[0] > p[2] + 50; }
bool orange(const uint8_t* p) { return p[0] > 200 && p[1] > 70 && p[1] < 170 && p[2] < 60; }
size_t differingPixels(const render::Image& a, const render::Image& b) {
    if (a.width != b.width || a.height != b.height) return static_cast<size_t>(-1);
    size_t n = 0;
    for (size_t i = 0; i + 3 < a.rgba.size(); i += 4)
        n += std::abs(a.rgba[i] - b.rgba[i]) + std::abs(a.rgba[i + 1] - b.rgba[i + 1]) + std::abs(a.rgba[i + 2] - b.rgba[i + 2]) > 30;
    return n;
}

std::string readText(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// One lane, one clip, composed.
ClipId composedClip(EditorHarness& h, const char* prompt, double start = 0.0, double dur = 3.0) {
    EditorState& st = h.state();
    LaneId lane = st.ensureLane();
    auto cmd = std::make_unique<timeline::AddClip>(lane, start, dur, prompt);
    auto* raw = cmd.get();
    if (!st.execute(std::move(cmd))) return kNoId;
    if (!h.waitForComposition()) return kNoId;
    return raw->createdId();
}

// A minimal SMPL-format model built from the mannequin (the editor only needs a valid file).
bool writeMannequinAsSmpl(const std::filesystem::path& path) {
    BodyMesh b = buildMannequin();
    const size_t V = b.positions.size();
    std::vector<float> vt, w(V * kNumJoints, 0.0f), jr(static_cast<size_t>(kNumJoints) * V, 0.0f);
    for (size_t v = 0; v < V; ++v) {
        vt.insert(vt.end(), {b.positions[v].x, b.positions[v].y - 0.95f, b.positions[v].z});
        for (int k = 0; k < 4; ++k) w[v * kNumJoints + b.joints[v][static_cast<size_t>(k)]] += b.weights[v][k];
    }
    auto rest = b.skeleton.restPositions();
    for (int j = 0; j < kNumJoints; ++j) {
        size_t best = 0;
        float bd = 1e9f;
        for (size_t v = 0; v < V; ++v) {
            float d = glm::length(b.positions[v] - rest[static_cast<size_t>(j)]);
            if (d < bd) bd = d, best = v;
        }
        jr[static_cast<size_t>(j) * V + best] = 1.0f;
    }
    std::vector<int32_t> f(b.indices.begin(), b.indices.end());
    std::vector<int64_t> kin;
    for (int j = 0; j < kNumJoints; ++j) kin.push_back(jointParent(j));
    for (int j = 0; j < kNumJoints; ++j) kin.push_back(j);
    NpzArchive a;
    a["v_template"] = NpyArray::fromFloats({V, 3}, vt);
    a["f"] = NpyArray::fromInt32({f.size() / 3, 3}, f);
    a["weights"] = NpyArray::fromFloats({V, static_cast<size_t>(kNumJoints)}, w);
    a["J_regressor"] = NpyArray::fromFloats({static_cast<size_t>(kNumJoints), V}, jr);
    a["kintree_table"] = NpyArray::fromInt64({2, static_cast<size_t>(kNumJoints)}, kin);
    return static_cast<bool>(writeNpz(path, a, false));
}

}  // namespace

TEST_CASE("editor files: recent list, missing entries, bad imports and exports") {
    EditorOptions opt;
    opt.stateDir = test::outputDir() / "editor_recent_state";
    opt.autosave = false;
    std::error_code ec;
    std::filesystem::remove_all(opt.stateDir, ec);
    auto dir = test::outputDir() / "editor_recent";
    std::filesystem::create_directories(dir, ec);
    {
        EditorState st(opt);
        CHECK(st.recent.empty());
        CHECK_FALSE(st.openRecent(0));  // out of range
        st.ensureLane();
        for (int i = 0; i < 10; ++i) REQUIRE(st.save(dir / ("p" + std::to_string(i) + ".json")));
        REQUIRE(st.recent.size() == EditorState::kMaxRecent);
        CHECK(st.recent.front().filename() == "p9.json");
        REQUIRE(st.open(dir / "p3.json"));  // re-opened: moves to the top, no duplicate
        CHECK(st.recent.front().filename() == "p3.json");
        CHECK(std::count(st.recent.begin(), st.recent.end(), st.recent.front()) == 1);
        // Exports refuse without a composition and with unknown formats, with a message.
        CHECK_FALSE(st.exportMotion(dir / "m.json"));
        CHECK(st.messages.back().level == Message::Level::Error);
        CHECK_FALSE(st.importStmcAdd(dir / "missing.txt"));
        CHECK(st.messages.back().level == Message::Level::Error);
    }
    std::filesystem::remove(dir / "p9.json", ec);
    {
        EditorState st(opt);  // the list persisted
        REQUIRE(st.recent.size() == EditorState::kMaxRecent);
        CHECK(st.recent.front().filename() == "p3.json");
        size_t at = std::find_if(st.recent.begin(), st.recent.end(), [](auto& p) { return p.filename() == "p9.json"; }) - st.recent.begin();
        REQUIRE(at < st.recent.size());
        CHECK_FALSE(st.openRecent(at));  // missing: skipped with a message and dropped
        CHECK(st.messages.back().level == Message::Level::Warning);
        CHECK(st.recent.size() == EditorState::kMaxRecent - 1);
        REQUIRE(st.openRecent(0));
        CHECK(st.projectPath.filename() == "p3.json");
    }
    test::TestEditor h(640, 400, 60.0);
    // A broken SMPL file: an error message, the mannequin stays.
    size_t verts = h.app().bodyVertexCount();
    {
        std::ofstream(dir / "bad_smpl.npz") << "not a zip";
    }
    CHECK_FALSE(h.app().importSmpl(dir / "bad_smpl.npz"));
    CHECK(h.state().messages.back().level == Message::Level::Error);
    CHECK(h.app().bodyVertexCount() == verts);
    CHECK_FALSE(h.app().exportPngSequence(dir / "seq", 64, 64));  // nothing composed
    CHECK_FALSE(h.app().exportContactSheet(dir / "sheet.png", 64, 64));
    h.frame(2);
}

TEST_CASE("editor files: STMC import adds lanes as one undo step; exports of timeline and clip") {
    test::TestEditor h(960, 600, 60.0);
    EditorState& st = h.state();
    ClipId a = composedClip(h, "walk forward", 0.0, 2.0);
    REQUIRE(a != kNoId);
    ClipId b = composedClip(h, "wave with the right hand", 2.0, 1.5);
    REQUIRE(b != kNoId);
    auto dir = test::outputDir() / "editor_exports";
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::create_directories(dir, ec);

    // Every motion format: written, or a visible error; never a crash.
    const int total = st.composition()->motion.numFrames();
    for (const char* ext : {"json", "bvh", "glb", "fbx", "npz", "xyz"}) {
        auto p = dir / (std::string("timeline.") + ext);
        size_t msgs = st.messages.size();
        bool ok = st.exportMotion(p);
        REQUIRE(st.messages.size() == msgs + 1);
        if (ok) {
            CHECK(std::filesystem::file_size(p) > 100);
            CHECK(st.messages.back().level == Message::Level::Info);
        } else {
            CHECK(st.messages.back().level == Message::Level::Error);
            MESSAGE("export ." << std::string(ext) << ": " << st.messages.back().text);
        }
        if (std::string(ext) == "xyz") CHECK_FALSE(ok);
        if (std::string(ext) == "json" || std::string(ext) == "bvh") CHECK(ok);
    }
    // The selected clip only: its span of the composition.
    Motion whole = st.exportedMotion();
    Motion part = st.exportedMotion(b);
    CHECK(whole.numFrames() == total);
    CHECK(part.numFrames() == 45);
    CHECK(part.frames.front().root == whole.frames[60].root);
    REQUIRE(st.exportMotion(dir / "clip.json", b));
    auto back = readMotionFile(dir / "clip.json");
    REQUIRE(back);
    CHECK(back->numFrames() == 45);

    // STMC text out, then in again as added lanes: one undo step takes all of it back.
    REQUIRE(st.exportStmcText(dir / "timeline.txt"));
    CHECK(readText(dir / "timeline.txt").find("walk forward") != std::string::npos);
    {
        std::ofstream out(dir / "two.txt");
        out << "jump # 0 # 2 # legs\nraise both arms # 1 # 3 # left arm # right arm\n";
    }
    const size_t lanes = st.doc.lanes.size(), clips = st.doc.clips.size(), undo = st.history.undoCount();
    REQUIRE(st.importStmcAdd(dir / "two.txt"));
    CHECK(st.doc.lanes.size() == lanes + 2);  // overlapping intervals: two lanes
    CHECK(st.doc.clips.size() == clips + 2);
    CHECK(st.history.undoCount() == undo + 1);
    CHECK(st.doc.clip(a));  // kept
    st.undo();
    CHECK(st.doc.lanes.size() == lanes);
    CHECK(st.doc.clips.size() == clips);
    // Replace: the STMC file becomes the project.
    REQUIRE(st.open(dir / "two.txt"));
    CHECK(st.doc.clips.size() == 2);

    // PNG frame at a chosen size, a sequence of one clip, a contact sheet.
    REQUIRE(h.waitForComposition());
    REQUIRE(h.app().exportPngFrame(dir / "frame.png", 320, 200));
    auto img = render::readPng(dir / "frame.png");
    REQUIRE(img);
    CHECK(img->width == 320);
    CHECK(img->height == 200);
    CHECK(pixelStdDev(*img) > 5.0);
    ClipId first = st.doc.clips.front().id;
    REQUIRE(h.app().exportPngSequence(dir / "seq", 96, 64, first));
    size_t files = 0;
    for (auto& e : std::filesystem::directory_iterator(dir / "seq")) files += e.path().extension() == ".png";
    CHECK(static_cast<double>(files) == doctest::Approx(st.doc.clip(first)->duration * 30.0).epsilon(0.05));
    REQUIRE(h.app().exportContactSheet(test::outputDir() / "editor_contact_sheet.png", 240, 180, 8));
    auto sheet = render::readPng(test::outputDir() / "editor_contact_sheet.png");
    REQUIRE(sheet);
    CHECK(sheet->width == 4 * 240);
    CHECK(sheet->height == 2 * 180);

    // The File menu lists Recent, Import and Export.
    h.click(22, 9);
    h.moveMouse(40, 140);  // "Export"
    h.frame(3);
    CHECK(h.screenshot(shot("editor_file_menu.png")));
    h.key(GLFW_KEY_ESCAPE);
}

TEST_CASE("editor: SMPL body import replaces the drawn body") {
    test::TestEditor h(800, 500, 60.0);
    auto path = test::outputDir() / "editor_mannequin_smpl.npz";
    REQUIRE(writeMannequinAsSmpl(path));
    REQUIRE(composedClip(h, "walk forward", 0.0, 2.0) != kNoId);
    bool ok = h.app().importSmpl(path);
    REQUIRE_MESSAGE(ok, h.state().messages.back().text);
    CHECK(h.state().messages.back().text.find("SMPL") != std::string::npos);
    h.state().playhead = 1.0;
    h.frame(2);
    CHECK(pixelStdDev(h.capture()) > 10.0);
    CHECK(h.screenshot(shot("editor_smpl_body.png")));
}

TEST_CASE("editor overlays: source vs edit, ghosts, trajectories, contacts, part colours draw") {
    test::TestEditor h(1280, 720, 60.0);
    EditorState& st = h.state();
    ClipId id = composedClip(h, "walk forward", 0.0, 3.0);
    REQUIRE(id != kNoId);
    st.select(id, false);
    st.playhead = 1.5;
    h.frame(2);
    // "Compare with parent" is disabled without an edit.
    REQUIRE(h.clickWidget("versions.compare"));
    CHECK(st.compareClip == kNoId);
    REQUIRE(st.execute(std::make_unique<timeline::AddVersion>(id, "faster", 1.0f)));
    REQUIRE(h.waitForComposition());
    auto only = [&](bool ViewToggles::*flag) {
        st.view = ViewToggles{};
        st.view.ghosts = st.view.trajectories = st.view.contacts = st.view.partColors = false;
        st.view.follow = false;
        if (flag) st.view.*flag = true;
    };
    // Look at a frame with a foot down (near 1.5 s): the contacts toggle marks planted feet,
    // and a frame with both feet in swing would have none to draw.
    {
        const timeline::Composition* c = st.composition();
        REQUIRE(c != nullptr);
        const Motion& m = c->motion;
        REQUIRE(m.hasContacts());
        int best = -1;
        for (int f = 0; f < m.numFrames(); ++f)
            if ((m.contacts[f][0] || m.contacts[f][1]) && (best < 0 || std::abs(f - 45) < std::abs(best - 45))) best = f;
        REQUIRE(best >= 0);
        st.playhead = best / static_cast<double>(m.fps);
        h.frame(2);
    }
    only(nullptr);
    st.frameRequest = true;
    render::Image base = h.app().renderViewportImage(640, 360);
    // Source vs edit through the version panel's toggle.
    h.frame();
    REQUIRE(h.clickWidget("versions.compare"));
    CHECK(st.compareClip == id);
    for (int i = 0; i < 3000 && !st.compareReady(); ++i) {
        h.frame();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    REQUIRE(st.compareReady());
    render::Image cmp = h.app().renderViewportImage(640, 360);
    CHECK(countPixels(cmp, reddish) > countPixels(base, reddish) + 300);
    h.frame(2);
    CHECK(h.screenshot(shot("editor_source_vs_edit.png")));
    REQUIRE(h.clickWidget("versions.compare"));
    CHECK(st.compareClip == kNoId);

    // Each toggle alone draws something the plain view does not have.
    for (auto flag : {&ViewToggles::ghosts, &ViewToggles::trajectories, &ViewToggles::contacts, &ViewToggles::partColors}) {
        only(flag);
        render::Image img = h.app().renderViewportImage(640, 360);
        const std::string name = flag == &ViewToggles::ghosts         ? "ghosts"
                                 : flag == &ViewToggles::trajectories ? "trajectories"
                                 : flag == &ViewToggles::contacts     ? "contacts"
                                                                      : "part colours";
        INFO("toggle " << name);
        CHECK(differingPixels(img, base) > 200);
    }
    only(&ViewToggles::trajectories);
    render::Image traj = h.app().renderViewportImage(640, 360);
    CHECK(countPixels(traj, orange) > countPixels(base, orange) + 200);  // the root path
    CHECK(render::writePng(test::outputDir() / "editor_trajectories.png", traj));
    st.view = ViewToggles{};
    st.view.ghosts = true;
    h.frame(2);
    CHECK(h.screenshot(shot("editor_overlays.png")));
}

TEST_CASE("editor input: characters typed as the inline editor opens are kept; content scale") {
    test::TestEditor h(1280, 720, 60.0);
    EditorState& st = h.state();
    st.ensureLane();
    h.frame();
    TimelineView& tv = h.timeline();
    // Double-click and type within the same frames (no settling frame before typing).
    h.moveMouse(tv.xAt(1.0), tv.laneCenterY(0));
    for (int i = 0; i < 2; ++i) h.click(tv.xAt(1.0), tv.laneCenterY(0));
    REQUIRE(st.doc.clips.size() == 1);
    REQUIRE(tv.editingClip != kNoId);
    h.type("ju");
    h.type("mp");
    h.key(GLFW_KEY_ENTER);
    CHECK(st.doc.clips[0].prompt == "jump");

    // A content-scale change rebuilds the fonts and sizes.
    ImGui::SetCurrentContext(h.app().imgui());
    const float before = ImGui::GetFontSize();
    const float laneH = tv.laneHeight;
    h.app().setContentScale(2.0f);
    CHECK(tv.laneHeight == doctest::Approx(laneH * 2.0f));
    h.frame(2);
    ImGui::SetCurrentContext(h.app().imgui());
    CHECK(h.app().contentScale() == doctest::Approx(2.0f));
    CHECK(ImGui::GetFontSize() == doctest::Approx(before * 2.0f));
    h.app().setContentScale(100.0f);  // out of range: ignored
    CHECK(h.app().contentScale() == doctest::Approx(2.0f));
    CHECK(pixelStdDev(h.capture()) > 10.0);
    CHECK(h.screenshot(shot("editor_scale2.png")));
}
