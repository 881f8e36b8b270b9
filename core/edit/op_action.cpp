// AddAction: an action made by the edit context's model from the clip's pose, composed onto it with the SINC rules.
#include <algorithm>
#include <cmath>

#include "core/compose/sinc.h"
#include "core/edit/op_internal.h"
#include "core/rig/blend.h"
#include "core/rig/foot_contact.h"
#include "core/rig/rig.h"

namespace mar::edit::detail {

OpResult opAddAction(Work& w, const EditOperator& op, const Env& env) {
    if (!op.action || op.action->action.empty()) return OpResult::error("add action: no action named");
    const int n = w.n();
    Range r = windowFrames(w.m, op.window);
    float dur = (r.b - r.a) / w.m.fps;
    if (dur < 0.3f) return OpResult::error("add action: the window is shorter than 0.3 s");
    auto out = synthesizeStep(env, *op.action, dur, w.m.frames[r.a]);
    if (!out) return OpResult::error("add action: " + out.message());
    Motion g = std::move(out->motion);
    if (std::fabs(g.fps - w.m.fps) > 1e-3f) {
        auto rs = resample(g, w.m.fps);
        if (!rs) return OpResult::error("add action: " + rs.message());
        g = std::move(rs.value());
    }
    g.frames.resize(r.len(), g.frames.back());
    g.contacts.clear();
    Motion seg = w.m;
    seg.frames.assign(w.m.frames.begin() + r.a, w.m.frames.begin() + r.b + 1);
    seg.contacts.clear();
    // The source keeps what the action does not take: it claims only what it moves.
    PartSet srcParts = env.ctx.sourceParts ? env.ctx.sourceParts : (env.active ? env.active : kAllParts);
    auto st = compose::stitchAll({{&seg, srcParts, "clip"}, {&g, out->parts, op.action->action}});
    PartSet taken = st.owned.size() > 1 ? st.owned[1] : 0;
    if (!taken) return OpResult::error("add action: '" + op.action->action + "' got no body part (conflict with the clip)");
    // Inside a shorter window the taken parts return to the clip over its last 0.3 s.
    int fade = r.b < n - 1 ? std::min(static_cast<int>(0.3f * w.m.fps), r.len() / 3) : 0;
    for (int i = 0; i < r.len(); ++i) {
        int f = r.a + i;
        Pose before = w.m.frames[f];
        int left = r.b - f;
        float weight = fade > 0 && left < fade ? rig::minJerk(static_cast<float>(left) / fade) : 1.0f;
        rig::blendInto(w.m.frames[f], st.motion.frames[i], rig::JointWeights::of(taken, weight));
        touchDiff(w, f, before, taken);
    }
    std::string msg = "added '" + op.action->action + "' on " + partSetToString(taken);
    if (detailIs(op, AddActionKind::Replace)) {
        // "X instead": what the clip did with the parts X leaves free stops (held from the
        // window's first pose), so only X is done.
        PartSet rest = env.active & ~taken;
        if (rest & (partBit(Part::LeftLeg) | partBit(Part::RightLeg))) rest |= kLegsAndRoot & ~taken;
        if (rest) {
            const Pose hold = w.m.frames[r.a];
            for (int f = r.a; f <= r.b; ++f) {
                Pose before = w.m.frames[f];
                rig::copyParts(w.m.frames[f], hold, rest);
                touchDiff(w, f, before, rest);
            }
            msg += "; stopped " + partSetToString(rest);
        }
    }
    for (const auto& c : st.conflicts) msg += "; " + c.loser + " lost " + partSetToString(c.parts) + " to " + c.winner;
    return msg;
}

}  // namespace mar::edit::detail
