#include "bench/bench_semantics.h"

#include <cstdio>
#include <map>

#include "app/cli.h"
#include "core/metrics/semantic_suite.h"

namespace mar::app {
namespace {

void printCalibration(const std::string& dir) {
    auto rows = metrics::calibrateOnCaptures(dir);
    if (rows.empty()) {
        std::printf("calibration: no real captures under '%s' (skipped)\n\n", dir.c_str());
        return;
    }
    int ok = 0;
    std::printf("calibration on real captures (%s): each must pass its kind's predicates and fail the others\n", dir.c_str());
    for (const auto& r : rows) {
        ok += r.ok();
        std::printf("  %-4s %-44s %s\n", r.ok() ? "ok" : "FAIL", r.clip.c_str(), r.kind.c_str());
        if (!r.error.empty()) {
            std::printf("         not read: %s\n", r.error.c_str());
            continue;
        }
        const auto& f = r.features;
        std::printf("         fwd %+.2f left %+.2f turn %+.0f flights %d low %.2f dips %d tilt %.0f speed %.2f footspeed %.1f"
                    " hand L/R %.2f/%.2f cycles %d/%d wrist-shoulder %+.2f/%+.2f foot %+.2f/%+.2f\n",
                    f.fwd, f.left, f.turn, f.flights, f.low, f.dips, f.tilt, f.speed, f.footSpeed, f.handTravel[0], f.handTravel[1],
                    f.cycles[0], f.cycles[1], f.wristShoulder[0], f.wristShoulder[1], f.foot[0], f.foot[1]);
        for (const auto& [o, want] : r.checks)
            std::printf("         %s %-6s %s\n", o.pass == want ? " " : "!", want ? "pass" : "fail", o.detail.c_str());
    }
    std::printf("  %d of %zu clips behave as calibrated\n\n", ok, rows.size());
}

struct Tally {
    int pass = 0, total = 0;
};

// Runs one file; prints the rate per category for every seed and the failures. Returns the
// lowest overall rate over the seeds.
double runFile(const std::string& path, bool edits, const SemanticsBenchOptions& opt) {
    auto cases = metrics::loadSemanticCases(path, edits);
    if (!cases) {
        std::printf("  %s\n", cases.message().c_str());
        return 0.0;
    }
    std::map<std::string, std::vector<Tally>> perCat;
    std::vector<Tally> overall(opt.seeds.size());
    std::vector<std::string> failures;
    for (size_t i = 0; i < cases->size(); i += static_cast<size_t>(std::max(1, opt.every))) {
        const auto& c = (*cases)[i];
        auto& t = perCat[c.category];
        t.resize(opt.seeds.size());
        for (size_t s = 0; s < opt.seeds.size(); ++s) {
            auto o = metrics::runSemanticCase(c, opt.seeds[s], opt.model);
            ++t[s].total, ++overall[s].total;
            if (o.pass) {
                ++t[s].pass, ++overall[s].pass;
                continue;
            }
            std::string why = o.error;
            for (const auto& p : o.predicates)
                if (!p.pass) why += (why.empty() ? "" : "; ") + p.detail;
            failures.push_back("seed " + std::to_string(opt.seeds[s]) + "  [" + c.category + "] " + c.prompt +
                               (edits ? "  +  " + c.edit : "") + "  ->  " + why);
        }
    }
    std::printf("  %-22s", edits ? "edit category" : "prompt category");
    for (uint32_t s : opt.seeds) std::printf("  seed %-4u", s);
    std::printf("\n");
    auto row = [&](const std::string& name, const std::vector<Tally>& t) {
        std::printf("  %-22s", name.c_str());
        for (const auto& x : t) std::printf("  %3d/%-3d%3.0f%%", x.pass, x.total, x.total ? 100.0 * x.pass / x.total : 0.0);
        std::printf("\n");
    };
    for (const auto& [cat, t] : perCat) row(cat, t);
    row("ALL", overall);
    std::printf("  failing lines (%zu):\n", failures.size());
    for (const auto& f : failures) std::printf("    %s\n", f.c_str());
    double worst = 1.0;
    for (const auto& x : overall) worst = std::min(worst, x.total ? double(x.pass) / x.total : 0.0);
    return worst;
}

}  // namespace

int runSemanticsBench(const SemanticsBenchOptions& opt) {
    if (!opt.dataDir.empty()) printCalibration(opt.dataDir);
    std::printf("semantic checker, model %s, %s\n", opt.modelName.c_str(), opt.every > 1 ? ("every " + std::to_string(opt.every) + "th case").c_str() : "all cases");
    double p = runFile(opt.casesDir + "/prompts.tsv", false, opt);
    std::printf("\n");
    double e = runFile(opt.casesDir + "/edits.tsv", true, opt);
    std::printf("\nsemantics, model %s: prompts %.1f%% (worst seed, goal >= 95%%), edits %.1f%% (worst seed, goal >= 90%%)\n",
                opt.modelName.c_str(), 100.0 * p, 100.0 * e);
    return 0;
}

}  // namespace mar::app
