// Semantic predicates: what any correct motion for a text must do, checked on the motion alone
// (issue 13). A motion is reduced once to `SemanticFeatures` (figures in the body's START frame:
// heading and ground position of frame 0); a predicate compares one figure with a bound.
//
// Predicate text: `MEASURE OP VALUE` (OP one of >= <= == > <), `hand L|R|both`, several joined
// by ';'. Edit predicates compare the edited motion with its source: `d.MEASURE` is
// edited - source, `r.MEASURE` is edited / source. Measures (metres, degrees, counts):
//   fwd back left right   net displacement along that axis of the start frame, m
//   net path              net horizontal distance start -> end / length of the pelvis path, m
//   turn aturn            unwrapped heading change (+ = to the left) / its absolute value, deg
//   flights               flight phases: both soles off the floor (> kFlightSole) for >= 0.1 s
//                         while the pelvis is above its standing height (a run's short float is not a jump)
//   low                   lowest pelvis height / standing pelvis height (ratio)
//   crouched              share of frames with the pelvis below 0.8 of standing height
//   dips                  pelvis dips below 0.85 of standing height, separated by rises
//   wrist:S-REF           highest (wrist S - REF) over frames, S = L|R|both (both: the lower wrist),
//                         REF = head|shoulder|pelvis, m
//   cycles:S              lateral oscillations of wrist S (body frame), peaks >= 4 cm apart
//   lift:S                highest sole of foot S while the other foot is planted, m
//   foot:S                highest (ankle S - pelvis) over frames, m (a kick to pelvis height ~ -0.1)
//   tilt                  largest trunk tilt (pelvis -> neck against the vertical) beyond frame 0's, deg
//   speed                 fastest horizontal speed over one second (cruise), m/s
//   footspeed             fastest foot joint (3-frame smoothed), m/s
//   tempo                 mean local angular speed of all joints, deg/s
//   duration              s
//   lowm                  lowest pelvis height above the floor, m
//   h1.M / h2.M           measure M of the first / second half of the clip on its own
// `hand S`: wrist S travels (body frame, from its frame-0 place) at least kHandMoves m and the
// other at most half as far, or the other only takes up a place and holds it (a boxer's guard,
// a hand on the hip: it moves at most half as far while it is there) (`both`: each at least
// kHandMoves and within a factor 2.5).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/motion/motion.h"
#include "core/util/result.h"

namespace mar::metrics {

constexpr float kFlightSole = 0.05f;   // m above the local floor for both soles = airborne
constexpr float kHandMoves = 0.25f;    // m of wrist travel in the body frame = the hand moves

struct SemanticFeatures {
    float duration = 0, standHeight = 1;
    float fwd = 0, left = 0, net = 0, path = 0, turn = 0;
    int flights = 0, dips = 0;
    float low = 1, crouched = 0, tilt = 0, speed = 0, footSpeed = 0, tempo = 0;
    // [0] left, [1] right
    std::array<float, 2> wristHead{}, wristShoulder{}, wristPelvis{}, handTravel{}, lift{}, foot{};
    // Wrist travel (body frame) from the place it holds longest, over the stretch from its first to
    // its last visit there: ~0 for a hand that goes to a guard and stays (handTravel without one).
    std::array<float, 2> handHeldTravel{};
    std::array<int, 2> cycles{};
    float bothWristsHead = 0, bothWristsShoulder = 0, bothWristsPelvis = 0;
    float lowMetres = 1;                 // lowest pelvis height above the floor, m
    // The first and second half of the clip measured on their own (each in its own start frame).
    std::vector<SemanticFeatures> halves;
};

SemanticFeatures semanticFeatures(const Motion& m);

struct Predicate {
    std::string text;                  // as written
    std::string measure;               // "fwd", "wrist:R-head", "hand", ...
    char relation = 0;                 // 0 absolute, 'd' difference, 'r' ratio
    std::string op;                    // ">=", "<=", "==", ">", "<" ("" for hand)
    float value = 0;
    std::string arg;                   // hand: "L", "R", "both"
};

// One predicate, or several separated by ';'. Errors name the bad predicate.
Result<std::vector<Predicate>> parsePredicates(const std::string& text);

struct PredicateOutcome {
    bool pass = false;
    float measured = 0;                // the figure compared (hand: the moving hand's travel)
    std::string detail;                // "fwd 0.12 >= 1.00"
};

// `source` is needed for d./r. predicates (they fail without one).
PredicateOutcome evaluatePredicate(const Predicate& p, const SemanticFeatures& f, const SemanticFeatures* source = nullptr);

}  // namespace mar::metrics
