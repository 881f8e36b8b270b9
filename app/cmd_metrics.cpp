#include "app/cmd_metrics.h"

#include <cstdio>
#include <string>
#include <vector>

#include "app/cli.h"
#include "core/io/motion_file.h"
#include "core/metrics/metrics.h"
#include "core/plan/catalog.h"
#include "core/rig/joint_rate.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kMetricsOptions = {
    {"--json", false, "print one JSON object instead of the table"},
    {"--boundaries", true, "comma-separated frames where a next action starts (transition boundaries)"},
    {"--window", true, "frames either side of a boundary for the local acceleration/jerk peaks (default 8)"},
    {"--unblended", true, "the same motion before the transition blend: reports the distance before it too"},
    {"--action", true, "the catalog action the motion performs: flags one-frame joint changes against its bound (strikes turn faster)"},
    {"--help", false, "show this help"},
};

void usage() {
    std::printf(
        "usage: marionette metrics MOTION.(json|bvh) [--json] [--boundaries f1,f2,...] [--window N]\n"
        "                          [--unblended MOTION] [--action ID]\n"
        "Measures a motion: root path, speed and heading; foot contacts, slide and ground\n"
        "penetration; peak joint acceleration and jerk; joint-limit violations; per-part activity;\n"
        "and the transition distance at each boundary (TEACH's metric, with its published figures).\n\n%s",
        formatOptions(kMetricsOptions).c_str());
}

Result<std::vector<int>> parseBoundaries(const std::string& s) {
    std::vector<int> out;
    size_t start = 0;
    while (start <= s.size()) {
        size_t comma = s.find(',', start);
        std::string item = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        auto v = parseInt(item, "boundary frame", 1, 100000000);
        if (!v) return v.status();
        out.push_back(*v);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

}  // namespace

int cmdMetrics(const ArgList& argv) {
    auto args = parseArgs(argv, kMetricsOptions);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        usage();
        return 0;
    }
    if (args->positional.size() != 1) return fail("metrics needs exactly one motion file (see marionette metrics --help)");

    metrics::MetricsOptions opt;
    if (auto b = args->get("--boundaries")) {
        auto bs = parseBoundaries(*b);
        if (!bs) return fail(bs.message());
        opt.boundaries = std::move(*bs);
    }
    if (auto w = args->get("--window")) {
        auto v = parseInt(*w, "--window", 0, 1000);
        if (!v) return fail(v.message());
        opt.window = *v;
    }
    if (auto a = args->get("--action")) {
        const ActionInfo* info = actionCatalog().find(*a);
        if (!info) return fail("unknown action '" + *a + "' (see marionette generate --list-actions)");
        opt.jointStepBoundDeg = rig::jointStepFlagDeg(info->jointRateDeg);
    }
    auto motion = readMotionFile(args->positional[0]);
    if (!motion) return fail(motion.message());
    Result<Motion> unblended = Result<Motion>::error("");
    if (auto u = args->get("--unblended")) {
        unblended = readMotionFile(*u);
        if (!unblended) return fail(unblended.message());
        opt.unblended = &*unblended;
    }
    auto m = metrics::computeMetrics(*motion, opt);
    if (!m) return fail(args->positional[0] + ": " + m.message());
    if (args->has("--json")) std::printf("%s\n", metrics::metricsToJson(*m).c_str());
    else std::printf("%s", metrics::metricsToText(*m).c_str());
    return 0;
}

}  // namespace mar::app
