#include "core/compose/plan_motion.h"

#include <algorithm>
#include <cmath>

#include "core/compose/teach.h"
#include "core/models/builtin.h"
#include "core/rig/foot_contact.h"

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
        AppendReport rep = appendTeach(out.motion, st.motion, si == 0 ? 0 : opt.transitionFrames, true);
        info.firstFrame = rep.boundaryFrame;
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
    if (out.steps.size() > 1) {
        std::vector<uint8_t> near(m.numFrames(), 0);
        for (const auto& st : out.steps)
            for (int f = std::max(0, st.firstFrame - 12); f < std::min(m.numFrames(), st.firstFrame + opt.transitionFrames + 12); ++f)
                near[f] = 1;
        m.contacts = rig::detectContacts(m);
        rig::lockFeet(m, 4, &near);
    }
    rig::clampToGround(m);
    m.contacts = rig::detectContacts(m);
    return out;
}

}  // namespace mar::compose
