#include "core/synth/action_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <set>

#include <nlohmann/json.hpp>

#include "core/plan/catalog.h"
#include "core/util/embedded_assets.h"

namespace mar::synth {
namespace {

using json = nlohmann::json;

Status fail(const std::string& msg) { return Status::error(msg); }

// Reads a number in [lo, hi] as the float the same C++ literal would be.
Status readNumber(const json& v, const std::string& what, double lo, double hi, float& out) {
    if (!v.is_number() || v.is_boolean()) return fail(what + " must be a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) return fail(what + " is not finite");
    if (d < lo || d > hi) {
        char buf[96];
        std::snprintf(buf, sizeof buf, " is %g, outside [%g, %g]", d, lo, hi);
        return fail(what + buf);
    }
    out = static_cast<float>(d);
    return {};
}

Status requireObject(const json& v, const std::string& what) {
    return v.is_object() ? Status{} : fail(what + " must be a JSON object");
}

// Every key of `o` must be one of `known`.
Status knownKeys(const json& o, const std::string& what, std::initializer_list<const char*> known) {
    for (const auto& [k, v] : o.items()) {
        bool ok = false;
        for (const char* n : known) ok = ok || k == n;
        if (!ok) return fail(what + ": unknown field '" + k + "'");
    }
    return {};
}

// The file's header: a JSON object of the given format, version 1.
Result<json> parseTable(const std::string& text, const char* format, const char* what) {
    json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) return Result<json>::error(std::string(what) + " is not valid JSON");
    if (!j.is_object()) return Result<json>::error(std::string(what) + " must be a JSON object");
    if (j.value("format", std::string()) != format)
        return Result<json>::error(std::string(what) + ": 'format' must be \"" + format + "\"");
    if (!j.contains("version") || j["version"] != 1) return Result<json>::error(std::string(what) + ": 'version' must be 1");
    return j;
}

Status knownAction(const std::string& id, const std::string& what) {
    return actionCatalog().find(id) ? Status{} : fail(what + ": unknown action '" + id + "'");
}

#define MAR_TRY(expr)                  \
    do {                               \
        Status st_ = (expr);           \
        if (!st_) return st_;          \
    } while (0)

// ---- gaits ----

struct GaitFieldInfo {
    const char* name;
    GaitField field;
    double lo, hi;
};
const GaitFieldInfo kGaitFields[] = {
    {"speed", &GaitStyle::speed, 0.0, 10.0},          {"cadence", &GaitStyle::cadence, 0.0, 400.0},
    {"swingFrac", &GaitStyle::swingFrac, 0.05, 0.95}, {"clearance", &GaitStyle::clearance, 0.0, 1.0},
    {"pelvisDrop", &GaitStyle::pelvisDrop, -0.3, 0.5}, {"bob", &GaitStyle::bob, 0.0, 0.3},
    {"trunkLean", &GaitStyle::trunkLean, -45.0, 90.0}, {"armSwing", &GaitStyle::armSwing, 0.0, 120.0},
    {"elbowBase", &GaitStyle::elbowBase, 0.0, 150.0}, {"elbowSwing", &GaitStyle::elbowSwing, 0.0, 90.0},
    {"heelStrike", &GaitStyle::heelStrike, -60.0, 60.0}, {"toeOff", &GaitStyle::toeOff, -60.0, 80.0},
    {"stepWidth", &GaitStyle::stepWidth, 0.0, 0.6},   {"kneeLift", &GaitStyle::kneeLift, 0.0, 0.6},
    {"rise", &GaitStyle::rise, 0.0, 0.5},             {"limp", &GaitStyle::limp, 0.0, 1.0},
    {"swingKnee", &GaitStyle::swingKnee, 0.0, 150.0}, {"pelvisYaw", &GaitStyle::pelvisYaw, 0.0, 30.0},
    {"shoulderYaw", &GaitStyle::shoulderYaw, 0.0, 30.0}, {"speedSurge", &GaitStyle::speedSurge, 0.0, 0.6},
    {"armBack", &GaitStyle::armBack, -30.0, 45.0},    {"strikeKnee", &GaitStyle::strikeKnee, 0.0, 45.0},
    {"swingFoldPeak", &GaitStyle::swingFoldPeak, 0.0, 0.8},
};
const GaitFieldInfo* gaitField(const std::string& name) {
    for (const auto& f : kGaitFields)
        if (name == f.name) return &f;
    return nullptr;
}

// {"field": number, ...}; `lo`/`hi` < 0 means "the field's own range".
Status readGaitFields(const json& o, const std::string& what, std::vector<std::pair<GaitField, float>>& out,
                      double lo = -1.0, double hi = -1.0) {
    MAR_TRY(requireObject(o, what));
    for (const auto& [k, v] : o.items()) {
        const GaitFieldInfo* f = gaitField(k);
        if (!f) return fail(what + ": unknown field '" + k + "'");
        float x = 0.0f;
        bool own = lo < 0.0 && hi < 0.0;
        MAR_TRY(readNumber(v, what + "." + k, own ? f->lo : lo, own ? f->hi : hi, x));
        out.push_back({f->field, x});
    }
    return {};
}

// A modifier's scale/add/set objects, read from `o` (which may hold `extra` keys too).
Status readModifier(const json& o, const std::string& what, GaitModifier& m, std::initializer_list<const char*> allowed) {
    MAR_TRY(requireObject(o, what));
    MAR_TRY(knownKeys(o, what, allowed));
    if (o.contains("scale")) MAR_TRY(readGaitFields(o["scale"], what + ".scale", m.scale, 0.0, 10.0));
    if (o.contains("add")) MAR_TRY(readGaitFields(o["add"], what + ".add", m.add, -90.0, 90.0));
    if (o.contains("set")) MAR_TRY(readGaitFields(o["set"], what + ".set", m.set));
    return {};
}

Status readPreset(const json& o, const std::string& what, GaitPreset& p) {
    MAR_TRY(requireObject(o, what));
    MAR_TRY(knownKeys(o, what, {"speed_range", "style", "jitter", "cadence_speed_exp", "arm_swing_speed_exp",
                                "clearance_per_speed", "brisk", "comment"}));
    if (!o.contains("speed_range") || !o["speed_range"].is_array() || o["speed_range"].size() != 2)
        return fail(what + ".speed_range must be [min, max]");
    MAR_TRY(readNumber(o["speed_range"][0], what + ".speed_range[0]", 0.05, 10.0, p.kMin));
    MAR_TRY(readNumber(o["speed_range"][1], what + ".speed_range[1]", 0.05, 10.0, p.kMax));
    if (p.kMin > p.kMax) return fail(what + ".speed_range: min is above max");
    if (o.contains("style")) {
        std::vector<std::pair<GaitField, float>> fields;
        MAR_TRY(readGaitFields(o["style"], what + ".style", fields));
        for (auto& [f, v] : fields) p.style.*f = v;
    }
    if (o.contains("jitter")) {
        const json& j = o["jitter"];
        MAR_TRY(requireObject(j, what + ".jitter"));
        MAR_TRY(knownKeys(j, what + ".jitter (only speed, armSwing, stepWidth are jittered)", {"speed", "armSwing", "stepWidth"}));
        if (j.contains("speed")) MAR_TRY(readNumber(j["speed"], what + ".jitter.speed", 0.0, 0.5, p.speedJitter));
        if (j.contains("armSwing")) MAR_TRY(readNumber(j["armSwing"], what + ".jitter.armSwing", 0.0, 0.5, p.armSwingJitter));
        if (j.contains("stepWidth")) MAR_TRY(readNumber(j["stepWidth"], what + ".jitter.stepWidth", 0.0, 0.5, p.stepWidthJitter));
    }
    if (o.contains("cadence_speed_exp")) MAR_TRY(readNumber(o["cadence_speed_exp"], what + ".cadence_speed_exp", 0.0, 2.0, p.cadenceSpeedExp));
    if (o.contains("arm_swing_speed_exp"))
        MAR_TRY(readNumber(o["arm_swing_speed_exp"], what + ".arm_swing_speed_exp", 0.0, 2.0, p.armSwingSpeedExp));
    if (o.contains("clearance_per_speed"))
        MAR_TRY(readNumber(o["clearance_per_speed"], what + ".clearance_per_speed", -0.5, 0.5, p.clearancePerSpeed));
    if (o.contains("brisk")) {
        const json& b = o["brisk"];
        MAR_TRY(readModifier(b, what + ".brisk", p.brisk, {"above", "scale", "add", "set"}));
        if (!b.contains("above")) return fail(what + ".brisk needs 'above' (speed multiplier)");
        MAR_TRY(readNumber(b["above"], what + ".brisk.above", 0.0, 10.0, p.briskAbove));
        p.hasBrisk = true;
    }
    return {};
}

Status readGaitAction(const json& o, const std::string& what, const std::map<std::string, GaitPreset>& presets,
                      GaitAction& a) {
    MAR_TRY(readModifier(o, what, a.mod, {"preset", "speed_factor", "scale", "add", "set", "backward", "sideways", "styles",
                                          "tread_m", "cadence_per_speed", "deg_per_step", "comment"}));
    if (!o.contains("preset") || !o["preset"].is_string()) return fail(what + " needs a 'preset' name");
    a.preset = o["preset"].get<std::string>();
    if (!presets.count(a.preset)) return fail(what + ": unknown preset '" + a.preset + "'");
    if (o.contains("speed_factor")) MAR_TRY(readNumber(o["speed_factor"], what + ".speed_factor", 0.05, 5.0, a.speedFactor));
    if (o.contains("backward")) MAR_TRY(readModifier(o["backward"], what + ".backward", a.backward, {"scale", "add", "set"}));
    if (o.contains("sideways")) MAR_TRY(readModifier(o["sideways"], what + ".sideways", a.sideways, {"scale", "add", "set"}));
    if (o.contains("styles")) {
        if (!o["styles"].is_array()) return fail(what + ".styles must be an array");
        for (const json& s : o["styles"]) {
            GaitStyleMod sm;
            MAR_TRY(readModifier(s, what + ".styles[]", sm.mod, {"names", "scale", "add", "set"}));
            if (!s.contains("names") || !s["names"].is_array() || s["names"].empty())
                return fail(what + ".styles[] needs a 'names' array");
            for (const json& n : s["names"]) {
                if (!n.is_string()) return fail(what + ".styles[].names must be strings");
                sm.names.push_back(n.get<std::string>());
            }
            a.styles.push_back(std::move(sm));
        }
    }
    if (o.contains("tread_m")) MAR_TRY(readNumber(o["tread_m"], what + ".tread_m", 0.05, 1.0, a.treadM));
    if (o.contains("cadence_per_speed"))
        MAR_TRY(readNumber(o["cadence_per_speed"], what + ".cadence_per_speed", 1.0, 400.0, a.cadencePerSpeed));
    if (o.contains("deg_per_step")) MAR_TRY(readNumber(o["deg_per_step"], what + ".deg_per_step", 5.0, 180.0, a.degPerStep));
    return {};
}

// ---- key poses ----

Status readLeg(const json& o, const std::string& what, keys::LegAngles& l) {
    MAR_TRY(requireObject(o, what));
    for (const auto& [k, v] : o.items()) {
        if (k == "flat") {
            if (!v.is_boolean()) return fail(what + ".flat must be true or false");
            l.flat = v.get<bool>();
            continue;
        }
        float* f = k == "hip" ? &l.hip : k == "knee" ? &l.knee : k == "ankle" ? &l.ankle : k == "abd" ? &l.abd
                 : k == "rot" ? &l.rot : k == "footPitch" ? &l.footPitch : k == "toe" ? &l.toe : nullptr;
        if (!f) return fail(what + ": unknown field '" + k + "'");
        MAR_TRY(readNumber(v, what + "." + k, -180.0, 180.0, *f));
    }
    return {};
}

// `mirror`: the object is written for the left arm and applied to the right one.
Status readArm(const json& o, const std::string& what, keys::ArmAngles& a, bool mirror) {
    MAR_TRY(requireObject(o, what));
    for (const auto& [k, v] : o.items()) {
        if (k == "relaxed") {
            if (!v.is_boolean()) return fail(what + ".relaxed must be true or false");
            a.relaxed = v.get<bool>();
        } else if (k == "dir") {
            if (!v.is_array() || v.size() != 3) return fail(what + ".dir must be [x, y, z]");
            vec3 d;
            for (int i = 0; i < 3; ++i) MAR_TRY(readNumber(v[i], what + ".dir", -2.0, 2.0, d[i]));
            if (glm::length(d) < 1e-3f) return fail(what + ".dir must not be zero");
            if (mirror) d.x = -d.x;
            a.dir = d;
        } else {
            float* f = k == "elbow" ? &a.elbow : k == "twist" ? &a.twist : k == "wrist" ? &a.wrist : k == "swing" ? &a.swing : nullptr;
            if (!f) return fail(what + ": unknown field '" + k + "'");
            MAR_TRY(readNumber(v, what + "." + k, -180.0, 180.0, *f));
            if (mirror && k == "twist") *f = -*f;
        }
    }
    return {};
}

struct PoseResolver {
    const json& raw;  // name -> pose object
    std::map<std::string, std::array<keys::BodyAngles, 2>>& done;
    std::set<std::string> visiting;

    Status resolve(const std::string& name, const std::string& from) {
        if (done.count(name)) return {};
        if (!raw.contains(name)) return fail("key poses: " + from + " names an unknown pose '" + name + "'");
        if (visiting.count(name)) return fail("key poses: '" + name + "' is its own base");
        visiting.insert(name);
        const json& o = raw[name];
        std::string what = "key pose '" + name + "'";
        MAR_TRY(requireObject(o, what));
        MAR_TRY(knownKeys(o, what, {"base", "pitch", "roll", "yaw", "spineFlex", "spineBend", "spineTwist", "neckFlex",
                                    "neckTwist", "neckBend", "legs", "leg_left", "leg_right", "leg_side", "leg_other",
                                    "arms", "arm_left", "arm_right", "arm_side", "arm_other", "comment"}));
        std::array<keys::BodyAngles, 2> out;
        if (o.contains("base")) {
            if (!o["base"].is_string()) return fail(what + ".base must be a pose name");
            std::string base = o["base"].get<std::string>();
            MAR_TRY(resolve(base, what));
            out = done[base];
        }
        for (int s = 0; s < 2; ++s) {
            keys::BodyAngles& b = out[s];
            Side side = s == 0 ? Side::Left : Side::Right;
            Side other = s == 0 ? Side::Right : Side::Left;
            std::pair<const char*, float*> body[] = {{"pitch", &b.pitch},         {"roll", &b.roll},
                                                     {"yaw", &b.yaw},             {"spineFlex", &b.spineFlex},
                                                     {"spineBend", &b.spineBend}, {"spineTwist", &b.spineTwist},
                                                     {"neckFlex", &b.neckFlex},   {"neckTwist", &b.neckTwist},
                                                     {"neckBend", &b.neckBend}};
            for (auto& [k, f] : body)
                if (o.contains(k)) MAR_TRY(readNumber(o[k], what + "." + k, -360.0, 360.0, *f));
            if (o.contains("legs"))
                for (keys::LegAngles& l : b.leg) MAR_TRY(readLeg(o["legs"], what + ".legs", l));
            if (o.contains("leg_left")) MAR_TRY(readLeg(o["leg_left"], what + ".leg_left", b.leg[0]));
            if (o.contains("leg_right")) MAR_TRY(readLeg(o["leg_right"], what + ".leg_right", b.leg[1]));
            if (o.contains("leg_side")) MAR_TRY(readLeg(o["leg_side"], what + ".leg_side", b.L(side)));
            if (o.contains("leg_other")) MAR_TRY(readLeg(o["leg_other"], what + ".leg_other", b.L(other)));
            if (o.contains("arms")) {
                MAR_TRY(readArm(o["arms"], what + ".arms", b.arm[0], false));
                MAR_TRY(readArm(o["arms"], what + ".arms", b.arm[1], true));
            }
            if (o.contains("arm_left")) MAR_TRY(readArm(o["arm_left"], what + ".arm_left", b.arm[0], false));
            if (o.contains("arm_right")) MAR_TRY(readArm(o["arm_right"], what + ".arm_right", b.arm[1], false));
            if (o.contains("arm_side")) MAR_TRY(readArm(o["arm_side"], what + ".arm_side", b.A(side), false));
            if (o.contains("arm_other")) MAR_TRY(readArm(o["arm_other"], what + ".arm_other", b.A(other), false));
        }
        visiting.erase(name);
        done[name] = out;
        return {};
    }
};

template <class T>
T builtIn(const char* file, Result<T> (*parse)(const std::string&)) {
    const char* text = embeddedAsset(file);
    auto r = parse(text ? text : "");
    if (!r) {
        std::fprintf(stderr, "marionette: built-in %s is broken: %s\n", file, r.message().c_str());
        std::abort();  // programmer error: the asset is compiled in
    }
    return std::move(r).value();
}

}  // namespace

// ---- GaitModifier / GaitPreset ----

void GaitModifier::apply(GaitStyle& s) const {
    for (const auto& [f, v] : scale) s.*f *= v;
    for (const auto& [f, v] : add) s.*f += v;
    for (const auto& [f, v] : set) s.*f = v;
}

GaitStyle GaitPreset::at(Variation& var, float speedMul) const {
    GaitStyle s = style;
    float k = std::clamp(speedMul, kMin, kMax);
    // The draw order (speed, arm swing, step width) is part of the seeded result.
    s.speed = style.speed * k * (speedJitter >= 0.0f ? var.jitter(1.0f, speedJitter) : 1.0f);
    s.cadence = style.cadence * std::pow(k, cadenceSpeedExp);
    // sqrt, not pow(k, 0.5): the two may differ in the last bit.
    float armK = armSwingSpeedExp == 0.0f ? 1.0f : armSwingSpeedExp == 0.5f ? std::sqrt(k) : std::pow(k, armSwingSpeedExp);
    s.armSwing = (armSwingJitter >= 0.0f ? var.jitter(style.armSwing, armSwingJitter) : style.armSwing) * armK;
    s.clearance = style.clearance + clearancePerSpeed * (k - 1.0f);
    if (stepWidthJitter >= 0.0f) s.stepWidth = var.jitter(style.stepWidth, stepWidthJitter);
    if (hasBrisk && k > briskAbove) brisk.apply(s);
    return s;
}

// ---- GaitTable ----

Result<GaitTable> GaitTable::fromJson(const std::string& text) {
    using R = Result<GaitTable>;
    auto j = parseTable(text, "marionette-gaits", "gait table");
    if (!j) return R(j.status());
    Status st = knownKeys(*j, "gait table", {"format", "version", "comment", "presets", "actions"});
    if (!st) return R(st);
    if (!j->contains("presets") || !(*j)["presets"].is_object()) return R::error("gait table needs a 'presets' object");
    if (!j->contains("actions") || !(*j)["actions"].is_object()) return R::error("gait table needs an 'actions' object");
    GaitTable t;
    for (const auto& [name, o] : (*j)["presets"].items()) {
        GaitPreset p;
        if (Status s = readPreset(o, "gait preset '" + name + "'", p); !s) return R(s);
        t.presets_[name] = p;
    }
    for (const auto& [id, o] : (*j)["actions"].items()) {
        if (Status s = knownAction(id, "gait table"); !s) return R(s);
        GaitAction a;
        if (Status s = readGaitAction(o, "gait '" + id + "'", t.presets_, a); !s) return R(s);
        t.actions_[id] = std::move(a);
    }
    return t;
}

const GaitAction* GaitTable::action(const std::string& id) const {
    auto it = actions_.find(id);
    return it == actions_.end() ? nullptr : &it->second;
}

const GaitPreset* GaitTable::preset(const std::string& name) const {
    auto it = presets_.find(name);
    return it == presets_.end() ? nullptr : &it->second;
}

std::vector<std::string> GaitTable::actionIds() const {
    std::vector<std::string> ids;
    for (const auto& [id, a] : actions_) ids.push_back(id);
    return ids;
}

const GaitTable& gaitTable() {
    static const GaitTable t = builtIn<GaitTable>("actions/gaits.json", &GaitTable::fromJson);
    return t;
}

// ---- KeyPoseTable ----

Result<KeyPoseTable> KeyPoseTable::fromJson(const std::string& text) {
    using R = Result<KeyPoseTable>;
    auto j = parseTable(text, "marionette-key-poses", "key pose table");
    if (!j) return R(j.status());
    Status st = knownKeys(*j, "key pose table", {"format", "version", "comment", "poses"});
    if (!st) return R(st);
    if (!j->contains("poses") || !(*j)["poses"].is_object()) return R::error("key pose table needs a 'poses' object");
    KeyPoseTable t;
    PoseResolver r{(*j)["poses"], t.poses_, {}};
    for (const auto& [name, o] : (*j)["poses"].items())
        if (Status s = r.resolve(name, "key pose table"); !s) return R(s);
    return t;
}

const keys::BodyAngles& KeyPoseTable::get(const std::string& name, Side side) const {
    auto it = poses_.find(name);
    if (it == poses_.end()) {
        std::fprintf(stderr, "marionette: no key pose '%s'\n", name.c_str());
        std::abort();  // programmer error: requiredKeyPoses() lists every name the code uses
    }
    return it->second[side == Side::Right ? 1 : 0];
}

const std::vector<std::string>& requiredKeyPoses() {
    static const std::vector<std::string> names = {
        "stand", "chair_sit", "floor_sit", "supine_knees_up", "supine", "tall_kneel", "half_kneel", "quadruped",
        "sit_down.lean", "sit_down.transfer", "stand_up.off", "kneel_to_stand.lift", "kneel_to_stand.rise",
        "kneel.back", "kneel.tuck", "kneel.lift", "kneel.lower", "lunge.swing", "lunge.land", "lunge.low", "lunge.rise", "stomp.lift", "stomp.hit"};
    return names;
}

const KeyPoseTable& keyPoseTable() {
    static const KeyPoseTable t = [] {
        KeyPoseTable k = builtIn<KeyPoseTable>("actions/key_poses.json", &KeyPoseTable::fromJson);
        for (const std::string& n : requiredKeyPoses())
            if (!k.has(n)) {
                std::fprintf(stderr, "marionette: built-in actions/key_poses.json lacks the pose '%s'\n", n.c_str());
                std::abort();
            }
        return k;
    }();
    return t;
}

// ---- RepetitionTable ----

Result<RepetitionTable> RepetitionTable::fromJson(const std::string& text) {
    using R = Result<RepetitionTable>;
    auto j = parseTable(text, "marionette-repetitions", "repetition table");
    if (!j) return R(j.status());
    Status st = knownKeys(*j, "repetition table", {"format", "version", "comment", "per_repetition_s"});
    if (!st) return R(st);
    if (!j->contains("per_repetition_s") || !(*j)["per_repetition_s"].is_object())
        return R::error("repetition table needs a 'per_repetition_s' object");
    RepetitionTable t;
    for (const auto& [id, v] : (*j)["per_repetition_s"].items()) {
        if (Status s = knownAction(id, "repetition table"); !s) return R(s);
        float x = 0.0f;
        if (Status s = readNumber(v, "per_repetition_s." + id, 0.05, 60.0, x); !s) return R(s);
        t.per_[id] = x;
    }
    return t;
}

float RepetitionTable::perRepetitionS(const std::string& action) const {
    auto it = per_.find(action);
    return it == per_.end() ? 0.0f : it->second;
}

const RepetitionTable& repetitionTable() {
    static const RepetitionTable t = builtIn<RepetitionTable>("actions/repetitions.json", &RepetitionTable::fromJson);
    return t;
}

}  // namespace mar::synth
