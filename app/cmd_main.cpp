// `marionette` with no subcommand: the editor window when a display is available, otherwise
// a headless demo that renders a contact sheet and exports the motion.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/body_choice.h"
#include "app/cli.h"
#include "app/cmd_editor.h"
#include "app/commands.h"
#include "core/io/bvh.h"
#include "core/io/motion_json.h"
#include "core/compose/plan_motion.h"
#include "core/motion/demo_motion.h"
#include "core/text/prompt_parser.h"
#include "render/motion_view.h"
#include "ui/viewer.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kMainOptions = {
    {"--demo", false, "run the headless demo even when a display is available"},
    {"--viewer", false, "open the plain motion viewer instead of the editor"},
    {"--screenshot", true, "render one frame of the whole editor to a PNG, headless (with --size, optional PROJECT)"},
    {"--out", true, "directory for the demo's outputs (default ./marionette-demo)"},
    {"--backend", true, "window, egl, osmesa or auto"},
    {"--body", true, "SMPL model .npz to draw instead of the mannequin"},
    {"--size", true, "window size WxH (default 1280x720)"},
    {"--skeleton", false, "show the skeleton overlay"},
    {"--quit-after", true, "close the window after this many seconds (smoke tests)"},
    {"--window-screenshot", true, "with --quit-after: save the last window frame as PNG"},
    {"--help", false, "show this help"},
};

// The motion the editor opens with and the demo exports: a short prompt through the embedded
// model (falls back to the hand-authored test motion if generation ever fails).
const char* kShowcasePrompt = "walk in a circle, then wave with the right hand";

Motion showcaseMotion() {
    auto pm = compose::motionFromPlan(parsePrompt(kShowcasePrompt));
    return pm ? pm->motion : demoMotion(4.0f);
}

int runDemo(const BodyMesh& body, render::Backend backend, const std::filesystem::path& dir) {
    Motion m = showcaseMotion();
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return fail("cannot create output directory '" + dir.string() + "': " + ec.message());
    render::OffscreenRenderer r;
    std::vector<std::string> log;
    if (Status s = r.init(backend == render::Backend::Window ? render::Backend::Auto : backend, 360, 420, 4, &log); !s)
        return fail(s.message());
    for (const auto& l : log) std::fprintf(stderr, "marionette: %s; trying the next backend\n", l.c_str());
    auto h = r.addMesh(body);
    if (!h) return fail(h.message());
    std::vector<int> frames;
    for (int i = 0; i < 8; ++i) frames.push_back(i * (m.numFrames() - 1) / 7);
    render::Image sheet = render::contactSheet(r, body, *h, m, frames, 4, {});
    auto png = dir / "demo_sheet.png", json = dir / "demo_motion.json", bvh = dir / "demo_motion.bvh";
    if (Status s = render::writePng(png, sheet); !s) return fail(s.message());
    if (Status s = writeMotionJson(m, json); !s) return fail(s.message());
    if (Status s = writeBvh(m, bvh); !s) return fail(s.message());
    std::printf("Marionette headless demo: \"%s\" (%s)\n", kShowcasePrompt, r.context().description().c_str());
    std::printf("  contact sheet : %s\n  motion (JSON) : %s\n  motion (BVH)  : %s\n",
                std::filesystem::absolute(png).c_str(), std::filesystem::absolute(json).c_str(),
                std::filesystem::absolute(bvh).c_str());
    return 0;
}

}  // namespace

int cmdMain(const ArgList& argv) {
    auto args = parseArgs(argv, kMainOptions);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        std::printf(
            "usage: marionette [options] [PROJECT]  open the editor (headless demo without a display)\n"
            "       marionette COMMAND --help       help on a command\n\n"
            "commands:\n"
            "  editor   the authoring editor (same as no command); --screenshot for a headless frame\n"
            "  generate text (or one action) to motion: .json, .bvh or a .png contact sheet\n"
            "  edit     apply a text edit to a motion (\"faster\", \"with the other hand\"), --strength\n"
            "  export   convert motions and timelines to .json/.bvh/.glb/.fbx/.npz (batch, --shard k/n)\n"
            "  import   convert an external file (.bvh, .npz, .glb, .json, .txt) into our motion or timeline\n"
            "  parse    explain how a prompt is understood (--json, --stdin)\n"
            "  metrics  transition distance, foot slide, jerk, limits, part activity of a motion\n"
            "  render   render a motion to a PNG frame or contact sheet, headless\n"
            "  bench    print performance figures\n\noptions:\n%s",
            formatOptions(kMainOptions).c_str());
        return 0;
    }
    if (auto shot = args->get("--screenshot")) {
        ArgList fwd{"--screenshot", *shot};
        if (auto sz = args->get("--size")) fwd.insert(fwd.end(), {"--size", *sz});
        fwd.insert(fwd.end(), args->positional.begin(), args->positional.end());
        return cmdEditor(fwd);
    }
    if (args->positional.size() > 1) return fail("give at most one project file (see marionette --help)");
    render::Backend backend = render::Backend::Auto;
    if (auto b = args->get("--backend")) {
        auto pb = render::parseBackend(*b);
        if (!pb) return fail(pb.message());
        backend = *pb;
    }
    ui::ViewerOptions vo;
    if (auto s = args->get("--size")) {
        auto ps = parseSize(*s);
        if (!ps) return fail(ps.message());
        std::tie(vo.width, vo.height) = *ps;
    }
    if (auto q = args->get("--quit-after")) {
        auto pq = parseNumber(*q, "--quit-after", 0.01, 86400);
        if (!pq) return fail(pq.message());
        vo.maxSeconds = static_cast<float>(*pq);
    }
    vo.screenshot = args->get("--window-screenshot").value_or("");
    vo.skeleton = args->has("--skeleton");
    auto body = loadBody(args->get("--body"));
    if (!body) return fail(body.message());
    std::filesystem::path out = args->get("--out").value_or("marionette-demo");

    const char* disp = std::getenv("DISPLAY");
    const char* way = std::getenv("WAYLAND_DISPLAY");
    bool display = (disp && *disp) || (way && *way);
    bool wantWindow = !args->has("--demo") && (backend == render::Backend::Window || (backend == render::Backend::Auto && display));
    if (wantWindow && !args->has("--viewer") && !args->has("--quit-after")) {
        ArgList fwd(args->positional.begin(), args->positional.end());
        return cmdEditor(fwd);
    }
    if (wantWindow) {
        int rc = ui::runViewer(*body, showcaseMotion(), vo);
        if (rc == 0) return 0;
        std::fprintf(stderr, "marionette: the window cannot open; running the headless demo instead\n");
    } else if (!display && !args->has("--demo")) {
        std::fprintf(stderr, "marionette: no display found (DISPLAY is not set); running the headless demo\n");
    }
    return runDemo(*body, backend, out);
}

}  // namespace mar::app
