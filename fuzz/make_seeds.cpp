// Writes the binary seeds that are too big when exported with the mannequin: a .glb and an .fbx
// of a motion JSON with a one-triangle body (as tests/test_fbx.cpp's tinyBody), and the motion as
// an AMASS-style .npz. Usage: fuzz_make_seeds MOTION.json OUTDIR (target fuzz_make_seeds).
#include <cstdio>
#include <filesystem>

#include "core/io/amass_npz.h"
#include "core/io/fbx_writer.h"
#include "core/io/gltf_export.h"
#include "core/io/motion_json.h"

using namespace mar;

int main(int argc, char** argv) {
    if (argc != 3) { std::fprintf(stderr, "usage: fuzz_make_seeds MOTION.json OUTDIR\n"); return 2; }
    auto m = readMotionJson(argv[1]);
    if (!m) { std::fprintf(stderr, "%s\n", m.message().c_str()); return 1; }
    BodyMesh b;
    b.name = "tiny";
    b.skeleton = m.value().skeleton;
    const auto rest = b.skeleton.restPositions();
    b.positions = {rest[Head], rest[LeftWrist], rest[RightAnkle]};
    b.indices = {0, 1, 2};
    b.joints = {{Head, 0, 0, 0}, {LeftWrist, LeftElbow, 0, 0}, {RightAnkle, 0, 0, 0}};
    b.weights = {vec4(1, 0, 0, 0), vec4(0.6f, 0.4f, 0, 0), vec4(1, 0, 0, 0)};
    b.computeNormals();
    const std::filesystem::path out = argv[2];
    for (const Status& s : {writeGlb(m.value(), b, out / "tiny.glb"), writeFbx(m.value(), b, out / "tiny.fbx"),
                            writeAmassNpz(m.value(), out / "tiny_amass.npz")})
        if (!s) { std::fprintf(stderr, "%s\n", s.message().c_str()); return 1; }
    return 0;
}
