// Recovery naming (issue 15): one autosave per project, named for it; recovery says which
// project and when, and restores the link to the project file.
#include <doctest/doctest.h>

#include <filesystem>

#include "support.h"
#include "ui/editor_harness.h"

using namespace mar;
using namespace mar::ui;

TEST_CASE("recovery: autosaves named per project, with the project and the time; recover restores the link") {
    EditorOptions opt;
    opt.stateDir = test::outputDir() / "recovery_state";
    opt.autosaveInterval = 0.0;
    std::filesystem::remove_all(opt.stateDir);
    const auto walk = std::filesystem::absolute(test::outputDir() / "recovery" / "walk scene.json").lexically_normal();
    const auto other = std::filesystem::absolute(test::outputDir() / "recovery_b" / "walk scene.json").lexically_normal();

    const std::string nameWalk = EditorState::autosaveName(walk);
    CHECK(nameWalk.find("walk_scene") != std::string::npos);
    CHECK(nameWalk != EditorState::autosaveName(other));  // same file name, other folder
    CHECK(EditorState::autosaveName({}) == "autosave-untitled.json");
    {
        EditorState untitled(opt);
        untitled.execute(std::make_unique<timeline::AddLane>("Lane 1"));
        untitled.update(0.1);
        CHECK(std::filesystem::exists(opt.stateDir / "autosave-untitled.json"));
    }
    {
        EditorState st(opt);
        timeline::Document d;
        timeline::addLane(d, "Body");
        st.replaceDocument(std::move(d), walk);
        REQUIRE(st.execute(std::make_unique<timeline::AddClip>(st.doc.lanes[0].id, 0.0, 2.0, "walk forward")));
        st.update(0.1);
        CHECK(st.autosavePath().filename().string() == nameWalk);
        CHECK(std::filesystem::exists(st.autosavePath()));
    }
    EditorState st(opt);
    const auto all = st.recoveries();
    REQUIRE(all.size() == 2);  // one per project
    const EditorState::Recovery* rw = all[0].project == walk ? &all[0] : &all[1];
    REQUIRE(rw->project == walk);
    CHECK(rw->takenMs > 1600000000000LL);  // a real time, not 0
    CHECK(rw->describe().find("walk scene.json") != std::string::npos);
    CHECK(rw->describe().find(rw->taken) != std::string::npos);
    CHECK(rw->taken.find("UTC") != std::string::npos);
    REQUIRE(st.recover(*rw));
    CHECK(st.projectPath == walk);  // the link to the project file is back
    CHECK(st.dirty());
    REQUIRE(st.doc.clips.size() == 1);
    CHECK(st.doc.clips[0].prompt == "walk forward");
    // Saving the recovered project removes its autosave (and only its own).
    std::filesystem::create_directories(walk.parent_path());
    REQUIRE(st.save(walk));
    const auto left = st.recoveries();
    REQUIRE(left.size() == 1);
    CHECK(left[0].project.empty());
    st.discardRecovery(left[0]);
    CHECK_FALSE(st.recoveryAvailable());
}
