// ActionPlan: what the prompt parser produces and the action library consumes (DESIGN §5).
// A plan is an ordered list of steps (composed in time, TEACH); each step is a set of actions
// performed simultaneously (composed in space, SINC). Every field says which words produced it.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/skeleton/skeleton.h"

namespace mar {

enum class Direction { Forward, Backward, Left, Right, Up, Down, Clockwise, CounterClockwise, Around, In, Out };
enum class TargetHeight { Floor, Knee, Waist, Chest, Shoulder, Head, Overhead };

const char* sideName(Side s);                // "left", "right", "both"
const char* directionName(Direction d);      // "forward", ..., "clockwise", "counterclockwise", "around"
const char* heightName(TargetHeight h);      // "floor", "knee", "waist", "chest", "shoulder", "head", "overhead"

struct ActionParams {
    std::optional<Side> side;
    std::optional<Direction> direction;
    std::optional<float> angleDeg;          // turn / rotation amount, degrees, positive
    std::optional<int> count;               // steps, repetitions, jumps
    std::optional<float> speed;             // multiplier: 1 normal, <1 slow, >1 fast
    std::optional<float> amplitude;         // multiplier: 1 normal, "slightly" 0.5, "a lot" 1.6
    std::optional<TargetHeight> height;
    std::optional<std::string> style;       // "tired", "energetic", "happy", "sad", "old", "angry", ...
    std::optional<float> durationS;         // explicit duration, seconds
    std::optional<std::string> object;      // "ball", "box", "cup", ... (for interactions)
};

struct ActionSpec {
    std::string action;                     // canonical action id, e.g. "walk", "wave", "sit_down"
    ActionParams params;
    PartSet parts = 0;                      // body parts the action drives (DESIGN §4.2)
    std::vector<std::string> words;         // the input words that produced this action and its params
    bool returnToStart = false;             // out and back: this leg ends where the plan started
};

struct ActionPlan {
    std::string input;
    std::vector<std::vector<ActionSpec>> steps;  // steps[i] = simultaneous actions
    std::vector<std::string> unused;             // words that did not contribute
    bool understood = false;                     // false: nothing recognised; steps holds a fallback idle
    bool fallback = false;                       // the plan is the neutral idle fallback
    std::vector<std::string> suggestions;        // closest known actions when not understood
    std::vector<std::string> notes;              // human-readable remarks (typo corrections, ...)
};

}  // namespace mar
