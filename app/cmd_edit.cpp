#include "app/cmd_edit.h"

#include <cstdio>
#include <string>

#include "app/cli.h"
#include "app/inputs.h"
#include "core/edit/operators.h"
#include "core/io/motion_file.h"
#include "core/text/edit_parser.h"
#include "core/text/prompt_parser.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kEditOptions = {
    {"--text", true, "the edit instruction, e.g. \"faster, and raise the left arm higher\" (required)"},
    {"-o", true, "output motion: .json or .bvh (required)"},
    {"--strength", true, "edit strength 0..2 (default 1): 0 = unchanged, 1 = the full edit, 2 = exaggerated"},
    {"--source", true, "the prompt the clip was generated from (helps 'with the other hand', 'backwards')"},
    {"--seed", true, "variation seed for actions the edit adds (default 1)"},
    {"--json", false, "print the parsed edit program as JSON"},
    {"--quiet", false, "print nothing on success"},
    modelOption(),
    {"--help", false, "show this help"},
};

}  // namespace

int cmdEdit(const ArgList& argv) {
    auto args = parseArgs(argv, kEditOptions);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        std::printf(
            "usage: marionette edit INPUT.(json|bvh|glb|npz) --text \"EDIT\" [--strength S] -o OUTPUT.(json|bvh|glb|fbx|npz)\n"
            "Edits a clip with a text instruction (speed, height, mirror, other hand, repetitions,\n"
            "timing, posture, added actions, style, stride) and writes the edited motion.\n\n%s",
            formatOptions(kEditOptions).c_str());
        return 0;
    }
    if (args->positional.size() != 1) return fail("edit needs exactly one input motion (see marionette edit --help)");
    auto text = args->get("--text");
    if (!text) return fail("edit needs --text \"EDIT\"");
    auto out = args->get("-o");
    if (!out) return fail("edit needs -o OUTPUT (.json or .bvh)");
    std::string ext = fileExtension(*out);
    if (ext != "json" && ext != "bvh" && ext != "glb" && ext != "fbx" && ext != "npz")
        return fail("unsupported output '" + *out + "' (use .json, .bvh, .glb, .fbx or .npz)");
    float strength = 1.0f;
    if (auto s = args->get("--strength")) {
        auto v = parseNumber(*s, "--strength", 0.0, edit::kMaxEditStrength);
        if (!v) return fail(v.message());
        strength = static_cast<float>(*v);
    }
    auto models = modelsFromArgs(*args);
    if (!models) return fail(models.message());
    edit::EditContext ctx;
    ctx.model = models->defaultModel();
    if (auto s = args->get("--seed")) {
        auto v = parseInt(*s, "--seed", 0, 2147483647L);
        if (!v) return fail(v.message());
        ctx.seed = static_cast<uint32_t>(*v);
    }
    if (auto src = args->get("--source")) {
        ActionPlan plan = parsePrompt(*src);
        if (!plan.understood || plan.fallback || plan.steps.empty()) return fail("--source prompt not understood: '" + *src + "'");
        edit::EditContext known = edit::contextFromPlan(plan);
        ctx.sourceAction = known.sourceAction;
        ctx.sourceParts = known.sourceParts;
    }
    auto motion = readMotionFile(args->positional[0]);
    if (!motion) return fail(motion.message());
    EditProgram program = parseEdit(*text);
    if (args->has("--json")) std::printf("%s\n", editProgramToJson(program).c_str());
    auto r = edit::applyEdit(*motion, program, strength, ctx);
    if (!r) return fail(r.message());
    Status w = writeMotionFile(r->motion, *out);
    if (!w) return fail(w.message());
    if (!args->has("--quiet")) {
        for (const auto& a : r->applied) std::printf("applied: %s\n", a.c_str());
        for (const auto& s : r->skipped) std::printf("skipped: %s\n", s.c_str());
        std::printf("%s: %d frames, %.2f s -> %d frames, %.2f s\n", out->c_str(), motion->numFrames(), motion->duration(),
                    r->motion.numFrames(), r->motion.duration());
    }
    return 0;
}

}  // namespace mar::app
