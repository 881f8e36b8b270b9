// `marionette bench --mocap-search`: motion matching time per 10 s clip (target < 20 ms) on the
// database the built-in models load, plus the database's load time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "app/cli.h"
#include "app/commands.h"
#include "core/mocap/mocap_model.h"

namespace mar::app {

int cmdBenchMocapSearch(const ArgList& argv) {
    bool quick = std::find(argv.begin(), argv.end(), "--quick") != argv.end();
    auto t0 = std::chrono::steady_clock::now();
    std::string note;
    auto db = mocap::loadLibrary({}, &note);
    double loadMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!db) return fail(note);
    int match = 0;
    for (auto m : db->matchable) match += m;
    std::printf("motion database: %d clips (+ mirrors), %d frames, %d matchable; loaded in %.0f ms\n", db->numOriginals(),
                db->totalFrames(), match, loadMs);
    mocap::MocapModel model(db);
    const int reps = quick ? 3 : 9;
    std::printf("motion matching, 10 s clip (median of %d): whole generate / matching loop, searches, jumps\n", reps);
    struct Case { const char* name; ActionSpec spec; };
    std::vector<Case> cases;
    for (auto [name, dir] : {std::pair{"walk forward", Direction::Forward}, std::pair{"walk in a circle", Direction::CounterClockwise},
                             std::pair{"walk backward", Direction::Backward}}) {
        ActionSpec s;
        s.action = "walk";
        s.params.direction = dir;
        cases.push_back({name, s});
    }
    for (const Case& c : cases) {
        std::vector<double> total, loop;
        mocap::MocapModel::Stats st;
        for (int i = 0; i < reps; ++i) {
            model::StepRequest r;
            r.spec = c.spec;
            r.duration = 10.0f;
            r.seed = static_cast<uint32_t>(i + 1);
            auto a = std::chrono::steady_clock::now();
            auto out = model.generate(r);
            total.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
            if (!out) return fail(out.message());
            st = mocap::MocapModel::lastStats();
            loop.push_back(st.searchMs);
        }
        std::sort(total.begin(), total.end());
        std::sort(loop.begin(), loop.end());
        std::printf("  %-18s %7.2f ms / %7.2f ms  %3d searches %3d jumps\n", c.name, total[reps / 2], loop[reps / 2], st.searches, st.jumps);
    }
    return 0;
}

}  // namespace mar::app
