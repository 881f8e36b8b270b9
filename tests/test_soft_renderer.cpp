// CPU rasteriser (render/soft_renderer): matches the GL golden image and the GL renderer's output
// for the scenes `marionette render` draws (plain, ghost overlay, skeleton, no grid), without a GL context.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>

#include "core/body/mannequin.h"
#include "render/motion_view.h"
#include "support.h"

using namespace mar;
using namespace mar::render;

namespace {


// Share of pixels whose largest channel difference exceeds 8/255.
double offPixels(const Image& a, const Image& b) {
    size_t off = 0;
    for (size_t i = 0; i < a.rgba.size(); i += 4) {
        int d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])));
        off += d > 8;
    }
    return static_cast<double>(off) / static_cast<double>(a.rgba.size() / 4);
}

}  // namespace

TEST_CASE("the CPU rasteriser matches the GL golden image of a posed mannequin") {
    OffscreenRenderer r;
    REQUIRE(r.init(Backend::CPU, 320, 240));
    CHECK_FALSE(r.usesGL());
    BodyMesh mesh = buildMannequin();
    auto h = r.addMesh(mesh);
    REQUIRE(h);
    ViewOptions v;
    Image img = r.render(sceneAt(mesh, *h, test::oneFrame(test::goldenPose()), 0, 320.0f / 240.0f, v));
    REQUIRE(img.width == 320);
    REQUIRE(img.height == 240);
    auto golden = readPng(test::sourceDir() / "tests/golden/posed_mannequin_320x240.png");
    REQUIRE(golden);
    double d = *meanAbsDifference(img, *golden), off = offPixels(img, *golden);
    std::printf("CPU rasteriser vs GL golden: mean abs difference %.4f, %.2f%% of pixels off by > 8/255\n", d, 100 * off);
    if (d >= 2e-3) writePng(test::outputDir() / "soft_posed_actual.png", img);
    CHECK(d < 2e-3);
    CHECK(off < 0.005);
    // The figure is drawn: an empty scene and another pose differ clearly.
    Scene empty;
    empty.camera = cameraFor(test::oneFrame(test::goldenPose()), 0, 320.0f / 240.0f, v);
    CHECK(*meanAbsDifference(img, r.render(empty)) > 0.01);
    CHECK(*meanAbsDifference(img, r.render(sceneAt(mesh, *h, test::oneFrame(Pose::rest()), 0, 320.0f / 240.0f, v))) > 5e-3);
}

TEST_CASE("the CPU rasteriser draws what the GL renderer draws: ghosts, skeleton, no grid") {
    OffscreenRenderer gl;
    if (Status s = gl.init(Backend::OSMesa, 480, 270, 0); !s) {
        MESSAGE("no GL context here, skipping the side-by-side comparison: " << s.message());
        return;
    }
    OffscreenRenderer cpu;
    REQUIRE(cpu.init(Backend::CPU, 480, 270));
    BodyMesh mesh = buildMannequin();
    auto hg = gl.addMesh(mesh), hc = cpu.addMesh(mesh);
    REQUIRE(hg);
    REQUIRE(hc);
    const float aspect = 480.0f / 270.0f;
    for (int variant = 0; variant < 4; ++variant) {
        ViewOptions v;
        v.skeleton = variant == 2;
        v.grid = variant != 3;
        v.yaw = 0.4f * variant;
        auto scene = [&](int handle) {
            Scene s = sceneAt(mesh, handle, test::oneFrame(test::goldenPose()), 0, aspect, v);
            if (variant == 1) {  // the edit overlay: blue source, translucent red edit
                s.bodies[0].color = vec3(0.15f, 0.35f, 0.9f);
                BodyDraw ghost = bodyAt(mesh, handle, test::oneFrame(Pose::rest()), 0);
                ghost.color = vec3(0.9f, 0.15f, 0.12f);
                ghost.alpha = 0.45f;
                ghost.castShadow = false;
                s.bodies.push_back(ghost);
            }
            return s;
        };
        Image a = gl.render(scene(*hg)), b = cpu.render(scene(*hc));
        double d = *meanAbsDifference(a, b), off = offPixels(a, b);
        std::printf("variant %d: CPU vs GL mean abs difference %.4f, %.2f%% of pixels off by > 8/255\n", variant, d, 100 * off);
        if (d >= 2e-3 || off >= 0.005) {
            writePng(test::outputDir() / ("soft_vs_gl_" + std::to_string(variant) + ".png"), diffImage(a, b));
        }
        CHECK(d < 2e-3);
        CHECK(off < 0.005);
    }
}

TEST_CASE("a tile drawn into a sheet equals the tile drawn alone") {
    OffscreenRenderer r;
    REQUIRE(r.init(Backend::CPU, 64, 48));
    BodyMesh mesh = buildMannequin();
    auto h = r.addMesh(mesh);
    REQUIRE(h);
    Scene s = sceneAt(mesh, *h, test::oneFrame(test::goldenPose()), 0, 64.0f / 48.0f, ViewOptions{});
    Image alone = r.render(s);
    Image sheet(64 * 2 + 3, 48 + 5);
    r.renderInto(s, sheet, 67, 5);
    bool same = true;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64 * 4; ++x) same &= alone.pixel(0, y)[x] == sheet.pixel(67, 5 + y)[x];
    CHECK(same);
    CHECK(sheet.pixel(0, 0)[3] == 0);  // outside the tile: untouched
    Image small(10, 10);
    r.renderInto(s, small, 0, 0);  // does not fit: clipped, nothing written past the image
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10 * 4; ++x) same &= alone.pixel(0, y)[x] == small.pixel(0, y)[x];
    CHECK(same);
}

TEST_CASE("tiles drawn on several threads equal tiles drawn one by one") {
    OffscreenRenderer r;
    REQUIRE(r.init(Backend::CPU, 48, 40));
    BodyMesh mesh = buildMannequin();
    auto h = r.addMesh(mesh);
    REQUIRE(h);
    std::vector<Scene> scenes;
    std::vector<std::pair<int, int>> at;
    for (int i = 0; i < 7; ++i) {
        ViewOptions v;
        v.yaw = 0.5f * i;
        scenes.push_back(sceneAt(mesh, *h, test::oneFrame(i % 2 ? test::goldenPose() : Pose::rest()), 0, 48.0f / 40.0f, v));
        at.emplace_back((i % 4) * 48, (i / 4) * 40);
    }
    Image par(4 * 48, 2 * 40), seq(4 * 48, 2 * 40);
    r.renderTiles(scenes, par, at);
    for (size_t i = 0; i < scenes.size(); ++i) r.renderInto(scenes[i], seq, at[i].first, at[i].second);
    CHECK(par.rgba == seq.rgba);
    CHECK(*meanAbsDifference(par, Image(4 * 48, 2 * 40)) > 0.1);  // something was drawn
}

TEST_CASE("a render into reused buffers equals a render by a fresh renderer") {
    // The visibility buffer and depth are reset only where bodies can be: a second scene whose body
    // stands elsewhere must not see the first one's fragments.
    BodyMesh mesh = buildMannequin();
    auto draw = [&](OffscreenRenderer& r, int h, float yaw, bool pose) {
        ViewOptions v;
        v.yaw = yaw;
        return r.render(sceneAt(mesh, h, test::oneFrame(pose ? test::goldenPose() : Pose::rest()), 0, 80.0f / 60.0f, v));
    };
    OffscreenRenderer used, fresh;
    REQUIRE(used.init(Backend::CPU, 80, 60));
    REQUIRE(fresh.init(Backend::CPU, 80, 60));
    auto hu = used.addMesh(mesh), hf = fresh.addMesh(mesh);
    REQUIRE(hu);
    REQUIRE(hf);
    Image first = draw(used, *hu, 0.0f, true);
    Image second = draw(used, *hu, 2.0f, false);
    CHECK(second.rgba == draw(fresh, *hf, 2.0f, false).rgba);
    CHECK(first.rgba != second.rgba);
}

TEST_CASE("skipping a closed body's back faces leaves the image as drawing both sides") {
    // The mannequin is closed and wound outward, so its back faces are skipped. One extra triangle
    // far below the ground opens the mesh: that copy is drawn with both sides, as GL draws it.
    BodyMesh closed = buildMannequin();
    BodyMesh open = closed;
    const uint32_t base = static_cast<uint32_t>(open.positions.size());
    for (const vec3& p : {vec3(0.0f, -50.0f, 0.0f), vec3(0.1f, -50.0f, 0.0f), vec3(0.0f, -50.0f, 0.1f)}) {
        open.positions.push_back(p);
        open.normals.push_back(vec3(0.0f, 1.0f, 0.0f));
        open.joints.push_back(open.joints[0]);
        open.weights.push_back(open.weights[0]);
    }
    open.indices.insert(open.indices.end(), {base, base + 1, base + 2});
    REQUIRE(open.validate());
    for (float yaw : {0.0f, 2.3f}) {
        ViewOptions v;
        v.yaw = yaw;
        auto draw = [&](const BodyMesh& m) {
            OffscreenRenderer r;
            REQUIRE(r.init(Backend::CPU, 160, 120));
            auto h = r.addMesh(m);
            REQUIRE(h);
            return r.render(sceneAt(m, *h, test::oneFrame(test::goldenPose()), 0, 160.0f / 120.0f, v));
        };
        const Image a = draw(closed), b = draw(open);
        CHECK(offPixels(a, b) < 0.001);
    }
    // Turned inside out (wound inward), the body is not taken for closed-outward: its faces seen
    // from the camera are drawn, so it still covers the same pixels as the mannequin.
    BodyMesh inward = closed;
    for (size_t t = 0; t + 2 < inward.indices.size(); t += 3) std::swap(inward.indices[t + 1], inward.indices[t + 2]);
    OffscreenRenderer r;
    REQUIRE(r.init(Backend::CPU, 160, 120));
    auto hc = r.addMesh(closed), hi = r.addMesh(inward);
    REQUIRE(hc);
    REQUIRE(hi);
    const Scene sc = sceneAt(closed, *hc, test::oneFrame(test::goldenPose()), 0, 160.0f / 120.0f, ViewOptions{});
    Scene si = sc;
    si.bodies[0].mesh = *hi;
    CHECK(offPixels(r.render(sc), r.render(si)) < 0.005);
}
