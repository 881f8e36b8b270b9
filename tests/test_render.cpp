// Renderer: backends start (or fail clearly), GPU skinning equals CPU skinning, and a posed
// mannequin matches its golden image within tolerance.
#include <doctest/doctest.h>

#include <cstdio>

#include "core/body/mannequin.h"
#include "render/gl_api.h"
#include "render/motion_view.h"
#include "support.h"

using namespace mar;
using namespace mar::render;

namespace {


OffscreenRenderer* sharedRenderer(Backend b) {
    static std::unique_ptr<OffscreenRenderer> egl, osm;
    auto& slot = b == Backend::EGL ? egl : osm;
    if (!slot) {
        slot = std::make_unique<OffscreenRenderer>();
        if (Status st = slot->init(b, 320, 240, 0); !st) {
            MESSAGE((std::string(backendName(b)) + " renderer cannot start: " + st.message()));
            slot.reset();
        }
    }
    if (slot) slot->context().makeCurrent();
    return slot.get();
}

}  // namespace

TEST_CASE("unknown backends and bad sizes are rejected with a reason") {
    auto b = parseBackend("vulkan");
    REQUIRE_FALSE(b);
    CHECK(b.message().find("unknown backend") != std::string::npos);
    CHECK(parseBackend("osmesa").value() == Backend::OSMesa);
    CHECK(parseBackend("egl").value() == Backend::EGL);
    OffscreenRenderer* r = sharedRenderer(Backend::OSMesa);
    REQUIRE(r);
    RenderTarget t;
    CHECK_FALSE(t.create(0, 100));
    CHECK_FALSE(t.create(100, 999999));
    CHECK_FALSE(r->addMesh(BodyMesh{}));
}

TEST_CASE("both headless backends start a GL 3.3+ core context") {
    for (Backend b : {Backend::OSMesa, Backend::EGL}) {
        auto c = b == Backend::OSMesa ? createOSMesaContext() : createEGLContext();
        if (!c) {
            MESSAGE((std::string(backendName(b)) + " unavailable here: " + c.message()));
            continue;
        }
        GLint major = 0;
        gl::GetIntegerv(GL_MAJOR_VERSION, &major);
        CHECK(major >= 3);
        MESSAGE((*c)->description());
    }
}

TEST_CASE("GPU skinning agrees with CPU skinning") {
    BodyMesh mesh = buildMannequin();
    Pose pose = test::goldenPose();
    JointMatrices skin = skinningMatrices(mesh.skeleton, pose);
    std::vector<vec3> cpu;
    skinCPU(mesh, skin, cpu);
    for (Backend b : {Backend::OSMesa, Backend::EGL}) {
        OffscreenRenderer* r = sharedRenderer(b);
        if (!r && b == Backend::EGL) {
            MESSAGE((std::string(backendName(b)) + " unavailable; skipped"));
            continue;
        }
        REQUIRE(r);  // OSMesa (software) is always installed by the setup script
        auto h = r->addMesh(mesh);
        REQUIRE(h);
        // 1) Vertex positions captured from the vertex shader (transform feedback).
        auto gpu = r->renderer().captureSkinnedPositions(*h, skin);
        REQUIRE(gpu);
        REQUIRE(gpu->size() == cpu.size());
        float maxErr = 0;
        for (size_t i = 0; i < cpu.size(); ++i) maxErr = std::max(maxErr, glm::length((*gpu)[i] - cpu[i]));
        CHECK(maxErr < 1e-5f);
        // 2) Pixels: the GPU-skinned body and the CPU-skinned mesh (rest = skinned, identity
        //    skin) render to the same image.
        BodyMesh baked = mesh;
        std::vector<vec3> nrm;
        skinCPU(mesh, skin, baked.positions, &nrm);
        baked.normals = nrm;
        auto hb = r->addMesh(baked);
        REQUIRE(hb);
        Motion m = test::oneFrame(pose);
        ViewOptions v;
        Scene gpuScene = sceneAt(mesh, *h, m, 0, 320.0f / 240.0f, v);
        Scene cpuScene = gpuScene;
        cpuScene.bodies[0].mesh = *hb;
        cpuScene.bodies[0].skin.fill(mat4(1.0f));
        Image a = r->render(gpuScene), c = r->render(cpuScene);
        auto d = meanAbsDifference(a, c);
        REQUIRE(d);
        CHECK(*d < 2e-3);
        // A different pose must be visibly different, or the comparison proves nothing.
        Scene restScene = sceneAt(mesh, *h, test::oneFrame(Pose::rest()), 0, 320.0f / 240.0f, v);
        CHECK(*meanAbsDifference(a, r->render(restScene)) > 5e-3);
    }
}

TEST_CASE("golden image of a posed mannequin") {
    OffscreenRenderer* r = sharedRenderer(Backend::OSMesa);
    REQUIRE(r);
    BodyMesh mesh = buildMannequin();
    auto h = r->addMesh(mesh);
    REQUIRE(h);
    ViewOptions v;
    Image img = r->render(sceneAt(mesh, *h, test::oneFrame(test::goldenPose()), 0, 320.0f / 240.0f, v));
    auto golden = readPng(test::sourceDir() / "tests/golden/posed_mannequin_320x240.png");
    auto out = test::outputDir();
    if (!golden) {
        writePng(out / "posed_mannequin_actual.png", img);
        FAIL("golden image missing: ", golden.message(), " (actual written to ", (out / "posed_mannequin_actual.png").string(), ")");
    }
    auto d = meanAbsDifference(img, *golden);
    REQUIRE(d);
    if (*d >= 2e-2) {
        writePng(out / "posed_mannequin_actual.png", img);
        writePng(out / "posed_mannequin_diff.png", diffImage(img, *golden));
    }
    CHECK_MESSAGE(*d < 2e-2, "mean abs difference ", *d, "; see ", out.string());
    // The figure is actually there: the centre column differs from an empty scene.
    Scene empty;
    empty.camera = cameraFor(test::oneFrame(test::goldenPose()), 0, 320.0f / 240.0f, v);
    CHECK(*meanAbsDifference(img, r->render(empty)) > 0.01);
}

TEST_CASE("frame ranges parse and reject nonsense") {
    CHECK(parseFrameRange("0:10:5", 20).value() == std::vector<int>{0, 5, 10});
    CHECK(parseFrameRange(":", 3).value() == std::vector<int>{0, 1, 2});
    CHECK(parseFrameRange("-1", 3).value() == std::vector<int>{2});
    CHECK_FALSE(parseFrameRange("0:50", 20));
    CHECK_FALSE(parseFrameRange("5:2", 20));
    CHECK_FALSE(parseFrameRange("a:b", 20));
    CHECK_FALSE(parseFrameRange("0:10:0", 20));
    CHECK_FALSE(parseFrameRange("0:1:2:3", 20));
    CHECK_FALSE(parseFrameRange("0", 0));
}
