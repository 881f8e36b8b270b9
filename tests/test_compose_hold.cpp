// Hold after a clip's end and before its start (issue 15): a base-lane clip ending under a
// continuing overlay keeps its last pose, a clip joining under motion on another lane holds its
// first pose before it starts, instead of popping to or from another pose.
#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "core/timeline/commands.h"
#include "core/timeline/composer.h"
#include "core/timeline/project_json.h"
#include "support.h"

using namespace mar;
using namespace mar::timeline;

namespace {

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
    const float own = test::largestJointStep(held.motion, 1, end - 2);
    const float atEndHeld = test::largestJointStep(held.motion, end - 2, end + 30);
    const float atEndNone = test::largestJointStep(none.motion, end - 2, end + 30);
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

namespace {

// A sit (or both arms raised) on the second lane, then, after a gap where nothing plays, a walk
// on the first lane: the walk is its lane's first clip and another lane moved before it.
Document walkAfter(const char* first, ExtendBefore walkBefore) {
    Document d;
    LaneId body = addLane(d, "Body").id;
    LaneId arms = addLane(d, "Arms").id;
    addClip(d, arms, 0.0, 2.0, first);
    addClip(d, body, 2.5, 3.5, "walk forward");
    d.clips[1].extendBefore = walkBefore;
    return d;
}

}  // namespace

TEST_CASE("compose hold first: a lane's first clip starting after other motion holds its first pose before it") {
    const int start = static_cast<int>(2.5 * 30.0), end = static_cast<int>(6.0 * 30.0);
    const int root = static_cast<int>(Part::Root), leg = static_cast<int>(Part::LeftLeg);
    for (const char* first : {"sit down", "raise both arms"}) {
        Composer composer;
        Composition held = composer.compose(walkAfter(first, ExtendBefore::Auto));
        Composition forced = composer.compose(walkAfter(first, ExtendBefore::HoldFirst));
        Composition none = composer.compose(walkAfter(first, ExtendBefore::None));
        REQUIRE(held.motion.numFrames() >= end);
        const ClipId walk = walkAfter(first, ExtendBefore::Auto).clips[1].id;
        // Auto is hold here: the walk's first pose fills the gap where nothing plays.
        CHECK(held.owner[start - 10][leg] == walk);
        CHECK(held.owner[start - 10][root] == walk);
        CHECK(held.owner[30][leg] != walk);  // the first clip keeps what it plays
        REQUIRE(forced.motion.numFrames() == held.motion.numFrames());
        for (int f = 0; f < held.motion.numFrames(); ++f) CHECK(glm::length(forced.motion.frames[f].root - held.motion.frames[f].root) < 1e-6f);
        // None keeps the old behaviour: nothing owns the gap.
        CHECK(none.owner[start - 10][leg] == kNoId);
        CHECK(none.owner[start + 5][leg] == walk);
        // The walk's own largest one-frame move, inside it, against the moves from the first
        // clip's end through the walk's start.
        const float own = test::largestJointStep(held.motion, start + 15, end - 2);
        const float atStartHeld = test::largestJointStep(held.motion, 55, start + 15);
        const float atStartNone = test::largestJointStep(none.motion, 55, start + 15);
        MESSAGE(std::string(first) << ": largest one-frame joint move: walk's own " << own << " m, at its start held " << atStartHeld
                      << " m, without hold " << atStartNone << " m");
        CHECK(atStartHeld < own);
        // Held: the body stands in the walk's first pose at its start (no pop when it begins).
        CHECK(test::largestJointStep(held.motion, start - 3, start + 3) < 0.5f * own);
    }
}

TEST_CASE("compose hold first: explicit hold after a gap on the lane; auto holds only a lane's first clip") {
    Document d = walkAfter("sit down", ExtendBefore::Auto);
    // A second clip on the walk's lane after a gap: auto does not hold it (not the lane's first).
    addClip(d, d.lanes[0].id, 7.0, 1.0, "jump");
    d.clips[1].extend = Extend::None;
    Composer composer;
    const ClipId jump = d.clips[2].id;
    const int gap = static_cast<int>(6.5 * 30), inWalk = static_cast<int>(5.5 * 30), leg = static_cast<int>(Part::LeftLeg);
    Composition autoC = composer.compose(d);
    CHECK(autoC.owner[gap][leg] == kNoId);
    d.clips[2].extendBefore = ExtendBefore::HoldFirst;
    Composition held = composer.compose(d);
    // From where the lane falls quiet (the walk's end, 6 s) to the jump's start.
    CHECK(held.owner[gap][leg] == jump);
    CHECK(held.owner[inWalk][leg] == d.clips[1].id);
}

TEST_CASE("compose hold first: the setting survives the project file; auto is not written; undo") {
    Document d = walkAfter("sit down", ExtendBefore::HoldFirst);
    d.clips[0].extendBefore = ExtendBefore::None;
    auto back = projectFromJson(projectToJson(d));
    REQUIRE(back);
    CHECK(back->clips[1].extendBefore == ExtendBefore::HoldFirst);
    CHECK(back->clips[0].extendBefore == ExtendBefore::None);
    CHECK(projectToJson(walkAfter("sit down", ExtendBefore::Auto)).find("\"extend_before\"") == std::string::npos);
    // An unknown mode is refused with the field's path.
    std::string text = projectToJson(d);
    const auto at = text.find("\"hold\"");
    REQUIRE(at != std::string::npos);
    text.replace(at, 6, "\"always\"");
    CHECK_FALSE(projectFromJson(text));
    History hist(d);
    const ClipId c = d.clips[0].id;
    REQUIRE(hist.execute(setClipExtendBefore(c, ExtendBefore::HoldFirst)));
    CHECK(d.clip(c)->extendBefore == ExtendBefore::HoldFirst);
    hist.undo();
    CHECK(d.clip(c)->extendBefore == ExtendBefore::None);
}
