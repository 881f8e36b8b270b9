// File > Character... in the editor: a loaded character makes .glb/.bvh exports retarget onto it.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/io/bvh.h"
#include "core/io/character.h"
#include "core/io/motion_file.h"
#include "core/timeline/commands.h"
#include "editor_support.h"
#include "support.h"
#include "core/body/mannequin.h"
#include "ui/editor_harness.h"
#include "ui/viewport_scene.h"

using namespace mar;
using namespace mar::ui;

TEST_CASE("editor: File > Character loads a rig and the BVH export is on its skeleton") {
    test::TestEditor h(960, 600, 60.0);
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

TEST_CASE("editor: a loaded character is previewed in the viewport instead of the mannequin, and .fbx exports use it") {
    test::TestEditor h(960, 600, 60.0);
    EditorState& st = h.state();
    LaneId lane = st.ensureLane();
    st.execute(std::make_unique<timeline::AddClip>(lane, 0.0, 2.0, "walk forward"));
    REQUIRE(h.waitForComposition());
    const auto dir = test::outputDir() / "editor_character_preview";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    // A skinned glb character: our own glb export (the mannequin on our skeleton).
    REQUIRE(writeMotionFile(st.exportedMotion(), dir / "body.glb"));
    REQUIRE(st.loadCharacter(dir / "body.glb"));
    REQUIRE(st.character);
    REQUIRE_FALSE(st.character->mesh.positions.empty());
    h.frame(2);
    CHECK(h.screenshot(dir / "preview.png"));  // the whole editor with the preview, to look at

    const BodyMesh mesh = buildMannequin(st.exportedMotion().skeleton);
    CharacterPreview preview;
    preview.update(st);
    REQUIRE(preview.active());
    const Character& c = *st.character;
    const int last = st.exportedMotion().numFrames() - 1;
    vec3 hipsAt[2];
    for (int k = 0; k < 2; ++k) {
        const int f = k == 0 ? 0 : last;
        render::Scene scene = buildScene(st, SceneInputs{&mesh, 0, nullptr, &preview}, f);
        CHECK(scene.bodies.empty());
        // Mesh edges (3 per triangle) and one bone per skin joint below the top one.
        CHECK(scene.lines.size() == 2 * (c.mesh.indices.size() + c.skinJoints.size() - 1));
        const auto world = characterWorldMatrices(c, preview.animation(), f);
        hipsAt[k] = vec3(world[c.hips()][3]);
        bool hipsDrawn = false;
        for (const auto& v : scene.lines) hipsDrawn = hipsDrawn || glm::length(v.pos - hipsAt[k]) < 1e-6f;
        CHECK(hipsDrawn);
    }
    // The preview walks: its hips travel what ours do (this rig is ours, so the ratio is 1).
    const Motion ours = st.exportedMotion();
    CHECK(glm::length((hipsAt[1] - hipsAt[0]) - (ours.frames.back().root - ours.frames.front().root)) < 1e-3f);

    // Exports use it for .fbx too (its own mesh and skin); without a character the body is back.
    REQUIRE(st.exportMotion(dir / "on_character.fbx"));
    if (characterFbxSupported()) {
        auto back = readCharacterFbx(dir / "on_character.fbx");
        REQUIRE_MESSAGE(back, back.message());
        CHECK(back->mesh.positions.size() == c.mesh.positions.size());
        CHECK(back->skinJoints.size() == c.skinJoints.size());
    }
    st.clearCharacter();
    preview.update(st);
    CHECK_FALSE(preview.active());
    CHECK(buildScene(st, SceneInputs{&mesh, 0, nullptr, &preview}, 0).bodies.size() >= 1);
}
