#include "core/compose/plan_motion.h"

#include <algorithm>
#include <cmath>

#include "core/compose/teach.h"
#include "core/models/builtin.h"
#include "core/rig/foot_contact.h"
#include "core/rig/rig.h"

namespace mar::compose {

namespace {

// Moving like a person across steps (issue 11 item 7): a gait followed by a step that is not a
// gait does not stop and stand first. The gait is made kCarryExtra longer and cut, at most at
// its planned length, at the last frame still moving at kCarryKeep of its cruising speed (the
// models' own stop and settling to a stance fall behind the cut); the next step inherits the
// body's horizontal velocity, decaying with a time constant: short for settling into a sit or
// a stance, longer for a jump taking off from a run.
constexpr float kCarryExtra = 1.0f;      // s generated beyond the planned length
constexpr float kCarryKeep = 0.5f;       // of the cruising (median) speed
constexpr float kCarryTau = 0.15f;       // s
constexpr float kCarryTauJump = 0.35f;   // s

bool isGait(const ActionSpec& a) { return a.action == "walk" || a.action == "run" || a.action == "jog"; }
bool hasGait(const std::vector<ActionSpec>& step) { return std::any_of(step.begin(), step.end(), isGait); }
bool isTakeOff(const std::vector<ActionSpec>& step) {
    return std::any_of(step.begin(), step.end(), [](const ActionSpec& a) { return a.action == "jump" || a.action == "hop"; });
}

vec3 flat(vec3 v) { return {v.x, 0.0f, v.z}; }
float reach(const Motion& m) { return m.frames.empty() ? 0.0f : glm::length(flat(m.frames.back().root - m.frames.front().root)); }

// Out and back ("walk back to where you started", "turn and sprint home"): the return leg heads
// for the start from wherever the body actually is. Its heading is eased over the first
// kSteerS seconds (the first frame stays, so the TEACH alignment keeps it) by the angle between
// where it goes and where home is, at most kSteerMaxDeg (a leg that goes elsewhere is left).
constexpr float kSteerS = 0.8f;
constexpr float kSteerMaxDeg = 30.0f;

void steerTowards(Motion& m, vec3 home) {
    const int n = m.numFrames();
    if (n < 3) return;
    for (int pass = 0; pass < 2; ++pass) {  // the eased turn covers less than its angle: once more
        vec3 go = flat(m.frames.back().root - m.frames.front().root), want = flat(home - m.frames.front().root);
        if (glm::length(go) < 0.2f || glm::length(want) < 0.2f) return;
        float delta = std::atan2(go.z * want.x - go.x * want.z, glm::dot(go, want));
        if (std::abs(delta) > deg2rad(kSteerMaxDeg)) return;
        const int ramp = std::max(1, std::min(n - 1, static_cast<int>(std::lround(kSteerS * m.fps))));
        vec3 prev = m.frames[0].root, placed = prev;
        for (int f = 1; f < n; ++f) {
            float w = static_cast<float>(std::min(f, ramp)) / static_cast<float>(ramp);
            quat r = yawRotation(delta * (3 * w * w - 2 * w * w * w));
            vec3 step = m.frames[f].root - prev;
            prev = m.frames[f].root;
            placed += r * step;
            m.frames[f].root = placed;
            m.frames[f].rot[0] = normalizeSafe(r * m.frames[f].rot[0]);
        }
    }
}

}  // namespace

Result<PlanMotion> motionFromPlan(const ActionPlan& plan, const PlanOptions& opt) {
    using R = Result<PlanMotion>;
    if (plan.steps.empty()) return R::error("the plan has no steps");
    const model::MotionModel& model = opt.model ? *opt.model : models::defaultModel();
    if (opt.totalDuration && !(std::isfinite(*opt.totalDuration) && *opt.totalDuration >= 0.2f && *opt.totalDuration <= 600.0f))
        return R::error("duration must be between 0.2 and 600 seconds");
    // Step durations: explicit ones kept, others natural; a requested total scales the natural ones.
    std::vector<float> dur;
    float fixed = 0, natural = 0;
    for (const auto& step : plan.steps) {
        if (step.empty()) return R::error("a plan step has no actions");
        float d = 0;
        bool explicitD = false;
        for (const auto& a : step) {
            d = std::max(d, model.naturalDuration(a));
            explicitD = explicitD || a.params.durationS.has_value();
        }
        dur.push_back(d);
        (explicitD ? fixed : natural) += d;
    }
    if (opt.totalDuration && natural > 0) {
        float k = std::max(0.05f, (*opt.totalDuration - fixed) / natural);
        for (size_t i = 0; i < dur.size(); ++i) {
            bool explicitD = std::any_of(plan.steps[i].begin(), plan.steps[i].end(), [](const ActionSpec& a) { return a.params.durationS.has_value(); });
            if (!explicitD) dur[i] = std::max(0.3f, dur[i] * k);
        }
    }
    PlanMotion out;
    std::vector<uint8_t> onOwnGround;  // per output frame: from a step standing on its own ground
    bool planRises = false;
    std::optional<Pose> start = opt.start;
    for (size_t si = 0; si < plan.steps.size(); ++si) {
        const auto& step = plan.steps[si];
        const bool carryOut = si + 1 < plan.steps.size() && hasGait(step) && !hasGait(plan.steps[si + 1]);
        const bool carryIn = si > 0 && hasGait(plan.steps[si - 1]) && !hasGait(step);
        std::vector<Motion> motions;
        std::vector<PartMotion> parts;
        std::vector<std::string> stepModels;
        motions.reserve(step.size());
        for (size_t ai = 0; ai < step.size(); ++ai) {
            model::StepRequest req;
            req.spec = step[ai];
            for (const auto& w : step[ai].words) req.text += (req.text.empty() ? "" : " ") + w;
            req.duration = dur[si] + (carryOut ? kCarryExtra : 0.0f);
            req.seed = opt.seed * 7919u + static_cast<uint32_t>(si * 31 + ai);
            req.start = start;
            if (!out.motion.frames.empty()) {
                int n = out.motion.numFrames();
                for (int k = std::max(0, n - 5); k < n; ++k) req.past.push_back(out.motion.frames[k]);
            }
            auto r = model.generate(req);
            if (!r) return r.status();
            // A return leg covers the distance the body is from the start: its length grows with
            // its duration, so two secant updates of the duration bring it within a few cm.
            if (step.size() == 1 && step[0].returnToStart && !carryOut && !out.motion.frames.empty()) {
                const float need = glm::length(flat(out.motion.frames.front().root - out.motion.frames.back().root));
                float d0 = *req.duration, a0 = reach(r->motion);
                if (need > 0.3f && a0 > 0.1f) {
                    float d1 = std::clamp(d0 * need / a0, 0.5f * d0, 3.0f * d0);
                    for (int it = 0; it < 3 && std::abs(a0 - need) > 0.05f; ++it) {
                        req.duration = d1;
                        auto r1 = model.generate(req);
                        if (!r1) break;
                        const float a1 = reach(r1->motion);
                        r = std::move(r1);
                        if (std::abs(a1 - need) <= 0.05f || std::abs(a1 - a0) < 1e-3f) break;
                        const float d2 = std::clamp(d1 + (need - a1) * (d1 - d0) / (a1 - a0), 0.3f, 120.0f);
                        d0 = d1, a0 = a1, d1 = d2;
                    }
                }
            }
            for (auto& note : r->notes) out.notes.push_back(step[ai].action + ": " + note);
            motions.push_back(std::move(r->motion));
            parts.push_back({nullptr, r->parts, step[ai].action});
            stepModels.push_back(r->model);
        }
        for (size_t i = 0; i < parts.size(); ++i) parts[i].motion = &motions[i];
        StitchResult st = stitchAll(parts);
        if (carryOut && st.motion.numFrames() > 4) {
            const Motion& g = st.motion;
            std::vector<float> v(g.numFrames());
            for (int f = 0; f < g.numFrames(); ++f) {
                int a = std::max(0, f - 1), b = std::min(g.numFrames() - 1, f + 1);
                vec3 d = g.frames[b].root - g.frames[a].root;
                v[f] = std::hypot(d.x, d.z) * g.fps / static_cast<float>(b - a);
            }
            std::vector<float> sorted = v;
            std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
            const float cruise = sorted[sorted.size() / 2];
            const int planned = std::min(g.numFrames(), static_cast<int>(std::lround(dur[si] * g.fps)) + 1);
            int c = planned - 1;
            while (c > planned / 2 && v[c] < kCarryKeep * cruise) --c;
            st.motion.frames.resize(c + 1);
            if (!st.motion.contacts.empty()) st.motion.contacts.resize(c + 1);
        }
        // The velocity the body arrives with (world, horizontal), for the step after a gait.
        vec3 v0(0.0f);
        if (carryIn && out.motion.numFrames() >= 3) {
            int n = out.motion.numFrames();
            v0 = (out.motion.frames[n - 1].root - out.motion.frames[n - 3].root) * (0.5f * out.motion.fps);
            v0.y = 0.0f;
        }
        for (auto& c : st.conflicts) out.conflicts.push_back(c);
        PlanMotion::StepInfo info;
        for (const auto& a : step) info.actions.push_back(a.action);
        info.models = std::move(stepModels);
        for (const auto& p : parts) info.parts |= p.parts;
        if (step.size() == 1 && step[0].returnToStart && !out.motion.frames.empty()) {
            st.motion = alignTo(out.motion.frames.back(), st.motion);
            steerTowards(st.motion, flat(out.motion.frames.front().root));
        }
        // Its own ground: the step goes > 10 cm below the floor (down the stairs). A step that
        // rises (up the stairs) does not yet carry its height to the next step, so a plan with
        // one keeps the floor clamp everywhere, as before.
        float lo = 0.0f;
        for (const Pose& p : st.motion.frames) {
            float l = rig::lowestSole(st.motion.skeleton, p);
            lo = std::min(lo, l);
            if (l > 0.10f) planRises = true;
        }
        const bool standsOwnGround = lo < -0.10f;
        AppendReport rep = appendTeach(out.motion, st.motion, si == 0 ? 0 : opt.transitionFrames, true);
        info.firstFrame = rep.boundaryFrame;
        onOwnGround.resize(out.motion.numFrames(), 0);
        for (int f = std::max(0, rep.boundaryFrame); f < out.motion.numFrames(); ++f) onOwnGround[f] = standsOwnGround;
        if (carryIn && glm::length(v0) > 1e-3f) {
            const float tau = isTakeOff(step) ? kCarryTauJump : kCarryTau;
            for (int f = rep.boundaryFrame; f < out.motion.numFrames(); ++f) {
                float t = static_cast<float>(f - rep.boundaryFrame + 1) / out.motion.fps;
                out.motion.frames[f].root += v0 * (tau * (1.0f - std::exp(-t / tau)));
            }
        }
        info.numFrames = st.motion.numFrames();
        info.transitionBefore = rep.distanceBefore;
        info.transitionAfter = rep.distanceAfter;
        out.steps.push_back(info);
        start = out.motion.frames.back();
    }
    // The Slerp transitions interpolate joint angles, which can dip a foot or knee into the floor
    // or slide a planted foot: lock the feet around the boundaries and keep everything above y = 0.
    Motion& m = out.motion;
    // A step that stands on its own ground (down the stairs) keeps it: the clamp's floor there is
    // that step's own lowest sole, elsewhere y = 0.
    std::vector<float> floor(m.numFrames(), 0.0f);
    for (int f = 0; f < m.numFrames() && f < static_cast<int>(onOwnGround.size()); ++f)
        if (onOwnGround[f] && !planRises) floor[f] = std::min(0.0f, rig::lowestSole(m.skeleton, m.frames[f]));
    if (out.steps.size() > 1) {
        std::vector<uint8_t> near(m.numFrames(), 0);
        for (const auto& st : out.steps)
            for (int f = std::max(0, st.firstFrame - 12); f < std::min(m.numFrames(), st.firstFrame + opt.transitionFrames + 12); ++f)
                near[f] = 1;
        m.contacts = rig::detectContacts(m);
        // On a step's own ground the feet are pinned where they stand (keepLevel): pinned to
        // y = 0, the feet at the foot of a stair descent were pulled 0.5 m up in one frame into a
        // squat under the lowered pelvis for the whole boundary window.
        const bool ownLevel = !planRises && std::any_of(onOwnGround.begin(), onOwnGround.end(), [](uint8_t o) { return o != 0; });
        rig::lockFeet(m, 4, &near, ownLevel);
    }
    rig::clampToGround(m, floor);
    m.contacts = rig::detectContacts(m);
    return out;
}

}  // namespace mar::compose
