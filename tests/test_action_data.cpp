// Tuning tables as data (assets/actions/gaits.json, key_poses.json, repetitions.json): the
// loaders reject broken files with a reason, the engine uses exactly what the files say, and an
// edited number changes the generated motion.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <regex>

#include "core/synth/action_data.h"
#include "core/util/embedded_assets.h"
#include "core/util/file_io.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::synth;

namespace {

std::string assetText(const char* name) {
    const char* t = embeddedAsset(name);
    REQUIRE(t != nullptr);
    return t;
}

// `text` with the first occurrence of `from` replaced (which must exist).
std::string edited(std::string text, const std::string& from, const std::string& to) {
    auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
}

// Runs a generator in the canonical frame, as synthesize() does before post-processing.
Motion runGenerator(const Generator& g, const ActionSpec& spec, float duration, uint32_t seed) {
    const Skeleton& skel = defaultSkeleton();
    Pose start = neutralStance(skel);
    GenContext ctx{spec, skel, start, classifyPosture(skel, start), duration,
                   static_cast<int>(std::lround(duration * kDefaultFps)) + 1, kDefaultFps, Variation(seed), {}};
    ctx.var.roll();
    Motion m;
    m.fps = kDefaultFps;
    m.skeleton = skel;
    g(ctx, m);
    return m;
}

bool samePoses(const Motion& a, const Motion& b) {
    if (a.numFrames() != b.numFrames()) return false;
    for (int f = 0; f < a.numFrames(); ++f) {
        if (a.frames[f].root != b.frames[f].root) return false;
        for (int j = 0; j < kNumJoints; ++j)
            if (a.frames[f].rot[j] != b.frames[f].rot[j]) return false;
    }
    return true;
}

}  // namespace

TEST_CASE("the built-in tuning tables load and cover what the engine asks for") {
    auto g = GaitTable::fromJson(assetText("actions/gaits.json"));
    REQUIRE_MESSAGE(g, g.message());
    for (const char* id : {"walk", "run", "jog", "march", "sneak", "limp", "skip", "side_step", "climb_stairs", "turn", "spin", "step"}) {
        CHECK_MESSAGE(makeGaitGenerator(id, *g), id);
        CHECK(findGenerator(id) != nullptr);
    }
    auto k = KeyPoseTable::fromJson(assetText("actions/key_poses.json"));
    REQUIRE_MESSAGE(k, k.message());
    for (const std::string& n : requiredKeyPoses()) CHECK_MESSAGE(k->has(n), n);
    auto r = RepetitionTable::fromJson(assetText("actions/repetitions.json"));
    REQUIRE_MESSAGE(r, r.message());
    CHECK(r->perRepetitionS("squat") > 0.0f);
    CHECK(r->perRepetitionS("sit_down") == 0.0f);  // not counted: the catalog's duration
}

TEST_CASE("every number in the tuning files parses to the float its C++ literal would be") {
    // The loaders read doubles and cast to float; that must equal strtof (the literal) or the
    // golden output would move by a last bit.
    const std::regex num(R"(-?\d+\.?\d*(?:[eE][-+]?\d+)?)");
    for (const char* f : {"actions/gaits.json", "actions/key_poses.json", "actions/repetitions.json"}) {
        std::string t = assetText(f);
        int n = 0;
        for (auto it = std::sregex_iterator(t.begin(), t.end(), num); it != std::sregex_iterator(); ++it, ++n) {
            std::string s = it->str();
            CHECK_MESSAGE(static_cast<float>(std::strtod(s.c_str(), nullptr)) == std::strtof(s.c_str(), nullptr), f, ": ", s);
        }
        CHECK(n > 10);
    }
}

TEST_CASE("the gait loader rejects unknown actions, unknown fields and bad numbers with a reason") {
    std::string ok = assetText("actions/gaits.json");
    struct Case {
        std::string from, to, reason;
    };
    // NaN and overflowing numbers (1e999) never reach the range check: the JSON parser refuses them.
    const Case cases[] = {
        {"\"sneak\": {", "\"moonwalk\": {", "unknown action 'moonwalk'"},
        {"\"bob\": 0.035, \"limp\"", "\"bobb\": 0.035, \"limp\"", "unknown field 'bobb'"},
        {"\"speed_factor\": 0.45,", "\"speed_factor\": 0.45, \"speedfactor\": 1,", "unknown field 'speedfactor'"},
        {"\"cadence\": 110.0", "\"cadence\": 5000.0", "cadence is 5000"},
        {"\"cadence\": 110.0", "\"cadence\": 1e999", "not valid JSON"},
        {"\"cadence\": 110.0", "\"cadence\": NaN", "not valid JSON"},
        {"\"cadence\": 110.0", "\"cadence\": \"fast\"", "must be a number"},
        {"\"preset\": \"jog\", \"speed_factor\": 0.7", "\"preset\": \"trot\", \"speed_factor\": 0.7", "unknown preset 'trot'"},
        {"\"jitter\": {\"speed\": 0.06", "\"jitter\": {\"cadence\": 0.06", "unknown field 'cadence'"},
    };
    for (const Case& c : cases) {
        auto r = GaitTable::fromJson(edited(ok, c.from, c.to));
        CHECK_FALSE_MESSAGE(r, c.to);
        CHECK_MESSAGE(r.message().find(c.reason) != std::string::npos, r.message());
    }
    CHECK_FALSE(GaitTable::fromJson("[]"));
    CHECK_FALSE(GaitTable::fromJson(R"({"format": "marionette-gaits", "version": 2, "presets": {}, "actions": {}})"));
}

TEST_CASE("the key pose and repetition loaders reject unknown names and bad numbers") {
    std::string poses = assetText("actions/key_poses.json");
    struct Case {
        std::string from, to, reason;
    };
    const Case poseCases[] = {
        {"\"legs\": {\"hip\": 86.0", "\"legs\": {\"hipp\": 86.0", "unknown field 'hipp'"},
        {"\"pitch\": -4.0", "\"pich\": -4.0", "unknown field 'pich'"},
        {"\"base\": \"tall_kneel\", \"pitch\"", "\"base\": \"tall_kneal\", \"pitch\"", "unknown pose 'tall_kneal'"},
        {"\"pitch\": -4.0", "\"pitch\": 720.0", "pitch is 720"},
        {"\"pitch\": -4.0", "\"pitch\": 1e400", "not valid JSON"},
        {"\"pitch\": -4.0", "\"pitch\": -NaN", "not valid JSON"},
        {"\"dir\": [0.35, -0.85, -0.45]", "\"dir\": [0.0, 0.0, 0.0]", "must not be zero"},
        {"\"flat\": true", "\"flat\": 1", "true or false"},
        {"\"stand\": {}", "\"stand\": {\"base\": \"supine\"}, \"x\": {\"base\": \"x\"}", "its own base"},
    };
    for (const Case& c : poseCases) {
        auto r = KeyPoseTable::fromJson(edited(poses, c.from, c.to));
        CHECK_FALSE_MESSAGE(r, c.to);
        CHECK_MESSAGE(r.message().find(c.reason) != std::string::npos, r.message());
    }
    std::string reps = assetText("actions/repetitions.json");
    const Case repCases[] = {
        {"\"wave\": 0.6", "\"wobble\": 0.6", "unknown action 'wobble'"},
        {"\"wave\": 0.6", "\"wave\": -0.6", "outside"},
        {"\"wave\": 0.6", "\"wave\": 1e500", "not valid JSON"},
        {"\"per_repetition_s\"", "\"per_rep_s\"", "unknown field 'per_rep_s'"},
    };
    for (const Case& c : repCases) {
        auto r = RepetitionTable::fromJson(edited(reps, c.from, c.to));
        CHECK_FALSE_MESSAGE(r, c.to);
        CHECK_MESSAGE(r.message().find(c.reason) != std::string::npos, r.message());
    }
}

TEST_CASE("the engine's gaits are the ones gaits.json in the source tree describes") {
    auto text = readFileText(std::string(MARIONETTE_SOURCE_DIR) + "/assets/actions/gaits.json", 1 << 20);
    REQUIRE(text);
    auto t = GaitTable::fromJson(*text);
    REQUIRE_MESSAGE(t, t.message());
    const GaitPreset* run = t->preset("run");
    REQUIRE(run);
    CHECK(run->style.speed == 2.9f);
    CHECK(run->style.cadence == 170.0f);
    CHECK(run->style.swingFrac == 0.685f);
    CHECK(run->style.swingFoldPeak == 0.42f);  // read from the file (0 = the engine's default)
    // At unit speed with no jitter drawn the style is the preset's own.
    GaitPreset still = *run;
    still.speedJitter = still.armSwingJitter = -1.0f;
    Variation v(7);
    GaitStyle s = still.at(v, 1.0f);
    CHECK(s.speed == 2.9f);
    CHECK(s.cadence == 170.0f);
    CHECK(s.clearance == 0.14f);
    // The registered generators (what synthesize runs) produce the same frames as generators bound
    // to the file on disk.
    for (const char* id : {"walk", "run", "sneak", "climb_stairs", "turn"}) {
        ActionSpec sp = mar::test::spec(id);
        sp.params.count = 3;
        Motion a = runGenerator(*findGenerator(id), sp, 3.0f, 5);
        Motion b = runGenerator(makeGaitGenerator(id, *t), sp, 3.0f, 5);
        CHECK_MESSAGE(samePoses(a, b), id);
    }
}

TEST_CASE("editing a gait number in the JSON changes the generated motion") {
    std::string ok = assetText("actions/gaits.json");
    auto base = GaitTable::fromJson(ok);
    // Walking speed 1.25 -> 1.6 m/s: the same seed travels further in the same time.
    auto faster = GaitTable::fromJson(edited(ok, "\"speed\": 1.25", "\"speed\": 1.6"));
    REQUIRE(base);
    REQUIRE(faster);
    ActionSpec sp = mar::test::spec("walk");
    Motion a = runGenerator(makeGaitGenerator("walk", *base), sp, 4.0f, 3);
    Motion b = runGenerator(makeGaitGenerator("walk", *faster), sp, 4.0f, 3);
    float da = a.frames.back().root.z - a.frames.front().root.z;
    float db = b.frames.back().root.z - b.frames.front().root.z;
    CHECK(da > 2.0f);
    CHECK(db / da == doctest::Approx(1.6 / 1.25).epsilon(0.12));
    // A modifier edit: marching knee lift 0.16 -> 0.30 m raises the swing ankle.
    auto high = GaitTable::fromJson(edited(ok, "\"kneeLift\": 0.16", "\"kneeLift\": 0.3"));
    REQUIRE(high);
    ActionSpec ms = mar::test::spec("march");
    auto maxAnkle = [](const Motion& m) {
        float y = 0.0f;
        for (const Pose& p : m.frames) y = std::max(y, jointPositions(m.skeleton, p)[LeftAnkle].y);
        return y;
    };
    float low = maxAnkle(runGenerator(makeGaitGenerator("march", *base), ms, 3.0f, 3));
    float raised = maxAnkle(runGenerator(makeGaitGenerator("march", *high), ms, 3.0f, 3));
    CHECK(raised > low + 0.08f);
}

TEST_CASE("key poses: omitted fields are defaults, sided legs follow the side, edits change the pose") {
    const KeyPoseTable& k = keyPoseTable();
    keys::BodyAngles def;
    const keys::BodyAngles& stand = k.get("stand");
    CHECK(stand.pitch == def.pitch);
    CHECK(stand.leg[1].knee == def.leg[1].knee);
    CHECK(stand.arm[0].relaxed);
    // Half kneel: the named side's hip goes back, the other leg is the front one (base: tall kneel).
    CHECK(k.get("half_kneel", Side::Left).leg[0].hip == -6.0f);
    CHECK(k.get("half_kneel", Side::Left).leg[1].hip == 86.0f);
    CHECK(k.get("half_kneel", Side::Right).leg[1].hip == -6.0f);
    CHECK(k.get("half_kneel", Side::Right).leg[0].knee == 88.0f);
    // Arms are mirrored onto the right.
    const keys::BodyAngles& q = k.get("quadruped");
    CHECK(q.arm[1].dir.x == -q.arm[0].dir.x);
    CHECK(q.arm[1].twist == -q.arm[0].twist);
    CHECK(keys::chairSitAngles().leg[0].knee == k.get("chair_sit").leg[0].knee);

    auto e = KeyPoseTable::fromJson(edited(assetText("actions/key_poses.json"), "\"knee\": 92.0", "\"knee\": 70.0"));
    REQUIRE(e);
    CHECK(e->get("chair_sit").leg[0].knee == 70.0f);
    Pose a = keys::buildPose(k.get("chair_sit")), b = keys::buildPose(e->get("chair_sit"));
    CHECK(std::fabs(glm::dot(a.rot[LeftKnee], b.rot[LeftKnee])) < 0.99f);  // ~22 deg apart
}

TEST_CASE("repetition times come from repetitions.json") {
    std::string ok = assetText("actions/repetitions.json");
    auto e = RepetitionTable::fromJson(edited(ok, "\"squat\": 2.0", "\"squat\": 3.0"));
    REQUIRE(e);
    CHECK(e->perRepetitionS("squat") == 3.0f);
    ActionSpec sp = mar::test::spec("squat");
    sp.params.count = 3;
    float per = repetitionTable().perRepetitionS("squat");
    CHECK(defaultDuration(sp) == doctest::Approx(3 * per + 1.0f));
}
