// `marionette bench --naturalness [DIR...]`: the naturalness figures (core/metrics/naturalness.h)
// of real captures and of ours, both models side by side over several seeds, per action, with
// the real range (min-max over the real clips of that action, widened by a stated margin) and
// how many seeds land inside it.
//
// Which real clip shows which action comes from the data's own descriptions: the `category`
// column of an index.tsv (the BVH dev clips) or the `description` column of a trials.tsv (CMU),
// else the file name. By default: ../shared/data/bvh and, of ../shared/data/cmu, only the
// trials held back from the committed database (scripts/build_library.sh) - the others are what
// the mocap model plays, so they would not be a fair reference.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "app/mocap_reference.h"
#include "core/metrics/naturalness.h"
#include "core/mocap/database.h"
#include "core/models/builtin.h"
#include "core/plan/catalog.h"

namespace mar::app {
namespace {

namespace fs = std::filesystem;
using metrics::Figure;

// The trials scripts/build_library.sh holds back from assets/mocap/cmu.mdb.
const std::vector<std::string> kHeldBack = {"07_06", "131_11", "16_05", "118_10", "118_20"};
const std::vector<std::string> kActions = {"walk", "run", "jog", "jump", "punch", "kick", "dance", "wave", "bow", "raise_arm"};
constexpr float kMargin = 0.15f;  // the real range is widened by 15% of its centre on both sides
constexpr int kSeeds = 3;
constexpr int kThinExtra = 3;     // in-database trials added per action short of independent clips

// The lower-case words of a description.
std::set<std::string> wordsOf(std::string d) {
    for (char& c : d) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (char& c : d)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = ' ';
    std::set<std::string> w;
    std::stringstream ss(d);
    for (std::string t; ss >> t;) w.insert(t);
    return w;
}

bool isGesture(const std::string& action) { return action == "wave" || action == "bow" || action == "raise_arm"; }

// The action a description names (one of kActions), "" for none or for variants that are not the
// plain action (backwards, sideways, hopping on one foot). Gestures come last: a clip that also
// walks or strikes is not a gesture standing still.
std::string actionOfText(const std::string& d) {
    std::set<std::string> w = wordsOf(d);
    auto has = [&](std::initializer_list<const char*> ws) {
        return std::any_of(ws.begin(), ws.end(), [&](const char* x) { return w.count(x) > 0; });
    };
    if (has({"back", "backward", "backwards", "sideways", "side", "hop", "hopping", "terrain", "playground", "dribble"})) return "";
    if (has({"dance", "dancing", "salsa"})) return "dance";
    if (has({"kick", "kicks"})) return "kick";
    if (has({"punch", "punches", "jab"})) return "punch";
    if (has({"jump", "jumps", "jumping"})) return "jump";
    if (has({"run", "running"})) return "run";  // "run/jog" is a run
    if (has({"jog", "jogging"})) return "jog";
    if (has({"walk", "walking"})) return "walk";
    if (has({"wave", "waves", "waving"})) return "wave";
    if (has({"bow", "bows", "bowing"})) return "bow";
    if (has({"raise", "raises", "raising"}) && has({"hand", "hands", "arm", "arms"})) return "raise_arm";
    return "";
}

// The side and direction a description names ("wave the right hand", "raise up the left hand"),
// so ours is generated with the same ones and the free parts are the same.
ActionParams paramsOfText(const std::string& d) {
    std::set<std::string> w = wordsOf(d);
    ActionParams p;
    if (w.count("both")) p.side = Side::Both;
    else if (w.count("left")) p.side = Side::Left;
    else if (w.count("right")) p.side = Side::Right;
    if (w.count("up")) p.direction = Direction::Up;
    return p;
}

// Columns of a tab-separated table with a header, by the first column.
std::map<std::string, std::string> tsvColumn(const fs::path& p, const std::string& col) {
    std::map<std::string, std::string> out;
    std::ifstream in(p);
    std::string line;
    int c = -1;
    while (std::getline(in, line)) {
        std::vector<std::string> cols;
        std::stringstream ss(line);
        for (std::string x; std::getline(ss, x, '\t');) cols.push_back(x);
        if (c < 0) {
            auto it = std::find(cols.begin(), cols.end(), col);
            if (it == cols.end()) return out;
            c = static_cast<int>(it - cols.begin());
            continue;
        }
        if (static_cast<int>(cols.size()) > c) out[fs::path(cols[0]).stem().string()] = cols[c];
    }
    return out;
}

struct RealClip {
    std::string name, action;
    ActionParams params;
    metrics::Figures fig;
    bool inDatabase = false;  // a trial the committed database holds (the mocap model may play it)
};

bool isGait(const std::string& action) { return action == "walk" || action == "run" || action == "jog"; }

PartSet freePartsOf(const std::string& action, std::optional<Side> side) {
    const ActionInfo* info = actionCatalog().find(action);
    if (!info) return 0;
    return kAllParts & ~actionCatalog().partsFor(*info, side);
}

// The figures of one clip; the gesture figures only in the gesture tables.
metrics::Figures figuresOf(const Motion& m, const std::string& action, const ActionParams& params) {
    metrics::Figures f = metrics::measureNaturalness(m, freePartsOf(action, params.side), isGait(action));
    if (!isGesture(action))
        for (Figure g : {Figure::FreeWrist, Figure::HeadTravel, Figure::PelvisSway}) f[static_cast<int>(g)] = NAN;
    return f;
}

// Real clips of `dir` (recursive .bvh/.amc); `only`: trial stems to keep (empty = all); `skip`:
// stems to leave out; `actions`: only clips of these actions (empty = all), at most `perAction`
// clips each (files in sorted order).
void collectReal(const fs::path& dir, const std::vector<std::string>& only, std::vector<RealClip>& out,
                 const std::vector<std::string>& skip = {}, const std::set<std::string>& actions = {}, int perAction = 1000,
                 bool inDatabase = false) {
    std::map<std::string, int> taken;
    auto category = tsvColumn(dir / "index.tsv", "category");
    auto trials = mocap::readTrials(dir / "trials.tsv");
    std::vector<fs::path> files;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        std::string ext = it->path().extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (ext == ".bvh" || ext == ".amc") files.push_back(it->path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
        std::string stem = p.stem().string();
        if (!only.empty() && std::find(only.begin(), only.end(), stem) == only.end()) continue;
        if (std::find(skip.begin(), skip.end(), stem) != skip.end()) continue;
        std::string text = category.count(stem) ? category[stem] : trials.count(stem) ? trials[stem].description : stem;
        std::string action = actionOfText(text);
        if (action.empty() || (!actions.empty() && !actions.count(action)) || taken[action] >= perAction) continue;
        ++taken[action];
        float fps = trials.count(stem) ? trials[stem].fps : 0.0f;
        auto m = mocap::importLibraryClip(p, fps);
        if (!m) {
            std::printf("  %s: not imported: %s\n", p.filename().string().c_str(), m.message().c_str());
            continue;
        }
        ActionParams params = paramsOfText(text);
        out.push_back({stem, action, params, figuresOf(*m, action, params), inDatabase});
    }
}

std::string num(float v) {
    if (!std::isfinite(v)) return "-";
    char b[32];
    float a = std::fabs(v);
    std::snprintf(b, sizeof b, a >= 100 ? "%.0f" : a >= 10 ? "%.1f" : "%.2f", static_cast<double>(v));
    return b;
}

struct Ours {
    bool ran = false;
    std::string note;                    // why not, when it did not run
    metrics::Figures mean{};
    std::array<int, metrics::kNumFigures> inCount{};
    int seeds = 0;
    std::vector<metrics::Figures> each;                       // per seed
    std::vector<std::array<bool, metrics::kNumFigures>> in;  // per seed: inside the real range
};

Ours measureOurs(const model::MotionModel& mdl, const std::string& action, const ActionParams& params,
                 const std::map<int, metrics::FigureRange>& ranges) {
    Ours o;
    ActionSpec spec;
    spec.action = action;
    spec.params = params;
    bool gait = isGait(action);
    std::array<double, metrics::kNumFigures> sum{};
    std::array<int, metrics::kNumFigures> cnt{};
    for (int s = 1; s <= kSeeds; ++s) {
        model::StepRequest r;
        r.spec = spec;
        if (gait) r.duration = 6.0f;
        r.seed = static_cast<uint32_t>(s);
        auto out = mdl.generate(r);
        if (!out) {
            o.note = out.message();
            return o;
        }
        metrics::Figures f = figuresOf(out->motion, action, params);
        std::array<bool, metrics::kNumFigures> in{};
        for (int k = 0; k < metrics::kNumFigures; ++k) {
            if (!std::isfinite(f[k])) continue;
            sum[k] += f[k];
            ++cnt[k];
            auto it = ranges.find(k);
            in[k] = metrics::figureInRange(static_cast<Figure>(k), f[k], it == ranges.end() ? metrics::FigureRange{} : it->second, kMargin);
            if (in[k]) ++o.inCount[k];
        }
        o.each.push_back(f);
        o.in.push_back(in);
        ++o.seeds;
    }
    for (int k = 0; k < metrics::kNumFigures; ++k) o.mean[k] = cnt[k] ? static_cast<float>(sum[k] / cnt[k]) : NAN;
    o.ran = true;
    return o;
}

}  // namespace

int runNaturalness(const std::vector<std::string>& dirs, bool perSeed, const std::vector<std::string>& only) {
    std::vector<RealClip> real;
    if (dirs.empty()) {
        fs::path data;
        if (const char* env = std::getenv("MARIONETTE_SHARED_DATA")) data = env;
        else data = "../shared/data";
        std::error_code ec;
        if (!fs::is_directory(data / "bvh", ec) && !fs::is_directory(data / "cmu", ec)) {
            std::printf("naturalness: skipped: no real clips (%s/bvh and %s/cmu are absent; pass DIR... or set MARIONETTE_SHARED_DATA)\n",
                        data.string().c_str(), data.string().c_str());
            return 0;
        }
        std::printf("real clips: %s/bvh (all) and %s/cmu (held-back trials only: ", data.string().c_str(), data.string().c_str());
        for (size_t i = 0; i < kHeldBack.size(); ++i) std::printf("%s%s", i ? " " : "", kHeldBack[i].c_str());
        std::printf(")\n");
        const std::set<std::string> want(only.begin(), only.end());  // empty = every action
        if (fs::is_directory(data / "bvh", ec)) collectReal(data / "bvh", {}, real, {}, want);
        if (fs::is_directory(data / "cmu", ec)) {
            collectReal(data / "cmu", kHeldBack, real, {}, want);
            // Actions with fewer than two independent clips (CMU has one short run, no held-back
            // dance, punch or kick): add up to kThinExtra trials the database was built from, marked.
            std::set<std::string> thin;
            for (const std::string& a : kActions)
                if ((want.empty() || want.count(a)) &&
                    std::count_if(real.begin(), real.end(), [&](const RealClip& c) { return c.action == a; }) < 2)
                    thin.insert(a);
            if (!thin.empty()) collectReal(data / "cmu", {}, real, kHeldBack, thin, kThinExtra, true);
        }
    } else {
        for (const std::string& d : dirs) {
            std::error_code ec;
            if (!fs::is_directory(d, ec)) {
                std::fprintf(stderr, "marionette: --naturalness: '%s' is not a folder\n", d.c_str());
                return 1;
            }
            std::printf("real clips: %s (all .bvh/.amc)\n", d.c_str());
            collectReal(d, {}, real, {}, std::set<std::string>(only.begin(), only.end()));
        }
    }
    model::ModelSet set = models::builtinModels();
    const model::MotionModel* proc = set.find("procedural");
    const model::MotionModel* moc = set.find("mocap");
    if (!moc) std::printf("mocap model unavailable: %s\n", models::libraryNote().c_str());
    std::printf("ours: seeds 1-%d (gaits 6 s, other actions their natural duration); columns: mean over seeds, seeds in range.\n",
                kSeeds);
    std::printf("real range: min-max over the real clips, widened by %.0f%% of its centre; knee_step, foot_slide and\n"
                "penetration are bounds (in = at most the widened real maximum or 20 deg/frame, 0.5 cm/frame, 1 cm).\n",
                static_cast<double>(100 * kMargin));
    if (perSeed) std::printf("per seed: seeds 1-%d in order, '!' = out of the real range.\n", kSeeds);
    for (const std::string& action : kActions) {
        if (!only.empty() && std::find(only.begin(), only.end(), action) == only.end()) continue;
        std::vector<const RealClip*> mine;
        for (const RealClip& c : real)
            if (c.action == action) mine.push_back(&c);
        std::printf("\n== %s: %zu real clip%s", action.c_str(), mine.size(), mine.size() == 1 ? "" : "s");
        for (size_t i = 0; i < mine.size(); ++i) std::printf("%s%s%s", i ? ", " : " (", mine[i]->name.c_str(), mine[i]->inDatabase ? "*" : "");
        std::printf("%s\n", mine.empty() ? " - ours printed without a reference" : ")");
        if (std::any_of(mine.begin(), mine.end(), [](const RealClip* c) { return c->inDatabase; }))
            std::printf("  * in the database: not independent of the mocap model (too few held-back or dev clips)\n");
        std::map<int, metrics::FigureRange> ranges;
        for (int k = 0; k < metrics::kNumFigures; ++k) {
            metrics::FigureRange r;
            for (const RealClip* c : mine) {
                float v = c->fig[k];
                if (!std::isfinite(v)) continue;
                r.lo = r.clips ? std::min(r.lo, v) : v;
                r.hi = r.clips ? std::max(r.hi, v) : v;
                ++r.clips;
            }
            ranges[k] = r;
        }
        // Ours does what the first real clip does (its side and direction).
        ActionParams params = mine.empty() ? ActionParams{} : mine.front()->params;
        Ours p = proc ? measureOurs(*proc, action, params, ranges) : Ours{};
        Ours m = moc ? measureOurs(*moc, action, params, ranges) : Ours{};
        if (params.side || params.direction)
            std::printf("  ours with the real clip's%s%s%s%s\n", params.side ? " side " : "", params.side ? sideName(*params.side) : "",
                        params.direction ? " direction " : "", params.direction ? directionName(*params.direction) : "");
        if (!p.ran) std::printf("  procedural: %s\n", p.note.empty() ? "unavailable" : p.note.c_str());
        if (!m.ran) std::printf("  mocap: %s\n", m.note.empty() ? "unavailable" : m.note.c_str());
        // Per seed: each seed's value, '!' when it is out of the real range (only where judged).
        const int seedW = 7 * kSeeds;
        auto seedCells = [&](const Ours& o, int k, bool judge) {
            std::string s;
            for (size_t i = 0; i < o.each.size(); ++i) {
                char b[32];
                std::snprintf(b, sizeof b, " %5s%s", num(o.each[i][k]).c_str(), judge && std::isfinite(o.each[i][k]) && !o.in[i][k] ? "!" : " ");
                s += b;
            }
            s.resize(static_cast<size_t>(seedW), ' ');
            return s;
        };
        if (perSeed)
            std::printf("  %-13s %-7s %17s | %10s %4s %-*s | %10s %4s %-*s | %s\n", "figure", "unit", "real range", "procedural", "in", seedW,
                        " per seed", "mocap", "in", seedW, " per seed", "real clips, in the order above");
        else
            std::printf("  %-13s %-7s %17s | %10s %4s | %10s %4s | %s\n", "figure", "unit", "real range", "procedural", "in", "mocap", "in",
                        "real clips, in the order above");
        int pin = 0, min = 0, judged = 0;
        for (int k = 0; k < metrics::kNumFigures; ++k) {
            Figure f = static_cast<Figure>(k);
            const metrics::FigureRange& r = ranges[k];
            bool hasReal = r.clips > 0, bound = metrics::figureIsUpperBound(f);
            std::string range = hasReal ? num(r.lo) + " - " + num(r.hi) : bound ? "<= " + num(metrics::absoluteBound(f)) : "-";
            auto cell = [&](const Ours& o, int& inAll) {
                if (!o.ran || !std::isfinite(o.mean[k])) return std::string("         - ") + "    ";
                char b[64];
                bool judge = hasReal || bound;
                if (judge && o.inCount[k] == o.seeds) ++inAll;
                std::snprintf(b, sizeof b, "%10s %4s", num(o.mean[k]).c_str(),
                              judge ? (std::to_string(o.inCount[k]) + "/" + std::to_string(o.seeds)).c_str() : "");
                return std::string(b);
            };
            bool anyOurs = (p.ran && std::isfinite(p.mean[k])) || (m.ran && std::isfinite(m.mean[k]));
            if (!anyOurs && !hasReal) continue;
            if ((hasReal || bound) && anyOurs) ++judged;
            std::string pc = cell(p, pin), mc = cell(m, min);
            if (perSeed) {
                pc += seedCells(p, k, hasReal || bound);
                mc += seedCells(m, k, hasReal || bound);
            }
            std::string each;
            for (const RealClip* c : mine) each += " " + num(c->fig[k]);
            std::printf("  %-13s %-7s %17s | %s | %s |%s\n", metrics::figureName(f), metrics::figureUnit(f), range.c_str(), pc.c_str(),
                        mc.c_str(), each.c_str());
        }
        std::printf("  figures in range on every seed: procedural %d/%d, mocap %d/%d\n", pin, judged, min, judged);
    }
    return 0;
}

}  // namespace mar::app
