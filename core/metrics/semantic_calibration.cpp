// Calibration of the semantic predicates on real captures: a real walk must pass "fwd", a real
// jump "flights >= 1", a real wave "hand R", and each must fail what it does not do.
#include <filesystem>

#include "core/io/motion_file.h"
#include "core/metrics/semantic_suite.h"

namespace mar::metrics {
namespace {

struct Clip {
    const char* file;
    const char* kind;
    const char* passes;  // predicates real motion of this kind satisfies
    const char* fails;   // predicates it must not satisfy
};

const Clip kClips[] = {
    {"bvh/bandai1_walk_normal_001.bvh", "walk", "fwd >= 1; footspeed <= 15", "flights >= 1; back >= 0.3; tilt >= 15; hand R; low <= 0.8"},
    {"bvh/cmu_08_01_trimmed_ganimator.bvh", "walk", "fwd >= 1", "flights >= 1; hand L; dips >= 1"},
    {"cmu/007/07_01.bvh", "walk", "fwd >= 1; aturn <= 45", "flights >= 1; speed >= 2.5"},
    {"bvh/bandai1_walk-back_normal_001.bvh", "walk backwards", "back >= 0.2", "fwd >= 0.2; flights >= 1"},
    {"bvh/bandai1_run_normal_001.bvh", "run", "speed >= 2; footspeed <= 15", "flights >= 1; back >= 0.2; speed >= 4"},
    {"cmu/002/02_03.bvh", "run/jog", "fwd >= 1; speed >= 2; footspeed <= 15", "flights >= 1; aturn >= 90; speed >= 4"},
    {"bvh/cmu_131_03_bvh11_scaled_1m.bvh", "hop", "flights >= 1", "hand R"},
    {"bvh/cmu_01_01_fairmotion.bvh", "forward jumps, turn around", "flights >= 3; fwd >= 1", "flights == 0; back >= 0.5"},
    {"cmu/016/16_01.amc", "jump", "flights >= 1", "fwd >= 1"},
    {"cmu/016/16_05.amc", "forward jump", "flights >= 1; fwd >= 0.5", "back >= 0.3"},
    {"cmu/006/06_10.bvh", "dribble, 90-degree left turns", "turn >= 60", "turn <= -60; flights >= 1"},
    {"cmu/006/06_11.bvh", "dribble, 90-degree right turns", "turn <= -60", "turn >= 60; flights >= 1"},
    {"bvh/bandai2_wave-right-hand_normal_001.bvh", "wave the right hand", "hand R; cycles:R >= 2; wrist:R-shoulder >= 0",
     "hand L; hand both; flights >= 1; wrist:L-shoulder >= 0"},
    {"bvh/bandai2_raise-up-left-hand_normal_001.bvh", "raise the left hand", "hand L; wrist:L-shoulder >= 0",
     "hand R; wrist:R-shoulder >= 0; fwd >= 0.5"},
    {"bvh/bandai1_bow_normal_001.bvh", "bow", "tilt >= 15", "flights >= 1; fwd >= 0.5; wrist:both-head >= 0; low <= 0.8"},
    // A real jab with the other fist held up as a guard: the guard must not count as the punch.
    {"bvh/bandai1_punch_normal_001.bvh", "left punch (guard up)", "hand L; flights == 0", "hand R; hand both; flights >= 1"},
    {"bvh/bandai1_kick_normal_001.bvh", "kick", "foot:R >= -0.3", "flights >= 1; wrist:both-head >= 0"},
};

}  // namespace

std::vector<CalibrationRow> calibrateOnCaptures(const std::string& dataDir) {
    std::vector<CalibrationRow> rows;
    for (const Clip& c : kClips) {
        std::filesystem::path p = std::filesystem::path(dataDir) / c.file;
        std::error_code ec;
        if (!std::filesystem::exists(p, ec)) continue;
        CalibrationRow row;
        row.clip = c.file;
        row.kind = c.kind;
        auto m = readMotionFile(p);
        if (!m) {
            row.error = m.message();
            rows.push_back(row);
            continue;
        }
        row.features = semanticFeatures(*m);
        for (auto [text, want] : {std::pair{c.passes, true}, std::pair{c.fails, false}}) {
            auto preds = parsePredicates(text);
            if (!preds) continue;
            for (const auto& pr : *preds) row.checks.push_back({evaluatePredicate(pr, row.features), want});
        }
        rows.push_back(std::move(row));
    }
    return rows;
}

}  // namespace mar::metrics
