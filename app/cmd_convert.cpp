// marionette export INPUT... -o OUT [--format EXT] [--shard k/n]
// marionette import FILE -o OUT [--asf SKELETON.asf] [--fps N]
// Formats follow the file extensions (core/io/motion_file.h); timelines (.txt STMC, project
// .json) are composed first.
#include <cstdio>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <fstream>
#include <sstream>

#include "app/batch.h"
#include "app/cli.h"
#include "app/commands.h"
#include "app/inputs.h"
#include "core/io/asf_amc.h"
#include "core/io/bvh.h"
#include "core/io/bvh_retarget.h"
#include "core/io/motion_file.h"
#include "core/io/motion_json.h"
#include "core/timeline/composer.h"
#include "core/io/character.h"
#include "core/timeline/project_json.h"
#include "core/timeline/stmc_text.h"
#include "core/timeline/validate.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kExportOptions = {
    {"-o", true, "output file (one input) or folder (several inputs; needs --format)"},
    {"--format", true, "output format for a folder: json, bvh, glb, fbx, npz"},
    {"--shard", true, "k/n: process only every n-th input starting at the k-th (cluster job arrays)"},
    {"--jobs", true, "N: export N inputs at a time (default: one per core)"},
    {"--bvh-order", true, "BVH rotation order, a permutation of XYZ (default ZXY)"},
    {"--bvh-units", true, "BVH units: m (default) or cm"},
    {"--character", true, "retarget onto this character: a skinned .glb (-o .glb/.fbx: its mesh + skin, or .bvh), a skinned .fbx (-o .fbx or .bvh) or a .bvh skeleton (-o .bvh)"},
    {"--quiet", false, "no progress lines"},
    modelOption(),
    {"--help", false, "show this help"},
};

Status writeWithOptions(const Motion& m, const std::filesystem::path& out, const Args& args) {
    if (fileExtension(out) == "bvh" && (args.has("--bvh-order") || args.has("--bvh-units"))) {
        BvhExportOptions o;
        if (auto r = args.get("--bvh-order")) o.rotationOrder = *r;
        if (auto u = args.get("--bvh-units")) {
            if (*u == "cm") o.unitScale = 100.0f;
            else if (*u != "m") return Status::error(Code::InvalidArgument, "--bvh-units must be m or cm");
        }
        return writeBvh(m, out, o);
    }
    return writeMotionFile(m, out);
}

}  // namespace

int cmdExport(const ArgList& argv) {
    auto args = parseArgs(argv, kExportOptions);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        std::printf(
            "usage: marionette export INPUT... -o OUT [--format EXT] [--shard k/n]\n"
            "Converts motions (.json, .bvh, .glb, .npz) and timelines (.txt STMC, project .json, composed)\n"
            "into .json, .bvh, .glb, .fbx or .npz. Several inputs go into a folder.\n\n%s",
            formatOptions(kExportOptions).c_str());
        return 0;
    }
    if (args->positional.empty()) return fail("export needs at least one input file");
    auto out = args->get("-o");
    if (!out) return fail("export needs -o OUTPUT");
    Shard shard;
    if (auto s = args->get("--shard")) {
        auto ps = parseShard(*s);
        if (!ps) return fail(ps.message());
        shard = *ps;
    }
    auto models = modelsFromArgs(*args);
    if (!models) return fail(models.message());
    auto jobs = parseJobs(args->get("--jobs").value_or(""));
    if (!jobs) return fail(jobs.message());
    std::string fmt = args->get("--format").value_or("");
    const auto& inputs = args->positional;
    if (auto charPath = args->get("--character")) {
        // The user's own rig: one motion in, the character (glb/fbx: mesh + skin; bvh: skeleton) animated out.
        if (inputs.size() != 1) return fail("--character takes exactly one input motion");
        const std::string ce = fileExtension(*charPath), oe = fileExtension(*out);
        if (ce != "glb" && ce != "fbx" && ce != "bvh") return fail("--character needs a .glb, .fbx or .bvh character");
        if (oe != "glb" && oe != "fbx" && oe != "bvh") return fail("--character writes .glb, .fbx or .bvh (-o OUT.glb|OUT.fbx|OUT.bvh)");
        if (oe == "glb" && ce != "glb") return fail("a .glb output needs a .glb character (its glTF model); write an FBX character's motion as .fbx and a BVH character's as .bvh");
        if (oe == "fbx" && ce == "bvh") return fail("an .fbx output needs a character with a skinned mesh (.glb or .fbx); write a BVH character's motion as .bvh");
        auto ch = readCharacter(*charPath);
        if (!ch) return fail(ch.message());
        for (const auto& w : ch->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        auto m = loadMotionOrTimeline(inputs[0], *models);
        if (!m) return fail(inputs[0] + ": " + m.message());
        if (Status st = writeCharacterFile(*m, *ch, *out); !st) return fail(st.message());
        if (!args->has("--quiet")) std::printf("%s -> %s (%s rig)\n", inputs[0].c_str(), out->c_str(), ch->kind.c_str());
        return 0;
    }
    std::vector<size_t> mine;
    for (size_t i = 0; i < inputs.size(); ++i)
        if (shard.contains(i)) mine.push_back(i);
    // Output names are decided up front, so a naming error stops the batch before any work.
    std::vector<std::filesystem::path> dst;
    for (size_t i : mine) {
        auto d = outputFor(inputs[i], *out, fmt, inputs.size());
        if (!d) return fail(d.message());
        dst.push_back(*d);
    }
    std::mutex mu;
    size_t done = 0, failed = 0;
    std::string firstError;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::pair<double, double>> spans(mine.size());
    auto since = [&t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    parallelFor(mine.size(), *jobs, [&](size_t k) {
        const double start = since();
        const std::string& in = inputs[mine[k]];
        auto m = loadMotionOrTimeline(in, *models);
        Status st = m ? writeWithOptions(*m, dst[k], *args) : m.status();
        std::lock_guard<std::mutex> lock(mu);
        spans[k] = {start, since()};
        ++done;
        if (!st) {
            ++failed;
            if (firstError.empty()) firstError = in + ": " + st.message();
            if (inputs.size() > 1) std::fprintf(stderr, "[%zu/%zu] %s: %s\n", done, mine.size(), in.c_str(), st.message().c_str());
        } else if (!args->has("--quiet")) {
            std::printf("[%zu/%zu] %s -> %s\n", done, mine.size(), in.c_str(), dst[k].c_str());
            std::fflush(stdout);
        }
    });
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (mine.size() > 1 && !args->has("--quiet"))
    {
        const Concurrency c = concurrency(spans);
        std::printf("exported %zu of %zu in %.2f s (%.1f clips/s; up to %d at once, several at once %.0f%% of the time)\n", done - failed, mine.size(),
                    secs, secs > 0 ? static_cast<double>(done - failed) / secs : 0.0, c.peak, secs > 0 ? 100.0 * c.severalSecs / secs : 0.0);
    }
    if (failed) return fail(std::to_string(failed) + " of " + std::to_string(done) + " exports failed (first: " + firstError + ")");
    return 0;
}

int cmdImport(const ArgList& argv) {
    static const std::vector<OptionSpec> opts = {
        {"-o", true, "output: .json motion, .bvh, .glb, .fbx, .npz, or .txt / project .json for timelines"},
        {"--asf", true, "ASF skeleton of an .amc input (default: the only .asf beside it, or the subject's)"},
        {"--fps", true, "capture rate of an .amc input (default 120, CMU's rate)"},
        {"--help", false, "show this help"},
    };
    auto args = parseArgs(argv, opts);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        std::printf(
            "usage: marionette import FILE.(bvh|amc|npz|glb|json|txt) -o OUT [--asf SKELETON.asf] [--fps N]\n"
            "Converts an external file into Marionette's motion (or timeline). Foreign BVH skeletons\n"
            "(CMU, Bandai Namco, Mixamo, Character Creator, generic) and CMU ASF/AMC are retargeted;\n"
            "AMASS .npz is converted from Z up.\n\n%s",
            formatOptions(opts).c_str());
        return 0;
    }
    if (args->positional.size() != 1) return fail("import needs exactly one input file");
    auto out = args->get("-o");
    if (!out) return fail("import needs -o OUTPUT");
    const std::filesystem::path in = args->positional[0];
    const bool amc = fileExtension(in) == "amc";
    if (!amc && (args->has("--asf") || args->has("--fps"))) return fail("--asf and --fps apply to .amc inputs only");
    if (amc) {
        AsfAmcImportOptions o;
        if (auto f = args->get("--fps")) {
            char* end = nullptr;
            o.fps = std::strtof(f->c_str(), &end);
            if (end == f->c_str() || *end != '\0' || !(o.fps > 0.0f) || o.fps > 1000.0f) return fail("--fps must be a number in (0, 1000]");
        }
        auto m = importAsfAmc(in, args->get("--asf").value_or(""), o);
        if (!m) return fail(m.message());
        if (Status s = writeMotionFile(*m, *out); !s) return fail(s.message());
    } else if (isTimelineFile(in)) {
        auto doc = loadTimeline(in);
        if (!doc) return fail(doc.message());
        std::string ext = fileExtension(*out);
        if (ext == "txt") {
            std::ofstream o(*out, std::ios::binary);
            o << timeline::exportStmc(*doc);
            if (!o) return fail("cannot write '" + *out + "'");
        } else if (ext == "json" && isTimelineFile(in) && fileExtension(in) == "txt") {
            if (Status s = timeline::saveProject(*doc, *out); !s) return fail(s.message());
        } else {
            timeline::Composer c;
            if (Status s = writeMotionFile(c.compose(*doc).motion, *out); !s) return fail(s.message());
        }
    } else if (fileExtension(in) == "bvh") {
        // The import report: how the skeleton was read and what placement corrected.
        RetargetReport rep;
        RetargetOptions ro;
        ro.groundFromSoles = true;
        auto m = importBvhFile(in, &rep, ro);
        if (!m) return fail(m.message());
        if (rep.skeletonKind != "smpl") {
            std::printf("%s skeleton, %s\n", rep.skeletonKind.c_str(), groundingSummary(rep).c_str());
            for (const auto& w : rep.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        }
        if (Status s = writeMotionFile(*m, *out); !s) return fail(s.message());
    } else {
        auto m = readMotionFile(in);
        if (!m) return fail(m.message());
        if (Status s = writeMotionFile(*m, *out); !s) return fail(s.message());
    }
    std::printf("wrote %s\n", out->c_str());
    return 0;
}

}  // namespace mar::app
