// The editor's file browser (issue 15): listing, filter, parent, typed path, overwrite
// confirmation and errors, driven through the editor at a simulated 3 fps.
#include <doctest/doctest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "editor_support.h"
#include "support.h"
#include "ui/editor_harness.h"
#include "ui/file_browser.h"

using namespace mar;
using namespace mar::ui;
namespace fs = std::filesystem;

namespace {

fs::path freshFolder(const std::string& name) {
    fs::path d = fs::absolute(test::outputDir() / name).lexically_normal();
    fs::remove_all(d);
    fs::create_directories(d / "shots");
    std::ofstream(d / "take.json") << "old";
    std::ofstream(d / "notes.txt") << "text";
    std::ofstream(d / "Clip.BVH") << "x";
    return d;
}

std::string slurp(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

bool listed(const FileBrowser& b, const std::string& name) {
    for (const auto& e : b.entries)
        if (e.name == name) return b.passes(e);
    return false;
}

}  // namespace

TEST_CASE("file browser: folders first, filter by extension, typed paths, overwrite and errors") {
    const fs::path d = freshFolder("browser_logic");
    FileBrowser b;
    b.open(d / "new.json", {".json", ".bvh"}, FileBrowser::Mode::Save);
    CHECK(b.dir == d);
    CHECK(b.name == "new.json");
    REQUIRE(!b.entries.empty());
    CHECK(b.entries.front().name == "shots");  // folders first
    CHECK(listed(b, "take.json"));
    CHECK(listed(b, "Clip.BVH"));  // extensions compare without case
    CHECK_FALSE(listed(b, "notes.txt"));
    b.showAll = true;
    CHECK(listed(b, "notes.txt"));
    CHECK(b.navigate("shots"));
    CHECK(b.dir == d / "shots");
    CHECK(b.up());
    CHECK(b.dir == d);
    CHECK_FALSE(b.navigate("no_such_folder"));
    CHECK(b.dir == d);
    CHECK(b.error.find("no_such_folder") != std::string::npos);

    b.name = (d / "shots").string();  // a typed folder opens it
    CHECK(b.choose() == FileBrowser::Choice::Navigated);
    CHECK(b.dir == d / "shots");
    b.name = "../take.json";  // relative to the folder shown; it exists: ask first
    CHECK(b.choose() == FileBrowser::Choice::Confirm);
    CHECK(b.confirmOverwrite);
    CHECK(b.choose() == FileBrowser::Choice::Chosen);
    CHECK(b.target() == d / "take.json");
    CHECK(b.recentFolders.front() == d);
    b.name = "missing_folder/x.json";
    CHECK(b.choose() == FileBrowser::Choice::Invalid);

    FileBrowser o;
    o.open(d / "take.json", {".json"}, FileBrowser::Mode::Open);
    o.name = "nothing.json";
    CHECK(o.choose() == FileBrowser::Choice::Invalid);
    CHECK(o.error.find("nothing.json") != std::string::npos);
    o.name = "take.json";
    CHECK(o.choose() == FileBrowser::Choice::Chosen);
}

TEST_CASE("file browser in the editor at 3 fps: Save As browses, filters, confirms overwrite; Open shows errors") {
    const fs::path d = freshFolder("browser_ui");
    test::TestEditor h(1280, 720);
    EditorState& st = h.state();
    LaneId lane = st.ensureLane();
    st.execute(std::make_unique<timeline::AddClip>(lane, 0.0, 1.0, "jump"));
    h.frame(2);

    h.key(GLFW_KEY_S, true);  // ctrl+s on an untitled project: Save As
    h.frame(3);
    REQUIRE(h.timeline().widgets.count("browser.name") == 1);
    h.type(d.string());  // typed into the name field (it opens focused, its text selected)
    h.key(GLFW_KEY_ENTER);
    h.frame(2);
    auto& w = h.timeline().widgets;
    CHECK(w.count("browser.entry.take.json") == 1);
    CHECK(w.count("browser.entry.shots") == 1);
    CHECK(w.count("browser.entry.notes.txt") == 0);  // filtered: a project is .json
    CHECK(h.clickWidget("browser.all"));
    h.frame();
    CHECK(w.count("browser.entry.notes.txt") == 1);
    CHECK(h.clickWidget("browser.all"));
    CHECK(h.clickWidget("browser.entry.shots"));
    h.frame();
    CHECK(w.count("browser.entry.take.json") == 0);
    CHECK(h.clickWidget("browser.up"));
    h.frame();
    CHECK(w.count("browser.entry.take.json") == 1);

    CHECK(h.clickWidget("browser.entry.take.json"));
    CHECK(h.clickWidget("browser.ok"));
    h.frame();
    CHECK(w.count("browser.overwrite") == 1);  // asks before replacing
    CHECK(slurp(d / "take.json") == "old");
    CHECK(h.clickWidget("browser.overwrite"));
    h.frame(2);
    CHECK(slurp(d / "take.json") != "old");
    CHECK(st.projectPath == d / "take.json");
    CHECK_FALSE(st.dirty());
    CHECK(w.count("browser.name") == 0);  // closed

    h.key(GLFW_KEY_O, true);  // Open: a typed name that does not exist
    h.frame(3);
    REQUIRE(h.timeline().widgets.count("browser.name") == 1);
    h.type("missing.json");
    h.key(GLFW_KEY_ENTER);
    h.frame(2);
    CHECK(st.status.level == Message::Level::Error);
    CHECK(st.status.text.find("missing.json") != std::string::npos);
    CHECK(st.toastSeconds > 0);
    CHECK(w.count("browser.name") == 1);  // still open to fix the name
    h.key(GLFW_KEY_ESCAPE);
    h.frame(2);
    CHECK(w.count("browser.name") == 0);
    CHECK(st.projectPath == d / "take.json");
}
