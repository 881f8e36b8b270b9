// Editor soak (issue 16): seeded random input through the headless harness (clicks, double-clicks,
// drags, scrolls, keys, typed text, menu picks, named widgets, undo/redo bursts, loads of corrupt
// project/STMC/BVH files). After every burst the document validates or reports (and, when it
// validates, survives a save/load round trip unchanged); at the end undoing everything restores
// the document the run started from (or last loaded), and redoing everything restores the end.
//
// MARIONETTE_SOAK_EVENTS sets the number of events (default 100, sized for ASan on a loaded
// 2-core machine; the long run is MARIONETTE_SOAK_EVENTS=10000). The input sequence is fixed by
// the seed; what the composition thread has finished when an event arrives may differ.
#include <doctest/doctest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/timeline/project_json.h"
#include "core/timeline/validate.h"
#include "support.h"
#include "ui/editor_harness.h"

using namespace mar;
using namespace mar::ui;

namespace {

const char* const kPrompts[] = {
    "walk forward",          "wave with the right hand", "jump twice",   "sit down then stand up",
    "turn left and clap",    "run in a circle",          "kick",         "look around slowly",
    "crouch while waving",   "walk backwards",           "xqzv blorp",   "",
};
const char* const kEdits[] = {"faster", "slower and higher", "twice", "only the arms", "more", "undo that"};
const int kKeys[] = {GLFW_KEY_Z,     GLFW_KEY_Y,      GLFW_KEY_DELETE, GLFW_KEY_D,         GLFW_KEY_SPACE, GLFW_KEY_LEFT,
                     GLFW_KEY_RIGHT, GLFW_KEY_UP,     GLFW_KEY_DOWN,   GLFW_KEY_ENTER,     GLFW_KEY_ESCAPE, GLFW_KEY_TAB,
                     GLFW_KEY_HOME,  GLFW_KEY_END,    GLFW_KEY_F,      GLFW_KEY_BACKSPACE, GLFW_KEY_A,     GLFW_KEY_S,
                     GLFW_KEY_N,     GLFW_KEY_O,      GLFW_KEY_Q,      GLFW_KEY_PAGE_UP,   GLFW_KEY_1};

// Small frames: the software GL renders each of the ~3 frames an event runs.
constexpr int kWidth = 720, kHeight = 450;

struct Soak {
    std::mt19937 rng;
    EditorHarness& h;
    std::filesystem::path dir;
    std::string base;  // the document undo-to-start must restore (the last history reset)
    size_t loadsOk = 0, loadsRefused = 0, resets = 0;

    int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
    float real(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
    bool chance(double p) { return std::bernoulli_distribution(p)(rng); }
    template <class T, size_t N> const T& pick(const T (&a)[N]) { return a[static_cast<size_t>(uniform(0, N - 1))]; }

    EditorState& st() { return h.state(); }
    std::string json() { return timeline::projectToJson(st().doc); }

    // An empty history means the document is the start state; a reset (New, a successful load)
    // is seen this way after the event that caused it.
    void noteReset() {
        if (st().history.undoCount() == 0 && st().history.redoCount() == 0 && !st().history.inGroup()) {
            std::string j = json();
            if (j != base) ++resets;
            base = std::move(j);
        }
    }

    std::string garbage() {
        std::string s(static_cast<size_t>(uniform(1, 24)), ' ');
        for (char& c : s) c = static_cast<char>(uniform(32, 126));
        return s;
    }

    // A valid project, an STMC text or a BVH with random damage: truncated, bytes flipped, a
    // number replaced by an absurd one.
    std::string corrupt(std::string text) {
        const char* absurd[] = {"1e308", "-1e308", "NaN", "-5", "0", "1e-320", "99999999999999999999", "\"x\"", "[]", "null"};
        int damage = uniform(1, 4);
        for (int k = 0; k < damage && !text.empty(); ++k) {
            size_t p = static_cast<size_t>(uniform(0, static_cast<int>(text.size()) - 1));
            switch (uniform(0, 3)) {
                case 0: text.resize(p); break;
                case 1: text[p] = static_cast<char>(uniform(0, 255)); break;
                case 2: {
                    size_t q = text.find_first_of("0123456789", p);
                    if (q == std::string::npos) break;
                    size_t e = text.find_first_not_of("0123456789.eE+-", q);
                    text.replace(q, (e == std::string::npos ? text.size() : e) - q, absurd[uniform(0, 9)]);
                    break;
                }
                default: text.insert(p, text.substr(p, static_cast<size_t>(uniform(1, 200)))); break;
            }
        }
        return text;
    }

    void write(const std::filesystem::path& p, const std::string& s) {
        std::ofstream out(p, std::ios::binary | std::ios::trunc);
        out << s;
    }

    void loadCorrupt() {
        const int kind = uniform(0, 2);
        if (kind == 0) {
            auto p = dir / "corrupt.json";
            write(p, corrupt(json()));
            if (st().open(p)) {
                ++loadsOk;
                // A successful open is a new start: the history is empty, the document is the file's.
                CHECK(st().history.undoCount() == 0);
            } else {
                ++loadsRefused;
            }
        } else if (kind == 1) {
            auto p = dir / "corrupt.txt";
            write(p, corrupt("# timeline\nlane legs\n0.0 2.0 walk forward\n1.5 3.0 jump twice\nlane arms\n0.5 2.5 wave\n"));
            (st().importStmcAdd(p) ? loadsOk : loadsRefused)++;
        } else {
            auto p = dir / "corrupt.bvh";
            write(p, corrupt("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                             " End Site\n {\n  OFFSET 0 10 0\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333\n0 90 0 0 0 0\n1 90 0 0 5 0\n"));
            (st().importMotion(p) ? loadsOk : loadsRefused)++;
        }
    }

    // Random points inside the menu bar then inside the menu that opened (any item: New, Save
    // As..., Export..., View toggles; files land in `dir`, the working folder).
    void menuPick() {
        float x = real(4, 200);
        h.click(x, real(2, 16));
        if (chance(0.8)) h.click(x + real(-10, 160), real(22, 360));
    }

    void timelineGesture() {
        TimelineView& tv = h.timeline();
        const int lanes = static_cast<int>(st().doc.lanes.size());
        const int lane = lanes > 0 ? uniform(0, lanes - 1) : 0;
        const float y = tv.laneCenterY(lane);
        if (!st().doc.clips.empty() && chance(0.7)) {
            const auto& c = st().doc.clips[static_cast<size_t>(uniform(0, static_cast<int>(st().doc.clips.size()) - 1))];
            // Middle (move) or near an edge (resize) of a clip, dragged along or across lanes.
            double at = c.start + c.duration * (chance(0.3) ? (chance(0.5) ? 0.02 : 0.98) : real(0.2f, 0.8f));
            float x0 = tv.xAt(at);
            h.drag(x0, y, x0 + real(-300, 300), y + (chance(0.3) ? real(-60, 60) : 0.0f), uniform(2, 8));
        } else {
            h.drag(tv.tracksX + real(0, tv.tracksW), y, tv.tracksX + real(0, tv.tracksW), y + real(-20, 20), uniform(2, 6));
        }
    }

    void createClip() {
        EditorState& s = st();
        if (s.doc.lanes.empty() || chance(0.1)) h.clickWidget("timeline.add_lane");
        TimelineView& tv = h.timeline();
        const int lanes = static_cast<int>(s.doc.lanes.size());
        h.doubleClick(tv.xAt(real(0, 12)), tv.laneCenterY(lanes > 0 ? uniform(0, lanes - 1) : 0));
        h.type(chance(0.1) ? garbage() : pick(kPrompts));
        h.key(chance(0.85) ? GLFW_KEY_ENTER : GLFW_KEY_ESCAPE);
    }

    void undoRedoBurst() {
        const int n = uniform(1, 20), m = uniform(0, n);
        const bool viaKeys = chance(0.5);
        for (int i = 0; i < n; ++i) viaKeys ? h.key(GLFW_KEY_Z, true) : (void)st().undo();
        for (int i = 0; i < m; ++i) viaKeys ? h.key(GLFW_KEY_Z, true, true) : (void)st().redo();
        if (!viaKeys) h.frame();
    }

    void event() {
        const int w = kWidth, hgt = kHeight;
        const int r = uniform(0, 99);
        if (r < 16) h.click(real(0, w), real(0, hgt), chance(0.85) ? 0 : 1);
        else if (r < 24) createClip();
        else if (r < 36) timelineGesture();
        else if (r < 40) h.drag(real(0, w), real(0, hgt), real(0, w), real(0, hgt), uniform(2, 6), uniform(0, 2));
        else if (r < 43) h.scroll(real(0, w), real(0, hgt), real(-3, 3), chance(0.5));
        else if (r < 58) h.key(pick(kKeys), chance(0.4), chance(0.2));
        else if (r < 66) h.type(chance(0.5) ? garbage() : chance(0.5) ? pick(kEdits) : pick(kPrompts));
        else if (r < 72) menuPick();
        else if (r < 80) undoRedoBurst();
        else if (r < 86) {
            auto& wid = h.timeline().widgets;
            if (!wid.empty()) {
                auto it = wid.begin();
                std::advance(it, uniform(0, static_cast<int>(wid.size()) - 1));
                h.clickWidget(it->first);
            }
        } else if (r < 90) loadCorrupt();
        else if (r < 94) h.doubleClick(real(0, w), real(0, hgt));
        else if (r < 97) st().playhead = real(-1, 30);
        else h.frame(uniform(1, 4));
        noteReset();
    }

    // The document validates or reports: every issue names its rule and says why; a document
    // without errors that block saving survives a save/load round trip unchanged.
    void checkDocument() {
        const auto issues = timeline::validate(st().doc);
        bool unsavable = false;
        for (const auto& i : issues) {
            REQUIRE_FALSE(i.rule.empty());
            REQUIRE_FALSE(i.message.empty());
            unsavable |= i.rule == "not-finite" || i.rule == "bad-source";
        }
        if (unsavable) return;
        const std::string j = json();
        auto back = timeline::projectFromJson(j);
        REQUIRE_MESSAGE(back, back.message());
        REQUIRE(timeline::projectToJson(*back) == j);
    }
};

size_t soakEvents() {
    const char* e = std::getenv("MARIONETTE_SOAK_EVENTS");
    long n = e ? std::strtol(e, nullptr, 10) : 0;
    return n > 0 ? static_cast<size_t>(n) : 100;
}

}  // namespace

TEST_CASE("editor soak: random input, corrupt files, undo to the start restores the document") {
    auto dir = test::outputDir() / "soak";
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::create_directories(dir);
    EditorOptions opt = EditorHarness::defaultOptions();
    opt.stateDir = dir / "state";
    EditorHarness h(kWidth, kHeight, opt);
    REQUIRE_MESSAGE(h.status(), h.status().message());
    // Menu picks may save or export with the default names: into the soak folder.
    const auto cwd = std::filesystem::current_path();
    std::filesystem::current_path(dir);
    // The 3D view at a quarter of the frame's resolution: software GL shading was two thirds of
    // the run's CPU, and the soak is about input and documents, not pixels.
    h.state().view.resolution = 0.25f;
    // Keep every step of the run so undo can reach its start.
    h.state().history = timeline::History(h.state().doc, 1000000);

    Soak s{std::mt19937(20261216), h, dir, {}};
    s.base = s.json();
    const size_t events = soakEvents();
    const size_t burst = 25;
    for (size_t i = 0; i < events; ++i) {
        s.event();
        if ((i + 1) % burst == 0 || i + 1 == events) {
            REQUIRE(h.status());
            s.checkDocument();
        }
    }
    // Close any open gesture, then undo everything, then redo everything.
    h.key(GLFW_KEY_ESCAPE);
    s.noteReset();
    EditorState& st = h.state();
    const std::string end = s.json();
    const size_t redoAtEnd = st.history.redoCount();  // steps an undo burst left undone
    size_t undone = 0;
    while (st.undo()) ++undone;
    CHECK(s.json() == s.base);
    for (size_t i = 0; i < undone; ++i) REQUIRE(st.redo());
    CHECK(s.json() == end);
    CHECK(st.history.redoCount() == redoAtEnd);
    h.frame(2);
    REQUIRE(h.status());
    std::filesystem::current_path(cwd);
    std::printf("editor soak: %zu events, %zu undo steps at the end, %zu corrupt loads refused, %zu accepted, %zu history resets, "
                "%zu clips, %zu lanes, %zu messages\n",
                events, undone, s.loadsRefused, s.loadsOk, s.resets, st.doc.clips.size(), st.doc.lanes.size(), st.messages.size());
}
