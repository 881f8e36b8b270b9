// marionette render INPUT -o out.png (--frame N | --sheet --frames a:b:step)
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/batch.h"
#include "app/body_choice.h"
#include "app/cli.h"
#include "app/commands.h"
#include "app/inputs.h"
#include "core/io/motion_file.h"
#include "render/antialias.h"
#include "render/motion_view.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kRenderOptions = {
    {"-o", true, "output .png (frame or sheet), or .mp4 / .gif video through ffmpeg"},
    {"--frame", true, "render one frame (default 0; negative counts from the end)"},
    {"--sheet", false, "render a contact sheet of several frames"},
    {"--frames", true, "frames for the sheet, a:b:step (default: 8 frames spread over the motion)"},
    {"--cols", true, "tiles per row in a sheet (default 4)"},
    {"--size", true, "image (or tile) size WxH (default 640x480; 320x320 tiles for sheets)"},
    {"--backend", true, "cpu (default: the CPU rasteriser, no GL), osmesa, egl or auto (EGL, then OSMesa)"},
    {"--body", true, "SMPL model .npz to draw instead of the mannequin"},
    {"--skeleton", false, "draw the skeleton over the body"},
    {"--overlay", true, "also draw this motion as a translucent red body (source vs edit: INPUT is blue)"},
    {"--no-grid", false, "hide the ground grid"},
    {"--yaw", true, "camera yaw in degrees (0 = facing the character's rest front)"},
    {"--shard", true, "k/n: with several inputs, render only every n-th starting at the k-th"},
    {"--jobs", true, "N: with several inputs, N render processes at a time (default: one per core)"},
    modelOption(),
    {"--help", false, "show this help"},
};

void usage() {
    std::printf(
        "usage: marionette render INPUT.(json|bvh|glb|npz|txt) -o out.png [--frame N | --sheet [--frames a:b:step]]\n"
        "       marionette render INPUT -o out.mp4|out.gif [--frames a:b:step] [--size WxH]\n"
        "       marionette render INPUT... -o FOLDER [--sheet] [--shard k/n] [--jobs N]   (batch, with progress)\n"
        "Renders motions, or timelines (STMC .txt, project .json) composed with --model, headlessly\n"
        "(no display needed) to PNG frames, contact sheets or videos\n"
        "(videos need Debian's ffmpeg).\n\n%s",
        formatOptions(kRenderOptions).c_str());
}

}  // namespace

int cmdRender(const ArgList& argv) {
    auto args = parseArgs(argv, kRenderOptions);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        usage();
        return 0;
    }
    if (args->positional.empty()) return fail("render needs an input motion file (see --help)");
    auto out = args->get("-o");
    if (!out) return fail("render needs -o out.png (or .mp4/.gif, or a folder for several inputs)");
    if (args->positional.size() > 1) {
        // Batch: each input to FOLDER/<stem>.png, with progress; shards for job arrays.
        Shard shard;
        if (auto s = args->get("--shard")) {
            auto ps = parseShard(*s);
            if (!ps) return fail(ps.message());
            shard = *ps;
        }
        auto jobs = parseJobs(args->get("--jobs").value_or(""));
        if (!jobs) return fail(jobs.message());
        std::vector<size_t> mine;
        std::vector<ArgList> calls;
        for (size_t i = 0; i < args->positional.size(); ++i) {
            if (!shard.contains(i)) continue;
            auto dst = outputFor(args->positional[i], *out, "png", args->positional.size());
            if (!dst) return fail(dst.message());
            ArgList one;
            for (size_t k = 0; k < argv.size(); ++k) {
                if (argv[k] == "-o" || argv[k] == "--shard" || argv[k] == "--jobs") { ++k; continue; }
                bool positional = std::find(args->positional.begin(), args->positional.end(), argv[k]) != args->positional.end();
                bool isValue = k > 0 && argv[k - 1].size() > 1 && argv[k - 1][0] == '-' && args->values.count(argv[k - 1]);
                if (positional && !isValue) continue;
                one.push_back(argv[k]);
            }
            one.insert(one.begin(), args->positional[i]);
            one.push_back("-o");
            one.push_back(dst->string());
            mine.push_back(i);
            calls.push_back(std::move(one));
        }
        // One GL context per process: workers are forked before any GL exists and take the next
        // input from a counter in shared memory, so both cores stay busy to the end.
        size_t workers = *jobs > 0 ? static_cast<size_t>(*jobs) : std::max(1u, std::thread::hardware_concurrency());
        workers = std::max<size_t>(1, std::min(workers, calls.size()));
        struct Shared {
            std::atomic<size_t> next, done, failed;
        };
        // The counters, then each input's (start, end) seconds, which show whether workers overlapped.
        const size_t bytes = sizeof(Shared) + calls.size() * sizeof(std::pair<double, double>);
        void* mem = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
        if (mem == MAP_FAILED) return fail("cannot share the batch counter between render processes");
        auto* sh = new (mem) Shared{{0}, {0}, {0}};
        auto* spans = reinterpret_cast<std::pair<double, double>*>(static_cast<char*>(mem) + sizeof(Shared));
        const auto t0 = std::chrono::steady_clock::now();
        auto since = [&t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
        auto work = [&] {
            for (size_t k; (k = sh->next.fetch_add(1)) < calls.size();) {
                const double start = since();
                int rc = cmdRender(calls[k]);  // prints its own "wrote ..." line
                spans[k] = {start, since()};
                size_t d = sh->done.fetch_add(1) + 1;
                if (rc != 0) sh->failed.fetch_add(1);
                std::printf("  [%zu/%zu] %s\n", d, calls.size(), args->positional[mine[k]].c_str());
                std::fflush(stdout);
            }
        };
        std::fflush(stdout);
        std::vector<pid_t> kids;
        for (size_t w = 0; w < workers && workers > 1; ++w) {
            pid_t pid = fork();
            if (pid == 0) {
                work();
                std::fflush(stdout);
                _exit(0);
            }
            if (pid > 0) kids.push_back(pid);
        }
        if (kids.empty()) work();  // one job, or fork refused: render here
        bool crashed = false;
        for (pid_t pid : kids) {
            int status = 0;
            waitpid(pid, &status, 0);
            crashed |= !WIFEXITED(status) || WEXITSTATUS(status) != 0;
        }
        const size_t failed = sh->failed.load(), done = sh->done.load();
        const Concurrency c = concurrency(std::vector<std::pair<double, double>>(spans, spans + calls.size()));
        munmap(mem, bytes);
        const double secs = since();
        if (crashed || done < calls.size()) return fail("a render worker stopped early: " + std::to_string(calls.size() - done) + " inputs not rendered");
        std::printf("rendered %zu of %zu in %.2f s (%.1f clips/s, %zu processes; up to %d at once, several at once %.0f%% of the time)\n", done - failed,
                    calls.size(), secs, secs > 0 ? static_cast<double>(done - failed) / secs : 0.0, kids.empty() ? size_t(1) : kids.size(), c.peak,
                    secs > 0 ? 100.0 * c.severalSecs / secs : 0.0);
        if (failed) return fail(std::to_string(failed) + " of " + std::to_string(calls.size()) + " renders failed");
        return 0;
    }
    const std::string outExt = fileExtension(*out);
    const bool video = outExt == "mp4" || outExt == "gif";
    if (outExt != "png" && !video) return fail("render writes .png, .mp4 or .gif; '" + *out + "' is none of them");
    if (video && std::system("command -v ffmpeg > /dev/null 2>&1") != 0)
        return fail("video output needs ffmpeg, which is not installed (Debian package ffmpeg); PNG frames and sheets work without it");
    bool sheet = !video && (args->has("--sheet") || args->has("--frames"));
    if (sheet && args->has("--frame")) return fail("use either --frame or --sheet/--frames, not both");

    // The CPU rasteriser by default: it draws what the GL renderer draws (tests/test_soft_renderer)
    // without Mesa's start-up, ~0.3 s of CPU per command before the first pixel.
    render::Backend backend = render::Backend::CPU;
    if (auto b = args->get("--backend")) {
        auto pb = render::parseBackend(*b);
        if (!pb) return fail(pb.message());
        backend = *pb;
    }
    int w = sheet ? 320 : 640, h = sheet ? 320 : 480;
    if (auto s = args->get("--size")) {
        auto ps = parseSize(*s);
        if (!ps) return fail(ps.message());
        std::tie(w, h) = *ps;
    }
    int cols = 4;
    if (auto c = args->get("--cols")) {
        auto pc = parseInt(*c, "--cols", 1, 64);
        if (!pc) return fail(pc.message());
        cols = *pc;
    }
    render::ViewOptions view;
    view.skeleton = args->has("--skeleton");
    view.grid = !args->has("--no-grid");
    if (auto y = args->get("--yaw")) {
        auto py = parseNumber(*y, "--yaw", -3600, 3600);
        if (!py) return fail(py.message());
        view.yaw = deg2rad(static_cast<float>(*py));
    }

    // The model set (and its motion database index) only for timelines, which are composed, or
    // to refuse an unknown --model name.
    Result<Motion> motion = Result<Motion>::error("no input");
    if (isTimelineFile(args->positional[0]) || args->has("--model")) {
        auto models = modelsFromArgs(*args);
        if (!models) return fail(models.message());
        motion = loadMotionOrTimeline(args->positional[0], *models);
    } else {
        motion = readMotionFile(args->positional[0]);
    }
    if (!motion) return fail(motion.message());
    std::vector<int> frames;
    if (video) {
        auto pf = render::parseFrameRange(args->get("--frames").value_or(":"), motion->numFrames());
        if (!pf && !args->has("--frames")) {  // long motions: every frame, up to the sheet cap per call
            frames.clear();
            for (int f = 0; f < motion->numFrames(); ++f) frames.push_back(f);
        } else if (!pf) {
            return fail(pf.message());
        } else {
            frames = *pf;
        }
    } else if (sheet) {
        std::string spec;
        if (auto f = args->get("--frames")) spec = *f;
        else spec = "0:" + std::to_string(motion->numFrames() - 1) + ":" + std::to_string(std::max(1, (motion->numFrames() - 1) / 7));
        auto pf = render::parseFrameRange(spec, motion->numFrames());
        if (!pf) return fail(pf.message());
        frames = *pf;
    } else {
        std::string spec = args->get("--frame").value_or("0");
        auto pf = parseInt(spec, "--frame", -100000000, 100000000);
        if (!pf) return fail(pf.message());
        auto r = render::parseFrameRange(spec, motion->numFrames());
        if (!r) return fail(r.message());
        frames = *r;
    }
    if (!video && static_cast<long>(w) * h * static_cast<long>(frames.size()) > 400L * 1000 * 1000)
        return fail("the requested sheet is too large (more than 400 megapixels)");

    auto body = loadBody(args->get("--body"));
    if (!body) return fail(body.message());
    render::OffscreenRenderer r;
    std::vector<std::string> log;
    // Single-sampled, edges smoothed on the CPU afterwards: llvmpipe's MSAA was ~40% of a sheet's CPU.
    if (Status s = r.init(backend, w, h, 0, &log); !s) return fail(s.message());
    for (const auto& l : log) std::fprintf(stderr, "marionette: %s; trying the next backend\n", l.c_str());
    auto handle = r.addMesh(*body);
    if (!handle) return fail(handle.message());
    if (video) {
        // Frames to a temporary folder, then ffmpeg (H.264 mp4, or a palette-optimised gif).
        std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("marionette-video-" + std::to_string(::getpid()));
        std::error_code ec;
        std::filesystem::create_directories(tmp, ec);
        if (ec) return fail("cannot create a temporary folder: " + ec.message());
        float aspect = static_cast<float>(w) / static_cast<float>(h);
        for (size_t i = 0; i < frames.size(); ++i) {
            render::Image img = r.render(render::sceneAt(*body, *handle, *motion, frames[i], aspect, view));
            render::smoothEdges(img);
            char name[32];
            std::snprintf(name, sizeof name, "f%06zu.png", i);
            if (Status s = render::writePng(tmp / name, img); !s) return fail(s.message());
        }
        int fps = static_cast<int>(std::lround(motion->fps));
        std::string cmd = "ffmpeg -loglevel error -y -framerate " + std::to_string(fps) + " -i '" + (tmp / "f%06d.png").string() + "' ";
        cmd += outExt == "gif" ? "-vf 'split[a][b];[a]palettegen[p];[b][p]paletteuse' "
                               : "-c:v libx264 -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' ";
        cmd += "'" + *out + "'";
        int rc = std::system(cmd.c_str());
        std::filesystem::remove_all(tmp, ec);
        if (rc != 0) return fail("ffmpeg failed to write '" + *out + "'");
        std::printf("wrote %s (%zu frames at %d fps, %dx%d)\n", out->c_str(), frames.size(), fps, w, h);
        return 0;
    }
    std::optional<Motion> overlay;
    if (auto o = args->get("--overlay")) {
        auto om = readMotionFile(*o);
        if (!om) return fail("overlay: " + om.message());
        overlay = std::move(*om);
    }
    render::Image img = render::contactSheet(r, *body, *handle, *motion, frames, sheet ? cols : 1, view, overlay ? &*overlay : nullptr);
    render::smoothEdges(img);
    if (Status s = render::writePng(*out, img); !s) return fail(s.message());
    std::printf("wrote %s (%dx%d, %zu frame%s, %s)\n", out->c_str(), img.width, img.height, frames.size(),
                frames.size() == 1 ? "" : "s", r.description().c_str());
    return 0;
}

}  // namespace mar::app
