// Semantic checker (issue 13): each predicate on synthetic motions built to pass or fail it,
// the predicate grammar, calibration on real captures (skipped without ../shared/data), and a
// sample of the test set with a floor on its pass rate far below the benchmark goal.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "core/compose/plan_motion.h"
#include "core/math/rotation.h"
#include "core/motion/kinematics.h"
#include "core/metrics/semantic_suite.h"
#include "core/models/builtin.h"
#include "core/text/prompt_parser.h"
#include "support.h"

using namespace mar;
using namespace mar::metrics;

namespace {

Motion still(int n) {
    Motion m;
    m.frames.assign(static_cast<size_t>(n), Pose::rest(m.skeleton));
    return m;
}

bool holds(const std::string& text, const Motion& m, const Motion* source = nullptr) {
    auto p = parsePredicates(text);
    REQUIRE_MESSAGE(p, p.message());
    SemanticFeatures f = semanticFeatures(m), s;
    if (source) s = semanticFeatures(*source);
    for (const auto& x : *p)
        if (!evaluatePredicate(x, f, source ? &s : nullptr).pass) return false;
    return true;
}

}  // namespace

TEST_CASE("predicate grammar: measures, operators, relations, errors") {
    auto p = parsePredicates("fwd >= 1; hand both ; d.flights == 1; r.tempo <= 0.8; wrist:L-head >= 0; h2.fwd > 0.3");
    REQUIRE(p);
    REQUIRE(p->size() == 6);
    CHECK((*p)[1].measure == "hand");
    CHECK((*p)[1].arg == "both");
    CHECK((*p)[2].relation == 'd');
    CHECK((*p)[3].relation == 'r');
    CHECK((*p)[3].value == doctest::Approx(0.8f));
    CHECK_FALSE(parsePredicates("speediness >= 1"));
    CHECK_FALSE(parsePredicates("fwd => 1"));
    CHECK_FALSE(parsePredicates("fwd >= far"));
    CHECK_FALSE(parsePredicates("hand middle"));
    CHECK_FALSE(parsePredicates(" ; "));
}

TEST_CASE("displacement and heading are measured in the start frame") {
    Motion m = still(31);
    const quat yaw = yawRotation(deg2rad(90.0f));  // facing +X = the world's left of +Z
    for (int f = 0; f <= 30; ++f) {
        m.frames[f].rot[Pelvis] = yaw;
        m.frames[f].root += vec3(0.05f * f, 0, 0);  // 1.5 m along its own forward
    }
    CHECK(holds("fwd >= 1.4; net >= 1.4; path >= 1.4", m));
    CHECK_FALSE(holds("left >= 0.3", m));
    CHECK_FALSE(holds("back >= 0.3", m));
    CHECK(holds("aturn <= 1", m));

    Motion t = still(31);
    for (int f = 0; f <= 30; ++f) t.frames[f].rot[Pelvis] = yawRotation(deg2rad(-6.0f * f));  // 180 deg to the right
    CHECK(holds("turn <= -170; turn >= -190; aturn >= 170; net <= 0.01", t));
    CHECK_FALSE(holds("turn >= 0", t));
}

TEST_CASE("flights need both soles off the floor and the pelvis up; height and dips") {
    Motion m = still(60);
    for (int f = 20; f < 28; ++f) m.frames[f].root.y += 0.2f;  // 8 frames airborne
    for (int f = 40; f < 42; ++f) m.frames[f].root.y += 0.2f;  // 2 frames: a bump, not a flight
    CHECK(holds("flights == 1", m));
    CHECK(holds("low >= 0.95; dips == 0", m));

    Motion s = still(90);
    for (int f = 0; f < 90; ++f) s.frames[f].root.y -= 0.4f * std::fabs(std::sin(f / 89.0f * 3.0f * 3.14159f));  // 3 dips
    // (The whole body sinks here, soles included: only the pelvis figures are meaningful.)
    SemanticFeatures sf = semanticFeatures(s);
    INFO("dips " << sf.dips << " low " << sf.low << " stand " << sf.standHeight);
    CHECK(holds("dips == 3; low <= 0.65", s));
    CHECK(holds("lowm <= 0.6", s));
    CHECK_FALSE(holds("crouched >= 0.9", s));
}

TEST_CASE("which hand moves, wrist heights, cycles") {
    Motion m = still(61);
    for (int f = 0; f <= 60; ++f) {
        // The right arm (along -X in the rest T-pose) raised 30-90 deg about +Z and back, 4 times.
        float a = -60.0f + 30.0f * std::sin(f / 60.0f * 4.0f * 6.28318f);
        m.frames[f].rot[RightShoulder] = glm::angleAxis(deg2rad(a), vec3(0, 0, 1));
    }
    SemanticFeatures f = semanticFeatures(m);
    INFO("travel " << f.handTravel[0] << "/" << f.handTravel[1] << " wrist-shoulder " << f.wristShoulder[1] << " cycles " << f.cycles[1]);
    CHECK(holds("hand R; wrist:R-shoulder >= 0.2; cycles:R >= 3", m));
    CHECK_FALSE(holds("hand L", m));
    CHECK_FALSE(holds("hand both", m));
    CHECK(holds("cycles:L == 0", m));
    Motion st = still(10);
    CHECK_FALSE(holds("hand R", st));
}

TEST_CASE("which hand moves: a hand that takes up a guard and holds it is not the working hand") {
    Motion m = still(61);
    for (int f = 0; f <= 60; ++f) {
        // The right arm works (raised and lowered 4 times); the left goes up 50 deg, holds, and comes back.
        m.frames[f].rot[RightShoulder] = glm::angleAxis(deg2rad(-60.0f + 30.0f * std::sin(f / 60.0f * 4.0f * 6.28318f)), vec3(0, 0, 1));
        float up = std::clamp(std::min(f, 60 - f) / 8.0f, 0.0f, 1.0f);
        m.frames[f].rot[LeftShoulder] = glm::angleAxis(deg2rad(50.0f * up), vec3(0, 0, 1));
    }
    SemanticFeatures f = semanticFeatures(m);
    INFO("travel " << f.handTravel[0] << "/" << f.handTravel[1] << " held " << f.handHeldTravel[0] << "/" << f.handHeldTravel[1]);
    CHECK(f.handTravel[0] > 0.5f * f.handTravel[1]);  // the guard hand travels: frame-0 travel alone calls it working
    CHECK(f.handHeldTravel[0] < 0.09f);  // stays within the held place (8 cm) once it is there
    CHECK(holds("hand R", m));
    CHECK_FALSE(holds("hand L", m));
    // The left hand working as well (out of phase) makes it no one-hand action.
    for (int f2 = 0; f2 <= 60; ++f2)
        m.frames[f2].rot[LeftShoulder] = glm::angleAxis(deg2rad(60.0f + 30.0f * std::cos(f2 / 60.0f * 4.0f * 6.28318f)), vec3(0, 0, 1));
    CHECK_FALSE(holds("hand R", m));
}

TEST_CASE("the procedural punch keeps the other fist up as a guard and still reads as that hand's punch") {
    const model::MotionModel* proc = models::defaultModels().find("procedural");
    REQUIRE(proc);
    for (const char* prompt : {"punch with the right hand", "a person throws a left punch"}) {
        for (uint32_t seed = 1; seed <= 3; ++seed) {
            CAPTURE(prompt);
            CAPTURE(seed);
            SemanticCase c;
            c.prompt = prompt;
            bool left = std::string(prompt).find("left") != std::string::npos;
            c.predicates = parsePredicates(left ? "hand L" : "hand R").value();
            SemanticOutcome o = runSemanticCase(c, seed, proc);
            CHECK_MESSAGE(o.pass, o.error << (o.predicates.empty() ? "" : o.predicates[0].detail));
            // The guard: the other wrist goes up near the chin and stays there.
            compose::PlanOptions po;
            po.seed = seed;
            po.model = proc;
            auto pm = compose::motionFromPlan(parsePrompt(prompt), po);
            REQUIRE(pm);
            auto J = motionJointPositions(pm->motion);
            const int other = left ? RightWrist : LeftWrist;
            int nearChin = 0;
            for (const auto& j : J) nearChin += glm::length(j[other] - j[Head]) < 0.3f;
            CHECK(nearChin > static_cast<int>(J.size()) / 3);
        }
    }
}

TEST_CASE("edit relations compare with the source") {
    Motion a = still(30), b = still(30);
    for (int f = 5; f < 30; ++f) b.frames[f].root.y -= 0.1f;  // frame 0 stands where the source does
    CHECK(holds("d.lowm <= -0.09", b, &a));
    CHECK_FALSE(holds("d.lowm >= 0.05", b, &a));
    CHECK_FALSE(holds("d.lowm <= -0.09", b));  // no source: a relation cannot hold
}

TEST_CASE("calibration: real captures pass their kind's predicates and fail the others") {
    auto data = test::sharedDataDir();
    if (!data) {
        MESSAGE("skipped: ../shared/data is absent");
        return;
    }
    auto rows = calibrateOnCaptures(data->string());
    if (rows.empty()) {
        MESSAGE("skipped: no calibration captures in ../shared/data");
        return;
    }
    for (const auto& r : rows) {
        INFO(r.clip << " (" << r.kind << ") " << r.error);
        CHECK(r.error.empty());
        for (const auto& [o, want] : r.checks) {
            INFO(o.detail << " expected to " << (want ? "pass" : "fail"));
            CHECK(o.pass == want);
        }
    }
}

TEST_CASE("the semantic test set loads and a sample passes above a floor") {
    const std::string dir = std::string(MARIONETTE_SOURCE_DIR) + "/tests/semantics";
    auto prompts = loadSemanticCases(dir + "/prompts.tsv", false);
    auto edits = loadSemanticCases(dir + "/edits.tsv", true);
    REQUIRE_MESSAGE(prompts, prompts.message());
    REQUIRE_MESSAGE(edits, edits.message());
    CHECK(prompts->size() >= 250);
    CHECK(edits->size() >= 120);
    // Every 5th case on seed 1 with the default model. The floor is far below the goal (95 % /
    // 90 %) so that model changes elsewhere do not make this flaky; the benchmark reports the rate.
    auto rate = [](const std::vector<SemanticCase>& cases) {
        int pass = 0, total = 0;
        for (size_t i = 0; i < cases.size(); i += 5, ++total) pass += runSemanticCase(cases[i], 1).pass;
        return static_cast<double>(pass) / total;
    };
    double p = rate(*prompts), e = rate(*edits);
    MESSAGE("sample pass rate: prompts " << 100.0 * p << " %, edits " << 100.0 * e << " %");
    CHECK(p >= 0.6);
    CHECK(e >= 0.5);
}

// Issue 13, categories fixed in general (each case failed before its fix, procedural model):
// half and full turns, out and back, a gait while turning, arms named by their side, backing
// up, a little lean; edits: "speed it up", reversing, a bare direction, depth on a bow, counts
// held in one returning movement.
TEST_CASE("words obeyed: the categories fixed for issue 13 pass on the procedural model") {
    const model::MotionModel* proc = models::defaultModels().find("procedural");
    REQUIRE(proc);
    struct Row {
        const char *prompt, *edit, *predicates;
    };
    const Row rows[] = {
        {"someone turns to face the other way", "", "aturn >= 150; aturn <= 220"},
        {"turn around 360 degrees", "", "aturn >= 300"},
        {"a person jumps turning left half way around", "", "flights >= 1; turn >= 130; turn <= 230"},
        {"jump with three quarters of a turn counter-clockwise", "", "flights >= 1; turn >= 220"},
        {"run forward, turn around and run back", "", "net <= 1.2; path >= 2.0"},
        {"a person walks forward then turns around and walks back to where they started", "", "net <= 1.2; path >= 2.0"},
        {"A person walks forward while gradually turning to the left.", "", "turn >= 60; turn <= 130; fwd >= 0.4"},
        {"curve a quarter of a circle to the right while walking", "", "turn <= -60; turn >= -130; fwd >= 0.4"},
        {"both arms go up", "", "hand both; wrist:both-shoulder >= 0"},
        {"a person stretches the right arm up high", "", "wrist:R-head >= 0; wrist:L-shoulder <= -0.15"},
        {"a person backs up then walks", "", "h1.back >= 0.3; h2.fwd >= 0.3"},
        {"lean forwards a little", "", "tilt >= 8; low >= 0.8"},
        {"wave with the right hand", "speed it up", "r.tempo >= 1.15; hand R"},
        {"walk forward", "reverse the direction", "back >= 0.4"},
        {"turn left", "to the right", "turn <= -45"},
        {"bow", "lower", "d.tilt >= 5"},
        {"squat twice", "add another squat", "d.dips == 1"},
    };
    for (const Row& r : rows) {
        SemanticCase c;
        c.prompt = r.prompt;
        c.edit = r.edit;
        auto p = parsePredicates(r.predicates);
        REQUIRE(p);
        c.predicates = *p;
        SemanticOutcome o = runSemanticCase(c, 1, proc);
        std::string why = o.error;
        for (const auto& x : o.predicates)
            if (!x.pass) why += x.detail + "; ";
        CHECK_MESSAGE(o.pass, r.prompt << " + " << r.edit << ": " << why);
    }
}

TEST_CASE("words obeyed: the plan says what the words mean") {
    auto only = [](const char* text) {
        ActionPlan p = parsePrompt(text);
        REQUIRE(p.steps.size() >= 1);
        return p;
    };
    ActionPlan face = only("someone turns to face the other way");
    REQUIRE(face.steps.size() == 1);
    CHECK(face.steps[0][0].action == "turn");
    CHECK(face.steps[0][0].params.angleDeg.value_or(0) == doctest::Approx(180));
    ActionPlan arms = only("both arms go up");
    CHECK(arms.steps[0][0].action == "raise_arm");
    CHECK(arms.steps[0][0].params.side == Side::Both);
    ActionPlan stretch = only("a person stretches the right arm up high");
    CHECK(stretch.steps[0][0].action == "raise_arm");
    CHECK(stretch.steps[0][0].params.side == Side::Right);
    ActionPlan curve = only("curve a quarter of a circle to the right while walking");
    REQUIRE(curve.steps.size() == 1);
    CHECK(curve.steps[0].size() == 1);  // one walk, not two at once
    CHECK(curve.steps[0][0].params.direction == Direction::Clockwise);
    ActionPlan back = only("a person backs up then walks");
    REQUIRE(back.steps.size() == 2);
    CHECK(back.steps[0][0].params.direction == Direction::Backward);
    CHECK(!back.steps[1][0].params.direction.has_value());
    // "stands back up" is getting up again, not backing up.
    for (const auto& step : only("someone sits down then stands back up").steps)
        for (const auto& a : step) CHECK(a.action != "walk");
    ActionPlan ret = only("walk forward, turn around and walk back");
    REQUIRE(ret.steps.size() == 3);
    CHECK(!ret.steps[0][0].returnToStart);
    CHECK(ret.steps[2][0].returnToStart);
    ActionPlan same = only("take a few steps forward then back up the same amount");
    REQUIRE(same.steps.size() == 2);
    CHECK(same.steps[1][0].params.count == same.steps[0][0].params.count);
    CHECK(same.steps[1][0].params.direction == Direction::Backward);
}
