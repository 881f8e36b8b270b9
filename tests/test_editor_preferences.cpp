// Preferences > Motion library (issue 11): the editor points the mocap model at a user's .mdb
// through the file browser, remembers it in its settings, and refuses a missing or corrupt file
// with a message in the status line, keeping the library in use. UI gestures at 3 fps.
#include <doctest/doctest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <filesystem>
#include <fstream>

#include "core/io/bvh.h"
#include "core/mocap/database.h"
#include "core/models/builtin.h"
#include "core/synth/procedural_model.h"
#include "editor_support.h"
#include "support.h"

using namespace mar;
using namespace mar::ui;
namespace fs = std::filesystem;

namespace {

// A tiny library built by the test: two procedural walks written as BVH, then `library build`'s
// own code path (buildDatabase + writeDatabase).
fs::path tinyLibrary(const fs::path& dir) {
    fs::create_directories(dir / "bvh");
    synth::ProceduralModel p;
    for (uint32_t seed : {1u, 2u}) {
        model::StepRequest r;
        r.spec.action = "walk";
        r.duration = 5.0f;
        r.seed = seed;
        auto m = p.generate(r);
        REQUIRE(m);
        REQUIRE(writeBvh(m->motion, dir / "bvh" / ("walk_0" + std::to_string(seed) + ".bvh")));
    }
    auto db = mocap::buildDatabase(dir / "bvh");
    REQUIRE_MESSAGE(db, db.message());
    const fs::path out = dir / "tiny.mdb";
    REQUIRE(mocap::writeDatabase(*db, out));
    return out;
}

// Preferences > Motion library..., then the path typed into the browser.
void pickLibrary(test::TestEditor& h, const fs::path& file) {
    REQUIRE(h.clickWidget("menu.preferences"));
    h.frame();
    REQUIRE(h.clickWidget("menu.library"));
    h.frame(3);
    REQUIRE(h.timeline().widgets.count("browser.name") == 1);
    h.type(file.string());
    h.key(GLFW_KEY_ENTER);
    h.frame(2);
}

}  // namespace

TEST_CASE("preferences: a user's motion library is picked in the browser, remembered, and a corrupt one refused") {
    const fs::path dir = test::outputDir() / "editor_library";
    fs::remove_all(dir);
    const fs::path lib = tinyLibrary(dir);
    const fs::path corrupt = dir / "corrupt.mdb";
    {
        std::ifstream in(lib, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::ofstream(corrupt, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    }
    EditorOptions opt = EditorHarness::defaultOptions();
    opt.stateDir = dir / "state";
    test::TestEditor h(1280, 720, 3.0, opt);
    EditorState& st = h.state();
    timeline::Document d;
    LaneId lane = timeline::addLane(d, "Body").id;
    const ClipId walk = timeline::addClip(d, lane, 0.0, 3.0, "walk forward").id;
    d.clip(walk)->model = "mocap";
    h.load(d, walk);
    CHECK(st.libraryPath().empty());
    // The inspector shows the clip's model and which model made it.
    CHECK(h.timeline().widgets.count("inspector.model") == 1);

    pickLibrary(h, lib);
    CHECK(st.status.level == Message::Level::Info);
    CHECK(st.libraryPath() == fs::absolute(lib).lexically_normal());
    const model::MotionModel* mine = st.models().find("mocap");
    REQUIRE(mine);
    const std::string myKey = mine->cacheKey();
    if (const model::MotionModel* def = models::defaultModels().find("mocap")) CHECK(myKey != def->cacheKey());
    REQUIRE(h.waitForComposition());
    const timeline::ClipResult* r = st.composition()->result(walk);
    REQUIRE(r);
    CHECK(r->model == "mocap");
    CHECK(r->error.empty());

    // A corrupt file and a missing one: refused, with a message; nothing lost.
    const timeline::Document before = st.doc;
    for (const fs::path& bad : {corrupt, dir / "missing.mdb"}) {
        pickLibrary(h, bad);
        CHECK(st.status.level == Message::Level::Error);
        CHECK(st.status.text.find(bad.filename().string()) != std::string::npos);
        CHECK(st.toastSeconds > 0);
        CHECK(st.libraryPath() == fs::absolute(lib).lexically_normal());
        REQUIRE(st.models().find("mocap"));
        CHECK(st.models().find("mocap")->cacheKey() == myKey);
        CHECK(st.doc == before);
    }
    REQUIRE(h.waitForComposition());
    CHECK(st.composition()->result(walk)->model == "mocap");

    // Remembered: a new editor with the same settings starts with it.
    EditorState again(opt);
    CHECK(again.libraryPath() == fs::absolute(lib).lexically_normal());
    REQUIRE(again.models().find("mocap"));
    CHECK(again.models().find("mocap")->cacheKey() == myKey);
    // Back to the default, also remembered.
    again.useDefaultLibrary();
    CHECK(EditorState(opt).libraryPath().empty());
}
