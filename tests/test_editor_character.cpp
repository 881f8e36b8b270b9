// File > Character... in the editor: a loaded character makes .glb/.bvh exports retarget onto it.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/io/bvh.h"
#include "core/io/character.h"
#include "core/io/motion_file.h"
#include "core/timeline/commands.h"
#include "support.h"
#include "ui/editor_harness.h"

using namespace mar;
using namespace mar::ui;

TEST_CASE("editor: File > Character loads a rig and the BVH export is on its skeleton") {
    EditorHarness h(960, 600);
    REQUIRE_MESSAGE(h.status(), h.status().message());
    EditorState& st = h.state();
    LaneId lane = st.ensureLane();
    st.execute(std::make_unique<timeline::AddClip>(lane, 0.0, 2.0, "walk forward"));
    REQUIRE(h.waitForComposition());
    const auto dir = test::outputDir() / "editor_character";
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::create_directories(dir, ec);

    // A character skeleton: our own BVH scaled 1.25 (a taller rig), joints renamed like CMU's.
    Motion tall = st.exportedMotion();
    for (vec3& o : tall.skeleton.offsets) o *= 1.25f;
    auto text = motionToBvh(tall);
    REQUIRE(text);
    std::string rig = *text;
    for (auto [a, b] : {std::pair<std::string, std::string>{"left_knee", "LeftLeg"}, {"right_knee", "RightLeg"}}) rig.replace(rig.find(a), a.size(), b);
    {
        std::ofstream(dir / "rig.bvh") << rig;
    }
    CHECK_FALSE(st.loadCharacter(dir / "missing.glb"));
    CHECK(st.messages.back().level == Message::Level::Error);
    REQUIRE(st.loadCharacter(dir / "rig.bvh"));
    CHECK(st.character);
    CHECK(st.messages.back().text.find("skeleton only") != std::string::npos);

    REQUIRE(st.exportMotion(dir / "on_rig.bvh"));
    auto parsed = parseBvh([&] {
        std::ifstream f(dir / "on_rig.bvh");
        return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    }());
    REQUIRE_MESSAGE(parsed, parsed.message());
    CHECK(parsed->skel.find("LeftLeg") >= 0);  // the character's names, not ours
    CHECK(parsed->numFrames() == st.exportedMotion().numFrames());
    // Its hips travel ours x the leg ratio (its rest hip height over ours; ~1.25, as it stands on y = 0).
    const int hips = parsed->skel.find("pelvis");
    REQUIRE(hips >= 0);
    const Motion ours = st.exportedMotion();
    const vec3 a = bvhJointTranslation(*parsed, 0, hips), b = bvhJointTranslation(*parsed, parsed->numFrames() - 1, hips);
    const vec3 oa = ours.frames.front().root, ob = ours.frames.back().root;
    const float ratio = st.character->nodes[st.character->hips()].world[3].y / ours.skeleton.restPositions()[Pelvis].y;
    CHECK(ratio == doctest::Approx(1.25f).epsilon(0.05));
    CHECK(glm::length((b - a) - ratio * (ob - oa)) < 0.005f);
    // A glb output needs a glb character (its mesh): a clear error; other formats are unchanged.
    CHECK_FALSE(st.exportMotion(dir / "on_rig.glb"));
    CHECK(st.messages.back().text.find(".glb character") != std::string::npos);
    REQUIRE(st.exportMotion(dir / "ours.json"));
    CHECK(readMotionFile(dir / "ours.json"));
    st.clearCharacter();
    CHECK_FALSE(st.character);
    REQUIRE(st.exportMotion(dir / "ours.glb"));
}
