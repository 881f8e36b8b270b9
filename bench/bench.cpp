// marionette bench: prints median timings; never fails because of a figure.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <chrono>
#include <cstdio>
#include <functional>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>
#include <thread>

#include "app/cli.h"
#include "app/cmd_parse.h"
#include "app/edit_coverage.h"
#include "app/mocap_reference.h"
#include "bench/bench_character.h"
#include "bench/bench_editor.h"
#include "app/batch.h"
#include "bench/bench_goals.h"
#include "bench/bench_sheet.h"
#include "bench/bench_semantics.h"
#include "app/inputs.h"
#include "app/commands.h"
#include "core/body/mannequin.h"
#include "core/body/mannequin_cache.h"
#include "core/edit/operators.h"
#include "core/io/bvh.h"
#include "core/text/edit_parser.h"
#include "core/io/bvh_retarget.h"
#include "core/io/gltf_export.h"
#include "core/io/motion_file.h"
#include "core/metrics/metrics.h"
#include "core/motion/demo_motion.h"
#include "core/plan/catalog.h"
#include "core/synth/synth.h"
#include "core/timeline/compose_profile.h"
#include "core/timeline/composer.h"
#include "render/motion_view.h"

namespace mar::app {
namespace {

using Clock = std::chrono::steady_clock;

double processCpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return 1000.0 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Median wall and median process CPU time of `runs` calls of fn(), ms. On a machine other jobs
// saturate the wall time mostly measures waiting for a core; the CPU time is the work.
std::pair<double, double> medianWallCpuMs(int runs, const std::function<void()>& fn) {
    std::vector<double> w, c;
    for (int i = 0; i < runs; ++i) {
        auto a = Clock::now();
        double c0 = processCpuMs();
        fn();
        c.push_back(processCpuMs() - c0);
        w.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
    }
    std::sort(w.begin(), w.end());
    std::sort(c.begin(), c.end());
    return {w[w.size() / 2], c[c.size() / 2]};
}

// Median of `runs` timings of fn(), in milliseconds.
double medianMs(int runs, const std::function<void()>& fn) {
    std::vector<double> t;
    for (int i = 0; i < runs; ++i) {
        auto a = Clock::now();
        fn();
        t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

long peakRssKiB() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

// A mesh with SMPL's vertex count (6,890) and random 4-joint weights: skinning cost depends
// only on the vertex count and weights per vertex.
BodyMesh smplSizedMesh() {
    BodyMesh m = buildMannequin();
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> joint(0, kNumJoints - 1);
    size_t n = 6890;
    m.positions.resize(n, vec3(0, 1, 0));
    m.normals.resize(n, vec3(0, 1, 0));
    m.joints.resize(n);
    m.weights.resize(n);
    for (size_t i = 0; i < n; ++i) {
        m.joints[i] = {uint8_t(joint(rng)), uint8_t(joint(rng)), uint8_t(joint(rng)), uint8_t(joint(rng))};
        m.weights[i] = vec4(0.4f, 0.3f, 0.2f, 0.1f);
    }
    m.indices.resize((n / 3) * 3);
    for (size_t i = 0; i < m.indices.size(); ++i) m.indices[i] = static_cast<uint32_t>(i);
    return m;
}

// A synthetic project: half the clips back to back on lane 1 (whole-body actions), the rest as
// upper-body overlays with gaps on the other lanes.
timeline::Document benchDocument(double seconds, int lanes, int clipsPerMinute) {
    static const char* body[] = {"walk forward", "turn left", "jog forward", "walk backwards", "jump", "turn right",
                                 "side step to the left", "sit down", "stand up", "squat"};
    static const char* upper[] = {"wave with the right hand", "clap", "look left", "raise the left arm", "point forward",
                                  "shrug", "nod", "punch with the right hand", "scratch head", "drink"};
    timeline::Document d;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const int total = std::max(lanes, static_cast<int>(clipsPerMinute * seconds / 60.0));
    const int bodyClips = total / 2, perOverlay = (total - bodyClips) / std::max(1, lanes - 1);
    for (int l = 0; l < lanes; ++l) {
        timeline::LaneId id = timeline::addLane(d, "lane " + std::to_string(l + 1)).id;
        int n = l == 0 ? bodyClips : perOverlay;
        double slot = seconds / std::max(1, n);
        for (int k = 0; k < n; ++k) {
            // Lane 1 is covered back to back; overlays sit inside their slot with gaps around.
            double dur = l == 0 ? slot : slot * (0.4 + 0.4 * u01(rng));
            double t = l == 0 ? k * slot : k * slot + (slot - dur) * u01(rng);
            const char* p = l == 0 ? body[k % 10] : upper[(k + 3 * l) % 10];
            timeline::Clip& c = timeline::addClip(d, id, t, dur, p);
            c.seed = static_cast<uint32_t>(k + 1);
        }
    }
    return d;
}

// The procedural counterparts of the real reference clips, measured the same way.
int compareWithMocap(const std::string& dir) {
    int rc = runMocapReference(dir);
    struct Item {
        const char* label;
        ActionSpec spec;
    };
    auto mk = [](const char* id, std::optional<Direction> d = std::nullopt, std::optional<Side> s = std::nullopt) {
        ActionSpec a;
        a.action = id;
        a.params.direction = d;
        a.params.side = s;
        return a;
    };
    std::vector<Item> items = {{"walk", mk("walk")},
                               {"run", mk("run")},
                               {"walk backwards", mk("walk", Direction::Backward)},
                               {"wave right hand", mk("wave", std::nullopt, Side::Right)},
                               {"raise left hand", mk("raise_arm", Direction::Up, Side::Left)},
                               {"bow", mk("bow")},
                               {"kick (right)", mk("kick", std::nullopt, Side::Right)},
                               {"punch (right)", mk("punch", std::nullopt, Side::Right)}};
    std::printf("\nprocedural actions, measured the same way (seed 1, natural duration)\n");
    std::printf("  %-16s %6s %8s %8s %6s %7s %12s %12s\n", "action", "dur s", "v m/s", "cadence", "bob cm", "wave Hz",
                "wrist L/R m", "ankle L/R m");
    for (auto& it : items) {
        synth::SynthRequest r;
        r.spec = it.spec;
        auto out = synth::synthesize(r);
        if (!out) continue;
        MotionFigures f = measureMotion(out->motion);
        std::printf("  %-16s %6.2f %8.2f %8.0f %6.1f %7.2f %5.2f/%5.2f %5.2f/%5.2f\n", it.label, f.duration, f.netSpeed,
                    f.cadence, f.bobCm, f.waveHz, f.wristPeak[0], f.wristPeak[1], f.ankleFloor[0], f.ankleFloor[1]);
    }
    return rc;
}

// File I/O: BVH import speed, glb/fbx export of a 60 s clip, and the same work by assimp
// (assimp-utils) when it is installed, as a ratio.
int benchIo(int reps) {
    std::printf("file I/O (60 s clip, mannequin body)\n");
    synth::SynthRequest r;
    r.spec.action = "walk";
    r.duration = 60.0f;
    auto walk = synth::synthesize(r);
    if (!walk) return fail(walk.message());
    const Motion& m = walk->motion;
    auto tmp = std::filesystem::temp_directory_path() / ("marionette-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(tmp);
    auto bvh = tmp / "walk.bvh", glb = tmp / "walk.glb", fbx = tmp / "walk.fbx";
    if (Status s = writeBvh(m, bvh); !s) return fail(s.message());
    double mb = std::filesystem::file_size(bvh) / 1e6;
    double ours = medianMs(reps, [&] { (void)importBvhFile(bvh); });
    std::printf("  BVH import (%.1f MB, %d frames)  %8.1f ms = %6.1f MB/s\n", mb, m.numFrames(), ours, mb / (ours / 1000.0));
    BodyMesh body = buildMannequin();
    double glbMs = medianMs(std::max(3, reps / 3), [&] { (void)writeGlb(m, body, glb); });
    std::printf("  glb export                       %8.1f ms  (%.1f MB)\n", glbMs, std::filesystem::file_size(glb) / 1e6);
    double fbxMs = medianMs(std::max(3, reps / 3), [&] { (void)writeMotionFile(m, fbx); });
    std::printf("  fbx export (incl. mannequin)     %8.1f ms  (%.1f MB)\n", fbxMs, std::filesystem::file_size(fbx) / 1e6);
    if (std::system("command -v assimp > /dev/null 2>&1") == 0) {
        auto run = [&](const std::string& cmd) {
            return medianMs(3, [&] { (void)!std::system((cmd + " > /dev/null 2>&1").c_str()); });
        };
        double aImport = run("assimp info '" + bvh.string() + "'");
        double aExport = run("assimp export '" + glb.string() + "' '" + (tmp / "assimp.glb").string() + "'");
        std::printf("  assimp info on the same BVH      %8.1f ms  (ours is %.1fx %s, incl. process start)\n", aImport,
                    aImport > ours ? aImport / ours : ours / aImport, aImport > ours ? "faster" : "slower");
        std::printf("  assimp glb -> glb conversion     %8.1f ms  (ratio to our export %.2f)\n", aExport, aExport / glbMs);
    } else {
        std::printf("  assimp not installed (Debian assimp-utils): no side-by-side figures\n");
    }
    std::error_code ec;
    std::filesystem::remove_all(tmp, ec);
    return 0;
}

int benchTimeline(int reps, GoalTable* goals) {
    timeline::Document d = benchDocument(60.0, 4, 30);
    std::printf("timeline composition (%zu clips on %zu lanes, %.0f s)\n", d.clips.size(), d.lanes.size(), d.duration());
    std::vector<timeline::ComposeProfile> split;
    auto [cold, coldCpu] = medianWallCpuMs(std::max(3, reps / 5), [&] {
        timeline::Composer c;
        (void)c.compose(d);
        split.push_back(timeline::lastComposeProfile());
    });
    auto median = [&](double timeline::ComposeProfile::*field) {
        std::vector<double> v;
        for (const auto& p : split) v.push_back(p.*field);
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[v.size() / 2];
    };
    double genWall = median(&timeline::ComposeProfile::generateWallMs), genCpu = median(&timeline::ComposeProfile::generateCpuMs);
    double finWall = median(&timeline::ComposeProfile::composeWallMs), finCpu = median(&timeline::ComposeProfile::composeCpuMs);
    double coldLoad[3] = {-1, -1, -1};
    if (getloadavg(coldLoad, 3) < 1) coldLoad[0] = -1;
    timeline::Composer warm;
    (void)warm.compose(d);
    auto [cached, cachedCpu] = medianWallCpuMs(reps, [&] { (void)warm.compose(d); });
    // Editing one clip: a new seed for the last clip on lane 2 (regenerates it only).
    timeline::Clip* last = nullptr;
    for (auto& c : d.clips)
        if (c.lane == d.lanes[1].id) last = &c;
    int flip = 0;
    auto [edited, editedCpu] = medianWallCpuMs(reps, [&] {
        last->seed = 1000 + flip++;
        (void)warm.compose(d);
    });
    // Dragging a clip (moving it in time): nothing regenerates.
    auto [dragged, draggedCpu] = medianWallCpuMs(reps, [&] {
        last->start += (flip++ % 2) ? 0.1 : -0.1;
        (void)warm.compose(d);
    });
    // A clip in the middle of lane 1 edited: it and its lane successors regenerate.
    timeline::Clip* mid = nullptr;
    for (auto& c : d.clips)
        if (c.lane == d.lanes[0].id && c.start < d.duration() / 2) mid = &c;
    auto [midEdited, midEditedCpu] = medianWallCpuMs(std::max(3, reps / 3), [&] {
        mid->seed = 2000 + flip++;
        (void)warm.compose(d);
    });
    auto goal = [](double v, double target) { return v < target ? "met" : "NOT met"; };
    std::printf("  (wall ms, and CPU ms of the process: the machine may be shared)\n");
    std::printf("  cold compose                    %8.2f ms  CPU %8.2f ms  (goal < 30: %s)\n", cold, coldCpu, goal(cold, 30));
    std::printf("    of which generation           %8.2f ms  CPU %8.2f ms  (%d lanes in parallel, CPU/wall %.2f)\n", genWall, genCpu,
                split.empty() ? 0 : split.back().lanesGenerated, genCpu / std::max(1e-9, genWall));
    std::printf("    of which composition          %8.2f ms  CPU %8.2f ms  (blend, contacts, foot lock, clamp)\n", finWall, finCpu);
    std::printf("    cold CPU/wall %.2f on %u cores, load average %.2f %.2f %.2f\n", coldCpu / std::max(1e-9, cold),
                std::thread::hardware_concurrency(), coldLoad[0], coldLoad[1], coldLoad[2]);
    std::printf("  recompose, nothing changed      %8.3f ms  CPU %8.3f ms  (goal < 0.5: %s)\n", cached, cachedCpu, goal(std::min(cached, cachedCpu), 0.5));
    std::printf("  recompose after editing 1 clip  %8.2f ms  CPU %8.2f ms  (goal < 3: %s)\n", edited, editedCpu, goal(std::min(edited, editedCpu), 3));
    std::printf("  recompose after dragging 1 clip %8.2f ms  CPU %8.2f ms  (goal < 2: %s)\n", dragged, draggedCpu, goal(std::min(dragged, draggedCpu), 2));
    int successors = 0;
    for (const auto& c : d.clips) successors += c.lane == mid->lane && c.start > mid->start;
    std::printf("  mid lane-1 clip edited, +%d successors regenerated %6.2f ms  CPU %6.2f ms\n", successors, midEdited, midEditedCpu);
    if (goals) {
        // Single-threaded work: judged on its CPU time (what an idle machine's wall time is).
        // Cold composition generates lanes in parallel: judged on wall time.
        goals->add("compose 60 s/4 lanes/30 clips: nothing changed", fmt("%.3f ms", cached) + fmt(" (CPU %.3f)", cachedCpu), "< 0.5 ms", std::min(cached, cachedCpu) < 0.5);
        goals->add("compose 60 s: one clip edited", fmt("%.2f ms", edited) + fmt(" (CPU %.2f)", editedCpu), "< 3 ms (CPU)", std::min(edited, editedCpu) < 3);
        goals->add("compose 60 s: one clip dragged", fmt("%.2f ms", dragged) + fmt(" (CPU %.2f)", draggedCpu), "< 2 ms (CPU)", std::min(dragged, draggedCpu) < 2);
        goals->add("compose 60 s: cold", fmt("%.1f ms", cold) + fmt(" (CPU %.1f)", coldCpu), "< 30 ms (wall)", cold < 30);
    }
    double perMinute[3] = {0, 0, 0};
    int k = 0;
    for (double minutes : {1.0, 5.0, 10.0}) {
        timeline::Document big = benchDocument(minutes * 60.0, 4, 30);
        auto a = Clock::now();
        timeline::Composer c;
        auto r = c.compose(big);
        double ms = std::chrono::duration<double, std::milli>(Clock::now() - a).count();
        perMinute[k++] = ms / minutes;
        std::printf("  %4.0f min timeline (%4zu clips)  %8.1f ms cold, %d frames\n", minutes, big.clips.size(), ms, r.motion.numFrames());
    }
    if (goals) {
        // Linear: the cost per minute of the 10-minute timeline within 1.5x of the 1-minute one.
        double ratio = perMinute[2] / std::max(1e-9, perMinute[0]);
        goals->add("compose cost per minute, 1/5/10 min", fmt("%.0f", perMinute[0]) + fmt("/%.0f", perMinute[1]) + fmt("/%.0f ms", perMinute[2]),
                   "linear (10 min/1 min per minute <= 1.5)", ratio <= 1.5);
    }
    std::printf("  peak memory (max RSS)           %8.1f MiB\n", peakRssKiB() / 1024.0);
    return 0;
}

// Batch export and render as a user runs them: one job, then one per core (default --jobs).
// 100 clips each, as the goal reads (--quick: 20 and 10).
int benchBatch(GoalTable* goals, bool quick) {
    namespace fs = std::filesystem;
    fs::path tmp = fs::temp_directory_path() / ("marionette_bench_batch_" + std::to_string(::getpid()));
    fs::create_directories(tmp / "in");
    const int nExport = quick ? 20 : 100, nRender = quick ? 10 : 100;
    std::vector<std::string> inputs;
    for (int i = 0; i < nExport; ++i) {
        fs::path p = tmp / "in" / ("clip" + std::to_string(i) + ".json");
        (void)writeMotionFile(demoMotion(2.0f + 0.1f * i), p);
        inputs.push_back(p.string());
    }
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    struct Batch {
        double perSec, busy;
        int peak;
        double severalPct;
    };
    auto run = [&](const char* cmd, int n, int jobs, const char* ext) {
        std::vector<std::string> argv{self, cmd};
        argv.insert(argv.end(), inputs.begin(), inputs.begin() + n);
        fs::path out = tmp / (std::string(cmd) + std::to_string(jobs));
        fs::create_directories(out);
        for (auto s : {std::string("-o"), out.string(), std::string("--jobs"), std::to_string(jobs)}) argv.push_back(s);
        if (std::string(cmd) == "export") argv.insert(argv.end(), {"--format", ext});
        const std::string log = (out / "stdout.txt").string();
        ChildRun r = runChild(argv, log);
        // The command's own summary: how many items ran at once, and for how long several did.
        Concurrency c;
        std::ifstream in(log);
        for (std::string line; std::getline(in, line);) {
            double pct = 0;
            if (auto at = line.find("up to "); at != std::string::npos && std::sscanf(line.c_str() + at, "up to %d at once, several at once %lf%%", &c.peak, &pct) == 2)
                c.severalSecs = pct;
        }
        return Batch{r.ok ? n / (r.ms / 1000.0) : 0.0, r.cpuMs / std::max(1e-9, r.ms), c.peak, c.severalSecs};
    };
    double load[3] = {-1, -1, -1};
    if (getloadavg(load, 3) < 1) load[0] = -1;
    std::printf("batch (%d clips exported to glb, %d rendered; 1 job, then %u; load average %.2f on %u cores)\n", nExport, nRender,
                cores, load[0], cores);
    const Batch e1 = run("export", nExport, 1, "glb"), eN = run("export", nExport, static_cast<int>(cores), "glb");
    const Batch r1 = run("render", nRender, 1, ""), rN = run("render", nRender, static_cast<int>(cores), "");
    // Cores busy = CPU time / wall time: above 1 only when the work really ran on several cores. On
    // a loaded machine with sched_autogroup the whole session gets about one core, so the overlap
    // (items running at once, from the command's own clock) is what shows the workers side by side.
    for (auto [name, one, all] : {std::tuple{"export", e1, eN}, std::tuple{"render", r1, rN}})
        std::printf("  %s: %.1f clips/s with 1 job (%.2f cores busy), %.1f with %u (%.2f cores busy; up to %d at once, several at once %.0f%% of the wall time)\n",
                    name, one.perSec, one.busy, all.perSec, cores, all.busy, all.peak, all.severalPct);
    const double e1v = e1.perSec, eNv = eN.perSec, ec1 = e1.busy, ecN = eN.busy, r1v = r1.perSec, rNv = rN.perSec, rc1 = r1.busy, rcN = rN.busy;
    if (goals) {
        // Both cores used: CPU over wall above 1.5 cores, or clips/s up 1.5x (a quiet machine); the
        // overlap column says whether two workers ran at once even when the machine was not quiet.
        goals->add("batch export: clips/s, cores busy (1 job -> all)",
                   fmt("%.1f", e1v) + fmt(" -> %.1f/s", eNv) + fmt(", %.2f", ec1) + fmt(" -> %.2f", ecN) + fmt(", 2+ at once %.0f%%", eN.severalPct),
                   "both cores used (> 1.5)", eNv > 1.5 * e1v || ecN > 1.5);
        goals->add("batch render: clips/s, cores busy (1 job -> all)",
                   fmt("%.1f", r1v) + fmt(" -> %.1f/s", rNv) + fmt(", %.2f", rc1) + fmt(" -> %.2f", rcN) + fmt(", 2+ at once %.0f%%", rN.severalPct),
                   "both cores used (> 1.5)", rNv > 1.5 * r1v || rcN > 1.5);
    }
    std::error_code ec;
    fs::remove_all(tmp, ec);
    return 0;
}

const std::vector<OptionSpec> kBenchOptions = {
    {"--quick", false, "fewer repetitions"},
    {"--prompts", true, "prompt coverage of a text file (one prompt per line) instead of the timings"},
    {"--edits", true, "edit-text coverage of a file (one edit per line) and edit timing"},
    {"--character", false, "the user's character: 60 s clip retargeted onto a 65-bone rig made here, glb, bvh and fbx export, fbx read back"},
    {"--io", false, "file I/O figures: BVH import MB/s, glb/fbx export, assimp side by side"},
    {"--editor", false, "editor UI frame time, prompt-to-motion latency, peak memory (OSMesa)"},
    {"--sheet", false, "contact sheet and single-frame render commands: wall time and peak memory"},
    {"--peer", false, "with --sheet: Blender renders the same frames in the same run, when installed"},
    {"--editor-memory", false, "the editor with a 10-minute, 300-clip timeline: its peak memory"},
    {"--batch", false, "batch export and render of 100 clips (--quick: 20/10) with 1 job and one per core: clips/s, cores busy"},
    {"--timeline", false, "timeline composition figures only (cold, after one edit, 1/5/10 minute timelines)"},
    {"--mocap", true, "reference figures (speed, cadence, bob, wave rate, part activity) of the BVH files in a folder"},
    {"--naturalness", false, "naturalness figures, real clips (DIR... or ../shared/data) against both models, per action"},
    {"--per-seed", false, "with --naturalness: every seed's value next to the mean, '!' when out of the real range"},
    {"--action", true, "with --naturalness: only these actions, comma-separated (walk,run,jog,jump,punch,kick,dance,...)"},
    {"--semantics", false, "semantic checker: calibration on real captures, pass rate per category of the test set"},
    {"--seeds", true, "with --semantics: seeds, comma-separated (default 1,2,3)"},
    {"--every", true, "with --semantics: run every n-th case (default 1)"},
    {"--cases", true, "with --semantics: folder of prompts.tsv / edits.tsv (default tests/semantics of the source tree)"},
    {"--data", true, "with --semantics: the shared data folder for calibration (default ../shared/data)"},
    modelOption(),
    {"--help", false, "show this help"},
};

int semanticsBench(const Args& args) {
    SemanticsBenchOptions o;
    namespace fs = std::filesystem;
    o.casesDir = args.get("--cases").value_or(fs::exists("tests/semantics/prompts.tsv") ? "tests/semantics"
                                                                                       : MARIONETTE_SOURCE_DIR "/tests/semantics");
    o.dataDir = args.get("--data").value_or(fs::exists("../shared/data") ? "../shared/data" : MARIONETTE_SOURCE_DIR "/../shared/data");
    if (auto s = args.get("--seeds")) {
        o.seeds.clear();
        size_t a = 0;
        while (a <= s->size()) {
            size_t b = s->find(',', a);
            if (b == std::string::npos) b = s->size();
            auto v = parseInt(s->substr(a, b - a), "--seeds", 0, 2147483647L);
            if (!v) return fail(v.message());
            o.seeds.push_back(static_cast<uint32_t>(*v));
            a = b + 1;
        }
    }
    if (auto e = args.get("--every")) {
        auto v = parseInt(*e, "--every", 1, 1000);
        if (!v) return fail(v.message());
        o.every = *v;
    }
    auto models = modelsFromArgs(args);
    if (!models) return fail(models.message());
    o.model = models->defaultModel();
    o.modelName = args.get("--model").value_or("auto");
    return runSemanticsBench(o);
}

}  // namespace

int cmdBench(const ArgList& argv) {
    auto args = parseArgs(argv, kBenchOptions);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        std::printf("usage: marionette bench [--quick] | --naturalness [DIR...] | ...\nPrints median timings of the hot paths.\n\n%s", formatOptions(kBenchOptions).c_str());
        return 0;
    }
    if (args->has("--naturalness")) {
        std::vector<std::string> actions;
        if (auto a = args->get("--action")) {
            std::stringstream ss(*a);
            for (std::string x; std::getline(ss, x, ',');)
                if (!x.empty()) actions.push_back(x);
        }
        return runNaturalness(args->positional, args->has("--per-seed"), actions);
    }
    if (!args->positional.empty()) return fail("bench takes no positional arguments (except --naturalness DIR...)");
    if (args->has("--semantics")) return semanticsBench(*args);
    if (auto p = args->get("--prompts")) return runPromptCoverage(*p);
    if (auto e = args->get("--edits")) {
        int rc = runEditCoverage(*e);
        // Edit time on a 5 s clip (target < 5 ms median).
        const int reps = args->has("--quick") ? 5 : 15;
        std::printf("\nedit time, 5 s clip (median of %d)\n", reps);
        for (auto [prompt, text] : {std::pair{"walk", "walk faster"}, std::pair{"wave", "do it with the other hand"},
                                    std::pair{"wave", "raise the hand higher"}, std::pair{"walk", "tired"},
                                    std::pair{"jump", "one more time"}}) {
            synth::SynthRequest r;
            r.spec.action = prompt;
            r.duration = 5.0f;
            auto src = synth::synthesize(r);
            if (!src) continue;
            EditProgram prog = parseEdit(text);
            edit::EditContext ctx;
            ctx.sourceAction = r.spec;
            double ms = medianMs(reps, [&] { (void)edit::applyEdit(src->motion, prog, 1.0f, ctx); });
            std::printf("  %-6s + %-28s %6.2f ms\n", prompt, text, ms);
        }
        return rc;
    }
    if (auto d = args->get("--mocap")) return compareWithMocap(*d);
    if (args->has("--timeline")) {
        GoalTable goals;
        int rc = benchTimeline(args->has("--quick") ? 5 : 15, &goals);
        goals.print();
        return rc;
    }
    if (args->has("--editor-memory")) return runEditorMemory(benchDocument(600.0, 4, 30));
    if (args->has("--batch")) {
        GoalTable goals;
        int rc = benchBatch(&goals, args->has("--quick"));
        goals.print();
        return rc;
    }
    if (args->has("--editor")) return runEditorBench();
    if (args->has("--sheet")) {
        GoalTable goals;
        int rc = runSheetBench(args->has("--peer"), args->has("--quick") ? 3 : 5, &goals);
        goals.print();
        return rc;
    }
    if (args->has("--character")) return runCharacterBench(args->has("--quick") ? 3 : 7);
    if (args->has("--io")) return benchIo(args->has("--quick") ? 3 : 7);
    const int reps = args->has("--quick") ? 5 : 25;
    std::printf("marionette bench (median of %d runs)\n", reps);
    GoalTable goals;

    BodyMesh mannequin;
    double buildMs = medianMs(3, [&] { mannequin = meshMannequin(); });
    std::printf("  mannequin build                 %8.2f ms  (%zu vertices, %zu triangles)\n", buildMs,
                mannequin.numVertices(), mannequin.numTriangles());
    {
        const std::string bytes = encodeBodyMesh(mannequin);
        double readMs = medianMs(reps, [&] { (void)decodeBodyMesh(bytes); });
        std::printf("  mannequin from the disk cache   %8.2f ms  (%.0f KiB; goal: start-up < 150 ms)\n", readMs, bytes.size() / 1024.0);
        // Whole commands as a user runs them: process start, the body, the real work.
        namespace fs = std::filesystem;
        fs::path tmp = fs::temp_directory_path() / ("marionette_bench_start_" + std::to_string(::getpid()));
        fs::create_directories(tmp);
        Motion one = demoMotion(1.0f / 30.0f);
        (void)writeMotionFile(one, tmp / "one.json");
        const std::string self = fs::read_symlink("/proc/self/exe").string();
        // Whole child processes: wall time, and their CPU time (on a shared machine the wall time
        // mostly measures the wait for a core; the CPU time is what the command costs).
        const int n = std::max(3, reps / 5);
        ChildRun help = medianChild(n, {self, "--help"});
        ChildRun exp = medianChild(n, {self, "export", (tmp / "one.json").string(), "-o", (tmp / "one.glb").string()});
        ChildRun ren = medianChild(n, {self, "render", (tmp / "one.json").string(), "-o", (tmp / "one.png").string()});
        double load[1] = {-1};
        if (getloadavg(load, 1) < 1) load[0] = -1;
        std::printf("  command: --help                 %8.1f ms  (CPU %5.1f ms)\n", help.ms, help.cpuMs);
        std::printf("  command: export 1 frame to glb  %8.1f ms  (CPU %5.1f ms; goal < 150: %s; load average %.2f)\n", exp.ms, exp.cpuMs,
                    exp.ms < 150 ? "met" : exp.cpuMs < 150 ? "met in CPU time only" : "NOT met", load[0]);
        goals.add("start-up: export 1 frame to glb (whole command)", fmt("%.0f ms", exp.ms) + fmt(" (CPU %.0f ms)", exp.cpuMs), "< 150 ms",
                  exp.ms < 150);
        std::printf("  command: render 1 frame 640x480 %8.1f ms  (CPU %5.1f ms; goal < 400: %s)\n", ren.ms, ren.cpuMs,
                    ren.ms < 400 ? "met" : ren.cpuMs < 400 ? "met in CPU time only" : "NOT met");
        std::error_code ec;
        fs::remove_all(tmp, ec);
    }
    Motion demo = demoMotion(4.0f);
    std::vector<vec3> out, nrm;
    int f = 0;
    for (const BodyMesh* m : {&mannequin}) {
        double ms = medianMs(reps * 4, [&] {
            skinCPU(*m, skinningMatrices(m->skeleton, demo.frames[f++ % demo.numFrames()]), out, &nrm);
        });
        std::printf("  CPU skinning, mannequin         %8.3f ms/frame  (%zu vertices)\n", ms, m->numVertices());
    }
    BodyMesh smpl = smplSizedMesh();
    double smplMs = medianMs(reps * 4, [&] {
        skinCPU(smpl, skinningMatrices(smpl.skeleton, demo.frames[f++ % demo.numFrames()]), out, &nrm);
    });
    std::printf("  CPU skinning, 6,890-vertex mesh %8.3f ms/frame\n", smplMs);

    // Metrics of a 10-minute motion (18,001 frames at 30 fps, a boundary every walk cycle; target < 1 s).
    {
        synth::SynthRequest r;
        r.spec.action = "walk";
        auto walk = synth::synthesize(r);
        if (walk && walk->motion.numFrames() > 0) {
            const Motion& w = walk->motion;
            Motion m;
            m.fps = w.fps;
            m.skeleton = w.skeleton;
            m.frames.reserve(18001);
            while (m.numFrames() < 18001) m.frames.push_back(w.frames[m.numFrames() % w.numFrames()]);
            metrics::MetricsOptions opt;
            for (int b = w.numFrames(); b < m.numFrames(); b += w.numFrames()) opt.boundaries.push_back(b);
            double ms = medianMs(3, [&] { (void)metrics::computeMetrics(m, opt); });
            std::printf("  metrics, 10 min motion          %8.1f ms  (%d frames, %zu boundaries)\n", ms, m.numFrames(),
                        opt.boundaries.size());
        }
    }

    // Text-to-motion generation: a 10 s clip per action (target < 5 ms median).
    {
        std::vector<double> all;
        double walkMs = 0, worst = 0;
        std::string worstId;
        for (const auto& a : actionCatalog().actions()) {
            uint32_t seed = 1;
            double ms = medianMs(std::max(3, reps / 5), [&] {
                synth::SynthRequest r;
                r.spec.action = a.id;
                r.duration = 10.0f;
                r.seed = seed++;
                (void)synth::synthesize(r);
            });
            all.push_back(ms);
            if (a.id == "walk") walkMs = ms;
            if (ms > worst) {
                worst = ms;
                worstId = a.id;
            }
        }
        std::sort(all.begin(), all.end());
        std::printf("  generate a 10 s clip: walk      %8.2f ms; median over %zu actions %.2f ms; slowest %s %.2f ms\n",
                    walkMs, all.size(), all[all.size() / 2], worstId.c_str(), worst);
    }

    for (render::Backend b : {render::Backend::OSMesa, render::Backend::EGL}) {
        auto ctx = b == render::Backend::OSMesa ? render::createOSMesaContext() : render::createEGLContext();
        if (!ctx) {
            std::printf("  render %-7s unavailable: %s\n", render::backendName(b), ctx.message().c_str());
            continue;
        }
        ctx->reset();
        render::OffscreenRenderer r;
        if (Status s = r.init(b, 480, 270, 0); !s) {
            std::printf("  render %-7s unavailable: %s\n", render::backendName(b), s.message().c_str());
            continue;
        }
        auto h = r.addMesh(mannequin);
        if (!h) continue;
        std::printf("  render backend %s\n", r.context().description().c_str());
        for (auto [w, hh] : {std::pair{480, 270}, std::pair{1280, 720}}) {
            r.resize(w, hh, 0);
            float aspect = static_cast<float>(w) / hh;
            r.render(render::sceneAt(mannequin, *h, demo, 0, aspect, {}));  // warm-up
            double ms = medianMs(reps, [&] {
                r.render(render::sceneAt(mannequin, *h, demo, f++ % demo.numFrames(), aspect, {}));
            });
            std::printf("  render %-7s %4dx%-4d         %8.2f ms/frame = %6.1f fps (incl. readback)\n",
                        render::backendName(b), w, hh, ms, 1000.0 / ms);
        }
    }
    std::printf("  peak memory (max RSS)           %8.1f MiB\n\n", peakRssKiB() / 1024.0);
    int rc = benchTimeline(reps, &goals);
    std::printf("\n");
    rc |= runSheetBench(args->has("--peer"), args->has("--quick") ? 3 : 5, &goals);
    std::printf("\n");
    rc |= benchBatch(&goals, args->has("--quick"));
    {
        const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
        ChildRun ed = runChild({self, "bench", "--editor-memory"});
        std::printf("\neditor with a 10-minute, 300-clip timeline (child process): peak %.0f MiB%s\n", ed.peakMiB, ed.ok ? "" : " (failed)");
        goals.add("editor memory, 10 min / 300 clips", ed.ok ? fmt("%.0f MiB", ed.peakMiB) : "failed", "< 300 MiB", ed.ok && ed.peakMiB < 300);
    }
    goals.print();
    return rc;
}

}  // namespace mar::app
