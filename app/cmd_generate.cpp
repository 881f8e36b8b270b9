// marionette generate "PROMPT" [--duration S] [--seed N] -o out.(json|bvh|png)
//            generate --action ID [--side ..] [--direction ..] [--count N] ... -o out
#include <cstdio>

#include "app/body_choice.h"
#include "app/cli.h"
#include "app/commands.h"
#include "app/inputs.h"
#include "core/compose/plan_motion.h"
#include "core/io/motion_file.h"
#include "core/plan/catalog.h"
#include "core/text/prompt_parser.h"
#include "core/timeline/composer.h"
#include "core/timeline/project_json.h"
#include "core/timeline/stmc_text.h"
#include "core/timeline/validate.h"

#include <fstream>
#include <set>
#include <sstream>
#include "render/antialias.h"
#include "render/motion_view.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kGenerateOptions = {
    {"-o", true, "output: .json motion, .bvh, or .png contact sheet (required)"},
    {"--duration", true, "total duration in seconds (default: natural duration of the actions)"},
    {"--seed", true, "variation seed (default 1); the same seed gives the same motion"},
    {"--action", true, "generate one catalog action directly instead of parsing a prompt"},
    {"--timeline", true, "compose a timeline: STMC text (.txt) or a project (.json)"},
    {"--side", true, "with --action: left, right or both"},
    {"--direction", true, "with --action: forward, backward, left, right, up, down, clockwise, counterclockwise, around"},
    {"--count", true, "with --action: steps or repetitions"},
    {"--angle", true, "with --action: angle in degrees"},
    {"--speed", true, "with --action: speed multiplier (1 = normal)"},
    {"--list-actions", false, "print the action catalog and exit"},
    {"--frames", true, "with a .png output: frames a:b:step for the sheet"},
    {"--size", true, "with a .png output: tile size WxH (default 240x320)"},
    {"--backend", true, "with a .png output: cpu (default, no GL), osmesa, egl or auto (EGL, then OSMesa)"},
    {"--yaw", true, "with a .png output: camera yaw in degrees (0 = front, 90 = the character's left side)"},
    {"--cols", true, "with a .png output: tiles per row (default 6)"},
    {"--quiet", false, "print nothing on success"},
    modelOption(),
    {"--help", false, "show this help"},
};

Result<std::optional<Direction>> parseDirection(const std::string& s) {
    static const std::pair<const char*, Direction> names[] = {
        {"forward", Direction::Forward}, {"backward", Direction::Backward}, {"left", Direction::Left},
        {"right", Direction::Right}, {"up", Direction::Up}, {"down", Direction::Down},
        {"clockwise", Direction::Clockwise}, {"counterclockwise", Direction::CounterClockwise},
        {"around", Direction::Around}};
    for (auto& [n, d] : names)
        if (s == n) return std::optional<Direction>(d);
    return Result<std::optional<Direction>>::error(Code::NotFound, "unknown direction '" + s + "'");
}

}  // namespace

int cmdGenerate(const ArgList& argv) {
    auto args = parseArgs(argv, kGenerateOptions);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        std::printf(
            "usage: marionette generate \"PROMPT\" -o out.(json|bvh|png) [--duration S] [--seed N]\n"
            "       marionette generate --action ID [--side S] [--direction D] [--count N] -o out\n"
            "       marionette generate --timeline FILE.(txt|json) -o out\n"
            "Text to motion with the chosen motion model (--model). A .png output is a contact sheet.\n\n%s",
            formatOptions(kGenerateOptions).c_str());
        return 0;
    }
    if (args->has("--list-actions")) {
        for (const auto& a : actionCatalog().actions())
            std::printf("%-16s %-22s %4.1f s  %s\n", a.id.c_str(), partSetToString(actionCatalog().partsFor(a, std::nullopt)).c_str(),
                        a.duration, a.description.c_str());
        return 0;
    }
    auto out = args->get("-o");
    if (!out) return fail("generate needs -o OUTPUT (.json, .bvh or .png)");
    std::string ext = fileExtension(*out);
    static const std::set<std::string> kOutputs = {"json", "bvh", "glb", "fbx", "npz", "png", "txt"};
    if (!kOutputs.count(ext))
        return fail("unsupported output '" + *out + "' (use .json, .bvh, .glb, .fbx, .npz, .txt (STMC timeline) or .png)");
    auto models = modelsFromArgs(*args);
    if (!models) return fail(models.message());
    compose::PlanOptions po;
    po.model = models->defaultModel();
    if (auto s = args->get("--seed")) {
        auto v = parseInt(*s, "--seed", 0, 2147483647L);
        if (!v) return fail(v.message());
        po.seed = static_cast<uint32_t>(*v);
    }
    if (auto d = args->get("--duration")) {
        auto v = parseNumber(*d, "--duration", 0.2, 600);
        if (!v) return fail(v.message());
        po.totalDuration = static_cast<float>(*v);
    }
    std::optional<Motion> composed;
    if (auto tl = args->get("--timeline")) {
        if (!args->positional.empty() || args->has("--action")) return fail("give either --timeline, --action or a prompt");
        std::string ext2 = fileExtension(*tl);
        Result<timeline::Document> doc = Result<timeline::Document>::error("");
        if (ext2 == "json") {
            std::vector<std::string> warnings;
            doc = timeline::loadProject(*tl, &warnings);
            for (const auto& w : warnings) std::fprintf(stderr, "marionette: warning: %s\n", w.c_str());
        } else if (ext2 == "txt") {
            std::ifstream in(*tl, std::ios::binary);
            if (!in) return fail("cannot read timeline '" + *tl + "'");
            std::stringstream ss;
            ss << in.rdbuf();
            std::vector<timeline::StmcIssue> issues;
            doc = timeline::importStmc(ss.str(), &issues);
            // A failed import gives one line with its first problem; otherwise every issue is shown.
            if (!doc) return fail(doc.message() + (issues.empty() ? "" : " (" + issues.front().message + ")"));
            for (const auto& i : issues)
                std::fprintf(stderr, "marionette: %s: %s\n", tl->c_str(), i.message.c_str());
        } else {
            return fail("timeline files are .txt (STMC) or .json (project), got '" + *tl + "'");
        }
        if (!doc) return fail(doc.message());
        for (const auto& issue : timeline::validate(*doc))
            if (issue.error) return fail("invalid timeline: " + issue.message);
        timeline::Composer composer(*models);
        timeline::Composition c = composer.compose(*doc);
        for (const auto& cf : c.conflicts)
            std::fprintf(stderr, "marionette: clip %lld lost %s to clip %lld (%.2f-%.2f s)\n", static_cast<long long>(cf.loser),
                         partSetToString(cf.parts).c_str(), static_cast<long long>(cf.winner), cf.start, cf.end);
        for (const auto& r : c.clips)
            if (r.fallback) std::fprintf(stderr, "marionette: clip %lld: prompt not understood, neutral idle used\n", static_cast<long long>(r.clip));
        composed = std::move(c.motion);
    }
    ActionPlan plan;
    if (composed) {
    } else if (auto id = args->get("--action")) {
        if (!args->positional.empty()) return fail("give either a prompt or --action, not both");
        const ActionInfo* info = actionCatalog().find(*id);
        if (!info) return fail("unknown action '" + *id + "' (see --list-actions)");
        ActionSpec spec;
        spec.action = *id;
        if (auto s = args->get("--side")) {
            if (*s == "left") spec.params.side = Side::Left;
            else if (*s == "right") spec.params.side = Side::Right;
            else if (*s == "both") spec.params.side = Side::Both;
            else return fail("--side must be left, right or both");
        }
        if (auto d = args->get("--direction")) {
            auto pd = parseDirection(*d);
            if (!pd) return fail(pd.message());
            spec.params.direction = *pd;
        }
        if (auto c = args->get("--count")) {
            auto v = parseInt(*c, "--count", 1, 300);
            if (!v) return fail(v.message());
            spec.params.count = *v;
        }
        if (auto a = args->get("--angle")) {
            auto v = parseNumber(*a, "--angle", 1, 3600);
            if (!v) return fail(v.message());
            spec.params.angleDeg = static_cast<float>(*v);
        }
        if (auto s = args->get("--speed")) {
            auto v = parseNumber(*s, "--speed", 0.1, 5);
            if (!v) return fail(v.message());
            spec.params.speed = static_cast<float>(*v);
        }
        spec.parts = actionCatalog().partsFor(*info, spec.params.side);
        plan.input = *id;
        plan.understood = true;
        plan.steps = {{spec}};
    } else {
        if (args->positional.size() != 1) return fail("generate needs one prompt in quotes (or --action ID)");
        plan = parsePrompt(args->positional[0]);
        if (!plan.understood) {
            std::string sugg;
            for (const auto& s : plan.suggestions) sugg += (sugg.empty() ? "" : ", ") + s;
            std::fprintf(stderr, "marionette: prompt not understood; generating a neutral idle instead%s\n",
                         sugg.empty() ? "" : (" (closest actions: " + sugg + ")").c_str());
        }
    }
    compose::PlanMotion planned;
    if (composed) {
        planned.motion = std::move(*composed);
    } else {
        auto pm = compose::motionFromPlan(plan, po);
        if (!pm) return fail(pm.message());
        for (const auto& c : pm->conflicts)
            std::fprintf(stderr, "marionette: %s lost %s to %s\n", c.loser.c_str(), partSetToString(c.parts).c_str(), c.winner.c_str());
        planned = std::move(*pm);
    }
    auto* pm = &planned;
    if (ext == "txt") {
        // STMC text: the timeline itself, or the plan's steps as a "text # duration" sequence.
        std::string text;
        if (auto tl = args->get("--timeline")) {
            std::ifstream in(*tl, std::ios::binary);
            std::stringstream ss;
            ss << in.rdbuf();
            if (fileExtension(*tl) == "txt") {
                text = ss.str();
            } else {
                auto doc = timeline::projectFromJson(ss.str());
                if (!doc) return fail(doc.message());
                text = timeline::exportStmc(*doc);
            }
        } else {
            for (const auto& st : pm->steps) {
                std::string names;
                for (const auto& a : st.actions) names += (names.empty() ? "" : " while ") + a;
                char line[64];
                std::snprintf(line, sizeof line, " # %.2f\n", st.numFrames / pm->motion.fps);
                text += names + line;
            }
        }
        std::ofstream o(*out, std::ios::binary);
        o << text;
        if (!o) return fail("cannot write '" + *out + "'");
    } else if (ext == "png") {
        int w = 240, h = 320;
        if (auto s = args->get("--size")) {
            auto ps = parseSize(*s);
            if (!ps) return fail(ps.message());
            std::tie(w, h) = *ps;
        }
        render::Backend backend = render::Backend::CPU;  // no Mesa start-up (~0.3 s CPU)
        if (auto b = args->get("--backend")) {
            auto pb = render::parseBackend(*b);
            if (!pb) return fail(pb.message());
            backend = *pb;
        }
        const Motion& m = pm->motion;
        std::string spec = args->get("--frames").value_or("0:" + std::to_string(m.numFrames() - 1) + ":" +
                                                          std::to_string(std::max(1, (m.numFrames() - 1) / 11)));
        auto frames = render::parseFrameRange(spec, m.numFrames());
        if (!frames) return fail(frames.message());
        auto body = loadBody(std::nullopt);
        render::OffscreenRenderer r;
        if (Status s = r.init(backend, w, h, 4); !s) return fail(s.message());
        auto handle = r.addMesh(*body);
        if (!handle) return fail(handle.message());
        render::ViewOptions view;
        int cols = 6;
        if (auto y = args->get("--yaw")) {
            auto py = parseNumber(*y, "--yaw", -3600, 3600);
            if (!py) return fail(py.message());
            view.yaw = deg2rad(static_cast<float>(*py));
        }
        if (auto c = args->get("--cols")) {
            auto pc = parseInt(*c, "--cols", 1, 64);
            if (!pc) return fail(pc.message());
            cols = *pc;
        }
        render::Image img = render::contactSheet(r, *body, *handle, m, *frames, cols, view);
        if (!r.usesGL()) render::smoothEdges(img);  // the CPU rasteriser is single-sampled
        if (Status s = render::writePng(*out, img); !s) return fail(s.message());
    } else if (Status s = writeMotionFile(pm->motion, *out); !s) {
        return fail(s.message());
    }
    if (!args->has("--quiet")) {
        std::string made;  // the model of each step, as "procedural" or "mocap, procedural"
        for (const auto& st : pm->steps) {
            std::string step;
            for (const auto& m : st.models) step += (step.empty() ? "" : "+") + m;
            made += (made.empty() ? "" : ", ") + step;
        }
        std::printf("wrote %s (%d frames, %.2f s%s)\n", out->c_str(), pm->motion.numFrames(), pm->motion.duration(),
                    composed ? ", composed timeline"
                             : (", " + std::to_string(pm->steps.size()) + (pm->steps.size() == 1 ? " step" : " steps") +
                                ", model " + made).c_str());
    }
    return 0;
}

}  // namespace mar::app
