// Prompt to motion end to end: real-style prompts parse, generate, compose and stay plausible.
#include <doctest/doctest.h>

#include <fstream>

#include "core/compose/plan_motion.h"
#include "core/text/prompt_parser.h"
#include "support.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::test;

namespace {
Motion fromPrompt(const std::string& p, uint32_t seed = 1) {
    compose::PlanOptions o;
    o.seed = seed;
    auto r = compose::motionFromPlan(parsePrompt(p), o);
    REQUIRE_MESSAGE(r, (p + ": " + r.message()));
    return r->motion;
}
}  // namespace

TEST_CASE("hostile prompts still give a valid (fallback) motion") {
    for (std::string p : {std::string(), std::string("   "), std::string(10000, 'x'), std::string("\x01\x02\xff\xfe"),
                          std::string("\xe2\x98\x83 \xe4\xbd\xa0\xe5\xa5\xbd"), std::string("a person")}) {
        Motion m = fromPrompt(p);
        CHECK(m.validate());
        CHECK(m.numFrames() > 10);
    }
}

TEST_CASE("composed prompts do what the words say") {
    // Sequence: the walk moves forward, then the sit lowers the pelvis at the end.
    Motion ws = fromPrompt("a person walks forward then sits down");
    CHECK(ws.frames.back().root.z > 1.0f);
    CHECK(ws.frames.back().root.y < ws.frames.front().root.y - 0.3f);
    // "before" keeps the order, "after" reverses it: waving happens first in both.
    for (const char* p : {"wave before sitting down", "sit down after waving"}) {
        Motion m = fromPrompt(p);
        auto first = jointPositions(m.skeleton, m.frames[m.numFrames() / 6]);
        CHECK_MESSAGE(first[RightWrist].y > first[RightShoulder].y, p);
        CHECK_MESSAGE(m.frames.back().root.y < m.frames.front().root.y - 0.3f, p);
    }
    // Simultaneity: the wave rides on the walk.
    Motion ww = fromPrompt("wave while walking");
    CHECK(ww.frames.back().root.z > 1.0f);
    int above = 0;
    for (const Pose& p : ww.frames) {
        auto j = jointPositions(ww.skeleton, p);
        above += j[RightWrist].y > j[RightShoulder].y;
    }
    CHECK(above > ww.numFrames() / 3);
    // Typos and numbers: "wals foward four steps" walks about four steps forward.
    Motion t = fromPrompt("a person wals foward four steps");
    CHECK(t.frames.back().root.z == doctest::Approx(4 * 0.65f).epsilon(0.3));
}

TEST_CASE("every development prompt generates a plausible motion") {
    auto dir = sharedDataDir();
    if (!dir) {
        MESSAGE("../shared/data not present: real-prompt generation check skipped");
        return;
    }
    std::ifstream in(*dir / "prompts_dev.txt");
    REQUIRE(in);
    std::string line;
    int n = 0, bad = 0;
    while (std::getline(in, line) && n < 800) {
        if (n++ % 4) continue;  // every 4th prompt keeps the test quick (200 prompts)
        Motion m = fromPrompt(line, static_cast<uint32_t>(n));
        Plausibility p = checkPlausibility(m);
        bool ok = m.validate().isOk() && p.penetration < kMaxPenetration && p.footSlide < kMaxFootSlide;
        if (!ok) {
            ++bad;
            MESSAGE((line + " -> slide " + std::to_string(p.footSlide) + ", penetration " + std::to_string(p.penetration)));
        }
    }
    CHECK(bad == 0);
}
