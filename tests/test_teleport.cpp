// No teleports in composed timelines (issue 16): whatever the lanes, clips and overlaps, no
// joint moves faster than a person can between two frames.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/motion/kinematics.h"
#include "core/plan/catalog.h"
#include "core/text/prompt_parser.h"
#include "core/timeline/composer.h"

using namespace mar;
using namespace mar::timeline;

namespace {

// Faster than any joint of a person moves against their own pelvis (a boxer's fist peaks
// ~10 m/s); a teleport shows 60+. Measured against the pelvis, so that a golf swing's hands
// over a run on another lane (each real) do not add up to a false teleport.
constexpr float kMaxJointSpeed = 15.0f;  // m/s
// The pelvis itself: faster than a sprint, far above any clip here (runs ~2.5-4 m/s, a jump's
// take-off ~3 m/s), far below a jump of the body between frames (0.3 m in a frame is 9 m/s).
constexpr float kMaxRootSpeed = 8.0f;  // m/s

struct Peak {
    float joint = 0, root = 0;  // m/s: a joint against the pelvis; the pelvis in the world
    int frame = -1, joint_index = -1, rootFrame = -1;
};

Peak peakSpeed(const Motion& m) {
    Peak p;
    if (m.numFrames() < 2) return p;
    auto prev = jointPositions(m.skeleton, m.frames[0]);
    for (int f = 1; f < m.numFrames(); ++f) {
        auto cur = jointPositions(m.skeleton, m.frames[f]);
        const vec3 pelvisStep = cur[Pelvis] - prev[Pelvis];
        for (size_t j = 0; j < cur.size(); ++j) {
            float v = glm::length(cur[j] - prev[j] - pelvisStep) * m.fps;
            if (v > p.joint) {
                p.joint = v;
                p.frame = f;
                p.joint_index = static_cast<int>(j);
            }
        }
        if (glm::length(pelvisStep) * m.fps > p.root) {
            p.root = glm::length(pelvisStep) * m.fps;
            p.rootFrame = f;
        }
        prev = cur;
    }
    return p;
}

struct Prompt {
    std::string text;
    double natural = 2.0;  // seconds: the catalog's durations of its steps
};

// Natural length of a prompt: its steps' catalog durations (simultaneous actions: the longest).
double naturalDuration(const std::string& prompt) {
    double total = 0;
    for (const auto& step : parsePrompt(prompt).steps) {
        double longest = 0;
        for (const auto& a : step)
            if (const ActionInfo* info = actionCatalog().find(a.action)) longest = std::max(longest, double(info->duration));
        total += longest;
    }
    return total > 0 ? total : 2.0;
}

constexpr double kMinStretch = 0.75, kMaxStretch = 1.5;  // clip length / natural length

// Prompts: every catalog action by its id, plus short prompts with directions and sides (the
// moving ones are what carries the body away from the other lanes' anchors). A few actions
// are fast by themselves (a throw's hand, a golf swing): those the generator makes faster than
// the limit even alone, at the lengths used here, cannot tell a composer teleport from the
// action, so they are left out (and counted); the composer is what this test is about.
std::vector<Prompt> prompts(Composer& composer, int& leftOut) {
    std::vector<std::string> texts;
    for (const auto& a : actionCatalog().actions()) {
        std::string s = a.id;
        std::replace(s.begin(), s.end(), '_', ' ');
        texts.push_back(s);
    }
    for (const char* s : {"walk backwards", "run forward", "jog in a circle", "side step to the left", "walk forward fast",
                          "wave with the right hand", "raise the left arm", "turn left", "look right", "crawl forward",
                          "skip backwards", "walk forward then turn right"})
        texts.push_back(s);
    std::vector<Prompt> out;
    leftOut = 0;
    for (const auto& t : texts) {
        Prompt p{t, naturalDuration(t)};
        float alone = 0;
        for (double k : {kMinStretch, kMaxStretch}) {
            Document d;
            addClip(d, addLane(d, "solo").id, 0.0, k * p.natural, t);
            alone = std::max(alone, peakSpeed(composer.compose(d).motion).joint);
        }
        if (alone < kMaxJointSpeed * 0.85f) out.push_back(p);
        else ++leftOut;
    }
    return out;
}

}  // namespace

TEST_CASE("regression: a walk backwards on the legs ending before the arm lanes end does not teleport") {
    Document d;
    LaneId l1 = addLane(d, "legs").id;
    LaneId l2 = addLane(d, "right arm").id;
    LaneId l3 = addLane(d, "left arm").id;
    addClip(d, l1, 0.0, 3.0, "walk backwards");
    addClip(d, l2, 0.0, 4.0, "wave with the right hand");
    addClip(d, l3, 0.0, 4.0, "raise the left arm");
    Composer c;
    Composition r = c.compose(d);
    const Motion& m = r.motion;
    REQUIRE(m.numFrames() == 120);
    Peak p = peakSpeed(m);
    CAPTURE(p.frame);
    CAPTURE(p.joint_index);
    CHECK(p.joint < kMaxJointSpeed);
    CHECK(p.root < 3.0f);  // walking backwards, then standing
    // The body stays where the walk took it: it does not jump back (or on) once the walk ends.
    vec3 endOfWalk = m.frames[89].root, last = m.frames.back().root;
    CHECK(glm::length(vec2(endOfWalk.x - last.x, endOfWalk.z - last.z)) < 0.3f);
    // ... and it did walk backwards (about a metre or more in 3 s).
    CHECK(glm::length(vec2(endOfWalk.x - m.frames[0].root.x, endOfWalk.z - m.frames[0].root.z)) > 0.8f);
}

// The lane's next clip (the wave) continues from the stairs' top while a gap with no owner holds
// the body lower: the fade out of the gap used the new owner on both sides and did nothing, so
// the pelvis jumped 0.5 m in one frame (found once the pelvis got its own bound).
TEST_CASE("regression: a gap with no owner fades into the next clip instead of jumping to it") {
    struct C { int lane; double start, end; const char* text; uint32_t seed; double speed, blend, tr; };
    const C clips[] = {{0, 0.55, 3.70, "push up", 1330103397u, 1.0, 0.5, 0.27},
                       {0, 3.70, 5.77, "bend", 2109035144u, 1.0, 0.5, 0.27},
                       {1, 0.05, 3.76, "wipe", 1605657272u, 1.0, 0.5, 0.27},
                       {1, 3.76, 6.18, "spin", 4218618620u, 1.08, 0.5, 0.07},
                       {2, 0.96, 5.96, "climb stairs", 929417012u, 1.06, 0.5, 0.27},
                       {2, 6.29, 10.70, "wave with the right hand", 4023452192u, 1.0, 0.5, 0.27}};
    Document d;
    LaneId lanes[3] = {addLane(d, "a").id, addLane(d, "b").id, addLane(d, "c").id};
    for (const C& c : clips) {
        Clip& k = addClip(d, lanes[c.lane], c.start, c.end - c.start, c.text);
        k.seed = c.seed;
        k.speed = c.speed;
        k.blendOverlap = c.blend;
        k.transitionIn = c.tr;
    }
    Composer composer;
    Composition r = composer.compose(d);
    Peak p = peakSpeed(r.motion);
    CAPTURE(p.frame);
    CAPTURE(p.rootFrame);
    CHECK(p.root < kMaxRootSpeed);
    CHECK(p.joint < kMaxJointSpeed);
}

TEST_CASE("no joint moves faster than a person can in generated multi-lane timelines") {
#if defined(__SANITIZE_ADDRESS__)
    const int kTimelines = 30;  // the sanitizer build is ~10x slower
#else
    const int kTimelines = 200;
#endif
    Composer composer;
    int leftOut = 0;
    const auto pool = prompts(composer, leftOut);
    MESSAGE(pool.size() << " prompts, " << leftOut << " left out as too fast alone");
    REQUIRE(pool.size() > 60);
    std::mt19937 rng(16);
    auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
    int worstCase = -1, allowed = 0;
    float worst = 0, worstRoot = 0;
    for (int t = 0; t < kTimelines; ++t) {
        Document d;
        int lanes = 1 + pick(4);
        std::string desc;
        for (int li = 0; li < lanes; ++li) {
            LaneId lane = addLane(d, "lane " + std::to_string(li)).id;
            double at = uni(0.0, 1.5);
            int clips = 1 + pick(2);
            for (int k = 0; k < clips; ++k) {
                const Prompt& pr = pool[pick(static_cast<int>(pool.size()))];
                double dur = std::min(pr.natural * uni(kMinStretch, kMaxStretch), 5.0);
                Clip& c = addClip(d, lane, at, dur, pr.text);
                c.seed = static_cast<uint32_t>(rng());
                if (pick(4) == 0) c.speed = uni(0.8, 1.1);
                if (pick(4) == 0) c.blendOverlap = uni(0.0, 1.5);
                if (pick(4) == 0) c.transitionIn = uni(0.0, std::min(0.6, dur));
                char buf[256];
                std::snprintf(buf, sizeof buf, " [lane %d %.2f-%.2f \"%s\" seed %u x%.2f blend %.2f tr %.2f]", li, c.start,
                              c.end(), c.prompt.c_str(), c.seed, c.speed, c.blendOverlap, c.transitionIn);
                desc += buf;
                at += dur + (pick(3) == 0 ? uni(0.0, 1.0) : 0.0);  // back to back or after a gap
            }
        }
        // A clip that is faster than the limit by itself (some seeds of a cartwheel) is the
        // generator's doing: the timeline may then be as fast as its fastest clip alone, no faster.
        float limit = kMaxJointSpeed;
        for (const Clip& c : d.clips) {
            Document solo;
            Clip& s = addClip(solo, addLane(solo, "solo").id, 0.0, c.duration, c.prompt);
            s.seed = c.seed;
            s.speed = c.speed;
            float alone = peakSpeed(composer.compose(solo).motion).joint;
            if (alone * 1.05f > limit) limit = alone * 1.05f;
        }
        allowed += limit > kMaxJointSpeed;
        Composition r = composer.compose(d);
        Peak p = peakSpeed(r.motion);
        CAPTURE(t);
        CAPTURE(desc);
        CAPTURE(p.frame);
        CAPTURE(p.joint_index);
        CHECK(p.joint < limit);
        CHECK(p.root < kMaxRootSpeed);
        worstRoot = std::max(worstRoot, p.root);
        if (p.joint > worst) {
            worst = p.joint;
            worstCase = t;
        }
        composer.clearCache();  // each timeline is new; keep the cache from growing
    }
    MESSAGE("worst peak joint speed " << worst << " m/s in timeline " << worstCase << "; " << allowed
                                        << " timelines with a clip faster than the limit alone; worst pelvis speed "
                                        << worstRoot << " m/s");
    CHECK(allowed < kTimelines / 10);  // the allowance stays an exception
}
