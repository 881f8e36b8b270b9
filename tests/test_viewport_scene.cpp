// The editor viewport's scene (ui/viewport_scene.h) as a pure function of the editor state: no
// GL context is needed, the same state gives the same scene, and each part of the state (frame,
// ghosts, overlays, lane colours, source vs edit, camera) shows in what the scene holds.
#include <doctest/doctest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "core/body/mannequin.h"
#include "render/motion_view.h"
#include "support.h"
#include "ui/viewport_scene.h"

using namespace mar;
using namespace mar::ui;

namespace {

bool sameCamera(const render::OrbitCamera& a, const render::OrbitCamera& b) {
    return a.target == b.target && a.yaw == b.yaw && a.pitch == b.pitch && a.distance == b.distance && a.fovY == b.fovY &&
           a.nearPlane == b.nearPlane && a.farPlane == b.farPlane;
}

bool sameBody(const render::BodyDraw& a, const render::BodyDraw& b) {
    return a.mesh == b.mesh && a.skin == b.skin && a.color == b.color && a.alpha == b.alpha && a.partColors == b.partColors &&
           a.partColor == b.partColor && a.castShadow == b.castShadow && a.joints == b.joints;
}

bool sameScene(const render::Scene& a, const render::Scene& b) {
    if (!sameCamera(a.camera, b.camera) || a.grid != b.grid || a.shadow != b.shadow || a.skeleton != b.skeleton) return false;
    if (a.bodies.size() != b.bodies.size() || a.lines.size() != b.lines.size()) return false;
    for (size_t i = 0; i < a.bodies.size(); ++i)
        if (!sameBody(a.bodies[i], b.bodies[i])) return false;
    for (size_t i = 0; i < a.lines.size(); ++i)
        if (a.lines[i].pos != b.lines[i].pos || a.lines[i].color != b.lines[i].color) return false;
    return true;
}

// Runs the state's update loop until the composition (and the compare overlay, when asked for)
// is ready.
bool settle(EditorState& st, bool compare = false) {
    for (int i = 0; i < 30000; ++i) {
        st.update(0.0);
        if (st.upToDate() && (!compare || st.compareReady())) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

EditorOptions quietOptions() {
    EditorOptions o;
    o.autosave = false;
    o.stateDir = test::outputDir() / "viewport_scene_state";
    return o;
}

}  // namespace

TEST_CASE("viewport scene: a pure function of the editor state") {
    EditorState st(quietOptions());
    const BodyMesh mesh = buildMannequin();
    const int handle = 7;  // any renderer handle: the scene only carries it

    // Nothing composed: no bodies, no lines, the state's camera and flags.
    {
        render::Scene s = buildScene(st, SceneInputs{&mesh, handle, nullptr});
        CHECK(s.bodies.empty());
        CHECK(s.lines.empty());
        CHECK(sameCamera(s.camera, st.camera));
        CHECK(viewportFrame(st) == -1);
    }

    LaneId lane = st.ensureLane();
    auto add = std::make_unique<timeline::AddClip>(lane, 0.0, 3.0, "walk forward");
    auto* addRaw = add.get();
    REQUIRE(st.execute(std::move(add)));
    const ClipId id = addRaw->createdId();
    REQUIRE(settle(st));
    const Motion& m = st.composition()->motion;
    REQUIRE(m.numFrames() > 60);
    st.view = ViewToggles{};
    st.view.ghosts = false;
    st.view.trajectories = st.view.contacts = st.view.partColors = true;
    st.playhead = 1.5;
    const int f = viewportFrame(st);
    CHECK(f == st.frame());
    CHECK(viewportFrame(st, 0) == 0);
    CHECK(viewportFrame(st, 1 << 20) == m.numFrames() - 1);

    JointPathCache paths;
    paths.update(st);
    REQUIRE(paths.positions().size() == static_cast<size_t>(m.numFrames()));
    const SceneInputs in{&mesh, handle, &paths.positions()};

    // Same state, same scene; the body is posed at the playhead's frame.
    const render::Scene a = buildScene(st, in);
    CHECK(sameScene(a, buildScene(st, in)));
    REQUIRE(a.bodies.size() == 1);
    CHECK(a.bodies[0].mesh == handle);
    CHECK(a.bodies[0].joints == render::bodyAt(mesh, handle, m, f).joints);
    CHECK(a.bodies[0].alpha == 1.0f);
    CHECK(a.bodies[0].partColors);
    CHECK_FALSE(a.lines.empty());
    CHECK(sameCamera(a.camera, st.camera));
    // Another frame, another pose.
    CHECK(buildScene(st, in, 0).bodies[0].joints != a.bodies[0].joints);

    SUBCASE("ghosts: translucent bodies 20 and 10 frames either side") {
        st.view.ghosts = true;
        render::Scene g = buildScene(st, in);
        REQUIRE(g.bodies.size() == 5);
        CHECK(sameBody(g.bodies[0], a.bodies[0]));
        const int offsets[] = {-20, -10, 10, 20};
        for (size_t i = 1; i < 5; ++i) {
            CHECK(g.bodies[i].alpha < 1.0f);
            CHECK_FALSE(g.bodies[i].castShadow);
            CHECK(g.bodies[i].joints == render::bodyAt(mesh, handle, m, f + offsets[i - 1]).joints);
        }
        // Near the start only the later ghosts fit.
        CHECK(buildScene(st, in, 5).bodies.size() == 3);
    }

    SUBCASE("overlays: trajectories and contacts add lines, each on its own") {
        st.view.trajectories = st.view.contacts = false;
        CHECK(buildScene(st, in).lines.empty());
        st.view.trajectories = true;
        const size_t traj = buildScene(st, in).lines.size();
        CHECK(traj > 0);
        // Without the joint positions the paths cannot be drawn.
        CHECK(buildScene(st, SceneInputs{&mesh, handle, nullptr}).lines.empty());
        st.view.trajectories = false;
        st.view.contacts = true;
        const size_t contacts = buildScene(st, in).lines.size();
        CHECK(contacts > 0);
        CHECK(a.lines.size() == traj + contacts);
        st.view.grid = false;
        st.view.skeleton = true;
        render::Scene s = buildScene(st, in);
        CHECK_FALSE(s.grid);
        CHECK(s.skeleton);
    }

    SUBCASE("part colours follow the lane's colour") {
        REQUIRE(st.execute(std::make_unique<timeline::SetLaneColor>(lane, 0xE01010FFu)));
        REQUIRE(settle(st));
        paths.update(st);
        render::Scene s = buildScene(st, SceneInputs{&mesh, handle, &paths.positions()});
        REQUIRE(s.bodies.size() == 1);
        REQUIRE(s.bodies[0].partColors);
        const auto& owner = st.composition()->owner[static_cast<size_t>(f)];
        int owned = 0;
        for (size_t p = 0; p < owner.size(); ++p) {
            if (owner[p] != id) continue;
            ++owned;
            CHECK(s.bodies[0].partColor[p].r > 2.0f * s.bodies[0].partColor[p].b);
        }
        CHECK(owned > 0);
        st.view.partColors = false;
        CHECK_FALSE(buildScene(st, in).bodies[0].partColors);
    }

    SUBCASE("camera: copied from the state; framing and follow happen before, in updateViewportCamera") {
        st.frameRequest = true;
        st.view.follow = true;
        const render::OrbitCamera before = st.camera;
        (void)buildScene(st, in);
        CHECK(st.frameRequest);
        CHECK(sameCamera(st.camera, before));
        updateViewportCamera(st, 16.0f / 9.0f);
        CHECK_FALSE(st.frameRequest);
        CHECK(st.camera.target.x == m.frames[static_cast<size_t>(f)].root.x);
        CHECK(st.camera.target.z == m.frames[static_cast<size_t>(f)].root.z);
        CHECK(sameCamera(buildScene(st, in).camera, st.camera));
    }

    SUBCASE("source vs edit: the compared clip in blue, its parent version in translucent red") {
        REQUIRE(st.execute(std::make_unique<timeline::AddVersion>(id, "faster", 1.0f)));
        st.compareClip = id;
        REQUIRE(settle(st, true));
        render::Scene s = buildScene(st, in);
        REQUIRE(s.bodies.size() == 2);
        CHECK_FALSE(s.bodies[0].partColors);
        CHECK(s.bodies[0].color.b > s.bodies[0].color.r);
        CHECK(s.bodies[1].alpha < 1.0f);
        CHECK(s.bodies[1].color.r > s.bodies[1].color.b);
        CHECK(sameScene(s, buildScene(st, in)));
        st.compareClip = kNoId;
        st.update(0.0);
        CHECK(buildScene(st, in).bodies.size() == 1);
    }
}
