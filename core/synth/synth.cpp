#include "core/synth/synth.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/motion/kinematics.h"
#include "core/rig/anatomy.h"
#include "core/plan/catalog.h"
#include "core/synth/action_data.h"
#include "core/synth/pose_keys.h"
#include "core/synth/whole_body.h"
#include "core/rig/blend.h"
#include "core/rig/foot_contact.h"
#include "core/rig/ground_frame.h"
#include "core/rig/joint_rate.h"

namespace mar::synth {
namespace {

const std::map<std::string, Generator>& registry() {
    static const std::map<std::string, Generator> reg = [] {
        std::vector<std::pair<std::string, Generator>> all;
        registerLocomotion(all);
        registerLowerBody(all);
        registerUpperBody(all);
        registerDance(all);
        std::map<std::string, Generator> m;
        for (auto& [id, g] : all) m[id] = std::move(g);
        return m;
    }();
    return reg;
}

}  // namespace

const Generator* findGenerator(const std::string& id) {
    auto it = registry().find(id);
    return it == registry().end() ? nullptr : &it->second;
}

std::vector<std::string> generatorIds() {
    std::vector<std::string> ids;
    for (const auto& [id, g] : registry()) ids.push_back(id);
    return ids;
}

float defaultDuration(const ActionSpec& spec) {
    const ActionInfo* info = actionCatalog().find(spec.action);
    float d = info ? info->duration : 2.0f;
    const ActionParams& p = spec.params;
    if (p.durationS && std::isfinite(*p.durationS)) return std::clamp(*p.durationS, 0.3f, 120.0f);
    float speed = p.speed && *p.speed > 0.05f ? std::clamp(*p.speed, 0.25f, 4.0f) : 1.0f;
    // Circles: a comfortable radius (1.3 m walking, 2.5 m running), so the feet never cross.
    bool circle = p.direction == Direction::Clockwise || p.direction == Direction::CounterClockwise;
    bool gaitAction = spec.action == "walk" || spec.action == "run" || spec.action == "jog" || spec.action == "march";
    if (circle && gaitAction && !(p.count && *p.count > 0)) {
        float turns = p.angleDeg ? std::clamp(*p.angleDeg / 360.0f, 0.1f, 10.0f) : 1.0f;
        bool fast = spec.action == "run" || spec.action == "jog";
        float radius = fast ? 2.5f : 1.3f, v = (fast ? 2.6f : 1.2f) * speed;
        return std::clamp(2.0f * kPi * radius * turns / v + 1.2f, 0.5f, 120.0f);
    }
    // Turning on the spot: a half turn takes the catalog's time, more turns take longer (pivot
    // steps keep their pace instead of the pelvis lagging behind the asked angle).
    if (spec.action == "turn" || spec.action == "spin") {
        const float nominal = spec.action == "spin" ? 360.0f : 180.0f;  // what the catalog's time is for
        const float one = spec.action == "spin" ? 360.0f : p.direction == Direction::Around ? 180.0f : 90.0f;
        float angle = (p.angleDeg ? *p.angleDeg : one) * static_cast<float>(p.count && *p.count > 1 ? std::min(*p.count, 6) : 1);
        if (angle > nominal) return std::clamp(d * std::min(angle, 1080.0f) / nominal / speed, 0.3f, 120.0f);
    }
    if (p.count && *p.count > 0) {
        int n = std::min(*p.count, 200);
        float per = repetitionTable().perRepetitionS(spec.action);  // assets/actions/repetitions.json
        if (per > 0) return std::clamp((n * per + 1.0f) / speed, 0.5f, 120.0f);
    }
    // Going faster covers more ground in the same time: a sprint needs its seconds to reach its
    // speed (start and stop take ~0.5 s each), so fast gaits keep the natural duration.
    if (gaitAction && speed > 1.0f) return d;
    return std::clamp(d / speed, 0.3f, 120.0f);
}

Result<SynthOutput> synthesize(const SynthRequest& req) {
    using R = Result<SynthOutput>;
    const ActionInfo* info = actionCatalog().find(req.spec.action);
    const Generator* gen = findGenerator(req.spec.action);
    if (!info || !gen) return R::error("unknown action '" + req.spec.action + "'");
    float duration = req.duration ? *req.duration : defaultDuration(req.spec);
    if (!std::isfinite(duration) || duration < 0.1f || duration > 600.0f)
        return R::error("duration must be between 0.1 and 600 seconds");
    const Skeleton& skel = defaultSkeleton();
    Pose startW = req.start ? *req.start : neutralStance(skel);
    for (const quat& q : startW.rot)
        if (!isFinite(q)) return R::error("start pose has a non-finite rotation");
    if (!isFinite(startW.root)) return R::error("start pose has a non-finite root");
    for (quat& q : startW.rot) q = normalizeSafe(q);

    const GroundFrame frame = GroundFrame::of(startW);
    Pose start = frame.toLocal(startW);
    // A start standing well below the floor (the foot of a stair descent) is on its own floor: the
    // generators and the ground clamp work at y = 0, so the action runs on a floor raised to y = 0
    // and is lowered back at the end (rig::startFloor). Else a walk after "walk down the stairs"
    // climbed back to the upper floor in its first second.
    const float floorY = rig::startFloor(skel, start);
    start.root.y -= floorY;

    GenContext ctx{req.spec, skel, start, classifyPosture(skel, start), duration,
                   static_cast<int>(std::lround(duration * kDefaultFps)) + 1, kDefaultFps, Variation(req.seed), {}};
    ctx.var.roll();

    Motion m;
    m.fps = kDefaultFps;
    m.skeleton = skel;
    (*gen)(ctx, m);
    if (m.numFrames() != ctx.frames) m.frames.resize(ctx.frames, m.frames.empty() ? start : m.frames.back());
    // The generator's own stance flags, kept where a foot stands above or below the floor (a
    // stair tread), which contact detection (soles near y = 0) cannot see.
    std::vector<FootContact> planted = ctx.onTreads && m.contacts.size() == m.frames.size() ? m.contacts : std::vector<FootContact>{};
    auto withTreads = [&](std::vector<FootContact> c) {
        if (planted.empty()) return c;
        const float rest = skel.restPositions()[LeftAnkle].y;
        auto J = motionJointPositions(m);
        for (size_t f = 0; f < c.size(); ++f)
            for (int s = 0; s < 2; ++s)
                if (planted[f][s] && std::fabs(J[f][s == 0 ? LeftAnkle : RightAnkle].y - rest) > 0.03f) c[f][s] = true;
        return c;
    };

    PartSet parts = actionCatalog().partsFor(*info, req.spec.params.side);
    if (req.spec.parts) parts = req.spec.parts;
    // On its own the action also drives its optional parts (a punch's stepping legs); the
    // reported parts leave them out, so a composer gives them to another action that wants them.
    const PartSet drive = parts | info->optionalParts;
    // Undriven parts hold the start pose, driven ones leave it over the blend-in; then the
    // whole-body layer moves the free parts (weight shift, head, reacting arm, breathing, sway).
    int blend = std::clamp(static_cast<int>(std::lround(req.blendIn * m.fps)), 0, m.numFrames() - 1);
    for (int f = 0; f < m.numFrames(); ++f) {
        Pose& p = m.frames[f];
        copyParts(p, start, kAllParts & ~drive);
        if (f < blend) {
            Pose from = p;
            copyParts(from, start, drive);
            p = blendPoses(from, p, JointWeights::of(drive, minJerk(static_cast<float>(f + 1) / (blend + 1))));
        }
    }
    // Reference poses (T-pose, A-pose) are for rigging and must land exactly: no layer on them.
    if (info->category != "t-pose" && info->category != "a-pose")
        addWholeBody(skel, start, {drive, ctx.posture, ctx.var.phase, ctx.var.amp, ctx.var.asym}, m);
    sanitize(m);
    // No pops: joint speed and acceleration bounded (the feet are re-pinned just below). A
    // smoothed support (hands in a cartwheel) must not sink the body into the floor.
    // Strikes have their own, higher speed bound (catalog joint_rate_deg); acceleration scales with it.
    RateLimits rate;
    if (info->jointRateDeg > 0.0f) {
        rate.accelDeg *= info->jointRateDeg / rate.stepDeg;
        rate.stepDeg = info->jointRateDeg;
    }
    const float flag = jointStepFlagDeg(info->jointRateDeg);
    std::vector<float> lowBefore(m.numFrames());
    for (int f = 0; f < m.numFrames(); ++f) lowBefore[f] = keys::lowestBodyPoint(skel, m.frames[f]);
    limitJointRates(m, rate);
    for (int f = 0; f < m.numFrames(); ++f) {
        float low = keys::lowestBodyPoint(skel, m.frames[f]);
        if (low < std::min(lowBefore[f], 0.0f)) m.frames[f].root.y += std::min(lowBefore[f], 0.0f) - low;
    }
    if (drive & kLegsAndRoot) {
        // Pinning can bend a knee quickly again: bound once more, leaving planted legs alone.
        m.contacts = withTreads(detectContacts(m));
        lockFeet(m, 4, nullptr, ctx.onTreads);
        limitJointRates(m, rate, &m.contacts);
        // A pin that lands the foot with a jump (end of a hop) is smoothed too, as a last resort.
        if (largestJointStep(m).deg > flag) limitJointRates(m, rate);
    }
    if (!ctx.belowFloor) clampToGround(m);
    if (ctx.onTreads) m.contacts = withTreads(detectContacts(m));
    for (Pose& p : m.frames) {
        p.root.y += floorY;
        p = frame.toWorld(p);
    }
    sanitize(m);
    if (!ctx.onTreads) m.contacts = detectContacts(m);
    SynthOutput out;
    out.motion = std::move(m);
    out.parts = parts;
    out.notes = std::move(ctx.notes);
    return out;
}

}  // namespace mar::synth
