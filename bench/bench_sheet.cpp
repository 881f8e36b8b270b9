#include "bench/bench_sheet.h"

#include "bench/bench_goals.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/io/motion_file.h"
#include "core/motion/demo_motion.h"

namespace mar::app {
namespace {
namespace fs = std::filesystem;

using RunFigures = ChildRun;
RunFigures median(int reps, const std::vector<std::string>& argv) { return medianChild(reps, argv); }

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

int runSheetBench(bool peer, int reps, GoalTable* goals) {
    fs::path tmp = fs::temp_directory_path() / ("marionette_bench_sheet_" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    Motion clip = demoMotion(5.0f);
    if (Status s = writeMotionFile(clip, tmp / "clip.json"); !s) {
        std::fprintf(stderr, "bench: %s\n", s.message().c_str());
        return 1;
    }
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    // Other work on the machine inflates wall times; only same-run ratios compare across runs.
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) < 1) load[0] = -1;
    std::printf("contact sheet: 12 frames of a 5 s clip, 480x270 tiles (median of %d whole commands; load average %.2f on %u cores)\n",
                reps, load[0], std::thread::hardware_concurrency());
    const std::vector<std::string> sheetCmd{self, "render", (tmp / "clip.json").string(), "-o", (tmp / "sheet.png").string(), "--sheet",
                                            "--frames", "0:150:13", "--size", "480x270"};
    const bool withBlender = peer && haveBlender();
    if (peer && !withBlender) std::printf("  peer: blender is not installed (Debian package blender): no side-by-side figure\n");
    std::vector<std::string> blenderCmd;
    if (withBlender) {
        (void)writeMotionFile(clip, tmp / "clip.glb");
        std::ofstream(tmp / "sheet.py") << kBlenderScript;
        fs::create_directories(tmp / "blender");
        blenderCmd = {"blender", "-b", "--factory-startup", "-noaudio", "--python", (tmp / "sheet.py").string(), "--", (tmp / "clip.glb").string(),
                      (tmp / "blender").string()};
    }
    // Ours and Blender alternate, so a change in the machine's load hits both sides alike; each
    // side is the median of its tries, by wall and by CPU time separately.
    std::vector<RunFigures> oursRuns, blenderRuns;
    bool oursOk = true, blenderOk = withBlender;
    for (int k = 0; k < std::max(1, reps); ++k) {
        oursRuns.push_back(runChild(sheetCmd));
        oursOk = oursOk && oursRuns.back().ok;
        if (withBlender && blenderOk) {
            blenderRuns.push_back(runChild(blenderCmd));
            blenderOk = blenderRuns.back().ok;
        }
    }
    if (!oursOk) {
        std::fprintf(stderr, "bench: the contact sheet command failed\n");
        return 1;
    }
    auto med = [](std::vector<RunFigures> runs, double RunFigures::*field) {
        std::sort(runs.begin(), runs.end(), [&](const RunFigures& x, const RunFigures& y) { return x.*field < y.*field; });
        return runs[runs.size() / 2].*field;
    };
    const double oursMs = med(oursRuns, &RunFigures::ms), oursCpu = med(oursRuns, &RunFigures::cpuMs), oursMiB = med(oursRuns, &RunFigures::peakMiB);
    std::printf("  marionette render --sheet       %8.0f ms  (CPU %4.0f ms)  peak %6.1f MiB  (goal < 100 MiB: %s)\n", oursMs, oursCpu, oursMiB,
                oursMiB < 100 ? "met" : "NOT met");
    RunFigures one = median(reps, {self, "render", (tmp / "clip.json").string(), "-o", (tmp / "one.png").string(), "--frame", "30"});
    std::printf("  marionette render --frame       %8.0f ms  (CPU %4.0f ms)  peak %6.1f MiB  (goal < 400 ms: %s)\n", one.ms, one.cpuMs, one.peakMiB,
                one.ms < 400 ? "met" : "NOT met");
    if (goals) {
        goals->add("contact sheet peak memory", fmt("%.1f MiB", oursMiB), "< 100 MiB", oursMiB < 100);
        goals->add("single-frame render command", fmt("%.0f ms", one.ms), "< 400 ms", one.ms < 400);
    }
    bool blenderRan = false;
    if (withBlender && !blenderOk) std::printf("  peer: blender failed to render the frames\n");
    if (withBlender && blenderOk) {
        blenderRan = true;
        const double bMs = med(blenderRuns, &RunFigures::ms), bCpu = med(blenderRuns, &RunFigures::cpuMs), bMiB = med(blenderRuns, &RunFigures::peakMiB);
        const double wall = bMs / std::max(1e-9, oursMs), cpu = bCpu / std::max(1e-9, oursCpu);
        // Each pair (ours, then Blender straight after) as its own try: the worst shows how stable the ratio is.
        double worst = 1e30, best = 0;
        for (size_t k = 0; k < blenderRuns.size(); ++k) {
            const double r = blenderRuns[k].ms / std::max(1e-9, oursRuns[k].ms);
            worst = std::min(worst, r), best = std::max(best, r);
        }
        std::printf("  blender 12 frames (workbench)   %8.0f ms  (CPU %4.0f ms)  peak %6.1f MiB\n", bMs, bCpu, bMiB);
        std::printf("  ratio, medians of %d alternated tries: wall %.1fx, CPU %.1fx; per try (wall) %.1fx .. %.1fx (goal >= 10x: %s)\n",
                    static_cast<int>(blenderRuns.size()), wall, cpu, worst, best, wall >= 10 && cpu >= 10 ? "met" : "NOT met");
        if (goals)
            goals->add("contact sheet vs Blender (same run)",
                       fmt("%.1fx wall", wall) + fmt(", %.1fx CPU", cpu) + fmt(", worst try %.1fx", worst) + fmt(" (%.0f ms", oursMs) + fmt(" vs %.0f ms)", bMs),
                       ">= 10x", wall >= 10 && cpu >= 10);
    }
    if (goals && !blenderRan)
        goals->add("contact sheet vs Blender (same run)", peer ? "blender not run" : "not run (add --peer)", ">= 10x", false);
    std::error_code ec;
    fs::remove_all(tmp, ec);
    return 0;
}

}  // namespace mar::app
