#include "core/edit/operators.h"
#include "core/edit/depth_rewrite.h"
#include "core/edit/side_rewrite.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/edit/op_internal.h"
#include "core/plan/catalog.h"
#include "core/rig/foot_contact.h"
#include "core/rig/rig.h"

namespace mar::edit {
namespace {

using namespace detail;

const char* opLabel(EditOp op) { return editOpName(op); }

bool isTiming(EditOp op) { return op == EditOp::Speed || op == EditOp::Timing || op == EditOp::Repetitions; }

OpFn dispatch(const EditOperator& op) {
    switch (op.op) {
        case EditOp::Speed: return opSpeed;
        case EditOp::Timing: return opTiming;
        case EditOp::Repetitions: return opRepetitions;
        case EditOp::Amplitude: return opAmplitude;
        case EditOp::Height: return opHeight;
        case EditOp::Mirror: return opMirror;
        case EditOp::SideSwap: return opSideSwap;
        case EditOp::Direction: return opDirection;
        case EditOp::TurnScale: return opTurnScale;
        case EditOp::Posture: return opPosture;
        case EditOp::AddAction: return opAddAction;
        case EditOp::Suppress: return opSuppress;
        case EditOp::Stride: return opStride;
        case EditOp::Style: return opFilter;  // only smoother/sharper remain after expansion
    }
    return nullptr;
}

EditOperator derived(const EditOperator& src, EditOp op, EditDetail detail, float factor,
                     std::optional<float> degrees = std::nullopt) {
    EditOperator o;
    o.op = op;
    o.parts = op == EditOp::Posture ? 0 : src.parts;
    o.window = src.window;
    o.detail = detail;
    o.magnitude.factor = factor;
    o.magnitude.degrees = degrees;
    o.words = src.words;
    return o;
}

// Styles become the primitive operators (DESIGN: "map onto the other operators"); an unknown
// style yields nothing.
std::vector<EditOperator> expandStyle(const EditOperator& s) {
    float k = intensity(s.magnitude);
    std::vector<EditOperator> v;
    auto speed = [&](float f) { v.push_back(derived(s, EditOp::Speed, f >= 1 ? SpeedDir::Faster : SpeedDir::Slower, std::pow(f, k))); };
    auto amp = [&](float f) { v.push_back(derived(s, EditOp::Amplitude, f >= 1 ? AmplitudeKind::More : AmplitudeKind::Less, std::pow(f, k))); };
    auto post = [&](PostureKind what, float deg) { v.push_back(derived(s, EditOp::Posture, what, 1.0f, deg * k)); };
    auto filt = [&](StyleKind what) { v.push_back(derived(s, EditOp::Style, what, s.magnitude.factor)); };
    auto style = detailAs<StyleKind>(s);
    if (!style) return v;
    switch (*style) {
        case StyleKind::Energetic:
        case StyleKind::Happy: speed(1.2f), amp(1.25f), filt(StyleKind::Sharper); break;
        case StyleKind::Tired:
        case StyleKind::Sad: speed(0.8f), amp(0.8f), post(PostureKind::Bend, 8.0f), post(PostureKind::LookDown, 10.0f); break;
        case StyleKind::Old: speed(0.75f), amp(0.75f), post(PostureKind::Bend, 12.0f); break;
        case StyleKind::Angry: speed(1.15f), amp(1.2f), filt(StyleKind::Sharper), post(PostureKind::LeanForward, 5.0f); break;
        case StyleKind::Relaxed: speed(0.9f), amp(0.9f), filt(StyleKind::Smoother); break;
        case StyleKind::Proud:
        case StyleKind::Confident: post(PostureKind::Straighten, 0.0f), post(PostureKind::LookUp, 5.0f); break;
        case StyleKind::Smoother: filt(StyleKind::Smoother); break;
        case StyleKind::Sharper: filt(StyleKind::Sharper); break;
        default: break;  // no recipe (stiff, natural, careful, sneaky, drunk, ...): skipped
    }
    return v;
}

std::string describe(const EditOperator& op) {
    std::string s = opLabel(op.op);
    if (std::string d = detailName(op); !d.empty()) s += " " + d;
    if (!op.words.empty()) {
        s += " (\"";
        for (size_t i = 0; i < op.words.size(); ++i) s += (i ? " " : "") + op.words[i];
        s += "\")";
    }
    return s;
}

// Strength: per frame and touched part, slerp from the timing reference to the full edit.
void blendStrength(Work& w, const Work& ref, float s) {
    for (int f = 0; f < w.n(); ++f) {
        PartSet t = w.touched[f];
        if (!t) continue;
        Pose& p = w.m.frames[f];
        const Pose& r = ref.m.frames[f];
        if (t & partBit(Part::Root)) p.root = r.root + s * (p.root - r.root);
        for (int j : jointsOf(t)) p.rot[j] = slerpExt(r.rot[j], p.rot[j], s);
    }
}

void rangeGuard(Work& w, const Work& ref) {
    for (int f = 0; f < w.n(); ++f) {
        if (!w.touched[f]) continue;
        for (int j : jointsOf(w.touched[f]))
            if (j > 0 && w.m.frames[f].rot[j] != ref.m.frames[f].rot[j])
                w.m.frames[f].rot[j] = keepInRange(j, w.m.frames[f].rot[j], ref.m.frames[f].rot[j]);
    }
}

void postProcess(Work& w) {
    const int n = w.n();
    std::vector<uint8_t> mask(n, 0);
    bool any = false;
    for (int f = 0; f < n; ++f)
        if (w.touched[f] & kLegsAndRoot) mask[f] = 1, any = true;
    if (any) {
        w.m.contacts = rig::detectContacts(w.m);
        rig::lockFeet(w.m, 4, &mask);
        for (int f = 0; f < n; ++f) {
            if (!mask[f]) continue;
            float low = rig::lowestSole(w.m.skeleton, w.m.frames[f]);
            if (low < 0.0f) w.m.frames[f].root.y -= low;
        }
        w.m.contacts = rig::detectContacts(w.m);
    }
    // Sign continuity and unit length, on touched frames only (untouched ones stay bit-exact).
    for (int f = 0; f < n; ++f) {
        if (!w.touched[f]) continue;
        for (int j : jointsOf(w.touched[f] | (mask[f] ? kLegsAndRoot : 0u))) {
            quat q = normalizeSafe(w.m.frames[f].rot[j]);
            if (f > 0) q = alignSign(q, w.m.frames[f - 1].rot[j]);
            w.m.frames[f].rot[j] = q;
        }
    }
}

Result<EditResult> applyImpl(const Motion& source, const EditProgram& program, float strength, const EditContext& ctx) {
    using R = Result<EditResult>;
    if (source.frames.empty()) return R::error("the clip has no frames");
    if (Status v = source.validate(); !v) return R::error("invalid clip: " + v.message());
    if (!std::isfinite(strength) || strength < 0.0f || strength > kMaxEditStrength)
        return R::error("edit strength must be between 0 and 2");
    EditResult res;
    res.motion = source;
    std::string unused;
    for (const auto& u : program.unused) unused += (unused.empty() ? "" : " ") + u;
    if (!program.understood || program.ops.empty()) {
        res.skipped.push_back("nothing understood in \"" + program.input + "\": the clip is unchanged");
        return res;
    }
    if (!unused.empty()) res.skipped.push_back("not understood: " + unused);
    if (strength == 0.0f) {
        res.skipped.push_back("edit strength 0: the clip is unchanged");
        return res;
    }
    std::vector<EditOperator> ops;
    for (EditOperator op : program.ops) {
        // "wave faster" on a wave: the window is the action itself, i.e. the whole clip.
        if (op.window.kind == TimeWindow::Kind::During && ctx.sourceAction && op.window.during == ctx.sourceAction->action)
            op.window = TimeWindow{};
        bool filter = detailIs(op, StyleKind::Smoother) || detailIs(op, StyleKind::Sharper);
        if (op.op != EditOp::Style || filter) {
            ops.push_back(op);
            continue;
        }
        auto ex = expandStyle(op);
        if (ex.empty()) res.skipped.push_back(describe(op) + ": unknown style '" + detailName(op) + "'");
        else res.applied.push_back(describe(op) + ": as " + std::to_string(ex.size()) + " operators");
        ops.insert(ops.end(), ex.begin(), ex.end());
    }
    Work w{source, std::vector<PartSet>(source.frames.size(), 0u)};
    Env env{ctx, ctx.sourceParts ? ctx.sourceParts : measuredActiveParts(source), strength};
    auto run = [&](const EditOperator& op, const Env& e) {
        OpFn fn = dispatch(op);
        if (!fn) return;
        Work backup = w;
        OpResult r = fn(w, op, e);
        if (r) res.applied.push_back(describe(op) + ": " + r.value());
        else {
            w = std::move(backup);  // an operator that gives up leaves no trace
            res.skipped.push_back(describe(op) + ": " + r.message());
        }
    };
    // Timing first, at the strength-scaled size: it defines the frames the rest is blended on.
    for (const auto& op : ops)
        if (isTiming(op.op)) run(op, env);
    Work ref = w;
    Env full{ctx, env.active, 1.0f};
    for (const auto& op : ops)
        if (!isTiming(op.op)) run(op, full);
    if (strength != 1.0f) blendStrength(w, ref, strength);
    rangeGuard(w, ref);
    postProcess(w);
    if (Status v = w.m.validate(); !v) return R::error("edit produced an invalid motion: " + v.message());
    res.motion = std::move(w.m);
    return res;
}

}  // namespace

Result<EditResult> applyEdit(const Motion& source, const EditProgram& program, float strength, const EditContext& ctx) {
    try {
        return applyImpl(source, rewriteSides(rewriteDepth(program, ctx), ctx), strength, ctx);
    } catch (const std::exception& e) {
        return Result<EditResult>::error(std::string("edit failed: ") + e.what());
    }
}

EditContext contextFromPlan(const ActionPlan& plan, PartSet knownParts) {
    EditContext ctx;
    ctx.sourceParts = knownParts;
    if (!knownParts)
        for (const auto& step : plan.steps)
            for (const ActionSpec& a : step) {
                PartSet p = a.parts;
                if (!p)
                    if (const ActionInfo* info = actionCatalog().find(a.action)) p = actionCatalog().partsFor(*info, a.params.side);
                ctx.sourceParts |= p;
            }
    if (plan.steps.size() == 1 && plan.steps[0].size() == 1) ctx.sourceAction = plan.steps[0][0];
    return ctx;
}

}  // namespace mar::edit
