// marionette render INPUT -o out.png (--frame N | --sheet --frames a:b:step)
#include <cstdio>

#include "app/body_choice.h"
#include "app/cli.h"
#include "app/commands.h"
#include "core/io/motion_file.h"
#include "render/motion_view.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kRenderOptions = {
    {"-o", true, "output PNG (required)"},
    {"--frame", true, "render one frame (default 0; negative counts from the end)"},
    {"--sheet", false, "render a contact sheet of several frames"},
    {"--frames", true, "frames for the sheet, a:b:step (default: 8 frames spread over the motion)"},
    {"--cols", true, "tiles per row in a sheet (default 4)"},
    {"--size", true, "image (or tile) size WxH (default 640x480; 320x320 tiles for sheets)"},
    {"--backend", true, "osmesa, egl or auto (default auto: EGL, then OSMesa)"},
    {"--body", true, "SMPL model .npz to draw instead of the mannequin"},
    {"--skeleton", false, "draw the skeleton over the body"},
    {"--no-grid", false, "hide the ground grid"},
    {"--yaw", true, "camera yaw in degrees (0 = facing the character's rest front)"},
    {"--help", false, "show this help"},
};

void usage() {
    std::printf(
        "usage: marionette render INPUT.(json|bvh) -o out.png [--frame N | --sheet [--frames a:b:step]]\n"
        "Renders a motion headlessly (no display needed) to a PNG frame or contact sheet.\n\n%s",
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
    if (args->positional.size() != 1) return fail("render needs exactly one input motion file (see --help)");
    auto out = args->get("-o");
    if (!out) return fail("render needs -o out.png");
    if (fileExtension(*out) != "png") return fail("render writes PNG images; '" + *out + "' does not end in .png");
    bool sheet = args->has("--sheet") || args->has("--frames");
    if (sheet && args->has("--frame")) return fail("use either --frame or --sheet/--frames, not both");

    render::Backend backend = render::Backend::Auto;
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

    auto motion = readMotionFile(args->positional[0]);
    if (!motion) return fail(motion.message());
    std::vector<int> frames;
    if (sheet) {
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
    if (static_cast<long>(w) * h * static_cast<long>(frames.size()) > 400L * 1000 * 1000)
        return fail("the requested sheet is too large (more than 400 megapixels)");

    auto body = loadBody(args->get("--body"));
    if (!body) return fail(body.message());
    render::OffscreenRenderer r;
    std::vector<std::string> log;
    if (Status s = r.init(backend, w, h, 4, &log); !s) return fail(s.message());
    for (const auto& l : log) std::fprintf(stderr, "marionette: %s; trying the next backend\n", l.c_str());
    auto handle = r.addMesh(*body);
    if (!handle) return fail(handle.message());
    render::Image img = render::contactSheet(r, *body, *handle, *motion, frames, sheet ? cols : 1, view);
    if (Status s = render::writePng(*out, img); !s) return fail(s.message());
    std::printf("wrote %s (%dx%d, %zu frame%s, %s)\n", out->c_str(), img.width, img.height, frames.size(),
                frames.size() == 1 ? "" : "s", r.context().description().c_str());
    return 0;
}

}  // namespace mar::app
