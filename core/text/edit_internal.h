// Internal to the edit grammar (core/text/edit_*.cpp): the edit vocabulary, the words-and-clauses
// front end and the per-clause Analyzer, whose passes live in edit_pass_*.cpp. Not a public API.
#pragma once
#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "core/plan/edit_program.h"
#include "core/text/prompt_parser.h"
#include "core/text/vocabulary.h"
#include "core/util/result.h"

namespace mar::text::edit {

// -- vocabulary (edit_vocab.cpp) --------------------------------------------------------------

struct EditVocab {
    struct Phrase {
        std::vector<std::string> words;
        std::string key;
    };
    std::unordered_map<std::string, std::vector<Phrase>> phrasesByFirst;  // longest first
    std::unordered_set<std::string> fillers, negations, instead, limiters, still, straight, other, repeatUnits, strideNouns, speedNouns;
    std::unordered_map<std::string, float> magnitudes;
    std::unordered_map<std::string, std::pair<std::string, std::string>> cues;  // op, detail
    std::unordered_map<std::string, std::string> styles, verbs, actionClasses, windows, windowIntro, sideWords, directions;
    std::unordered_map<std::string, int> ordinals;
    std::unordered_set<std::string> keys;     // every word the edit vocabulary knows
    std::vector<std::string> typoTargets;     // single words, >= 4 letters
    std::vector<uint64_t> typoMasks;          // charMask() of each typo target
    Status status;
};

std::vector<std::string> splitSpaces(const std::string& s);
// Parses and checks an edit vocabulary; status says what is wrong.
EditVocab parseEditVocab(std::string_view src);
// The embedded vocabulary, parsed once (thread-safe initialisation, immutable afterwards).
const EditVocab& editVocab();
void named(EditOperator& o, const std::string& name);

// -- words and clauses: the front end (edit_words.cpp) -----------------------------------------

struct T {
    std::string surface;    // as typed (lower-case), merged words joined by spaces
    std::string lemma;      // the prompt parser's key
    std::string key;        // the edit key: a word the edit vocabulary knows, else the lemma
    std::string corrected;
    bool brk = false;
    bool number = false;
    double value = 0.0;
    std::string action;     // prompt-parser action id this word names ("" none)
    bool comboPart = false;
    bool anchor = false;    // the word that named the action (not a word absorbed into it)
    bool editPhrase = false;  // merged by the edit vocabulary ("shoulder width"): one meaning
    bool known = false;
    std::string role = "unused", detail;
    bool used = false;
};

struct Ctx {
    const Vocabulary& V;
    const EditVocab& E;
    std::vector<T> t;
    std::vector<std::string> notes;
    std::vector<std::vector<ActionSpec>> steps;  // the prompt parser's plan of the whole text

    void note(const std::string& n) {
        if (std::find(notes.begin(), notes.end(), n) == notes.end()) notes.push_back(n);
    }
};

struct Clause {
    std::vector<int> toks;        // main words
    std::vector<int> replaced;    // "instead of Y": Y's words
    std::vector<int> windowToks;  // "while turning", "before standing up": the window clause
    std::string windowIntro;      // during | before | after
    bool replace = false;         // "instead, X" / "X instead"
};

const std::unordered_set<std::string>& gapWords();
std::vector<std::string> stems(const std::string& w);
std::string resolveKey(const EditVocab& E, const T& x);
std::string actionFromDetail(const std::string& d);
void readWords(Ctx& c, std::string_view text, const PromptAnalysis& pa);
inline bool matches(const T& x, const std::string& w) { return !x.brk && (x.key == w || x.lemma == w || x.surface == w); }
void mergePhrases(Ctx& c);
bool isVerbish(const Ctx& c, const T& x);
bool isCue(const Ctx& c, const T& x);
std::vector<Clause> splitClauses(Ctx& c);

// -- clause analysis (edit_analyzer.cpp, edit_pass_*.cpp) --------------------------------------

struct PartHit {
    int tok = -1;
    PartSet parts = 0;
    std::string cls;     // arm, leg, head, spine, root, body
    bool sideGiven = false;
    bool otherSide = false;  // "the other hand", "opposite leg"
};

const std::set<std::string>& decreasing();
PartSet classParts(const std::string& cls, std::optional<Side> side);

struct ClauseState {
    PartSet parts = 0;
    bool hasParts = false;
    std::string verbClass;
    std::string scopeAction;  // an action a modifier scopes to ("stand up faster")
};

struct Analyzer {
    Ctx& c;
    const Vocabulary& V;
    const EditVocab& E;
    std::vector<int> idx;
    std::vector<EditOperator>& ops;
    ClauseState prev;
    TimeWindow window;
    bool windowSet = false;
    bool replace = false;

    Analyzer(Ctx& ctx, std::vector<int> toks, std::vector<EditOperator>& o) : c(ctx), V(ctx.V), E(ctx.E), idx(std::move(toks)), ops(o) {}

    T& at(size_t p) { return c.t[static_cast<size_t>(idx[p])]; }
    const std::string& key(size_t p) { return at(p).key; }
    bool valid(long p) const { return p >= 0 && p < static_cast<long>(idx.size()); }
    void mark(size_t p, const std::string& role, const std::string& detail) {
        at(p).role = role;
        at(p).detail = detail;
        at(p).used = true;
    }
    bool is(size_t p, std::initializer_list<const char*> words) {
        if (!valid(static_cast<long>(p))) return false;
        for (const char* w : words)
            if (matches(at(p), w)) return true;
        return false;
    }

    // -- parts -------------------------------------------------------------------------------
    std::vector<PartHit> parts;
    std::vector<std::pair<int, std::string>> targets;  // body landmarks parts move to
    bool bothNoted = false;

    std::string partClass(size_t p);

    void findParts();

    PartSet partSet() {
        PartSet s = 0;
        for (const auto& h : parts) s |= h.parts;
        return s;
    }

    // -- magnitudes --------------------------------------------------------------------------
    std::vector<bool> magUsed;

    Magnitude magnitudeFor(size_t p, bool decreasingDetail);

    // -- operators ---------------------------------------------------------------------------
    EditOperator& emit(EditOp op, const std::string& detail, size_t cuePos, bool withParts = true);

    std::string wordVerbClassOf(const T& x) {
        if (auto v = E.verbs.find(x.key); v != E.verbs.end()) return v->second;
        if (auto v = E.verbs.find(x.lemma); v != E.verbs.end()) return v->second;
        return "";
    }
    std::string wordVerbClass(size_t p) {
        const T& x = at(p);
        if (auto v = E.verbs.find(x.key); v != E.verbs.end()) return v->second;
        if (auto v = E.verbs.find(x.lemma); v != E.verbs.end()) return v->second;
        return "";
    }
    std::string verbClassOf(size_t p);

    std::optional<std::string> directionAt(size_t p);

    ActionSpec specFor(size_t p);

    void run(bool elliptic);

    // -- what run() finds first and every pass reads (one Analyzer per clause) ----------------
    std::string vclass;      // the clause's verb class ("raise", "travel", ...)
    int vpos = -1;
    std::string scope;       // the action a modifier scopes to ("stand up faster")
    int scopePos = -1;
    size_t before = 0;       // ops.size() when the clause began
    int negPos = -1;         // the negation word, -1 none
    bool limiter = false;    // "not so much", "not too fast"
    bool strideNoun = false, speedNoun = false, turnVerb = false;
    bool negated(size_t p) const { return negPos >= 0 && static_cast<int>(p) > negPos; }
    // "don't sit down completely", "not so high": a negated comparative is its opposite.
    bool invert(size_t p) const { return negated(p); }

    // -- the passes, in run()'s order (edit_pass_*.cpp) ------------------------------------------
    bool inheritParts(bool elliptic);
    void findVerb(bool elliptic, bool hasVerb);
    void findNegation();
    void repetitionsPass();
    void windowsPass();
    void speedPhrasesPass();
    void cuesPass();
    void holdsPass();
    void dedupeOps();

    ClauseState state;
    int lowerVerb = -1;
    std::vector<size_t> holdCandidates, directionCues;
    std::set<size_t> lessBefore;

    // The verb a comparative belongs to: the nearest one before it, else after it ("turn less,
    // bend down a bit more").
    std::pair<std::string, int> verbNear(size_t p);

    bool anyKey(std::initializer_list<const char*> ks) {
        for (size_t p = 0; p < idx.size(); ++p)
            if (is(p, ks)) return true;
        return false;
    }
    bool anyVerbClass(const std::string& vc) {
        for (size_t p = 0; p < idx.size(); ++p)
            if (verbClassOf(p) == vc) return true;
        return false;
    }
    // "lower" directly before a part or pronoun (articles and sides between) is a verb.
    bool isVerbUse(size_t p) {
        for (size_t q = p + 1; q < idx.size() && q <= p + 4; ++q) {
            if (!partClass(q).empty() || is(q, {"them", "it", "both"})) return true;
            if (!(gapWords().count(key(q)) || E.sideWords.count(key(q)) || is(q, {"both", "upper", "raised"}))) return false;
        }
        return false;
    }

    void setWindow(const std::string& kind, const std::string& words);

    void styleLess(EditOperator& o, size_t p);

    // A modifier of a verb ("stand up faster") applies while that action happens, unless the
    // verb is the operator's own kind ("raise higher": the raise is what changes).
    void scoped(EditOperator& o, const std::string& scope, int scopePos, const std::string& ownClass);

    void resolveGeneric(size_t p, const std::string& d, bool dec, const std::string& vclass, int vpos, bool strideNoun, bool speedNoun, const std::string& scope, int scopePos);

    void fixFactor(bool grow) {
        float& f = ops.back().magnitude.factor;
        f = grow ? std::max(f, 1.0f / f) : std::min(f, 1.0f / f);
    }
    // Only arms / head named: "rotate the hands" is not a body turn.
    bool limbOnly() {
        if (parts.empty()) return false;
        PartSet s = partSet();
        return s != 0 && (s & ~(partBit(Part::LeftArm) | partBit(Part::RightArm) | partBit(Part::Head))) == 0;
    }
    static bool isLocomotion(const std::string& id) {
        static const std::set<std::string> s = {"walk", "run", "jog", "march", "sneak", "limp", "skip", "side_step", "climb_stairs", "crawl", "step", "turn", "spin"};
        return s.count(id) > 0;
    }
    bool anyPartClass(const std::string& cls) {
        return std::any_of(parts.begin(), parts.end(), [&](const PartHit& h) { return h.cls == cls; });
    }
    void consumeVerb(size_t p, EditOperator& o) {
        if (at(p).role == "operator") return;
        mark(p, "operator", std::string(editOpName(o.op)) + " " + detailName(o) + " (verb)");
        o.words.push_back(at(p).surface);
    }

    std::string leanDetail();

    void verbOps(std::string& vclass, int vpos, bool cueOps, int negPos, const std::string& scope, int scopePos);

    // The verb an operator was read from ("turn" in "turn the other way") is explained by it.
    void markVerb(const std::string& vclass);

    void markDirections() {
        for (size_t q = 0; q < idx.size(); ++q)
            if (auto d = directionAt(q); d && !at(q).used) mark(q, "direction", *d);
    }

    void headPosture(bool cueOps, int negPos);

    // "to shoulder height", "above the head": a target height for the raised parts.
    void targetHeight(EditOperator& o);

    // "put hands on hips", "keep the left hand on the right shoulder": the part is placed at a
    // body landmark (Posture "place:<target>").
    bool placement(size_t from);

    void sidesAndDirections(const std::string& vclass, int negPos);

    std::vector<int> replacedToks;  // tokens of "instead of Y" (global indices)
    size_t opsBefore = 0;

    void contrast(const std::string& vclass);
    bool replaceHandled = false;

    void keepOps(int negPos);

    void negationOps(size_t neg, bool limiter, size_t before, const std::string& vclass);

    void addActions(size_t before, int negPos, int scopePos);
};

}  // namespace mar::text::edit
