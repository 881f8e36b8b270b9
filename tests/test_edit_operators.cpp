// Motion-editing operators (core/edit/operators.h) on motions from the action library.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "core/edit/cycles.h"
#include "core/edit/operators.h"
#include "core/io/motion_json.h"
#include "core/rig/anatomy.h"
#include "core/rig/foot_contact.h"
#include "support.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::test;
using mar::edit::applyEdit;
using mar::edit::EditContext;
using mar::edit::EditResult;

namespace {

EditOperator makeOp(EditOp op, const std::string& detail = "", PartSet parts = 0, float factor = 1.4f) {
    EditOperator o;
    o.op = op;
    REQUIRE(setDetail(o, detail));
    o.parts = parts;
    o.magnitude.factor = factor;
    o.words = {detail};
    return o;
}

EditProgram program(std::vector<EditOperator> ops, const std::string& text = "edit") {
    EditProgram p;
    p.input = text;
    p.ops = std::move(ops);
    p.understood = !p.ops.empty();
    return p;
}

EditResult editOrDie(const Motion& m, const EditProgram& p, float strength = 1.0f, const EditContext& ctx = {}) {
    auto r = applyEdit(m, p, strength, ctx);
    REQUIRE_MESSAGE(r.isOk(), r.message());
    return std::move(r.value());
}

bool samePose(const Pose& a, const Pose& b) {
    if (a.root != b.root) return false;
    for (int j = 0; j < kNumJoints; ++j)
        if (a.rot[j] != b.rot[j]) return false;
    return true;
}

bool sameMotion(const Motion& a, const Motion& b) {
    if (a.numFrames() != b.numFrames()) return false;
    for (int f = 0; f < a.numFrames(); ++f)
        if (!samePose(a.frames[f], b.frames[f])) return false;
    return true;
}

ActionSpec sided(const std::string& id, Side s) {
    ActionSpec sp = spec(id);
    sp.params.side = s;
    return sp;
}

int countFlights(const Motion& m) {
    int n = 0;
    bool air = false;
    for (const Pose& p : m.frames) {
        bool a = rig::lowestSole(m.skeleton, p) > 0.05f;
        n += a && !air;
        air = a;
    }
    return n;
}

// Largest distance a joint of `joints` moves between two equally long motions.
float jointsDiff(const Motion& a, const Motion& b, std::initializer_list<int> joints) {
    auto pa = motionJointPositions(a), pb = motionJointPositions(b);
    float d = 0;
    for (size_t f = 0; f < pa.size() && f < pb.size(); ++f)
        for (int j : joints) d = std::max(d, glm::length(pa[f][j] - pb[f][j]));
    return d;
}

float forwardTravel(const Motion& m) {
    vec3 d = m.frames.back().root - m.frames.front().root;
    vec3 fwd = yawRotation(headingOf(m.frames.front().rot[0])) * vec3(0, 0, 1);
    return glm::dot(d, fwd);
}

void checkPlausible(const Motion& m, const std::string& what) {
    CAPTURE(what);
    REQUIRE(m.validate().isOk());
    Plausibility p = checkPlausibility(m);
    CHECK(p.footSlide < kMaxFootSlide);
    CHECK(p.penetration < kMaxPenetration);
    CHECK_MESSAGE(p.limit.empty(), p.limit);
}

}  // namespace

TEST_CASE("edit: invalid inputs are rejected, empty programs change nothing") {
    Motion walk = synthOrDie(spec("walk"), 1, std::nullopt, 3.0f);
    EditProgram speed = program({makeOp(EditOp::Speed, "faster", 0, 2.0f)});
    CHECK_FALSE(applyEdit(Motion{}, speed, 1.0f).isOk());
    Motion broken = walk;
    broken.frames[3].rot[5] = quat(NAN, 0, 0, 0);
    CHECK_FALSE(applyEdit(broken, speed, 1.0f).isOk());
    CHECK_FALSE(applyEdit(walk, speed, NAN).isOk());
    CHECK_FALSE(applyEdit(walk, speed, -0.01f).isOk());
    CHECK_FALSE(applyEdit(walk, speed, 2.01f).isOk());
    CHECK_FALSE(applyEdit(walk, speed, INFINITY).isOk());
    CHECK(applyEdit(walk, speed, 2.0f).isOk());

    EditProgram none;
    none.input = "make it purple";
    none.unused = {"make", "it", "purple"};
    EditResult r = editOrDie(walk, none);
    CHECK(sameMotion(r.motion, walk));
    CHECK(r.applied.empty());
    REQUIRE_FALSE(r.skipped.empty());
    CHECK(r.skipped[0].find("nothing understood") != std::string::npos);
}

TEST_CASE("edit: an edit that cannot apply changes nothing and says why") {
    Motion wave = synthOrDie(sided("wave", Side::Right));
    EditProgram p = program({makeOp(EditOp::Style, "sneaky"), makeOp(EditOp::Stride, "further"),
                             makeOp(EditOp::TurnScale, "more"), makeOp(EditOp::Repetitions, "set")});
    p.unused = {"purple"};
    EditResult r = editOrDie(wave, p);
    CHECK(sameMotion(r.motion, wave));
    CHECK(r.applied.empty());
    CHECK(r.skipped.size() == 5);  // unused words + four operators
    bool named = false;
    for (const auto& s : r.skipped) named = named || s.find("purple") != std::string::npos;
    CHECK(named);
    for (const auto& s : r.skipped) MESSAGE(s);
}

TEST_CASE("edit: speed changes the duration; strength 0 returns the source exactly") {
    Motion walk = synthOrDie(spec("walk"), 2, std::nullopt, 4.0f);
    EditResult fast = editOrDie(walk, program({makeOp(EditOp::Speed, "faster", 0, 2.0f)}));
    CHECK(std::fabs(fast.motion.duration() - walk.duration() / 2) <= 1.0f / walk.fps + 1e-4f);
    EditResult slow = editOrDie(walk, program({makeOp(EditOp::Speed, "slower")}));
    CHECK(slow.motion.duration() > 1.3f * walk.duration());
    // "slower" written as a factor below one slows down too.
    EditResult slow2 = editOrDie(walk, program({makeOp(EditOp::Speed, "slower", 0, 0.5f)}));
    CHECK(std::fabs(slow2.motion.duration() - 2 * walk.duration()) <= 1.0f / walk.fps + 1e-4f);
    checkPlausible(fast.motion, "twice as fast");
    checkPlausible(slow.motion, "slower");
    // Half strength: half the time change (factor^0.5).
    EditResult half = editOrDie(walk, program({makeOp(EditOp::Speed, "faster", 0, 2.0f)}), 0.5f);
    CHECK(std::fabs(half.motion.duration() - walk.duration() / std::sqrt(2.0f)) <= 1.0f / walk.fps + 1e-4f);

    for (auto op : {makeOp(EditOp::Speed, "faster", 0, 2.0f), makeOp(EditOp::Mirror),
                    makeOp(EditOp::Posture, "look_down"), makeOp(EditOp::Height, "higher", partBit(Part::LeftArm))}) {
        EditResult z = editOrDie(walk, program({op}), 0.0f);
        CHECK(sameMotion(z.motion, walk));
    }
}

TEST_CASE("edit: frames outside the window stay bit for bit; untouched parts stay put") {
    Motion walk = synthOrDie(spec("walk"), 3, std::nullopt, 4.0f);
    // Speed on the second half: everything before it is kept exactly.
    EditOperator sp = makeOp(EditOp::Speed, "faster", 0, 2.0f);
    sp.window.kind = TimeWindow::Kind::End;
    sp.window.from = 0.5f;
    sp.window.to = 1.0f;
    EditResult r = editOrDie(walk, program({sp}));
    int a = static_cast<int>(std::floor(0.5f * (walk.numFrames() - 1)));
    for (int f = 0; f < a; ++f) CHECK(samePose(r.motion.frames[f], walk.frames[f]));
    CHECK(r.motion.numFrames() < walk.numFrames() - 20);
    // A window in the middle: the frames after it are the source's, shifted, bit for bit.
    EditOperator mid = makeOp(EditOp::Speed, "slower");
    mid.window.kind = TimeWindow::Kind::Middle;
    mid.window.from = 0.33f;
    mid.window.to = 0.67f;
    EditResult rm = editOrDie(walk, program({mid}));
    int shift = rm.motion.numFrames() - walk.numFrames();
    CHECK(shift > 10);
    int b = static_cast<int>(std::ceil(0.67f * (walk.numFrames() - 1)));
    // Untouched frames after the window (the foot lock may reach 4 frames into them).
    REQUIRE(b + 5 < walk.numFrames());
    for (int f = b + 5; f < walk.numFrames(); ++f) CHECK(samePose(rm.motion.frames[f + shift], walk.frames[f]));
    checkPlausible(rm.motion, "slower in the middle");

    // Look down in the middle: frames outside the window identical, body below the neck within 1 mm.
    EditOperator look = makeOp(EditOp::Posture, "look_down");
    look.window.kind = TimeWindow::Kind::Middle;
    look.window.from = 0.33f;
    look.window.to = 0.67f;
    EditResult l = editOrDie(walk, program({look}));
    REQUIRE(l.motion.numFrames() == walk.numFrames());
    int changed = 0;
    for (int f = 0; f < walk.numFrames(); ++f) {
        bool inside = f >= std::floor(0.33f * (walk.numFrames() - 1)) && f <= std::ceil(0.67f * (walk.numFrames() - 1));
        bool same = samePose(l.motion.frames[f], walk.frames[f]);
        if (!inside) CHECK(same);
        changed += !same;
    }
    CHECK(changed > 20);
    CHECK(jointsDiff(l.motion, walk, {Pelvis, LeftAnkle, RightAnkle, LeftWrist, RightWrist, Spine3}) < 0.001f);
    CHECK(jointsDiff(l.motion, walk, {Head}) > 0.02f);
}

TEST_CASE("edit: raise the left arm higher") {
    Motion m = synthOrDie(sided("raise_arm", Side::Left));
    EditResult r = editOrDie(m, program({makeOp(EditOp::Height, "higher", partBit(Part::LeftArm))}));
    auto peak = [](const Motion& x) {
        float h = -9;
        for (const auto& j : motionJointPositions(x)) h = std::max(h, j[LeftWrist].y);
        return h;
    };
    MESSAGE("left wrist peak " << peak(m) << " -> " << peak(r.motion));
    CHECK(peak(r.motion) >= peak(m) + 0.05f);
    CHECK(jointsDiff(r.motion, m, {RightWrist, RightElbow, RightShoulder, LeftAnkle, RightAnkle, Head}) < 0.001f);
    checkPlausible(r.motion, "left arm higher");

    // Knees higher on a march: the swing foot rises, the other parts stay.
    Motion march = synthOrDie(spec("march"), 1, std::nullopt, 3.0f);
    EditResult k = editOrDie(march, program({makeOp(EditOp::Height, "higher", partBit(Part::LeftLeg) | partBit(Part::RightLeg))}));
    float before = -9, after = -9;
    for (const auto& j : motionJointPositions(march)) before = std::max(before, j[LeftKnee].y);
    for (const auto& j : motionJointPositions(k.motion)) after = std::max(after, j[LeftKnee].y);
    CHECK(after > before + 0.03f);
    checkPlausible(k.motion, "knees higher");
}

TEST_CASE("edit: mirroring twice is the identity; the other hand waves") {
    Motion wave = synthOrDie(sided("wave", Side::Right), 4);
    Motion walk = synthOrDie(spec("walk"), 4, std::nullopt, 3.0f);
    for (const Motion* m : {&wave, &walk}) {
        Motion twice = edit::mirrorMotion(edit::mirrorMotion(*m));
        CHECK(maxJointDifference(twice, *m) < 1e-4f);
        for (int f = 0; f < m->numFrames(); ++f)
            for (int j = 0; j < kNumJoints; ++j) CHECK(std::fabs(glm::dot(twice.frames[f].rot[j], m->frames[f].rot[j])) > 0.99999f);
    }
    EditResult once = editOrDie(wave, program({makeOp(EditOp::Mirror)}));
    EditResult back = editOrDie(once.motion, program({makeOp(EditOp::Mirror)}));
    CHECK(maxJointDifference(back.motion, wave) < 1e-4f);
    checkWave(once.motion, Side::Left);

    EditContext ctx;
    ctx.sourceAction = sided("wave", Side::Right);
    ctx.sourceParts = partBit(Part::RightArm);
    // With the action known only its arms swap: legs, spine and head untouched. Without it the
    // measured parts include the body's response to the hand (weight shift, head), which then
    // follows the hand: those parts are the mirror image of the original's.
    const Motion mirrored = edit::mirrorMotion(wave);
    for (const EditContext& c : {ctx, EditContext{}}) {
        EditResult other = editOrDie(wave, program({makeOp(EditOp::SideSwap)}), 1.0f, c);
        checkWave(other.motion, Side::Left);
        const Motion& body = c.sourceAction ? wave : mirrored;
        CHECK(jointsDiff(other.motion, body, {LeftAnkle, RightAnkle, Head, Spine3, Pelvis}) < 0.001f);
        checkPlausible(other.motion, "other hand");
    }
}

TEST_CASE("edit: walk backwards instead; turn the other way; turn further") {
    Motion walk = synthOrDie(spec("walk"), 5, std::nullopt, 4.0f);
    REQUIRE(forwardTravel(walk) > 1.0f);
    EditResult rev = editOrDie(walk, program({makeOp(EditOp::Direction, "reverse")}));
    CHECK(forwardTravel(rev.motion) < -1.0f);
    checkPlausible(rev.motion, "backwards (time reversed)");
    EditContext ctx;
    ctx.sourceAction = spec("walk");
    EditResult regen = editOrDie(walk, program({makeOp(EditOp::Direction, "reverse")}), 1.0f, ctx);
    CHECK(forwardTravel(regen.motion) < -0.5f);
    CHECK(regen.motion.numFrames() == walk.numFrames());
    checkPlausible(regen.motion, "backwards (regenerated)");

    ActionSpec turnLeft = spec("turn");
    turnLeft.params.direction = Direction::Left;
    turnLeft.params.angleDeg = 90.0f;
    Motion turn = synthOrDie(turnLeft);
    auto totalTurn = [](const Motion& m) {
        float acc = 0;
        for (int f = 1; f < m.numFrames(); ++f)
            acc += std::remainder(headingOf(m.frames[f].rot[0]) - headingOf(m.frames[f - 1].rot[0]), 2 * kPi);
        return rad2deg(acc);
    };
    float t0 = totalTurn(turn);
    REQUIRE(std::fabs(t0) > 45.0f);
    EditResult other = editOrDie(turn, program({makeOp(EditOp::Direction, "turn_other_way")}));
    CHECK(totalTurn(other.motion) == doctest::Approx(-t0).epsilon(0.02));
    checkPlausible(other.motion, "turn the other way");
    EditOperator further = makeOp(EditOp::TurnScale, "set");
    further.magnitude.degrees = 180.0f;
    EditResult big = editOrDie(turn, program({further}));
    CHECK(std::fabs(totalTurn(big.motion)) == doctest::Approx(180.0f).epsilon(0.03));
    CHECK(checkPlausibility(big.motion).footSlide < kMaxFootSlide);
    CHECK(checkPlausibility(big.motion).penetration < kMaxPenetration);
}

TEST_CASE("edit: repetitions: one more jump, only twice, one more wave") {
    ActionSpec j3 = spec("jump");
    j3.params.count = 3;
    Motion jumps = synthOrDie(j3);
    REQUIRE(countFlights(jumps) == 3);
    edit::Cycles c = edit::detectCycles(jumps);
    CHECK(c.signal == "flight");
    CHECK(c.count == 3);
    EditOperator more = makeOp(EditOp::Repetitions, "add");
    EditResult r4 = editOrDie(jumps, program({more}));
    CHECK(countFlights(r4.motion) == 4);
    CHECK(r4.motion.duration() > jumps.duration() + 0.5f);
    checkPlausible(r4.motion, "one more jump");
    EditOperator twice = makeOp(EditOp::Repetitions, "set");
    twice.magnitude.count = 2;
    EditResult r2 = editOrDie(jumps, program({twice}));
    CHECK(countFlights(r2.motion) == 2);
    checkPlausible(r2.motion, "only twice");

    Motion wave = synthOrDie(sided("wave", Side::Right), 2);
    edit::Cycles cw = edit::detectCycles(wave, partBit(Part::RightArm));
    CHECK(cw.signal == "oscillation");
    CHECK(cw.count >= 3);
    EditResult w1 = editOrDie(wave, program({more}));
    edit::Cycles cw1 = edit::detectCycles(w1.motion, partBit(Part::RightArm));
    CHECK(cw1.count == cw.count + 1);
    CHECK(w1.motion.duration() > wave.duration());
    checkPlausible(w1.motion, "one more wave");
}

TEST_CASE("edit: timing, posture, suppress, add action, style, stride") {
    Motion walk = synthOrDie(spec("walk"), 6, std::nullopt, 4.0f);
    // Pause: longer by about a second, beginning kept.
    EditResult pause = editOrDie(walk, program({makeOp(EditOp::Timing, "pause")}));
    CHECK(pause.motion.duration() == doctest::Approx(walk.duration() + 1.0f).epsilon(0.05));
    CHECK(samePose(pause.motion.frames[10], walk.frames[10]));
    // Stop at the end: same length, still over the last fifth (the stop lands on the double
    // support nearest 2/3 of the clip, up to 0.5 s later; the re-pinned feet settle the body by
    // a few millimetres after it).
    EditResult stop = editOrDie(walk, program({makeOp(EditOp::Timing, "stop_at_end")}));
    REQUIRE(stop.motion.numFrames() == walk.numFrames());
    int n = stop.motion.numFrames();
    CHECK(glm::length(stop.motion.frames[n - 1].root - stop.motion.frames[4 * n / 5].root) < 0.01f);
    // Don't stand up: cut where the rise begins.
    ActionSpec sit = spec("sit_down");
    Motion down = synthOrDie(sit);
    Pose seated = down.frames.back();
    Motion up = synthOrDie(spec("stand_up"), 1, seated);
    Motion both = down;
    both.frames.insert(both.frames.end(), up.frames.begin() + 1, up.frames.end());
    both.contacts.clear();
    EditOperator cut = makeOp(EditOp::Timing, "truncate");
    cut.action = spec("stand_up");
    EditResult noStand = editOrDie(both, program({cut}));
    CHECK(noStand.motion.numFrames() < both.numFrames() - up.numFrames() / 2);
    CHECK(noStand.motion.frames.back().root.y < both.frames.front().root.y - 0.25f);
    // The same as a suppressed action: it stays seated, and the sitting down is kept exactly.
    EditOperator dont = makeOp(EditOp::Suppress);
    dont.action = spec("stand_up");
    EditResult seatedEnd = editOrDie(both, program({dont}));
    REQUIRE(seatedEnd.motion.numFrames() == both.numFrames());
    CHECK(seatedEnd.motion.frames.back().root.y < both.frames.front().root.y - 0.25f);
    for (int f = 0; f < down.numFrames() - 5; ++f) CHECK(samePose(seatedEnd.motion.frames[f], both.frames[f]));
    checkPlausible(seatedEnd.motion, "don't stand up");

    // Back straight on a bow: spine flexion gone, legs untouched.
    Motion bow = synthOrDie(spec("bow"));
    EditResult straight = editOrDie(bow, program({makeOp(EditOp::Posture, "back_straight")}));
    float flexBefore = 0, flexAfter = 0;
    for (int f = 0; f < bow.numFrames(); ++f) {
        flexBefore = std::max(flexBefore, anat::decompose(Spine2, bow.frames[f].rot[Spine2]).flex);
        flexAfter = std::max(flexAfter, anat::decompose(Spine2, straight.motion.frames[f].rot[Spine2]).flex);
    }
    // The bow is a hip hinge with a fairly flat back (issue 12): its spine still rounds a little.
    CHECK(flexBefore > 6.0f);
    CHECK(flexAfter < 2.0f);
    // The bow now hinges at the hips: feet and pelvis stay, the head still goes down.
    CHECK(jointsDiff(straight.motion, bow, {LeftAnkle, RightAnkle, LeftFoot, RightFoot}) < 0.002f);
    CHECK(jointsDiff(straight.motion, bow, {Pelvis}) < 0.05f);
    float headLow = 9, headLowBefore = 9;
    for (const auto& j : motionJointPositions(straight.motion)) headLow = std::min(headLow, j[Head].y);
    for (const auto& j : motionJointPositions(bow)) headLowBefore = std::min(headLowBefore, j[Head].y);
    CHECK(headLow < bow.frames[0].root.y + 0.55f);
    CHECK(headLow > headLowBefore - 0.1f);
    checkPlausible(straight.motion, "back straight");

    // Walk without moving the arms: wrists stay near their start relative to the pelvis.
    EditResult still = editOrDie(walk, program({makeOp(EditOp::Suppress, "", partBit(Part::LeftArm) | partBit(Part::RightArm))}));
    for (int f = 0; f < walk.numFrames(); ++f) {
        for (int j : {LeftCollar, LeftShoulder, LeftElbow, RightShoulder, RightElbow})
            CHECK(std::fabs(glm::dot(still.motion.frames[f].rot[j], walk.frames[0].rot[j])) > 0.99999f);
    }
    CHECK(jointsDiff(still.motion, walk, {LeftAnkle, RightAnkle, Pelvis}) < 0.001f);

    // Don't jump: no flight left.
    ActionSpec j2 = spec("jump");
    j2.params.count = 2;
    Motion jumps = synthOrDie(j2);
    EditOperator nojump = makeOp(EditOp::Suppress);
    nojump.action = spec("jump");
    EditResult grounded = editOrDie(jumps, program({nojump}));
    CHECK(countFlights(grounded.motion) == 0);
    checkPlausible(grounded.motion, "don't jump");

    // Walk while waving: the right arm waves, the legs keep walking.
    EditOperator add = makeOp(EditOp::AddAction);
    add.action = sided("wave", Side::Right);
    EditResult waving = editOrDie(walk, program({add}));
    CHECK(jointsDiff(waving.motion, walk, {LeftAnkle, RightAnkle, Pelvis, LeftWrist}) < 0.001f);
    int above = 0;
    for (const auto& j : motionJointPositions(waving.motion)) above += j[RightWrist].y > j[RightShoulder].y;
    CHECK(above > waving.motion.numFrames() / 2);
    checkPlausible(waving.motion, "while waving");

    // Tired: slower, head lower; energetic: faster.
    EditResult tired = editOrDie(walk, program({makeOp(EditOp::Style, "tired")}));
    CHECK(tired.motion.duration() > walk.duration() * 1.15f);
    EditResult lively = editOrDie(walk, program({makeOp(EditOp::Style, "energetic")}));
    CHECK(lively.motion.duration() < walk.duration() * 0.9f);
    checkPlausible(tired.motion, "tired");
    checkPlausible(lively.motion, "energetic");
    EditResult smooth = editOrDie(walk, program({makeOp(EditOp::Style, "smoother")}));
    checkPlausible(smooth.motion, "smoother");

    // Walk further: longer path, feet planted.
    EditResult further = editOrDie(walk, program({makeOp(EditOp::Stride, "further", 0, 1.25f)}));
    CHECK(forwardTravel(further.motion) > 1.15f * forwardTravel(walk));
    checkPlausible(further.motion, "walk further");
    EditResult shorter = editOrDie(walk, program({makeOp(EditOp::Stride, "smaller_steps")}));
    CHECK(forwardTravel(shorter.motion) < 0.85f * forwardTravel(walk));
    checkPlausible(shorter.motion, "smaller steps");

    // Amplitude on the arms of a wave, and intermediate strength lies between.
    Motion wave = synthOrDie(sided("wave", Side::Right), 3);
    EditResult big = editOrDie(wave, program({makeOp(EditOp::Amplitude, "more", partBit(Part::RightArm))}));
    checkPlausible(big.motion, "bigger wave");
    EditResult halfBig = editOrDie(wave, program({makeOp(EditOp::Amplitude, "more", partBit(Part::RightArm))}), 0.5f);
    float dFull = maxJointDifference(big.motion, wave), dHalf = maxJointDifference(halfBig.motion, wave);
    CHECK(dFull > 0.02f);
    CHECK(dHalf < 0.75f * dFull);
    CHECK(dHalf > 0.25f * dFull);
}

TEST_CASE("edit: edited motions stay plausible across operators and seeds") {
    struct Case {
        const char* action;
        EditOperator op;
    };
    std::vector<Case> cases = {
        {"walk", makeOp(EditOp::Speed, "faster")},
        {"run", makeOp(EditOp::Speed, "slower")},
        {"walk", makeOp(EditOp::Mirror)},
        {"walk", makeOp(EditOp::Posture, "lean_forward")},
        {"walk", makeOp(EditOp::Posture, "knees_bent")},
        {"walk", makeOp(EditOp::Amplitude, "more", partBit(Part::LeftArm) | partBit(Part::RightArm))},
        {"squat", makeOp(EditOp::Repetitions, "add")},
        {"jump", makeOp(EditOp::Height, "higher")},
        {"clap", makeOp(EditOp::Posture, "arms_shoulder_height")},
        {"kick", makeOp(EditOp::SideSwap)},
        {"wave", makeOp(EditOp::Style, "tired")},
        {"march", makeOp(EditOp::Style, "energetic")},
        {"walk", makeOp(EditOp::Stride, "further")},
        {"walk", makeOp(EditOp::Direction, "reverse")},
        {"walk", makeOp(EditOp::Timing, "stop_at_end")},
        {"jumping_jacks", makeOp(EditOp::Style, "energetic")},
        {"run", makeOp(EditOp::Amplitude, "less")},
        {"bow", makeOp(EditOp::Posture, "bend")},
        {"wave", makeOp(EditOp::Amplitude, "bigger")},
    };
    for (const auto& c : cases)
        for (uint32_t seed : {1u, 2u}) {
            Motion m = synthOrDie(spec(c.action), seed);
            auto r = applyEdit(m, program({c.op}));
            REQUIRE(r.isOk());
            std::string what = std::string(c.action) + " / " + (r->applied.empty() ? "(nothing)" : r->applied.back());
            for (const auto& s : r->skipped) MESSAGE(what << " skipped: " << s);
            CHECK_MESSAGE(!r->applied.empty(), what);
            checkPlausible(r->motion, what + " seed " + std::to_string(seed));
        }
}

