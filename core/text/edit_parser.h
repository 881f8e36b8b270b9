// Edit grammar: an edit instruction ("raise your hand faster and a little higher", "do it with
// the opposite leg", "don't stand up") -> EditProgram (core/plan/edit_program.h, DESIGN §4.6, §8).
//
// Pipeline: the prompt parser's word machinery (analyzePrompt: tokenising, lemmas, typo
// correction, phrase merging, numbers, parts, embedded actions such as "while waving") ->
// edit phrases (assets/text/edit_vocabulary.json) -> clauses (punctuation, "then", "and"/"but"
// before a new verb) -> per clause: time window, negation, "instead (of)", cues -> operators.
//
// Conventions the operators can rely on:
// - Magnitude.factor is a multiplier on the quantity the operator changes: > 1 increases it,
//   < 1 decreases it. Strength words give s ("a bit", "slightly", "a little" 1.2; none 1.4;
//   "much", "a lot", "way", "very" 1.8; "twice as" 2, "three times" 3; "slow motion" 2.5) and
//   decreasing details (slower, lower, less, narrower, smaller, shorter, smaller_steps,
//   turn "less") get 1/s. "half the speed" = 0.5. Speed.factor is the speed ratio.
// - meters / degrees are set when the text gives them ("10 cm higher", "turn 45 degrees more").
// - Details beyond edit_program.h's list (documented here, the operator layer may ignore them):
//   SideSwap "swap" (other/opposite), "to_left" / "to_right" (use that side);
//   Direction "reverse", "turn_other_way", or a target "left" | "right" | "forward" |
//   "backward" (with degrees when given, "45 degree crawl direction left");
//   TurnScale "more" | "less" | "set" (degrees = the angle asked for);
//   Height "higher" | "lower" | "to_<height>" (to_shoulder, to_chest, to_head, to_waist, ...);
//   Posture also "lean_left" | "lean_right" | "look_forward" | "look_left" | "look_right";
//   AddAction "add" | "replace" ("instead"); Suppress "action" (action set) | "parts";
//   Timing also "end_later" ("stop jumping later": the action lasts longer);
//   Posture "place:<landmark>" (the parts go to / stay at a body landmark or place: "keep the
//   left hand on the right shoulder" -> place:right_shoulder, "hands closer to the face" ->
//   place:face with factor = how much closer, "keep arms in front" -> place:front).
// - Windows: "at the end" End [.67,1], "at the start" Start [0,.33], "in the middle" Middle
//   [.33,.67], "the second time" Occurrence 2 (occurrence -1 = the last), "when turning" During
//   "turn" (an action id), "before standing up" During "before stand_up", "after X" During
//   "after X". A verb that a modifier changes ("stand up faster") scopes it: During that action;
//   the operator layer treats a During it cannot locate as the whole clip.
// - Parts come from body-part words: "left arm" -> left_arm, "arms"/"hands" -> both arms, a
//   hand/leg without a side -> both and a note (the operator layer picks the one the clip
//   uses); pronouns ("lower them") take the previous clause's parts. 0 = the whole body.
// - Unknown edits: understood = false, no operators, every content word in unused, a note.
// Never fails: any bytes are accepted (the prompt tokenizer's limits apply: 512 tokens).
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "core/plan/edit_program.h"
#include "core/util/result.h"

namespace mar {

EditProgram parseEdit(std::string_view text);

// One JSON object (DESIGN §8): input, understood, operators [{op, parts, window {kind, from, to,
// occurrence?, during?}, magnitude {factor, meters?, degrees?, count?}, detail, action?, words}],
// unused, notes. Window kinds: whole, start, end, middle, occurrence, during.
std::string editProgramToJson(const EditProgram& p);

const char* windowKindName(TimeWindow::Kind k);

namespace text {

struct EditWordInfo {
    std::string word;       // as typed (lower-case); merged phrases keep all their words
    std::string role;       // "operator", "magnitude", "part", "window", "action", "side",
                            // "direction", "negation", "connective", "filler", "unused"
    std::string detail;     // "Speed faster", "factor 1.2", "left_arm", ...
    std::string corrected;  // the typo correction applied, if any
};

struct EditAnalysis {
    EditProgram program;
    std::vector<EditWordInfo> words;  // in input order
};

EditAnalysis analyzeEdit(std::string_view text);

// Loads an edit vocabulary (the JSON of assets/text/edit_vocabulary.json) the way the parser does:
// an error names the first bad entry (a missing section, a verb class, cue "op:detail", style,
// window or direction name the rules do not know).
Status checkEditVocabulary(std::string_view json);
// editProgramToJson plus "words": [{word, role, detail, corrected?}].
std::string editAnalysisToJson(const EditAnalysis& a);
// Human-readable: every word and its role, then the operators, unused words and notes.
std::string formatEditAnalysis(const EditAnalysis& a);

}  // namespace text
}  // namespace mar
