// The prompt parser's vocabulary (assets/text/vocabulary.json, embedded in the binary): which
// words are fillers, connectives, actions, body parts and parameters, the phrases that merge
// into one word, irregular lemmas, and misspellings worth catching. Data, not code, so users can
// extend it; the JSON's "comment" field describes every section.
//
// Word keys are lower-case base forms. The loader derives inflected forms (walks, walking,
// walked; steps) for every key, so lookup("walking") gives {walk, "ing"}. Every action id it
// names is checked against the action catalog (core/plan/catalog.h).
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/plan/action_plan.h"
#include "core/util/result.h"

namespace mar::text {

// A word that names an action, with the parameters it implies ("sprint" = run, speed 1.9).
struct ActionWord {
    std::string action;      // catalog id
    bool weak = false;       // used only when the clause names no other action ("go", "move")
    bool verbOnly = false;   // "a circle", "his head": as a noun it is not this action
    bool nounOnly = false;
    ActionParams defaults;
};

// All groups present in one clause (one word from each) -> action. "raise" + "arm" -> raise_arm.
struct Combo {
    std::vector<std::vector<std::string>> groups;
    std::string action;
    bool oppositeSide = false;  // "lift the left leg" -> balance on the right leg
};

struct Phrase {
    std::vector<std::string> words;  // lemmas
    std::vector<std::string> exact;  // per word: "" = any inflection; else it was written inflected
                                     // ("right handed") and only that word matches
    std::vector<std::string> keys;   // what the phrase becomes (one or more keys)
};

enum class ConnectiveKind { Sequence, And, Or, Simultaneous, Before, After, As };

struct Vocabulary {
    std::unordered_map<std::string, std::string> fillers;  // key -> category (subject, article, ...)
    std::unordered_set<std::string> gapWords;              // may sit inside a phrase
    std::unordered_map<std::string, std::string> lemmas;   // irregular form -> key
    std::unordered_map<std::string, std::string> corrections;
    std::unordered_set<std::string> noCorrect;
    std::unordered_map<std::string, ConnectiveKind> connectives;
    std::unordered_map<std::string, std::vector<Phrase>> phrasesByFirst;  // longest first
    std::unordered_map<std::string, ActionWord> actions;
    std::unordered_map<std::string, std::string> passive;  // "push" in "is pushed" -> stumble
    std::unordered_map<std::string, std::vector<std::string>> absorbs;
    std::vector<Combo> combos;                             // most groups first
    std::unordered_map<std::string, std::string> parts;    // -> arm, leg, head, spine, root
    std::unordered_map<std::string, Direction> directions;
    std::unordered_set<std::string> weakDirections;
    std::unordered_map<std::string, float> speeds, amplitudes, intensifiers;
    std::unordered_map<std::string, TargetHeight> heights;
    std::unordered_set<std::string> heightMarkers, heightPrepositions;
    std::unordered_map<std::string, std::string> styles, objects, units, markers;
    std::unordered_map<std::string, double> numbers, quantities, fractions;
    std::unordered_set<std::string> countWords;
    std::unordered_map<std::string, float> pathShapes;     // -> default angle (0 = none)
    std::unordered_set<std::string> legSided, directional, oneArmOk;  // action ids

    // Derived by the loader.
    struct Form {
        std::string lemma;
        std::string suffix;  // "", "s", "ing", "ed"
    };
    std::unordered_map<std::string, Form> forms;
    std::unordered_set<std::string> keys;                  // every known word
    std::vector<std::string> phraseWords;                  // words that only occur in phrases
    // Typo targets: (surface, rank) where rank 0 = content word, 1 = filler.
    std::vector<std::pair<std::string, int>> typoTargets;
    std::vector<uint64_t> typoMasks;                       // charMask() of each typo target
    // actionWords(), computed once by the loader (the fallback's suggestions search it per prompt).
    std::map<std::string, std::vector<std::string>> actionWordList;

    static Result<Vocabulary> fromJson(const std::string& text);

    struct Lookup {
        std::string key;        // lemma / vocabulary key; the lower-cased word itself when unknown
        std::string suffix;     // inflection that was removed
        bool known = false;
        std::string corrected;  // non-empty when an explicit correction applied (the corrected word)
    };
    Lookup lookup(const std::string& word) const;
    // The closest known word to a misspelled one, or "" when none is close enough or the match
    // is ambiguous. Thresholds by length: <= 2 letters never; 3 letters only by inserting one
    // letter into a non-action word ("lef" -> left); 4-5 letters distance 1 with the same first
    // letter; 6-8 letters distance 1; 9+ letters distance 2 with the same first letter. Up to 8
    // letters a substitution must be a QWERTY neighbour ("flat" is not corrected to "flap").
    std::string correctTypo(const std::string& word) const;
    bool isKnown(const std::string& word) const;
    // Every action id the vocabulary can produce, with the words/phrases that produce it.
    std::map<std::string, std::vector<std::string>> actionWords() const;
};

// The embedded vocabulary, parsed once on first use (a function-local static: C++11 guarantees
// thread-safe initialisation, and the data is immutable afterwards). When the embedded JSON is
// broken (a build bug), this is an empty vocabulary and vocabularyStatus() says why.
const Vocabulary& vocabulary();
const Status& vocabularyStatus();

std::optional<Direction> directionFromName(const std::string& s);
std::optional<TargetHeight> heightFromName(const std::string& s);

}  // namespace mar::text
