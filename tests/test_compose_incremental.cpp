// Incremental composition: after any sequence of edits, drags, mutes, deletes and additions the
// kept-state composer gives exactly what a fresh one gives (bit for bit), and the finishing
// stages recomputed over a span equal the whole-motion stages.
#include <doctest/doctest.h>

#include <cstring>
#include <random>

#include "core/compose/finish.h"
#include "core/synth/synth.h"
#include "core/timeline/composer.h"

using namespace mar;
using namespace mar::timeline;

namespace {

bool samePoses(const std::vector<Pose>& a, const std::vector<Pose>& b) {
    if (a.size() != b.size()) return false;
    for (size_t f = 0; f < a.size(); ++f)
        if (std::memcmp(&a[f], &b[f], sizeof(Pose)) != 0) return false;
    return true;
}

bool sameMotion(const Motion& a, const Motion& b) { return samePoses(a.frames, b.frames) && a.contacts == b.contacts; }

std::vector<Pose> walkFrames(float seconds, uint32_t seed) {
    synth::SynthRequest r;
    r.spec.action = "walk";
    r.duration = seconds;
    r.seed = seed;
    auto out = synth::synthesize(r);
    REQUIRE(out);
    return out->motion.frames;
}

}  // namespace

TEST_CASE("incremental finish: any changed span, near mask or length gives the whole-motion result") {
    std::mt19937 rng(5);
    std::vector<Pose> frames = walkFrames(8.0f, 1);
    const std::vector<Pose> other = walkFrames(8.0f, 2);
    std::vector<uint8_t> near(frames.size(), 0);
    for (size_t f = 60; f < 120; ++f) near[f] = 1;
    compose::IncrementalFinish inc;
    const compose::FinishOptions opt;
    CHECK(sameMotion(inc.run(frames, near, opt), compose::finishMotion(frames, near, opt)));
    for (int step = 0; step < 40; ++step) {
        int n = static_cast<int>(frames.size());
        int kind = static_cast<int>(rng() % 5);
        int a = static_cast<int>(rng() % n), len = 1 + static_cast<int>(rng() % 40);
        if (kind == 0 || kind == 1) {  // another motion over a span (a regenerated clip)
            for (int f = a; f < std::min(n, a + len); ++f) frames[f] = other[f % other.size()];
        } else if (kind == 2) {  // a placement change: the span shifted sideways
            for (int f = a; f < std::min(n, a + len); ++f) frames[f].root.x += 0.05f;
        } else if (kind == 3) {  // the near mask moves
            for (int f = a; f < std::min(n, a + len); ++f) near[f] = !near[f];
        } else {  // the timeline grows or shrinks
            int m = std::clamp(n + static_cast<int>(rng() % 61) - 30, 10, 400);
            frames.resize(m, frames.back());
            near.resize(m, 0);
        }
        if (step == 20) {
            compose::FinishOptions noLock;
            noLock.footLock = false;
            CHECK(sameMotion(inc.run(frames, near, noLock), compose::finishMotion(frames, near, noLock)));
        }
        const Motion& got = inc.run(frames, near, opt);
        CHECK_MESSAGE(sameMotion(got, compose::finishMotion(frames, near, opt)), "step ", step, " kind ", kind);
        CHECK(inc.lastRecomputed() <= static_cast<int>(frames.size()));
    }
    // Nothing changed: nothing is locked again.
    (void)inc.run(frames, near, opt);
    CHECK(inc.lastRecomputed() == 0);
}

TEST_CASE("incremental composer: random edits, drags, mutes and deletes equal a fresh composition every step") {
    static const char* body[] = {"walk forward", "turn left", "jump", "walk backwards", "squat", "stand up"};
    static const char* upper[] = {"wave with the right hand", "clap", "look left", "raise the left arm", "nod"};
    Document d;
    LaneId l1 = addLane(d, "body").id;
    LaneId l2 = addLane(d, "upper").id;
    LaneId l3 = addLane(d, "head").id;
    for (int k = 0; k < 4; ++k) addClip(d, l1, 2.0 * k, 2.0, body[k]).seed = static_cast<uint32_t>(k + 1);
    addClip(d, l2, 0.5, 1.5, upper[0]);
    addClip(d, l2, 4.0, 2.0, upper[1]);
    addClip(d, l3, 2.5, 2.0, upper[2]);
    std::mt19937 rng(3);
    auto pick = [&]() -> Clip& { return d.clips[rng() % d.clips.size()]; };
    Composer warm;
    (void)warm.compose(d);
    int changedFrames = 0;
    for (int step = 0; step < 24; ++step) {
        int kind = static_cast<int>(rng() % 8);
        if (d.clips.size() < 3) kind = 6;
        Clip& c = pick();
        switch (kind) {
            case 0: c.seed = 100 + static_cast<uint32_t>(step); break;                        // regenerate
            case 1: c.start = std::max(0.0, c.start + (rng() % 2 ? 0.3 : -0.4)); break;        // drag
            case 2: c.duration = std::max(0.5, c.duration + (rng() % 2 ? 0.5 : -0.5)); break;  // trim
            case 3: c.mute = !c.mute; break;
            case 4: d.lane(c.lane)->mute = !d.lane(c.lane)->mute; break;
            case 5: d.clips.erase(d.clips.begin() + static_cast<long>(rng() % d.clips.size())); break;
            case 6: {
                LaneId lane = rng() % 2 ? l2 : l3;
                addClip(d, lane, 0.5 * static_cast<double>(rng() % 14), 1.5, upper[rng() % 5]);
                break;
            }
            default: c.prompt = c.lane == l1 ? body[rng() % 6] : upper[rng() % 5]; break;  // a new prompt
        }
        Composition inc = warm.compose(d);
        Composition fresh = Composer().compose(d);
        CHECK_MESSAGE(sameMotion(inc.motion, fresh.motion), "step ", step, " kind ", kind);
        CHECK(inc.owner == fresh.owner);
        CHECK(inc.boundaries == fresh.boundaries);
        REQUIRE(inc.clips.size() == fresh.clips.size());
        for (size_t i = 0; i < inc.clips.size(); ++i) {
            CHECK(inc.clips[i].clip == fresh.clips[i].clip);
            CHECK(inc.clips[i].parts == fresh.clips[i].parts);
            CHECK(inc.clips[i].firstFrame == fresh.clips[i].firstFrame);
        }
        changedFrames += inc.motion.numFrames();
    }
    CHECK(changedFrames > 0);
}

// Five body clips (walks and turns, 3 s each) and, on a second lane, a clap at 1 s and a wave at
// 11 s; returns the wave.
static ClipId walksWithOverlays(Document& d) {
    LaneId l1 = addLane(d, "body").id;
    LaneId l2 = addLane(d, "upper").id;
    for (int k = 0; k < 5; ++k) addClip(d, l1, 3.0 * k, 3.0, k % 2 ? "turn left" : "walk forward");
    addClip(d, l2, 1.0, 2.0, "clap");
    return addClip(d, l2, 11.0, 2.0, "wave with the right hand").id;
}

TEST_CASE("incremental composer: dragging or editing an overlay near the end recomposes only from there") {
    Document d;
    const ClipId wave = walksWithOverlays(d);
    Composer c;
    Composition first = c.compose(d);
    const int n = first.motion.numFrames();
    CHECK(first.rawFrom == 0);
    CHECK(first.relocked == n);
    d.clip(wave)->start = 11.5;  // a drag
    Composition moved = c.compose(d);
    CHECK(moved.generated == 0);
    CHECK(moved.rawFrom >= 11 * 30 - 1);
    CHECK(moved.relocked < n / 2);
    CHECK(sameMotion(moved.motion, Composer().compose(d).motion));
    d.clip(wave)->seed = 9;  // an edit: only the wave regenerates
    Composition edited = c.compose(d);
    CHECK(edited.generated == 1);
    CHECK(edited.rawFrom >= 11 * 30);
    CHECK(edited.relocked < n / 2);
    CHECK(sameMotion(edited.motion, Composer().compose(d).motion));
}

TEST_CASE("incremental finish: a cold run on a long motion equals the whole-motion stages, under every option") {
    // Walks with a jump between them (both feet off the ground), and a plain walk.
    std::vector<Pose> frames = walkFrames(6.0f, 3);
    synth::SynthRequest r;
    r.spec.action = "jump";
    r.duration = 2.0f;
    r.seed = 4;
    auto jump = synth::synthesize(r);
    REQUIRE(jump);
    frames.insert(frames.end(), jump->motion.frames.begin(), jump->motion.frames.end());
    const std::vector<Pose> walk = walkFrames(7.0f, 5);
    frames.insert(frames.end(), walk.begin(), walk.end());
    for (const std::vector<Pose>* fr : std::vector<const std::vector<Pose>*>{&frames, &walk}) {
        std::vector<uint8_t> near(fr->size(), 0);
        for (size_t f = 0; f < fr->size(); ++f) near[f] = (f / 50) % 2;
        for (int o = 0; o < 4; ++o) {
            compose::FinishOptions opt;
            opt.footLock = o & 1;
            opt.groundClamp = o & 2;
            compose::IncrementalFinish inc;
            CHECK_MESSAGE(sameMotion(inc.run(*fr, near, opt), compose::finishMotion(*fr, near, opt)), "options ", o, " frames ", fr->size());
        }
    }
}

TEST_CASE("incremental composer: a changed blend or transition reruns the handovers from its window on, as a fresh composition") {
    Document d;
    const ClipId wave = walksWithOverlays(d);
    ClipId last = d.clips[4].id;
    Composer c;
    Composition first = c.compose(d);
    const int n = first.motion.numFrames();
    CHECK(first.handoverFrom == 0);
    // The wave's blend overlap: no raw frame changes, only the handovers around the wave.
    d.clip(wave)->blendOverlap = 1.2;
    Composition blended = c.compose(d);
    CHECK(blended.rawFrom == n);
    CHECK(blended.handoverFrom >= 11 * 30 - 90);  // a crossfade is at most 90 frames a side
    CHECK(blended.handoverFrom < 11 * 30);
    CHECK(sameMotion(blended.motion, Composer().compose(d).motion));
    // The last body clip's transition in.
    d.clip(last)->transitionIn = 0.5;
    Composition slower = c.compose(d);
    CHECK(slower.handoverFrom >= 11 * 30 - 90);
    CHECK(sameMotion(slower.motion, Composer().compose(d).motion));
    // An edit early on: the handovers rerun from before it.
    d.clips[1].seed = 77;
    Composition early = c.compose(d);
    CHECK(early.handoverFrom <= 3 * 30);
    CHECK(sameMotion(early.motion, Composer().compose(d).motion));
    CHECK(early.owner == Composer().compose(d).owner);
}
