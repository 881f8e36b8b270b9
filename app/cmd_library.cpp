// `marionette library build DIR [--labels FILE] [--exclude LIST] -o FILE.mdb` and
// `marionette library info FILE.mdb`: the motion database of the "mocap" model (DESIGN §5b).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>

#include "app/cli.h"
#include "app/commands.h"
#include "core/mocap/database.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kLibraryOptions = {
    {"-o", true, "output .mdb file (build)"},
    {"--labels", true, "label JSON (format marionette-mocap-labels) naming segments by trial and time"},
    {"--exclude", true, "comma-separated trial stems to hold back (e.g. 07_01,16_05)"},
    {"--trials", true, "trials.tsv with a per-trial fps column (default DIR/trials.tsv)"},
    {"--quiet", false, "no per-file progress"},
    {"--help", false, "show this help"},
};

void usage() {
    std::printf(
        "usage: marionette library build DIR [--labels FILE] [--exclude LIST] -o FILE.mdb\n"
        "       marionette library info FILE.mdb\n"
        "build: imports every .bvh, .amc (with its .asf) and AMASS .npz under DIR, retargets them onto\n"
        "Marionette's skeleton at 30 fps, drops reference poses, detects foot contacts, and writes a\n"
        "compressed database (mirrored copies and matching features are made when it is loaded).\n"
        "Use it with --library FILE.mdb on any generating command.\n\n%s",
        formatOptions(kLibraryOptions).c_str());
}

int info(const std::string& file) {
    auto t0 = std::chrono::steady_clock::now();
    auto db = mocap::readDatabase(file);
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!db) return fail(db.message());
    int frames = 0;
    for (const auto& c : db->clips) frames += c.mirrored ? 0 : std::max(c.numFrames(), c.stored);
    std::printf("%s: %d clips (+%d mirrored), %d frames (%.1f min) at 30 fps, %zu labelled segments, hash %s, loaded in %.0f ms\n",
                file.c_str(), db->numOriginals(), static_cast<int>(db->clips.size()) - db->numOriginals(), frames,
                frames / 30.0 / 60.0, db->segments.size() / 2, db->hash.c_str(), ms);
    std::map<std::string, std::pair<int, float>> acts;
    for (const auto& s : db->segments)
        if (!db->clips[s.clip].mirrored) { acts[s.action].first++; acts[s.action].second += s.end - s.start; }
    for (const auto& [a, v] : acts) std::printf("  %-12s %3d segments %7.1f s\n", a.c_str(), v.first, v.second);
    int match = 0;
    for (auto m : db->matchable) match += m;
    std::printf("  locomotion matching: %d of %d frames\n", match, db->totalFrames());
    // How fast the matchable data goes (root ground speed over +-4 frames): what a run can match.
    int bySpeed[4] = {0, 0, 0, 0};  // < 1, 1-2, 2-3, >= 3 m/s
    for (int g = 0; g < db->totalFrames(); ++g) {
        if (!db->matchable[g]) continue;
        const auto& c = db->clips[db->frameClip[g]];
        int i = db->frameIndex[g], a = std::max(0, i - 4), b = std::min(c.numFrames() - 1, i + 4);
        if (b <= a) continue;
        float v = std::hypot(c.frames[b].root.x - c.frames[a].root.x, c.frames[b].root.z - c.frames[a].root.z) * 30.0f / (b - a);
        bySpeed[std::min(3, static_cast<int>(v))]++;
    }
    std::printf("  matchable by speed: %d under 1 m/s, %d at 1-2, %d at 2-3, %d at 3 m/s or more (mirrors included)\n",
                bySpeed[0], bySpeed[1], bySpeed[2], bySpeed[3]);
    return 0;
}

}  // namespace

int cmdLibrary(const ArgList& argv) {
    if (argv.empty()) { usage(); return 1; }
    std::string sub = argv[0];
    auto args = parseArgs(ArgList(argv.begin() + 1, argv.end()), kLibraryOptions);
    if (!args) return fail(args.message());
    if (sub == "--help" || args->has("--help")) { usage(); return 0; }
    if (sub == "info") {
        if (args->positional.size() != 1) return fail("library info needs one .mdb file");
        return info(args->positional[0]);
    }
    if (sub != "build") return fail("unknown library command '" + sub + "' (build, info)");
    if (args->positional.size() != 1) return fail("library build needs one folder");
    auto out = args->get("-o");
    if (!out) return fail("library build needs -o FILE.mdb");
    mocap::BuildOptions opt;
    if (auto l = args->get("--labels")) opt.labels = *l;
    if (auto t = args->get("--trials")) opt.trials = *t;
    if (auto e = args->get("--exclude")) {
        std::stringstream ss(*e);
        std::string s;
        while (std::getline(ss, s, ','))
            if (!s.empty()) opt.exclude.push_back(s);
    }
    if (!args->has("--quiet")) opt.progress = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
    mocap::BuildReport rep;
    auto db = mocap::buildDatabase(args->positional[0], opt, &rep);
    if (!db) return fail(db.message());
    for (const auto& w : rep.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (Status s = mocap::writeDatabase(*db, *out); !s) return fail(s.message());
    std::printf("%s: %d clips imported, %d skipped, %d held back, %d labelled, %d labelled from descriptions, %d reference frames dropped\n",
                out->c_str(), rep.imported, rep.skipped, rep.excluded, rep.labelled, rep.autoLabelled, rep.droppedFrames);
    return info(*out);
}

}  // namespace mar::app
