// Screens of the editor for people to look at (issue 15): first start, a three-lane timeline
// with blend handles, a toast and the file browser, at 1600x900 and 640x400, written as PNGs
// into the test output folder (shots/). The checks are about what must be on screen.
#include <doctest/doctest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <filesystem>

#include "support.h"
#include "ui/editor_harness.h"

using namespace mar;
using namespace mar::ui;

namespace {

timeline::Document threeLanes() {
    timeline::Document d;
    d.name = "three lanes";
    LaneId a = timeline::addLane(d, "Body").id;
    LaneId b = timeline::addLane(d, "Arms").id;
    LaneId c = timeline::addLane(d, "Head").id;
    timeline::addClip(d, a, 0.0, 3.0, "walk forward");
    timeline::addClip(d, a, 3.0, 2.5, "sit down");
    timeline::addClip(d, b, 1.0, 2.5, "wave with the right hand");
    timeline::addClip(d, c, 2.0, 2.0, "nod");
    d.markers.push_back({1.5, "cue"});
    return d;
}

}  // namespace

TEST_CASE("editor screens at 1600x900 and 640x400") {
    const auto dir = test::outputDir() / "shots";
    std::filesystem::create_directories(dir);
    for (auto [w, hgt] : {std::pair{1600, 900}, std::pair{640, 400}}) {
        const std::string tag = std::to_string(w) + "x" + std::to_string(hgt);
        EditorHarness h(w, hgt);
        REQUIRE_MESSAGE(h.status(), h.status().message());
        EditorState& st = h.state();
        // First start: one lane and the hint.
        timeline::Document first;
        st.currentLane = timeline::addLane(first, "Lane 1").id;
        st.replaceDocument(std::move(first), {});
        st.currentLane = st.doc.lanes[0].id;
        h.frame(3);
        CHECK(h.screenshot(dir / ("first_start_" + tag + ".png")));

        st.replaceDocument(threeLanes(), {});
        st.select(st.doc.clips[2].id, false);
        REQUIRE(h.waitForComposition(180.0));
        st.playhead = 2.0;
        st.setRange(0.5, 4.5);
        h.frame(3);
        CHECK(h.timeline().widgets.count("clip." + std::to_string(st.doc.clips[2].id) + ".blend_in") == 1);
        CHECK(h.timeline().laneCenterY(2) < h.timeline().tracksY + h.timeline().tracksH);
        CHECK(h.screenshot(dir / ("three_lanes_" + tag + ".png")));

        st.notify(Message::Level::Info, "Wrote " + (dir / "motion.bvh").string() + " (150 frames)");
        h.frame(2);
        CHECK(h.timeline().widgets.count("toast") == 1);
        CHECK(h.screenshot(dir / ("toast_" + tag + ".png")));

        std::filesystem::create_directories(dir / "takes");
        REQUIRE(st.save(dir / "project.json"));
        h.key(GLFW_KEY_O, true);  // Open: the browser lists the shots folder
        h.frame(3);
        CHECK(h.timeline().widgets.count("browser.name") == 1);
        CHECK(h.timeline().widgets.count("browser.ok") == 1);
        auto ok = h.timeline().widgets["browser.ok"];
        CHECK(ok[1] + ok[3] <= static_cast<float>(hgt));
        CHECK(h.screenshot(dir / ("file_browser_" + tag + ".png")));
        h.key(GLFW_KEY_ESCAPE);
        h.frame(2);
        // The inspector's last rows: hold before the start and after the end.
        h.scroll(static_cast<float>(w) - 100.0f, 120.0f, -40.0f);
        h.frame(2);
        CHECK(h.timeline().widgets.count("inspector.extend_before.hold") == 1);
        CHECK(h.screenshot(dir / ("inspector_hold_" + tag + ".png")));
        // Preferences > Motion library: the browser lists .mdb files.
        CHECK(h.clickWidget("menu.preferences"));
        h.frame();
        CHECK(h.clickWidget("menu.library"));
        h.frame(3);
        CHECK(h.timeline().widgets.count("browser.name") == 1);
        CHECK(h.screenshot(dir / ("library_browser_" + tag + ".png")));
        h.key(GLFW_KEY_ESCAPE);
    }
}
