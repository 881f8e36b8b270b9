// Prompt parser (core/text): invalid inputs first, then typos, lemmas, numbers, connectives,
// sides and parts, unknown words, fallback, JSON, and coverage on real prompts when present.
#include <doctest/doctest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/plan/catalog.h"
#include "core/text/edit_distance.h"
#include "core/text/prompt_parser.h"
#include "core/text/tokenizer.h"
#include "core/text/vocabulary.h"
#include "support.h"

using namespace mar;

namespace {

// The single action of a one-step, one-action plan (fails the test otherwise).
const ActionSpec& only(const ActionPlan& p) {
    REQUIRE(p.steps.size() == 1);
    REQUIRE(p.steps[0].size() == 1);
    return p.steps[0][0];
}

std::vector<std::string> actionsOf(const ActionPlan& p) {
    std::vector<std::string> out;
    for (const auto& s : p.steps)
        for (const auto& a : s) out.push_back(a.action);
    return out;
}

bool hasNote(const ActionPlan& p, const std::string& part) {
    for (const auto& n : p.notes)
        if (n.find(part) != std::string::npos) return true;
    return false;
}

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

void checkFallback(const ActionPlan& p) {
    CHECK_FALSE(p.understood);
    CHECK(p.fallback);
    REQUIRE(p.steps.size() == 1);
    REQUIRE(p.steps[0].size() == 1);
    CHECK(p.steps[0][0].action == "idle");
}

}  // namespace

TEST_CASE("the embedded vocabulary loads and only names catalog actions") {
    REQUIRE_MESSAGE(text::vocabularyStatus().isOk(), text::vocabularyStatus().message());
    for (const auto& [id, words] : text::vocabulary().actionWords()) CHECK_MESSAGE(actionCatalog().find(id), id);
    CHECK_FALSE(text::Vocabulary::fromJson("").isOk());
    CHECK_FALSE(text::Vocabulary::fromJson("[1,2]").isOk());
    CHECK_FALSE(text::Vocabulary::fromJson(R"({"format":"marionette-vocabulary","actions":{"fly":{"action":"no_such_action"}}})").isOk());
    CHECK_FALSE(text::Vocabulary::fromJson(R"({"format":"marionette-vocabulary","actions":{"fly":{"action":7}}})").isOk());
}

TEST_CASE("invalid inputs give a safe fallback") {
    SUBCASE("empty and whitespace") {
        for (const char* s : {"", "   ", "\t\n  \r"}) {
            ActionPlan p = parsePrompt(s);
            checkFallback(p);
            CHECK(hasNote(p, "empty prompt"));
            CHECK(p.unused.empty());
        }
    }
    SUBCASE("10,000 characters") {
        std::string big;
        while (big.size() < 10000) big += "walk forward then wave ";
        ActionPlan p = parsePrompt(big);
        CHECK(p.understood);
        CHECK(hasNote(p, "512 tokens"));
        size_t actions = 0;
        for (const auto& s : p.steps) actions += s.size();
        CHECK(actions <= 512);
        ActionPlan junk = parsePrompt(std::string(10000, 'x'));
        checkFallback(junk);
    }
    SUBCASE("control characters and invalid UTF-8") {
        std::string s = "a person \x01\x02 walks\x7f forward \xff\xfe\xc3 ";
        ActionPlan p = parsePrompt(s);
        CHECK(only(p).action == "walk");
        CHECK(only(p).params.direction == Direction::Forward);
        CHECK(hasNote(p, "ignored"));
        auto j = nlohmann::json::parse(planToJson(p));  // must stay valid JSON
        CHECK(j["understood"] == true);
        ActionPlan u = parsePrompt("caf\xc3\xa9 \xe2\x82\xac walks");
        CHECK(only(u).action == "walk");
    }
    SUBCASE("only filler words") {
        ActionPlan p = parsePrompt("a person, the human and someone");
        checkFallback(p);
        CHECK(p.unused.empty());  // fillers are not "unused"
        CHECK(p.suggestions.size() == 3);
    }
    SUBCASE("numbers only") {
        ActionPlan p = parsePrompt("3 4 5 90");
        checkFallback(p);
        CHECK(p.suggestions.size() == 3);
    }
    SUBCASE("tokenizer limits") {
        text::Tokenized t = text::tokenize(std::string(3000, 'a') + " b", 4);
        REQUIRE(t.tokens.size() == 2);
        CHECK(t.tokens[0].text.size() == text::kMaxWordLength);
        text::Tokenized many = text::tokenize("a b c d e f", 3);
        CHECK(many.tokens.size() == 3);
        CHECK(many.truncated);
        text::Tokenized num = text::tokenize("99999999999999999999999999 1,5 7/8 1/0");
        REQUIRE(num.tokens.size() == 4);
        CHECK(std::isfinite(num.tokens[0].value));
        CHECK(num.tokens[1].value == doctest::Approx(1.5));
        CHECK(num.tokens[2].value == doctest::Approx(0.875));
        CHECK(num.tokens[3].value == 0.0);
    }
}

TEST_CASE("edit distance") {
    CHECK(text::editDistance("walk", "walk") == 0);
    CHECK(text::editDistance("wals", "walk") == 1);
    CHECK(text::editDistance("rigth", "right") == 1);  // transposition
    CHECK(text::editDistance("foward", "forward") == 1);
    CHECK(text::editDistance("abc", "xyzabc", 2) == 3);  // over the limit
    CHECK(text::editDistance("", "ab") == 2);
}

TEST_CASE("typos are corrected and noted") {
    ActionPlan p = parsePrompt("a person wals forward");
    CHECK(only(p).action == "walk");
    CHECK(only(p).params.direction == Direction::Forward);
    CHECK(hasNote(p, "wals"));

    ActionPlan c = parsePrompt("a person walks a counte clockwise circle");
    CHECK(only(c).action == "walk");
    CHECK(only(c).params.direction == Direction::CounterClockwise);
    for (const char* s : {"walks counter clockwise", "walks anti clockwise", "walks anticlockwise", "walks counter-clockwise", "walks counterclockwise"})
        CHECK_MESSAGE(only(parsePrompt(s)).params.direction == Direction::CounterClockwise, s);

    CHECK(only(parsePrompt("jump foward")).params.direction == Direction::Forward);
    CHECK(only(parsePrompt("turn a quater turn")).params.angleDeg == doctest::Approx(90.0f));
    CHECK(only(parsePrompt("wave with the lef hand")).params.side == Side::Left);
    CHECK(only(parsePrompt("he tu rns left")).action == "turn");
    // Short unknown words are never turned into actions ("ist" is not "sit").
    ActionPlan ist = parsePrompt("he ist dancing");
    CHECK(only(ist).action == "dance");
    // Real words are not "corrected" into other words by a far-off key.
    ActionPlan flat = parsePrompt("wipes a flat surface");
    CHECK(only(flat).action == "wipe");
    CHECK(contains(flat.unused, "flat"));
}

TEST_CASE("lemmas and irregular forms") {
    for (const char* s : {"walks", "walking", "walked", "walk"}) CHECK_MESSAGE(only(parsePrompt(s)).action == "walk", s);
    for (const char* s : {"runs", "running", "ran"}) CHECK_MESSAGE(only(parsePrompt(s)).action == "run", s);
    for (const char* s : {"sat down", "sitting down", "sits down"}) CHECK_MESSAGE(only(parsePrompt(s)).action == "sit_down", s);
    CHECK(only(parsePrompt("she stood up")).action == "stand_up");
    CHECK(only(parsePrompt("the man knelt down")).action == "kneel");
    CHECK(only(parsePrompt("someone threw the ball")).action == "throw");
    CHECK(only(parsePrompt("someone threw the ball")).params.object == "ball");
    CHECK(only(parsePrompt("a person jogs")).action == "jog");
    CHECK(only(parsePrompt("a person sprints")).params.speed > 1.5f);
}

TEST_CASE("numbers") {
    CHECK(only(parsePrompt("walk four steps")).params.count == 4);
    CHECK(only(parsePrompt("jumps 3 times")).params.count == 3);
    CHECK(only(parsePrompt("jumps three times")).params.count == 3);
    CHECK(only(parsePrompt("turn 90 degrees")).params.angleDeg == doctest::Approx(90.0f));
    CHECK(only(parsePrompt("turn 90-degree to the left")).params.angleDeg == doctest::Approx(90.0f));
    CHECK(only(parsePrompt("wave for 2 seconds")).params.durationS == doctest::Approx(2.0f));
    CHECK(only(parsePrompt("clap twice")).params.count == 2);
    CHECK(only(parsePrompt("a quarter turn")).params.angleDeg == doctest::Approx(90.0f));
    CHECK(only(parsePrompt("make a half turn")).params.angleDeg == doctest::Approx(180.0f));
    CHECK(only(parsePrompt("walk a full circle")).params.angleDeg == doctest::Approx(360.0f));
    CHECK(only(parsePrompt("walk three quarters of a circle")).params.angleDeg == doctest::Approx(270.0f));
    CHECK(only(parsePrompt("walks a few steps")).params.count == 3);
    CHECK(only(parsePrompt("walks several steps")).params.count == 4);
    CHECK(only(parsePrompt("walks a couple of steps")).params.count == 2);
    CHECK(only(parsePrompt("walk ten steps")).params.count == 10);
    CHECK(only(parsePrompt("walk twenty five steps")).params.count == 25);
    CHECK(only(parsePrompt("turn one hundred and eighty degrees")).params.angleDeg == doctest::Approx(180.0f));
    CHECK(only(parsePrompt("walks four and a half steps")).params.count == 5);
    // "N steps" alone is a walk with that count; one step is a step.
    ActionPlan s = parsePrompt("someone does 4 steps backward");
    CHECK(only(s).action == "walk");
    CHECK(only(s).params.direction == Direction::Backward);
    CHECK(only(parsePrompt("takes one step to the right")).action == "step");
    CHECK(only(parsePrompt("walks two meters forward")).params.count == 3);  // 0.7 m per step
}

TEST_CASE("connectives build the steps") {
    ActionPlan a = parsePrompt("walk forward then sit down");
    REQUIRE(a.steps.size() == 2);
    CHECK(a.steps[0][0].action == "walk");
    CHECK(a.steps[1][0].action == "sit_down");

    ActionPlan b = parsePrompt("wave before sitting down");
    CHECK(actionsOf(b) == std::vector<std::string>{"wave", "sit_down"});
    CHECK(b.steps.size() == 2);
    ActionPlan c = parsePrompt("sit down after waving");
    CHECK(actionsOf(c) == std::vector<std::string>{"wave", "sit_down"});
    CHECK(c.steps.size() == 2);
    ActionPlan c2 = parsePrompt("after waving, sit down");
    CHECK(actionsOf(c2) == std::vector<std::string>{"wave", "sit_down"});
    ActionPlan c3 = parsePrompt("before sitting down, wave");
    CHECK(actionsOf(c3) == std::vector<std::string>{"wave", "sit_down"});

    ActionPlan d = parsePrompt("wave while walking");
    REQUIRE(d.steps.size() == 1);
    REQUIRE(d.steps[0].size() == 2);
    CHECK(d.steps[0][0].action == "wave");
    CHECK(d.steps[0][1].action == "walk");
    ActionPlan d2 = parsePrompt("walk and wave at the same time");
    REQUIRE(d2.steps.size() == 1);
    CHECK(d2.steps[0].size() == 2);

    ActionPlan e = parsePrompt("a person walks and then turns around");
    REQUIRE(e.steps.size() == 2);
    CHECK(e.steps[1][0].action == "turn");
    CHECK(e.steps[1][0].params.direction == Direction::Around);
    CHECK(e.steps[1][0].params.angleDeg == doctest::Approx(180.0f));

    ActionPlan f = parsePrompt("walk forward, turn left, jump");
    CHECK(actionsOf(f) == std::vector<std::string>{"walk", "turn", "jump"});
    CHECK(f.steps.size() == 3);
    ActionPlan g = parsePrompt("walks forward and turns around");
    CHECK(g.steps.size() == 2);

    // A clause without an action adds to the previous one, or repeats it when it contradicts.
    ActionPlan h = parsePrompt("walk forward, slowly");
    CHECK(only(h).params.speed == doctest::Approx(0.6f));
    ActionPlan i = parsePrompt("walks 2 steps forward, 2 to the left");
    REQUIRE(i.steps.size() == 2);
    CHECK(i.steps[1][0].action == "walk");
    CHECK(i.steps[1][0].params.direction == Direction::Left);
    CHECK(i.steps[1][0].params.count == 2);
}

TEST_CASE("sides, directions and parts") {
    const PartSet L = partBit(Part::LeftArm), R = partBit(Part::RightArm);
    ActionPlan a = parsePrompt("wave with the left hand");
    CHECK(only(a).action == "wave");
    CHECK(only(a).params.side == Side::Left);
    CHECK(only(a).parts == L);
    CHECK(only(parsePrompt("wave")).parts == R);  // catalog default side
    CHECK(only(parsePrompt("wave with both hands")).parts == (L | R));
    CHECK(only(parsePrompt("raise the right arm")).action == "raise_arm");
    CHECK(only(parsePrompt("raise the right arm")).parts == R);
    // Explicit single hand restricts a two-arm action listed as one_arm_ok.
    ActionSpec circ = only(parsePrompt("circles his left arm"));
    CHECK(circ.action == "circle_arms");
    CHECK(circ.parts == L);
    // Raising a leg is balancing on the other one.
    ActionSpec leg = only(parsePrompt("raise the left leg"));
    CHECK(leg.action == "balance");
    CHECK(leg.params.side == Side::Right);
    ActionSpec kick = only(parsePrompt("kicks with the left foot"));
    CHECK(kick.action == "kick");
    CHECK(kick.params.side == Side::Left);
    // Left/right as directions.
    CHECK(only(parsePrompt("walks to the left")).params.direction == Direction::Left);
    CHECK(only(parsePrompt("turn right")).params.direction == Direction::Right);
    CHECK(only(parsePrompt("walks backwards")).params.direction == Direction::Backward);
    CHECK(only(parsePrompt("walks in a circle to the right")).params.direction == Direction::Clockwise);
    CHECK(only(parsePrompt("walks in a circle")).params.direction == Direction::CounterClockwise);
    CHECK(only(parsePrompt("picks a box up from the ground")).params.height == TargetHeight::Floor);
    CHECK(only(parsePrompt("raises both hands above his head")).params.height == TargetHeight::Overhead);
    // Pushes: "from the left" moves the body to the right.
    ActionSpec push = only(parsePrompt("a person is pushed from the left"));
    CHECK(push.action == "stumble");
    CHECK(push.params.direction == Direction::Right);
    CHECK(only(parsePrompt("pushes the box")).action == "push");
}

TEST_CASE("phrases, stretched concepts and parameters") {
    CHECK(only(parsePrompt("does jumping jacks")).action == "jumping_jacks");
    CHECK(only(parsePrompt("stands in a t-pose")).action == "t_pose");
    CHECK(only(parsePrompt("shakes his head")).action == "shake_head");
    CHECK(only(parsePrompt("crosses his arms")).action == "cross_arms");
    CHECK(only(parsePrompt("puts his hands on his hips")).action == "hands_on_hips");
    CHECK(only(parsePrompt("talks on the phone")).action == "phone_call");
    CHECK(only(parsePrompt("picks something up")).action == "pick_up");
    CHECK(only(parsePrompt("does push ups")).action == "push_up");
    CHECK(only(parsePrompt("plays the violin")).action == "play_violin");
    CHECK(only(parsePrompt("wipes the table")).action == "wipe");
    CHECK(only(parsePrompt("goes up the stairs")).action == "climb_stairs");
    CHECK(only(parsePrompt("a sidestep to the left")).action == "side_step");
    CHECK(only(parsePrompt("walks on tiptoes")).action == "sneak");
    ActionSpec over = only(parsePrompt("jumps over an obstacle"));
    CHECK(over.action == "jump");
    CHECK(over.params.direction == Direction::Forward);
    CHECK(only(parsePrompt("walks slowly")).params.speed == doctest::Approx(0.6f));
    CHECK(only(parsePrompt("runs very fast")).params.speed == doctest::Approx(1.9f));
    CHECK(only(parsePrompt("bows slightly")).params.amplitude == doctest::Approx(0.5f));
    CHECK(only(parsePrompt("a tired person walks")).params.style == "tired");
}

TEST_CASE("unknown words and unknown prompts") {
    ActionPlan a = parsePrompt("a person violently jumps over the obstacle");
    CHECK(only(a).action == "jump");
    CHECK(contains(a.unused, "violently"));
    CHECK(contains(a.unused, "obstacle") == false);  // "obstacle" is a known object here
    ActionPlan b = parsePrompt("a person quibbles gloriously");
    checkFallback(b);
    CHECK(contains(b.unused, "quibbles"));
    CHECK(b.suggestions.size() == 3);
    // A one-letter typo is read as the action; one beyond the matcher falls back, and the
    // suggestions still lead to it.
    ActionPlan c = parsePrompt("a person wavez");
    CHECK_FALSE(c.fallback);
    CHECK(only(c).action == "wave");
    ActionPlan d = parsePrompt("a person wavvvez");
    checkFallback(d);
    CHECK(contains(d.suggestions, "wave"));
    // Every word gets a role; fillers are never unused. A word missing from the analysis fails.
    text::PromptAnalysis an = text::analyzePrompt("the person walks forward and bumps into xyzzy");
    struct Expect {
        const char* word;
        text::WordRole role;
    };
    for (const Expect& e : {Expect{"the", text::WordRole::Filler}, Expect{"person", text::WordRole::Filler},
                            Expect{"xyzzy", text::WordRole::Unused}, Expect{"walks", text::WordRole::Action},
                            Expect{"forward", text::WordRole::Parameter}, Expect{"and", text::WordRole::Connective}}) {
        int found = 0;
        for (const auto& w : an.words)
            if (w.word == e.word) {
                ++found;
                CHECK_MESSAGE(w.role == e.role, e.word);
            }
        CHECK_MESSAGE(found == 1, e.word);
    }
}

TEST_CASE("JSON output has the documented keys") {
    ActionPlan p = parsePrompt("wave with the left hand while walking forward 3 steps");
    auto j = nlohmann::json::parse(planToJson(p));
    for (const char* k : {"input", "understood", "fallback", "steps", "unused", "suggestions", "notes"}) CHECK_MESSAGE(j.contains(k), k);
    REQUIRE(j["steps"].is_array());
    REQUIRE(j["steps"].size() == 1);
    REQUIRE(j["steps"][0].size() == 2);
    const auto& wave = j["steps"][0][0];
    CHECK(wave["action"] == "wave");
    CHECK(wave["parts"] == nlohmann::json::array({"left_arm"}));
    CHECK(wave["params"]["side"] == "left");
    CHECK_FALSE(wave["params"].contains("count"));  // only set parameters
    CHECK(wave["words"].size() >= 2);
    CHECK(j["steps"][0][1]["params"]["count"] == 3);
    CHECK(j["steps"][0][1]["params"]["direction"] == "forward");
    auto a = nlohmann::json::parse(text::analysisToJson(text::analyzePrompt("a person wals")));
    REQUIRE(a.contains("words"));
    CHECK(a["words"][2]["role"] == "action");
    CHECK(a["words"][2]["corrected"] == "walks");
    CHECK(text::formatAnalysis(text::analyzePrompt("walk then sit down")).find("step 2: sit_down") != std::string::npos);
}

TEST_CASE("real prompts are mostly understood (shared data)") {
    auto dir = test::sharedDataDir();
    if (!dir || !std::filesystem::exists(*dir / "prompts_dev.txt")) {
        MESSAGE("skipped: ../shared/data/prompts_dev.txt not present");
        return;
    }
    std::ifstream in(*dir / "prompts_dev.txt");
    std::string line;
    int total = 0, understood = 0;
    while (std::getline(in, line)) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        ++total;
        ActionPlan p = parsePrompt(line);
        if (p.understood && !p.fallback) ++understood;
        for (const auto& s : p.steps)
            for (const auto& a : s) CHECK_MESSAGE(actionCatalog().find(a.action), a.action);
    }
    REQUIRE(total > 0);
    double share = static_cast<double>(understood) / total;
    MESSAGE("understood " << understood << " of " << total);
    CHECK(share >= 0.85);
}
