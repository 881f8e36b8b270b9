#include "bench/bench_sheet.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/io/motion_file.h"
#include "core/motion/demo_motion.h"

namespace mar::app {
namespace {
namespace fs = std::filesystem;

struct RunFigures {
    double ms = 0;
    double peakMiB = 0;
    bool ok = false;
};

// Runs argv as a child, timing it and reading its own peak RSS (not ours) from wait4.
RunFigures runChild(const std::vector<std::string>& argv) {
    RunFigures r;
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    auto t0 = std::chrono::steady_clock::now();
    pid_t pid = fork();
    if (pid == 0) {
        FILE* devnull = std::fopen("/dev/null", "w");
        if (devnull) {
            dup2(fileno(devnull), 1);
            dup2(fileno(devnull), 2);
        }
        execvp(a[0], a.data());
        _exit(127);
    }
    if (pid < 0) return r;
    int status = 0;
    rusage ru{};
    if (wait4(pid, &status, 0, &ru) < 0) return r;
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    r.peakMiB = ru.ru_maxrss / 1024.0;
    r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    return r;
}

RunFigures median(int reps, const std::vector<std::string>& argv) {
    std::vector<RunFigures> runs;
    for (int i = 0; i < reps; ++i) runs.push_back(runChild(argv));
    std::sort(runs.begin(), runs.end(), [](const RunFigures& a, const RunFigures& b) { return a.ms < b.ms; });
    RunFigures m = runs[runs.size() / 2];
    for (const auto& r : runs) m.ok = m.ok && r.ok;
    return m;
}

bool haveBlender() { return std::system("command -v blender > /dev/null 2>&1") == 0; }

// Imports our glb and renders frames 0, 13, ... 143 at 480x270 with the workbench engine.
const char* kBlenderScript = R"PY(
import bpy, sys
glb, out = sys.argv[sys.argv.index("--") + 1:][:2]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb)
scene = bpy.context.scene
scene.render.engine = "BLENDER_WORKBENCH"
scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 480, 270, 100
scene.render.fps = 30
cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam"))
scene.collection.objects.link(cam)
cam.location = (0.0, -4.5, 1.0)
cam.rotation_euler = (1.5708, 0.0, 0.0)
scene.camera = cam
for i, f in enumerate(range(0, 144, 13)):
    scene.frame_set(f)
    scene.render.filepath = "%s/frame_%02d.png" % (out, i)
    bpy.ops.render.render(write_still=True)
)PY";

}  // namespace

int runSheetBench(bool peer, int reps) {
    fs::path tmp = fs::temp_directory_path() / ("marionette_bench_sheet_" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    Motion clip = demoMotion(5.0f);
    if (Status s = writeMotionFile(clip, tmp / "clip.json"); !s) {
        std::fprintf(stderr, "bench: %s\n", s.message().c_str());
        return 1;
    }
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    std::printf("contact sheet: 12 frames of a 5 s clip, 480x270 tiles (median of %d whole commands)\n", reps);
    RunFigures ours = median(reps, {self, "render", (tmp / "clip.json").string(), "-o", (tmp / "sheet.png").string(), "--sheet",
                                    "--frames", "0:150:13", "--size", "480x270"});
    if (!ours.ok) {
        std::fprintf(stderr, "bench: the contact sheet command failed\n");
        return 1;
    }
    std::printf("  marionette render --sheet       %8.0f ms  peak %6.1f MiB  (goal < 100 MiB: %s)\n", ours.ms, ours.peakMiB,
                ours.peakMiB < 100 ? "met" : "NOT met");
    RunFigures one = median(reps, {self, "render", (tmp / "clip.json").string(), "-o", (tmp / "one.png").string(), "--frame", "30"});
    std::printf("  marionette render --frame       %8.0f ms  peak %6.1f MiB  (goal < 400 ms: %s)\n", one.ms, one.peakMiB,
                one.ms < 400 ? "met" : "NOT met");
    if (peer) {
        if (!haveBlender()) {
            std::printf("  peer: blender is not installed (Debian package blender): no side-by-side figure\n");
        } else {
            (void)writeMotionFile(clip, tmp / "clip.glb");
            std::ofstream(tmp / "sheet.py") << kBlenderScript;
            fs::create_directories(tmp / "blender");
            RunFigures b = median(std::max(1, reps / 2), {"blender", "-b", "--factory-startup", "-noaudio", "--python", (tmp / "sheet.py").string(),
                                                          "--", (tmp / "clip.glb").string(), (tmp / "blender").string()});
            if (!b.ok) std::printf("  peer: blender failed to render the frames\n");
            else
                std::printf("  blender 12 frames (workbench)   %8.0f ms  peak %6.1f MiB  -> we are %.1fx faster (goal >= 10x: %s)\n", b.ms,
                            b.peakMiB, b.ms / ours.ms, b.ms / ours.ms >= 10 ? "met" : "NOT met");
        }
    }
    std::error_code ec;
    fs::remove_all(tmp, ec);
    return 0;
}

}  // namespace mar::app
