// The timeline composer: TEACH within a lane, SINC/STMC across lanes, handovers, caching.
#include <doctest/doctest.h>

#include "core/compose/teach.h"
#include "core/metrics/metrics.h"
#include "core/rig/rig.h"
#include "core/timeline/composer.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::timeline;
using namespace mar::test;

namespace {
bool sameFrames(const Motion& a, const Motion& b) {
    if (a.numFrames() != b.numFrames()) return false;
    for (int f = 0; f < a.numFrames(); ++f)
        if (a.frames[f].root != b.frames[f].root || a.frames[f].rot != b.frames[f].rot) return false;
    return true;
}
float wristAboveShoulder(const Motion& m, int from, int to) {
    int n = 0, above = 0;
    for (int f = from; f < to && f < m.numFrames(); ++f, ++n) {
        auto j = jointPositions(m.skeleton, m.frames[f]);
        above += j[RightWrist].y > j[RightShoulder].y;
    }
    return n ? static_cast<float>(above) / n : 0.0f;
}
}  // namespace

TEST_CASE("degenerate documents compose to something valid") {
    Composer c;
    Document empty;
    Composition e = c.compose(empty);
    CHECK(e.motion.numFrames() >= 1);
    CHECK(e.motion.validate());
    Document bad;
    LaneId l = addLane(bad, "lane").id;
    ClipId k = addClip(bad, l, NAN, 2.0, "walk").id;
    (void)k;
    addClip(bad, l, 0.0, -1.0, "walk");
    addClip(bad, 999, 0.0, 1.0, "walk");  // unknown lane: ignored
    Composition r = c.compose(bad);
    CHECK(r.motion.validate());
    Document unknown;
    LaneId u = addLane(unknown, "lane").id;
    addClip(unknown, u, 0.0, 2.0, "xylophone quantum");
    Composition ur = c.compose(unknown);
    REQUIRE(ur.clips.size() == 1);
    CHECK(ur.clips[0].fallback);
}

TEST_CASE("TEACH within a lane: continuity, small transition distance, no acceleration spike") {
    Document d;
    LaneId l = addLane(d, "body").id;
    addClip(d, l, 0.0, 4.0, "walk forward");
    addClip(d, l, 4.0, 3.0, "turn left");
    addClip(d, l, 7.0, 3.0, "walk forward");
    Composer c;
    Composition r = c.compose(d);
    const Motion& m = r.motion;
    REQUIRE(m.numFrames() == 300);
    for (int b : {120, 210}) {
        float dist = compose::transitionDistance(m.skeleton, m.frames[b - 1], m.frames[b]);
        CHECK(dist < 0.02f);
    }
    Plausibility p = checkPlausibility(m);
    CHECK(p.footSlide < kMaxFootSlide);
    CHECK(p.penetration < kMaxPenetration);
    CHECK(p.maxJerk < kMaxJerk);
    // No acceleration spike at the boundaries: within +/-8 frames of each, the peak joint
    // acceleration stays under 150 m/s^2 (walking itself peaks ~100-130 at the knees; a pop of
    // 5 cm in one frame alone would show ~45,000).
    metrics::MetricsOptions mo;
    mo.boundaries = r.boundaries;
    mo.boundaries.erase(std::remove(mo.boundaries.begin(), mo.boundaries.end(), 0), mo.boundaries.end());
    auto mm = metrics::computeMetrics(m, mo);
    REQUIRE(mm);
    REQUIRE(mm->boundaries.size() == 2);
    for (const auto& b : mm->boundaries) {
        CAPTURE(b.frame);
        CHECK(b.accel.value < 150.0f);
        CHECK(b.transitionDistanceAfter < 0.05f);  // one frame of walking moves joints ~4.6 cm
    }
    // The second walk continues from where the turn left the body: it ends far from the origin,
    // heading about +90 degrees (to the left).
    CHECK(headingOf(m.frames.back().rot[0]) == doctest::Approx(deg2rad(90)).epsilon(0.25));
    CHECK(m.frames.back().root.x > 1.0f);
}

TEST_CASE("SINC across lanes: a wave over a walk takes the right arm, the walk keeps the legs") {
    Document d;
    LaneId a = addLane(d, "legs").id;
    LaneId b = addLane(d, "arms").id;
    ClipId walk = addClip(d, a, 0.0, 5.0, "walk forward").id;
    ClipId wave = addClip(d, b, 1.0, 3.0, "wave with the right hand").id;
    Composer c;
    Composition r = c.compose(d);
    const Motion& m = r.motion;
    CHECK(wristAboveShoulder(m, 45, 105) > 0.6f);   // waving inside the clip (after the fade in)
    CHECK(wristAboveShoulder(m, 130, 150) < 0.2f);  // arm back down after it
    CHECK(m.frames.back().root.z > 2.0f);           // the walk carried the body forward
    CHECK(r.owner[60][static_cast<int>(Part::RightArm)] == wave);
    CHECK(r.owner[60][static_cast<int>(Part::LeftLeg)] == walk);
    CHECK(r.owner[10][static_cast<int>(Part::RightArm)] == walk);
    bool reported = false;
    for (const auto& cf : r.conflicts)
        reported |= cf.loser == walk && cf.winner == wave && (cf.parts & partBit(Part::RightArm)) && cf.start == doctest::Approx(1.0);
    CHECK(reported);
    Plausibility p = checkPlausibility(m);
    CHECK(p.footSlide < kMaxFootSlide);
    CHECK(p.maxJerk < kMaxJerk);
}

TEST_CASE("three overlapping lanes and a nested clip: ownership follows the rules") {
    Document d;
    LaneId l1 = addLane(d, "1").id;
    LaneId l2 = addLane(d, "2").id;
    LaneId l3 = addLane(d, "3").id;
    ClipId walk = addClip(d, l1, 0.0, 6.0, "walk forward").id;
    ClipId wave = addClip(d, l2, 1.0, 4.0, "wave with the right hand").id;
    ClipId look = addClip(d, l3, 2.0, 1.5, "look left").id;   // nested inside the wave
    Composer c;
    Composition r = c.compose(d);
    auto own = [&](int f, Part p) { return r.owner[f][static_cast<int>(p)]; };
    CHECK(own(75, Part::Head) == look);
    CHECK(own(75, Part::RightArm) == wave);
    CHECK(own(75, Part::LeftLeg) == walk);
    CHECK(own(120, Part::Head) == walk);   // look over: the base gets the head back
    CHECK(own(160, Part::RightArm) == walk);
    CHECK(r.motion.validate());
}

TEST_CASE("gaps continue the last pose; muted and solo lanes; deterministic") {
    Document d;
    LaneId l = addLane(d, "1").id;
    addClip(d, l, 0.0, 2.0, "walk forward");
    addClip(d, l, 4.0, 2.0, "jump");
    Composer c;
    Composition r = c.compose(d);
    // In the gap (2-4 s) the body stands where the walk ended.
    vec3 a = r.motion.frames[70].root, b = r.motion.frames[110].root;
    CHECK(glm::length(vec2(a.x - b.x, a.z - b.z)) < 0.05f);
    Composer c2;
    Composition r2 = c2.compose(d);
    CHECK(maxJointDifference(r.motion, r2.motion) == 0.0f);
    d.lanes[0].mute = true;
    Composition muted = c.compose(d);
    CHECK(muted.clips.empty());
}

TEST_CASE("incremental: moving a clip regenerates nothing, editing one regenerates it and its lane successors") {
    Document d;
    LaneId l1 = addLane(d, "1").id;
    LaneId l2 = addLane(d, "2").id;
    addClip(d, l1, 0.0, 3.0, "walk forward");
    ClipId mid = addClip(d, l1, 3.0, 2.0, "turn right").id;
    addClip(d, l1, 5.0, 3.0, "walk forward");
    ClipId wave = addClip(d, l2, 1.0, 3.0, "wave").id;
    Composer c;
    Composition first = c.compose(d);
    CHECK(first.generated == 4);
    Composition again = c.compose(d);
    CHECK(again.generated == 0);
    d.clip(wave)->start = 2.0;  // a drag
    Composition moved = c.compose(d);
    CHECK(moved.generated == 0);
    d.clip(mid)->prompt = "turn left";
    Composition edited = c.compose(d);
    CHECK(edited.generated == 2);  // the turn and the walk after it
}

TEST_CASE("an unchanged document returns the last composition; any change, or other options, recomposes") {
    Document d;
    LaneId l1 = addLane(d, "1").id;
    LaneId l2 = addLane(d, "2").id;
    ClipId walk = addClip(d, l1, 0.0, 3.0, "walk forward").id;
    ClipId wave = addClip(d, l2, 0.5, 2.0, "wave").id;
    Composer c;
    Composition first = c.compose(d);
    Composition same = c.compose(d);
    CHECK(same.generated == 0);
    CHECK(sameFrames(same.motion, first.motion));
    CHECK(same.owner == first.owner);
    for (const ClipResult& r : same.clips) CHECK(r.cached);

    // A change the clip cache does not see (placement only) must still move the result.
    d.clip(wave)->start = 1.0;
    Composition moved = c.compose(d);
    CHECK(moved.generated == 0);
    CHECK(moved.owner != first.owner);
    Composer fresh;
    CHECK(sameFrames(moved.motion, fresh.compose(d).motion));

    // Lane flags, options and a mutation of a copy never serve a stale result.
    d.lane(l2)->mute = true;
    Composition muted = c.compose(d);
    CHECK(muted.clips.size() == 1);
    ComposeOptions noLock;
    noLock.footLock = false;
    CHECK(sameFrames(c.compose(d, noLock).motion, Composer().compose(d, noLock).motion));
    d.clip(walk)->seed = 7;
    CHECK(sameFrames(c.compose(d).motion, Composer().compose(d).motion));
}

TEST_CASE("the current version's edit chain is applied; switching versions changes the motion") {
    Document d;
    LaneId l = addLane(d, "1").id;
    ClipId wave = addClip(d, l, 0.0, 3.0, "wave with the right hand").id;
    Composer c;
    Composition a = c.compose(d);
    Clip* clip = d.clip(wave);
    Version v;
    v.id = d.newId();
    v.parent = clip->currentVersion;
    v.editText = "do it with the other hand";
    clip->versions.push_back(v);
    clip->currentVersion = v.id;
    Composition b = c.compose(d);
    auto raised = [](const Motion& m, int wrist, int shoulder) {
        int n = 0;
        for (const Pose& p : m.frames) {
            auto j = jointPositions(m.skeleton, p);
            n += j[wrist].y > j[shoulder].y;
        }
        return n;
    };
    CHECK(raised(a.motion, RightWrist, RightShoulder) > 30);
    CHECK(raised(b.motion, LeftWrist, LeftShoulder) > 30);
    CHECK(raised(b.motion, RightWrist, RightShoulder) < 5);
    // Back to the root version: the cached original comes back unchanged.
    clip->currentVersion = clip->versions.front().id;
    Composition back = c.compose(d);
    CHECK(back.generated == 0);
    CHECK(maxJointDifference(back.motion, a.motion) == 0.0f);
}

TEST_CASE("an edit that swaps sides moves the clip's parts: a left-hand wave over a walk waves the left hand") {
    Document d;
    LaneId l1 = addLane(d, "1").id, l2 = addLane(d, "2").id;
    addClip(d, l1, 0.0, 4.0, "walk forward");
    ClipId wave = addClip(d, l2, 0.5, 3.0, "wave with the right hand").id;
    Composer c;
    auto raised = [](const Motion& m, int wrist, int shoulder) {
        int n = 0;
        for (const Pose& p : m.frames) {
            auto j = jointPositions(m.skeleton, p);
            n += j[wrist].y > j[shoulder].y;
        }
        return n;
    };
    Composition a = c.compose(d);
    CHECK(raised(a.motion, RightWrist, RightShoulder) > 30);
    Clip* clip = d.clip(wave);
    Version v;
    v.id = d.newId();
    v.parent = clip->currentVersion;
    v.editText = "with the left hand";
    clip->versions.push_back(v);
    clip->currentVersion = v.id;
    Composition b = c.compose(d);
    CHECK(raised(b.motion, LeftWrist, LeftShoulder) > 30);
    CHECK(raised(b.motion, RightWrist, RightShoulder) < 5);
    const ClipResult* r = b.result(wave);
    REQUIRE(r);
    CHECK((r->parts & partBit(Part::LeftArm)) != 0);
    CHECK((r->parts & partBit(Part::RightArm)) == 0);
}

TEST_CASE("a punch's legs are optional: over a walk on another lane the walk keeps them; alone the punch steps") {
    Document d;
    LaneId a = addLane(d, "legs").id;
    LaneId b = addLane(d, "arms").id;
    ClipId walk = addClip(d, a, 0.0, 5.0, "walk forward").id;
    Clip& pc = addClip(d, b, 1.0, 2.0, "punch with the right hand");
    pc.model = "procedural";  // the procedural punch steps; a captured one is whatever was recorded
    ClipId punch = pc.id;
    Composer c;
    Composition r = c.compose(d);
    const Motion& m = r.motion;
    for (int f : {45, 60, 75}) {
        CHECK(r.owner[f][static_cast<int>(Part::LeftLeg)] == walk);
        CHECK(r.owner[f][static_cast<int>(Part::Root)] == walk);
        CHECK(r.owner[f][static_cast<int>(Part::RightArm)] == punch);
    }
    // The walk went on under the punch: the body kept travelling.
    CHECK(m.frames[80].root.z - m.frames[40].root.z > 0.8f);
    bool legsLost = false;
    for (const auto& cf : r.conflicts) legsLost |= cf.loser == punch && (cf.parts & kLegsAndRoot);
    CHECK_FALSE(legsLost);  // optional parts are not asked for, so no conflict is reported

    // The same punch alone: it owns the legs and staggers the feet.
    Document solo;
    LaneId l = addLane(solo, "body").id;
    Clip& sc = addClip(solo, l, 0.0, 2.0, "punch with the right hand");
    sc.model = "procedural";
    ClipId p = sc.id;
    Composition s = c.compose(solo);
    CHECK(s.owner[30][static_cast<int>(Part::LeftLeg)] == p);
    float stagger = 0.0f;
    for (const Pose& q : s.motion.frames) {
        auto j = jointPositions(s.motion.skeleton, q);
        stagger = std::max(stagger, std::fabs(j[LeftAnkle].z - j[RightAnkle].z));
    }
    CHECK(stagger > 0.2f);
}

TEST_CASE("a throw and a golf swing ride on a walk: its legs and root are optional; alone they own them") {
    for (const char* text : {"throw a ball", "swing a golf club"}) {
        CAPTURE(text);
        Document d;
        LaneId a = addLane(d, "legs").id;
        LaneId b = addLane(d, "arms").id;
        ClipId walk = addClip(d, a, 0.0, 6.0, "walk forward").id;
        Clip& tc = addClip(d, b, 1.0, 3.0, text);
        tc.model = "procedural";
        ClipId act = tc.id;
        Composer c;
        Composition r = c.compose(d);
        for (int f : {45, 75, 100}) {
            CHECK(r.owner[f][static_cast<int>(Part::RightLeg)] == walk);
            CHECK(r.owner[f][static_cast<int>(Part::Root)] == walk);
            CHECK(r.owner[f][static_cast<int>(Part::RightArm)] == act);
        }
        CHECK(r.motion.frames[110].root.z - r.motion.frames[40].root.z > 1.5f);  // still walking under it
        bool legsLost = false;
        for (const auto& cf : r.conflicts) legsLost |= cf.loser == act && (cf.parts & kLegsAndRoot);
        CHECK_FALSE(legsLost);

        Document solo;
        Clip& sc = addClip(solo, addLane(solo, "body").id, 0.0, 3.0, text);
        sc.model = "procedural";
        ClipId own = sc.id;
        Composition s = c.compose(solo);
        CHECK(s.owner[45][static_cast<int>(Part::LeftLeg)] == own);
        CHECK(s.owner[45][static_cast<int>(Part::Root)] == own);
    }
}

TEST_CASE("stairs down inside a timeline: the ground clamp keeps the clip's own treads") {
    Document d;
    LaneId l = addLane(d, "body").id;
    addClip(d, l, 0.0, 2.0, "walk forward");
    addClip(d, l, 2.0, 5.0, "go down the stairs");
    Composer c;
    Composition r = c.compose(d);
    const Motion& m = r.motion;
    REQUIRE(m.numFrames() > 200);
    float start = m.frames[30].root.y, end = m.frames[200].root.y;
    CHECK(start - end > 0.4f);  // was lifted back to the floor: the body stayed at walking height
    // The same clip alone, without the clamp: the clamp changes nothing on its treads.
    Document solo;
    LaneId s = addLane(solo, "body").id;
    addClip(solo, s, 0.0, 5.0, "go down the stairs");
    ComposeOptions noClamp;
    noClamp.groundClamp = false;
    Composer c2;
    Composition a = c2.compose(solo), b = Composer().compose(solo, noClamp);
    REQUIRE(a.motion.numFrames() == b.motion.numFrames());
    float worst = 0.0f;
    for (int f = 0; f < a.motion.numFrames(); ++f) worst = std::max(worst, std::fabs(a.motion.frames[f].root.y - b.motion.frames[f].root.y));
    CHECK(worst < 0.02f);
    CHECK(a.motion.frames.back().root.y < a.motion.frames.front().root.y - 0.4f);
}

// Stairs down on a lane, then a walk: the walk (the mocap model under auto when the library is
// found, else the procedural one) carries on along the lower floor instead of climbing back to the
// upper one in its first second.
TEST_CASE("a walk after stairs down inside a timeline stays on the lower floor") {
    Document d;
    LaneId l = addLane(d, "body").id;
    addClip(d, l, 0.0, 5.0, "walk down the stairs");
    addClip(d, l, 5.0, 8.0, "walk forward");
    Composer c;
    Composition r = c.compose(d);
    const Motion& m = r.motion;
    REQUIRE(m.numFrames() >= 240);
    float floorY = 0.0f;  // the lower floor: the lowest sole of the whole timeline
    for (const Pose& p : m.frames) floorY = std::min(floorY, rig::lowestSole(m.skeleton, p));
    REQUIRE(floorY < -0.4f);
    float high = -1e9f, lowest = 1e9f;
    for (int f = 160; f < m.numFrames(); ++f) {
        high = std::max(high, m.frames[f].root.y);
        lowest = std::min(lowest, rig::lowestSole(m.skeleton, m.frames[f]));
    }
    CHECK(high - floorY < 1.0f);     // walking height over the lower floor (0.94 m over the upper was the bug)
    CHECK(lowest < floorY + 0.03f);  // the feet stay on that floor
    const vec3 travel = m.frames.back().root - m.frames[160].root;
    CHECK(std::hypot(travel.x, travel.z) > 1.0f);  // and it walks
}
