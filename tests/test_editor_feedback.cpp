// Editor feedback where the eye is (issue 15): status bar line and toast for open failures,
// exports and saves with problems; human clip and version names.
#include <doctest/doctest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <filesystem>

#include "editor_support.h"
#include "support.h"
#include "ui/editor_harness.h"

using namespace mar;
using namespace mar::ui;

TEST_CASE("editor feedback: open failure and export success show in the status line and a toast") {
    test::TestEditor h(1280, 720, 60.0);
    EditorState& st = h.state();
    const auto missing = test::outputDir() / "feedback_missing.json";
    std::filesystem::remove(missing);
    CHECK_FALSE(st.open(missing));
    h.frame(2);
    CHECK(st.status.level == Message::Level::Error);
    CHECK(st.status.text.find("feedback_missing.json") != std::string::npos);
    CHECK(st.toastSeconds > 0);
    CHECK(h.timeline().widgets.count("toast") == 1);
    CHECK(h.app().wantsFrames());  // the toast keeps frames coming until it is gone
    h.setFrameRate(2.0);
    h.frame(12);  // 6 s > kToastSeconds
    CHECK(st.toastSeconds == 0);
    CHECK(h.timeline().widgets.count("toast") == 0);
    CHECK_FALSE(h.app().wantsFrames());

    LaneId lane = st.ensureLane();
    st.execute(std::make_unique<timeline::AddClip>(lane, 0.0, 1.0, "jump"));
    REQUIRE(h.waitForComposition());
    const auto cwd = std::filesystem::current_path();
    std::filesystem::current_path(test::outputDir());
    CHECK(st.exportMotion("feedback_export.bvh"));
    std::filesystem::current_path(cwd);
    CHECK(st.status.level == Message::Level::Info);
    CHECK(st.status.text.find((test::outputDir() / "feedback_export.bvh").lexically_normal().string()) != std::string::npos);
}

TEST_CASE("editor feedback: saving a project with errors asks first; overlaps toast") {
    test::TestEditor h(1280, 720, 60.0);
    EditorState& st = h.state();
    LaneId lane = st.ensureLane();
    st.execute(std::make_unique<timeline::AddClip>(lane, 0.0, 2.0, "walk forward"));
    h.frame();
    st.execute(std::make_unique<timeline::AddClip>(lane, 1.0, 2.0, "jump"));  // overlaps on the lane
    h.frame();
    CHECK(st.status.text.find("overlaps") != std::string::npos);
    CHECK(st.toastSeconds > 0);
    REQUIRE(timeline::hasErrors(st.issues()));

    const auto path = test::outputDir() / "feedback_invalid.json";
    std::filesystem::remove(path);
    st.projectPath = path;
    h.key(GLFW_KEY_S, true);  // ctrl+s
    h.frame(2);
    CHECK_FALSE(std::filesystem::exists(path));  // warned, not written
    CHECK(st.status.level == Message::Level::Warning);
    h.key(GLFW_KEY_ESCAPE);  // cancel
    CHECK_FALSE(std::filesystem::exists(path));
    CHECK(st.status.text.find("Not saved") != std::string::npos);
}

TEST_CASE("editor names: clips by their place and prompt, versions numbered per clip") {
    timeline::Document d;
    LaneId l = timeline::addLane(d, "Body").id;
    timeline::addClip(d, l, 0.0, 2.0, "walk forward");
    timeline::addClip(d, l, 2.0, 2.0, "");
    const timeline::Clip& a = d.clips[0];
    const timeline::Clip& b = d.clips[1];
    CHECK(clipName(d, a) == "Clip 1 \u00b7 walk forward");
    CHECK(clipName(d, b) == "Clip 2");
    CHECK(versionNumber(a, a.versions.front().id) == 1);
    CHECK(versionNumber(a, 987654) == 0);
}
