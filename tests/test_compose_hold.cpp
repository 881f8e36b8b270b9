// Hold after a clip's end (issue 15): a base-lane clip ending under a continuing overlay keeps
// its last pose instead of popping to another one.
#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "core/motion/kinematics.h"
#include "core/timeline/composer.h"
#include "core/timeline/project_json.h"

using namespace mar;
using namespace mar::timeline;

namespace {

// Largest one-frame move of any joint (metres) over frames [a, b).
float largestStep(const Motion& m, int a, int b) {
    float best = 0;
    a = std::max(a, 1);
    b = std::min(b, m.numFrames());
    auto prev = jointPositions(m.skeleton, m.frames[a - 1]);
    for (int f = a; f < b; ++f) {
        auto cur = jointPositions(m.skeleton, m.frames[f]);
        for (size_t j = 0; j < cur.size(); ++j) best = std::max(best, glm::length(cur[j] - prev[j]));
        prev = cur;
    }
    return best;
}

Document sitUnderWave(Extend baseExtend) {
    Document d;
    LaneId body = addLane(d, "Body").id;
    LaneId arms = addLane(d, "Arms").id;
    addClip(d, body, 0.0, 4.0, "walk forward then sit down");
    addClip(d, arms, 1.0, 6.0, "wave with the right hand");
    d.clips[0].extend = baseExtend;
    return d;
}

}  // namespace

TEST_CASE("compose hold: the base lane holds its last pose under a continuing overlay") {
    Composer composer;
    const int end = static_cast<int>(4.0 * 30.0);
    Composition held = composer.compose(sitUnderWave(Extend::Auto));
    Composition none = composer.compose(sitUnderWave(Extend::None));
    REQUIRE(held.motion.numFrames() > end + 30);
    // The walk-and-sit's own largest one-frame move, inside the clip.
    const float own = largestStep(held.motion, 1, end - 2);
    const float atEndHeld = largestStep(held.motion, end - 2, end + 30);
    const float atEndNone = largestStep(none.motion, end - 2, end + 30);
    MESSAGE("largest one-frame joint move: clip's own " << own << " m, at its end held " << atEndHeld << " m, without hold " << atEndNone << " m");
    CHECK(atEndHeld < own);
    // Held: the pelvis stays where the sit ended (seated height), one second after the end.
    const float pelvisEnd = held.motion.frames[end - 1].root.y;
    CHECK(std::fabs(held.motion.frames[end + 30].root.y - pelvisEnd) < 0.05f);
    // The legs stay owned by the held clip after its end.
    CHECK(held.owner[end + 10][static_cast<int>(Part::LeftLeg)] == held.owner[end - 5][static_cast<int>(Part::LeftLeg)]);
}

TEST_CASE("compose hold: extend survives the project file; auto is not written") {
    Document d = sitUnderWave(Extend::HoldLast);
    d.clips[1].extend = Extend::None;
    auto text = projectToJson(d);
    auto back = projectFromJson(text);
    REQUIRE(back);
    CHECK(back->clips[0].extend == Extend::HoldLast);
    CHECK(back->clips[1].extend == Extend::None);
    Document a = sitUnderWave(Extend::Auto);
    CHECK(projectToJson(a).find("\"extend\"") == std::string::npos);
}
