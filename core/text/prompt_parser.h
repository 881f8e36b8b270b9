// Prompt parser: free text -> ActionPlan (DESIGN §5, §8), explainably.
//
// Pipeline: tokenize (tokenizer.h) -> look up, lemmatise, correct typos, merge split words and
// multi-word phrases (vocabulary.h) -> read numbers (numbers.h) -> cut into clauses at
// connectives and punctuation -> per clause find actions (word, combo such as raise + arm,
// passive "is pushed" -> stumble) and parameters -> order clauses into steps.
//
// Policies (documented because the output depends on them):
// - Input: any bytes. Non-ASCII and control characters are ignored (noted), at most 512 tokens
//   are read (noted when cut). Empty / whitespace-only input -> fallback with note "empty prompt".
// - Word roles: every word is reported as action, part, parameter, connective, filler or unused.
//   Fillers are subjects ("a person", "she"), articles, pronouns, auxiliaries, prepositions and
//   light verbs ("makes a step", "does a jump", "starts running"); they are never "unused".
//   `unused` lists the content words that changed nothing: unknown words ("obstacle"), and known
//   words that had no effect in their context (a comparison after "like" when the clause already
//   has an action, a distance for an action without steps).
// - Typos: an unknown word is matched to the closest vocabulary word (Vocabulary::correctTypo
//   thresholds); two adjacent fragments that form a known word are joined ("tu rns"). Every
//   correction is noted. Known words are never corrected, so function words never become actions.
// - Sequence: "then", "after that", "next", "finally", commas, full stops and "and" between two
//   verb phrases make new steps; "A before B" keeps A first; "A after B" / "after B, A" put B
//   first ("after" + a quantity, "after two steps", is plain sequence). Simultaneity: "while",
//   "whilst", "as", "during", "at the same time", "simultaneously" put actions in one step. Two
//   actions in one clause without a connective are simultaneous ("walks backwards crouched").
// - A clause without an action ("..., slowly") adds its parameters to the previous action; when
//   they contradict it ("2 steps forward, 2 to the left") it repeats that action with the new
//   parameters as the next step. A leading action-less clause applies to the next action.
// - Left/right: before a body part it is that part's side; after "with"/"using" it is a side;
//   otherwise a direction, except for one-handed/one-legged actions that are not directional
//   (wave, salute, ...), where it is the side.
// - Sides: the side names the acting limb: the hand for arm actions, the kicking/hopping leg for
//   leg actions, the standing leg for balance ("lift the left leg" -> balance, side right), the
//   leading or pivot foot for locomotion and turns ("starting with the right leg").
// - Parts: catalog parts for the action and side (ActionCatalog::partsFor); for two-arm actions
//   listed in vocabulary "one_arm_ok" (circle_arms, swing_arms, ...) an explicit single hand/arm
//   restricts the arms to that side. Other body-part words do not add parts.
// - Circles: "circle", "curve", "bend", "corner" make left/right turn into counterclockwise /
//   clockwise (seen from above, turning left = counterclockwise); with no side given the default
//   is counterclockwise (noted). "a quarter circle" = 90°, "half" 180, "full" 360.
// - "N steps" with N >= 2 and no other action becomes walk with count N; a distance in metres
//   becomes a step count for walk-like actions (0.7 m per step, 1.0 jog, 1.4 run) and an
//   amplitude for jumps (0.3 m = 1).
// - Unknown prompt: understood = false, fallback = true, one step with "idle", and suggestions =
//   the 3 known actions whose words are closest (edit distance) to the prompt's content words.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "core/plan/action_plan.h"

namespace mar {

// Parses a prompt. Never fails: unusable input gives the fallback plan described above.
ActionPlan parsePrompt(std::string_view text);

// One JSON object (DESIGN §8): input, understood, fallback, steps [[{action, parts, params,
// words}]], unused, suggestions, notes. params holds only the parameters that are set:
// side, direction, angle_deg, count, speed, amplitude, height, style, duration_s, object.
std::string planToJson(const ActionPlan& plan);

namespace text {

enum class WordRole { Action, Part, Parameter, Connective, Filler, Unused };
const char* roleName(WordRole r);  // "action", "part", "parameter", "connective", "filler", "unused"

struct WordInfo {
    std::string word;       // as typed (lower-case); a merged phrase keeps all its words
    std::string lemma;      // vocabulary key it became
    WordRole role = WordRole::Unused;
    std::string detail;     // "walk", "direction=forward", "subject", ...
    std::string corrected;  // the correction applied ("walks" for "wals"), or empty
};

struct PromptAnalysis {
    ActionPlan plan;
    std::vector<WordInfo> words;  // in input order
};

PromptAnalysis analyzePrompt(std::string_view text);
// planToJson plus "words": [{word, lemma, role, detail, corrected?}].
std::string analysisToJson(const PromptAnalysis& a);
// Human-readable: a word -> role table, then the plan, unused words, notes.
std::string formatAnalysis(const PromptAnalysis& a);

}  // namespace text
}  // namespace mar
