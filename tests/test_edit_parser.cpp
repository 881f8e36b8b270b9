// Edit grammar (core/text/edit_parser): invalid inputs first, then one group per operator family
// with real-style edit texts (windows, magnitudes, parts, sides), several operators in one text,
// the JSON shape, and coverage on real MotionFix edits when ../shared/data is present.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/text/edit_parser.h"
#include "core/util/embedded_assets.h"
#include "support.h"

using namespace mar;

namespace {

const PartSet kArms = partBit(Part::LeftArm) | partBit(Part::RightArm);
const PartSet kLegs = partBit(Part::LeftLeg) | partBit(Part::RightLeg);

// A copy of the first operator of kind `op` (and detail, when given); fails the test when there
// is none.
EditOperator find(const EditProgram& p, EditOp op, const std::string& detail = "") {
    for (const auto& o : p.ops)
        if (o.op == op && (detail.empty() || detailName(o) == detail)) return o;
    std::string have;
    for (const auto& o : p.ops) have += std::string(editOpName(o.op)) + ":" + detailName(o) + " ";
    FAIL("no " << std::string(editOpName(op)) << " " << detail << " in '" << p.input << "' (have: " << have << ")");
    return EditOperator{};
}

bool has(const EditProgram& p, EditOp op, const std::string& detail = "") {
    for (const auto& o : p.ops)
        if (o.op == op && (detail.empty() || detailName(o) == detail)) return true;
    return false;
}

bool noted(const EditProgram& p, const std::string& part) {
    for (const auto& n : p.notes)
        if (n.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("edit parser: invalid inputs change nothing and say why") {
    SUBCASE("empty and whitespace") {
        for (const char* s : {"", "   ", "\t\n", ",,, ..."}) {
            EditProgram p = parseEdit(s);
            CHECK_FALSE(p.understood);
            CHECK(p.ops.empty());
            CHECK(noted(p, "empty edit"));
        }
    }
    SUBCASE("10,000 characters") {
        std::string big;
        while (big.size() < 10000) big += "faster ";
        EditProgram p = parseEdit(big);
        CHECK(p.understood);  // the first 512 tokens are read
        CHECK(noted(p, "only the first"));
        std::string junk(10000, 'x');
        EditProgram q = parseEdit(junk);
        CHECK_FALSE(q.understood);
        CHECK(q.ops.empty());
    }
    SUBCASE("control characters and invalid UTF-8") {
        std::string s = "fast\x01er \xff\xfe slo\x7fwer";
        s += '\0';
        s += "higher";
        EditProgram p = parseEdit(s);
        CHECK(noted(p, "ignored"));
        nlohmann::json j = nlohmann::json::parse(editProgramToJson(p));  // stays valid JSON
        CHECK(j["input"].get<std::string>().find('\x01') == std::string::npos);
    }
    SUBCASE("only filler or unknown words") {
        for (const char* s : {"the a an", "please do it", "zorblax quimble frobnicate", "the person does the thing"}) {
            EditProgram p = parseEdit(s);
            CHECK_MESSAGE(!p.understood, s);
            CHECK(p.ops.empty());
            CHECK(noted(p, "not understood"));
        }
        EditProgram p = parseEdit("zorblax quimble");
        CHECK(p.unused == std::vector<std::string>{"zorblax", "quimble"});
    }
}

TEST_CASE("edit parser: speed") {
    const EditOperator f = find(parseEdit("do the turning motion a bit faster"), EditOp::Speed, "faster");
    CHECK(f.magnitude.factor == doctest::Approx(1.2f));
    CHECK(f.window.kind == TimeWindow::Kind::During);
    CHECK(f.window.during == "turn");
    CHECK(find(parseEdit("slower"), EditOp::Speed, "slower").magnitude.factor == doctest::Approx(1.0f / 1.4f));
    CHECK(find(parseEdit("much slower"), EditOp::Speed, "slower").magnitude.factor == doctest::Approx(1.0f / 1.8f));
    CHECK(find(parseEdit("twice as fast"), EditOp::Speed, "faster").magnitude.factor == doctest::Approx(2.0f));
    CHECK(find(parseEdit("move at half the speed"), EditOp::Speed, "slower").magnitude.factor == doctest::Approx(0.5f));
    CHECK(has(parseEdit("speed up"), EditOp::Speed, "faster"));
    CHECK(has(parseEdit("slow down a little"), EditOp::Speed, "slower"));
    CHECK(has(parseEdit("do it more quickly"), EditOp::Speed, "faster"));
    CHECK(has(parseEdit("perform the movement in slow motion"), EditOp::Speed, "slower"));
    // A verb scopes the modifier: "stand up faster" changes the standing up.
    const EditOperator s = find(parseEdit("bend down a bit more, stand up faster"), EditOp::Speed, "faster");
    CHECK(s.window.during == "stand_up");
    // Typos are corrected (the prompt parser's machinery) and noted.
    EditProgram t = parseEdit("do it fatser");
    CHECK(has(t, EditOp::Speed, "faster"));
    CHECK(noted(t, "typo"));
}

TEST_CASE("edit parser: amplitude and height") {
    const EditOperator h = find(parseEdit("raise your hand higher"), EditOp::Height, "higher");
    CHECK(h.parts == kArms);  // no side: both arms, and a note says the operator picks
    CHECK(noted(parseEdit("raise your hand higher"), "without a side"));
    CHECK(find(parseEdit("lift the left knee higher"), EditOp::Height, "higher").parts == partBit(Part::LeftLeg));
    CHECK(has(parseEdit("throw from higher"), EditOp::Height, "higher"));
    CHECK(find(parseEdit("keep your hands slightly lower"), EditOp::Height, "lower").magnitude.factor == doctest::Approx(1.0f / 1.2f));
    const EditOperator w = find(parseEdit("extend arms wider"), EditOp::Amplitude, "wider");
    CHECK(w.parts == kArms);
    CHECK(w.magnitude.factor > 1.0f);
    CHECK(find(parseEdit("make the movement much bigger"), EditOp::Amplitude, "bigger").magnitude.factor == doctest::Approx(1.8f));
    CHECK(find(parseEdit("smaller arm swings"), EditOp::Amplitude, "smaller").magnitude.factor < 1.0f);
    CHECK(has(parseEdit("move your arms less"), EditOp::Amplitude, "less"));
    CHECK(find(parseEdit("raise the right arm 10 cm higher"), EditOp::Height, "higher").magnitude.meters.value_or(0) == doctest::Approx(0.1f));
    // "closer to the face": the hands go to a landmark; the face is the target, not a mover.
    const EditOperator c = find(parseEdit("Bring your hands closer to the face"), EditOp::Posture, "place:face");
    CHECK(c.parts == kArms);
    // Negation with a limiter reduces instead of removing.
    CHECK(has(parseEdit("don't raise your leg too much"), EditOp::Height, "lower"));
    CHECK(has(parseEdit("don't swing to the side as much"), EditOp::Amplitude, "less"));
}

TEST_CASE("edit parser: mirror, side swap and direction") {
    const EditOperator o = find(parseEdit("do it with the opposite leg"), EditOp::SideSwap, "swap");
    CHECK(o.parts == kLegs);
    CHECK(find(parseEdit("with the other hand"), EditOp::SideSwap, "swap").parts == kArms);
    CHECK(find(parseEdit("raise the left hand instead of the right"), EditOp::SideSwap, "to_left").parts == kArms);
    CHECK(find(parseEdit("use the right arm"), EditOp::SideSwap, "to_right").parts == kArms);
    CHECK(has(parseEdit("mirror it"), EditOp::Mirror));
    CHECK(has(parseEdit("switch sides"), EditOp::SideSwap, "swap"));
    CHECK(has(parseEdit("turn right instead of left"), EditOp::Direction, "turn_other_way"));
    CHECK(has(parseEdit("turn the other way"), EditOp::Direction, "turn_other_way"));
    CHECK(has(parseEdit("walk backwards instead"), EditOp::Direction, "reverse"));
    CHECK(has(parseEdit("walk backwards instead of forwards"), EditOp::Direction, "reverse"));
    const EditOperator d = find(parseEdit("45 degree crawl direction left"), EditOp::Direction, "left");
    CHECK(d.magnitude.degrees.value_or(0) == doctest::Approx(45.0f));
}

TEST_CASE("edit parser: turn scale and repetitions") {
    CHECK(find(parseEdit("turn further"), EditOp::TurnScale, "more").magnitude.factor > 1.0f);
    CHECK(find(parseEdit("turn less"), EditOp::TurnScale, "less").magnitude.factor < 1.0f);
    CHECK(find(parseEdit("turn 45 degrees more"), EditOp::TurnScale, "more").magnitude.degrees.value_or(0) == doctest::Approx(45.0f));
    const EditOperator r = find(parseEdit("one more repetition"), EditOp::Repetitions, "add");
    CHECK(r.magnitude.count == 1);
    CHECK(find(parseEdit("do it one more time"), EditOp::Repetitions, "add").magnitude.count == 1);
    CHECK(find(parseEdit("only twice"), EditOp::Repetitions, "set").magnitude.count == 2);
    CHECK(find(parseEdit("do it three times"), EditOp::Repetitions, "set").magnitude.count == 3);
    CHECK(find(parseEdit("do the circular motion only once"), EditOp::Repetitions, "set").magnitude.count == 1);
    CHECK(has(parseEdit("fewer"), EditOp::Repetitions, "remove"));
    CHECK(find(parseEdit("two more jumps"), EditOp::Repetitions, "add").magnitude.count == 2);
    // "twice as fast" is a factor, not a count.
    CHECK_FALSE(has(parseEdit("twice as fast"), EditOp::Repetitions));
}

TEST_CASE("edit parser: timing, suppress and posture") {
    const EditOperator e = find(parseEdit("start crawling earlier"), EditOp::Timing, "start_earlier");
    CHECK(e.window.during == "crawl");
    CHECK(has(parseEdit("raise the arm later"), EditOp::Timing, "start_later"));
    CHECK(has(parseEdit("hold it"), EditOp::Timing, "hold"));
    CHECK(has(parseEdit("pause in the middle"), EditOp::Timing, "pause"));
    CHECK(find(parseEdit("pause in the middle"), EditOp::Timing, "pause").window.kind == TimeWindow::Kind::Middle);
    CHECK(find(parseEdit("stop moving at the end"), EditOp::Timing, "stop_at_end").window.kind == TimeWindow::Kind::End);

    const EditOperator s = find(parseEdit("don't stand up"), EditOp::Suppress, "action");
    REQUIRE(s.action);
    CHECK(s.action->action == "stand_up");
    const EditOperator j = find(parseEdit("don't jump"), EditOp::Suppress, "action");
    REQUIRE(j.action);
    CHECK(j.action->action == "jump");
    CHECK(find(parseEdit("without moving the arms"), EditOp::Suppress, "parts").parts == kArms);
    CHECK(find(parseEdit("keep the legs still"), EditOp::Suppress, "parts").parts == kLegs);
    // "Don't bend down when picking": the bend is removed while picking up.
    const EditOperator b = find(parseEdit("Don't bend down when picking"), EditOp::Suppress, "action");
    CHECK(b.action->action == "bend");
    CHECK(b.window.kind == TimeWindow::Kind::During);
    CHECK(b.window.during == "pick_up");

    CHECK(has(parseEdit("lean forward more"), EditOp::Posture, "lean_forward"));
    CHECK(has(parseEdit("lean back a little"), EditOp::Posture, "lean_back"));
    CHECK(find(parseEdit("bend down a bit more"), EditOp::Posture, "bend").magnitude.factor == doctest::Approx(1.2f));
    CHECK(has(parseEdit("keep the back straight"), EditOp::Posture, "back_straight"));
    CHECK(has(parseEdit("keep the arms at shoulder height"), EditOp::Posture, "arms_shoulder_height"));
    CHECK(find(parseEdit("look down"), EditOp::Posture, "look_down").parts == partBit(Part::Head));
}

TEST_CASE("edit parser: add action, style, stride") {
    const EditOperator w = find(parseEdit("while waving"), EditOp::AddAction);
    REQUIRE(w.action);
    CHECK(w.action->action == "wave");
    EditProgram e = parseEdit("walk faster and wave at the end");
    CHECK(has(e, EditOp::Speed, "faster"));
    const EditOperator we = find(e, EditOp::AddAction);
    CHECK(we.action->action == "wave");
    CHECK(we.window.kind == TimeWindow::Kind::End);
    CHECK(find(parseEdit("add a jump"), EditOp::AddAction).action->action == "jump");
    const EditOperator r = find(parseEdit("instead of squatting, sit down"), EditOp::AddAction, "replace");
    CHECK(r.action->action == "sit_down");
    CHECK(find(parseEdit("instead of squatting, sit down"), EditOp::Suppress, "action").action->action == "squat");

    CHECK(has(parseEdit("more energetic"), EditOp::Style, "energetic"));
    CHECK(has(parseEdit("look tired"), EditOp::Style, "tired"));
    CHECK(has(parseEdit("smoother"), EditOp::Style, "smoother"));
    CHECK(has(parseEdit("make it more dynamic"), EditOp::Style, "energetic"));
    CHECK(find(parseEdit("less aggressive"), EditOp::Style, "angry").magnitude.factor < 1.0f);

    CHECK(has(parseEdit("walk further"), EditOp::Stride, "further"));
    CHECK(has(parseEdit("take smaller steps"), EditOp::Stride, "smaller_steps"));
    CHECK(has(parseEdit("longer strides"), EditOp::Stride, "longer_steps"));
}

TEST_CASE("edit parser: windows") {
    CHECK(find(parseEdit("wave at the end"), EditOp::AddAction).window.kind == TimeWindow::Kind::End);
    const EditOperator st = find(parseEdit("raise the arms higher at the start"), EditOp::Height);
    CHECK(st.window.kind == TimeWindow::Kind::Start);
    CHECK(st.window.to == doctest::Approx(0.33f));
    CHECK(find(parseEdit("in the beginning move slower"), EditOp::Speed).window.kind == TimeWindow::Kind::Start);
    const EditOperator oc = find(parseEdit("Do the same faster the second time"), EditOp::Speed, "faster");
    CHECK(oc.window.kind == TimeWindow::Kind::Occurrence);
    CHECK(oc.window.occurrence == 2);
    const EditOperator du = find(parseEdit("raise the arms higher when turning"), EditOp::Height);
    CHECK(du.window.kind == TimeWindow::Kind::During);
    CHECK(du.window.during == "turn");
    CHECK(find(parseEdit("wait before standing up"), EditOp::Timing, "pause").window.during == "before stand_up");
}

TEST_CASE("edit parser: several operators in one text") {
    EditProgram p = parseEdit("raise your hand faster and a little higher");
    CHECK(has(p, EditOp::Speed, "faster"));
    const EditOperator h = find(p, EditOp::Height, "higher");
    CHECK(h.magnitude.factor == doctest::Approx(1.2f));
    CHECK(h.parts == kArms);
    EditProgram q = parseEdit("one more repetition and extend arms wider");
    CHECK(has(q, EditOp::Repetitions, "add"));
    CHECK(has(q, EditOp::Amplitude, "wider"));
    EditProgram r = parseEdit("take smaller and slower steps");
    CHECK(has(r, EditOp::Stride, "smaller_steps"));
    CHECK(has(r, EditOp::Speed, "slower"));
    EditProgram s = parseEdit("turn less, bend down a little bit more");
    CHECK(has(s, EditOp::TurnScale, "less"));
    CHECK(has(s, EditOp::Posture, "bend"));
    // Every operator names the words that produced it.
    for (const auto& o : p.ops) CHECK_FALSE(o.words.empty());
}

TEST_CASE("edit parser: JSON shape and explanation") {
    EditProgram p = parseEdit("raise your left hand a bit higher at the end, don't jump");
    nlohmann::json j = nlohmann::json::parse(editProgramToJson(p));
    CHECK(j["input"] == "raise your left hand a bit higher at the end, don't jump");
    CHECK(j["understood"] == true);
    REQUIRE(j["operators"].is_array());
    REQUIRE(j["operators"].size() >= 2);
    for (const auto& o : j["operators"]) {
        CHECK(o["op"].is_string());
        CHECK(o["parts"].is_array());
        CHECK(o["window"]["kind"].is_string());
        CHECK(o["window"]["from"].is_number());
        CHECK(o["window"]["to"].is_number());
        CHECK(o["magnitude"]["factor"].is_number());
        CHECK(o["detail"].is_string());
        CHECK(o["words"].is_array());
    }
    const auto& h = j["operators"][0];
    CHECK(h["op"] == "height");
    CHECK(h["parts"] == nlohmann::json::array({"left_arm"}));
    CHECK(h["window"]["kind"] == "end");
    CHECK(h["magnitude"]["factor"].get<double>() == doctest::Approx(1.2));
    bool suppress = false;
    for (const auto& o : j["operators"])
        if (o["op"] == "suppress") {
            suppress = true;
            CHECK(o["action"]["action"] == "jump");
        }
    CHECK(suppress);
    CHECK(j["unused"].is_array());
    CHECK(j["notes"].is_array());

    text::EditAnalysis a = text::analyzeEdit("raise your hand faster qwzx");
    nlohmann::json aj = nlohmann::json::parse(text::editAnalysisToJson(a));
    REQUIRE(aj["words"].is_array());
    CHECK(aj["words"].size() == 5);
    std::string txt = text::formatEditAnalysis(a);
    CHECK(txt.find("faster") != std::string::npos);
    CHECK(txt.find("unused: qwzx") != std::string::npos);
    CHECK(a.program.unused == std::vector<std::string>{"qwzx"});
}

namespace {

// Every value of K for `op`: its name goes back to the same typed detail, through setDetail and
// through the JSON writer. Enumerates K until detailName has no name for it ("?").
template <class K>
void roundTrips(EditOp op, const std::string& target = "") {
    int n = 0;
    for (int i = 0; i < 64; ++i) {
        EditOperator o;
        o.op = op;
        o.detail = static_cast<K>(i);
        std::string name = detailName(o);
        if (name == "?") break;
        ++n;
        if (name.back() == '_' || name.back() == ':') {  // to_<level>, place:<landmark>
            o.target = target;
            name = detailName(o);
            CHECK(name.size() > target.size());
        }
        CAPTURE(name);
        EditOperator back;
        back.op = op;
        REQUIRE(setDetail(back, name));
        CHECK(back.detail == o.detail);
        CHECK(back.target == o.target);
        CHECK(detailIs(back, static_cast<K>(i)));
        EditProgram p;
        p.ops = {o};
        nlohmann::json j = nlohmann::json::parse(editProgramToJson(p));
        CHECK(j["operators"][0]["detail"] == name);
        CHECK(j["operators"][0]["op"] == editOpName(op));
    }
    CHECK(n >= 2);
}

}  // namespace

TEST_CASE("edit contract: each operator kind's detail round-trips through detailName and JSON") {
    roundTrips<SpeedDir>(EditOp::Speed);
    roundTrips<AmplitudeKind>(EditOp::Amplitude);
    roundTrips<HeightDir>(EditOp::Height, "shoulder");
    roundTrips<SideSwapKind>(EditOp::SideSwap);
    roundTrips<DirectionKind>(EditOp::Direction);
    roundTrips<TurnScaleKind>(EditOp::TurnScale);
    roundTrips<RepetitionKind>(EditOp::Repetitions);
    roundTrips<TimingKind>(EditOp::Timing);
    roundTrips<PostureKind>(EditOp::Posture, "right_shoulder");
    roundTrips<AddActionKind>(EditOp::AddAction);
    roundTrips<SuppressKind>(EditOp::Suppress);
    roundTrips<StyleKind>(EditOp::Style);
    roundTrips<StrideKind>(EditOp::Stride);

    EditOperator o;
    o.op = EditOp::Height;
    REQUIRE(setDetail(o, "to_chest"));
    CHECK(detailIs(o, HeightDir::ToLevel));
    CHECK(o.target == "chest");
    // A name of another kind, a typo, or any detail on Mirror is refused and leaves o unchanged.
    o.op = EditOp::Speed;
    CHECK_FALSE(setDetail(o, "higher"));
    CHECK_FALSE(setDetail(o, "fastr"));
    CHECK(detailIs(o, HeightDir::ToLevel));
    o.op = EditOp::Mirror;
    CHECK_FALSE(setDetail(o, "swap"));
    REQUIRE(setDetail(o, ""));
    CHECK(std::holds_alternative<std::monostate>(o.detail));
    CHECK(detailName(o).empty());
}

TEST_CASE("edit contract: the parser's details are typed") {
    EditProgram p = parseEdit("do it slower and lift the arms to chest height, then keep the left hand on the right shoulder");
    CHECK(detailIs(find(p, EditOp::Speed), SpeedDir::Slower));
    EditOperator h = find(p, EditOp::Height, "to_chest");
    CHECK(detailIs(h, HeightDir::ToLevel));
    CHECK(h.target == "chest");
    EditOperator pl = find(p, EditOp::Posture, "place:right_shoulder");
    CHECK(detailIs(pl, PostureKind::Place));
    CHECK(pl.target == "right_shoulder");
}

TEST_CASE("edit vocabulary: the loader rejects unknown verb classes and detail names") {
    const char* src = embeddedAsset("text/edit_vocabulary.json");
    REQUIRE(src);
    CHECK(text::checkEditVocabulary(src).isOk());
    const nlohmann::json good = nlohmann::json::parse(src);
    auto broken = [&](const char* section, const char* key, const char* value) {
        nlohmann::json j = good;
        j[section][key] = value;
        Status s = text::checkEditVocabulary(j.dump());
        CAPTURE(section);
        CAPTURE(value);
        REQUIRE_FALSE(s.isOk());
        // The message names the entry, so the typo is easy to find.
        CHECK(s.message().find(key) != std::string::npos);
        CHECK(s.message().find(value) != std::string::npos);
    };
    broken("verbs", "walk", "travle");
    broken("action_classes", "jump", "jumping");
    broken("cues", "faster", "speed:fastr");
    broken("cues", "faster", "sped:faster");
    broken("cues", "louder", "generic:louder");
    broken("styles", "smooth", "smoothe");
    broken("windows", "finally", "ending");
    broken("directions", "ahead", "forwards");
    // A cue without the op:detail form, and a missing section.
    nlohmann::json j = good;
    j["cues"]["faster"] = "faster";
    CHECK_FALSE(text::checkEditVocabulary(j.dump()).isOk());
    j = good;
    j.erase("verbs");
    CHECK_FALSE(text::checkEditVocabulary(j.dump()).isOk());
    CHECK_FALSE(text::checkEditVocabulary("{not json").isOk());
}

TEST_CASE("edit parser: coverage on real MotionFix edits") {
    auto dir = test::sharedDataDir();
    if (!dir || !std::filesystem::exists(*dir / "edits_dev.txt")) {
        MESSAGE("skipped: ../shared/data/edits_dev.txt not present");
        return;
    }
    std::ifstream in(*dir / "edits_dev.txt");
    std::string line;
    int total = 0, mapped = 0;
    while (std::getline(in, line)) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        ++total;
        EditProgram p = parseEdit(line);
        if (p.understood) ++mapped;
        CHECK(p.understood == !p.ops.empty());
    }
    REQUIRE(total > 100);
    double share = static_cast<double>(mapped) / total;
    MESSAGE("edits mapped to at least one operator: " << mapped << "/" << total);
    CHECK(share >= 0.75);
}
