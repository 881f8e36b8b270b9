// [SECTION] index: edit vocabulary · words (prompt analysis + alignment) · phrases · clauses ·
// clause analysis (cues, parts, windows, negation, contrast) · program assembly · output.
#include "core/text/edit_parser.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "core/plan/catalog.h"
#include "core/text/edit_distance.h"
#include "core/text/numbers.h"
#include "core/text/prompt_parser.h"
#include "core/text/tokenizer.h"
#include "core/text/vocabulary.h"
#include "core/util/embedded_assets.h"

namespace mar {


const char* windowKindName(TimeWindow::Kind k) {
    switch (k) {
        case TimeWindow::Kind::Whole: return "whole";
        case TimeWindow::Kind::Start: return "start";
        case TimeWindow::Kind::End: return "end";
        case TimeWindow::Kind::Middle: return "middle";
        case TimeWindow::Kind::Occurrence: return "occurrence";
        case TimeWindow::Kind::During: return "during";
    }
    return "?";
}

namespace text {
namespace {

using json = nlohmann::json;

// ---------------------------------------------------------------------------------------------
// [SECTION] edit vocabulary
// ---------------------------------------------------------------------------------------------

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
    Status status;
};

std::vector<std::string> splitSpaces(const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (char ch : s) {
        if (ch == ' ') {
            if (!cur.empty()) out.push_back(cur);
            cur.clear();
        } else {
            cur += ch;
        }
    }
    if (!cur.empty()) out.push_back(cur);
    return out;
}

// The values the rules dispatch on. A vocabulary value outside them (a typo: "travle") would
// silently never match, so loading rejects it.
const std::set<std::string, std::less<>> kVerbClasses = {"add", "bend", "end", "extend", "jump", "keep", "knees", "lean", "look", "lower", "mirror",
                                                         "move", "raise", "repeat", "start", "stop", "straighten", "switch", "travel", "turn", "use", "wait"};
const std::map<std::string, EditOp, std::less<>> kCueOps = {{"speed", EditOp::Speed}, {"height", EditOp::Height}, {"amplitude", EditOp::Amplitude},
                                                            {"timing", EditOp::Timing}, {"mirror", EditOp::Mirror}, {"direction", EditOp::Direction}};
const std::set<std::string, std::less<>> kGenericCues = {"more", "less", "further", "deeper", "fewer", "longer", "shorter"};
const std::set<std::string, std::less<>> kWindowNames = {"start", "end", "middle", "whole"};
const std::set<std::string, std::less<>> kWindowIntros = {"during", "before", "after"};
const std::set<std::string, std::less<>> kSideNames = {"left", "right"};
const std::set<std::string, std::less<>> kDirectionNames = {"forward", "backward", "left", "right", "up", "down", "clockwise", "counterclockwise", "sideways", "out"};

bool isDetailOf(EditOp op, std::string_view name) {
    EditOperator o;
    o.op = op;
    return setDetail(o, name);
}

// Throws naming the section, the word and the bad value.
void checkValues(const char* section, const std::unordered_map<std::string, std::string>& m, const std::function<bool(const std::string&)>& ok,
                 const char* what) {
    std::vector<std::string> bad;
    for (const auto& [k, v] : m)
        if (!ok(v)) bad.push_back("'" + k + "': '" + v + "'");
    if (bad.empty()) return;
    std::sort(bad.begin(), bad.end());  // deterministic message
    throw std::runtime_error(std::string(section) + " " + bad.front() + " is not " + what);
}

void checkEditVocab(const EditVocab& v) {
    auto in = [](const std::set<std::string, std::less<>>& s) { return [&s](const std::string& x) { return s.count(x) > 0; }; };
    checkValues("verbs", v.verbs, in(kVerbClasses), "a verb class");
    checkValues("action_classes", v.actionClasses, in(kVerbClasses), "a verb class");
    checkValues("styles", v.styles, [](const std::string& x) { return isDetailOf(EditOp::Style, x); }, "a style (core/plan/edit_program.h StyleKind)");
    checkValues("windows", v.windows, in(kWindowNames), "start, end, middle or whole");
    checkValues("window_intro", v.windowIntro, in(kWindowIntros), "during, before or after");
    checkValues("side_words", v.sideWords, in(kSideNames), "left or right");
    checkValues("directions", v.directions, in(kDirectionNames), "a direction");
    std::unordered_map<std::string, std::string> cues;  // "op:detail", as written
    for (const auto& [k, c] : v.cues) cues[k] = c.first + ":" + c.second;
    checkValues("cues", cues, [](const std::string& s) {
        std::string op = s.substr(0, s.find(':')), detail = s.substr(s.find(':') + 1);
        if (op == "generic") return kGenericCues.count(detail) > 0;  // more/less/...: the verb decides
        auto o = kCueOps.find(op);
        if (o == kCueOps.end()) return false;
        return detail.empty() ? o->second == EditOp::Mirror : isDetailOf(o->second, detail);
    }, "an operator with one of its details (speed:faster, generic:more, mirror:, ...)");
}

EditVocab parseEditVocab(std::string_view src) {
    EditVocab v;
    try {
        json j = json::parse(src);
        auto set = [&](const char* name, std::unordered_set<std::string>& into) {
            for (const auto& w : j.at(name)) into.insert(w.get<std::string>());
        };
        auto map = [&](const char* name, std::unordered_map<std::string, std::string>& into) {
            for (auto it = j.at(name).begin(); it != j.at(name).end(); ++it) into[it.key()] = it->get<std::string>();
        };
        set("fillers", v.fillers);
        set("negations", v.negations);
        set("instead", v.instead);
        set("limiters", v.limiters);
        set("still", v.still);
        set("straight", v.straight);
        set("other", v.other);
        set("repeat_units", v.repeatUnits);
        set("stride_nouns", v.strideNouns);
        set("speed_nouns", v.speedNouns);
        map("styles", v.styles);
        map("verbs", v.verbs);
        map("action_classes", v.actionClasses);
        map("windows", v.windows);
        map("window_intro", v.windowIntro);
        map("side_words", v.sideWords);
        map("directions", v.directions);
        for (auto it = j.at("magnitudes").begin(); it != j.at("magnitudes").end(); ++it) v.magnitudes[it.key()] = it->get<float>();
        for (auto it = j.at("ordinals").begin(); it != j.at("ordinals").end(); ++it) v.ordinals[it.key()] = it->get<int>();
        for (auto it = j.at("cues").begin(); it != j.at("cues").end(); ++it) {
            std::string s = it->get<std::string>();
            size_t c = s.find(':');
            if (c == std::string::npos) throw std::runtime_error("cue '" + it.key() + "' needs 'op:detail'");
            v.cues[it.key()] = {s.substr(0, c), s.substr(c + 1)};
        }
        for (const auto& p : j.at("phrases")) {
            EditVocab::Phrase ph;
            ph.words = splitSpaces(p.at(0).get<std::string>());
            ph.key = p.at(1).get<std::string>();
            if (ph.words.empty()) continue;
            v.phrasesByFirst[ph.words[0]].push_back(ph);
            v.keys.insert(ph.key);
        }
        for (auto& [k, list] : v.phrasesByFirst)
            std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.words.size() > b.words.size(); });
        for (const auto* s : {&v.fillers, &v.negations, &v.instead, &v.limiters, &v.still, &v.straight, &v.other, &v.repeatUnits, &v.strideNouns, &v.speedNouns})
            v.keys.insert(s->begin(), s->end());
        for (const auto* m : {&v.styles, &v.verbs, &v.windows, &v.windowIntro, &v.sideWords, &v.directions})
            for (const auto& [k, x] : *m) v.keys.insert(k);
        for (const auto& [k, x] : v.magnitudes) v.keys.insert(k);
        for (const auto& [k, x] : v.ordinals) v.keys.insert(k);
        for (const auto& [k, x] : v.cues) v.keys.insert(k);
        for (const auto& k : v.keys)
            if (k.size() >= 4 && k.find('_') == std::string::npos) v.typoTargets.push_back(k);
        std::sort(v.typoTargets.begin(), v.typoTargets.end());
        checkEditVocab(v);
    } catch (const std::exception& e) {
        EditVocab bad;
        bad.status = Status::error(std::string("edit vocabulary is broken: ") + e.what());
        return bad;
    }
    return v;
}

EditVocab loadEditVocab() {
    const char* src = embeddedAsset("text/edit_vocabulary.json");
    if (!src) {
        EditVocab v;
        v.status = Status::error("edit vocabulary 'text/edit_vocabulary.json' is not embedded");
        return v;
    }
    EditVocab v = parseEditVocab(src);
    // The prompt vocabulary's styles become Style operators too.
    for (const auto& [word, style] : vocabulary().styles)
        if (v.status && !isDetailOf(EditOp::Style, style)) {
            EditVocab bad;
            bad.status = Status::error("edit vocabulary is broken: prompt style '" + word + "': '" + style + "' is not an edit style");
            return bad;
        }
    return v;
}

// The rules below name details as the vocabulary does ("faster", "to_" + level); every name they
// build is one of the contract's (edit_program.h), the vocabulary's are checked when it loads.
void named(EditOperator& o, const std::string& name) {
    [[maybe_unused]] bool ok = setDetail(o, name);
    assert(ok && "the edit parser built a detail name outside the contract");
}

// Parsed once (function-local static: thread-safe initialisation, immutable afterwards).
const EditVocab& editVocab() {
    static const EditVocab v = loadEditVocab();
    return v;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] words
// ---------------------------------------------------------------------------------------------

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

const std::unordered_set<std::string>& gapWords() {
    static const std::unordered_set<std::string> g = {"a", "an", "the", "his", "her", "your", "their", "its", "my", "this", "that", "these", "those", "our"};
    return g;
}

// Inflection candidates for a word the edit vocabulary may list in its base form.
std::vector<std::string> stems(const std::string& w) {
    std::vector<std::string> out;
    auto ends = [&](const char* s) {
        size_t k = std::char_traits<char>::length(s);
        return w.size() > k + 2 && w.compare(w.size() - k, k, s) == 0;
    };
    auto cut = [&](size_t k) { return w.substr(0, w.size() - k); };
    if (ends("ing")) {
        std::string b = cut(3);
        out.push_back(b);
        out.push_back(b + "e");
        if (b.size() >= 2 && b[b.size() - 1] == b[b.size() - 2]) out.push_back(b.substr(0, b.size() - 1));
    }
    if (ends("ed")) {
        std::string b = cut(2);
        out.push_back(b);
        out.push_back(cut(1));
        if (b.size() >= 2 && b[b.size() - 1] == b[b.size() - 2]) out.push_back(b.substr(0, b.size() - 1));
        if (ends("ied")) out.push_back(cut(3) + "y");
    }
    if (ends("es")) out.push_back(cut(2));
    if (ends("s") && !ends("ss")) out.push_back(cut(1));
    return out;
}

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

std::string resolveKey(const EditVocab& E, const T& x) {
    for (const std::string* c : {&x.surface, &x.lemma, &x.corrected})
        if (!c->empty() && E.keys.count(*c)) return *c;
    for (const auto& s : stems(x.surface))
        if (E.keys.count(s)) return s;
    return x.lemma;
}

std::string actionFromDetail(const std::string& d) {
    std::string s = d;
    if (s.rfind("part of ", 0) == 0) {
        s = s.substr(8);
        if (s.rfind("a combination", 0) == 0) return "";
        // "part of wave (not touch_face)": the word itself names touch_face.
        if (size_t n = s.find("(not "); n != std::string::npos) s = s.substr(n + 5);
    }
    size_t n = 0;
    while (n < s.size() && ((s[n] >= 'a' && s[n] <= 'z') || s[n] == '_')) ++n;
    std::string id = s.substr(0, n);
    return actionCatalog().find(id) ? id : "";
}

void readWords(Ctx& c, std::string_view text, const PromptAnalysis& pa) {
    Tokenized tk = tokenize(text);
    const auto& toks = tk.tokens;
    size_t ti = 0;
    bool aligned = true;
    for (const WordInfo& w : pa.words) {
        while (ti < toks.size() && toks[ti].kind == Token::Kind::Break) {
            T b;
            b.brk = true;
            b.surface = toks[ti].text;
            b.role = "connective";
            b.known = true;
            c.t.push_back(b);
            ++ti;
        }
        std::vector<std::string> pieces = splitSpaces(w.word);
        size_t n = std::max<size_t>(1, pieces.size());
        T x;
        x.surface = w.word;
        x.lemma = w.lemma;
        x.corrected = w.corrected;
        x.known = w.role != WordRole::Unused || c.V.isKnown(w.lemma) || w.lemma == "#";
        if (w.role == WordRole::Action) {
            x.action = actionFromDetail(w.detail);
            x.comboPart = w.detail == "part of a combination";
            x.anchor = !x.action.empty() && w.detail.rfind("part of", 0) != 0;
        }
        // Numbers: the aligned tokens (digits keep their value) read as one number.
        std::vector<NumberToken> nt;
        for (size_t k = 0; k < n && ti + k < toks.size(); ++k) {
            const Token& tok = toks[ti + k];
            if (tok.kind == Token::Kind::Number) nt.push_back({"", true, tok.value});
            else nt.push_back({c.V.lookup(tok.text).key, false, 0.0});
        }
        if (ti + n > toks.size()) aligned = false;
        if (auto m = matchNumber(nt, 0, c.V.numbers); m && m->length == nt.size() && !nt.empty()) {
            x.number = true;
            x.value = m->value;
            x.known = true;
        }
        ti += n;
        x.key = resolveKey(c.E, x);
        if (c.E.keys.count(x.key)) x.known = true;
        c.t.push_back(x);
    }
    if (!aligned) c.note("could not align punctuation with the words; clause breaks may be missed");
    // Words neither vocabulary knows: the closest edit word (thresholds as Vocabulary::correctTypo).
    for (auto& x : c.t) {
        if (x.brk || x.number || x.known || x.surface.find(' ') != std::string::npos) continue;
        const std::string& w = x.surface;
        if (w.size() < 4) continue;
        int limit = w.size() >= 9 ? 2 : 1;
        std::string best;
        int bd = limit + 1;
        bool tie = false;
        for (const auto& cand : c.E.typoTargets) {
            if ((w.size() <= 5 || w.size() >= 9) && cand[0] != w[0]) continue;
            int d = editDistance(w, cand, limit);
            if (d < bd) {
                bd = d;
                best = cand;
                tie = false;
            } else if (d == bd) {
                tie = true;
            }
        }
        if (!best.empty() && bd <= limit && !tie) {
            x.corrected = best;
            x.key = best;
            x.known = true;
            c.note("typo: read '" + w + "' as '" + best + "'");
        }
    }
}

bool matches(const T& x, const std::string& w) { return !x.brk && (x.key == w || x.lemma == w || x.surface == w); }

void mergePhrases(Ctx& c) {
    std::vector<T> out;
    auto& t = c.t;
    for (size_t i = 0; i < t.size();) {
        bool merged = false;
        if (!t[i].brk) {
            for (const std::string* first : {&t[i].key, &t[i].lemma, &t[i].surface}) {
                auto it = c.E.phrasesByFirst.find(*first);
                if (it == c.E.phrasesByFirst.end()) continue;
                for (const auto& p : it->second) {
                    size_t j = i + 1;
                    bool ok = true;
                    for (size_t k = 1; k < p.words.size() && ok; ++k) {
                        int gaps = 0;
                        while (j < t.size() && !matches(t[j], p.words[k]) && !t[j].brk && gapWords().count(t[j].lemma) && gaps < 2) {
                            ++j;
                            ++gaps;
                        }
                        if (j < t.size() && matches(t[j], p.words[k])) ++j;
                        else ok = false;
                    }
                    if (!ok) continue;
                    T m;
                    m.known = true;
                    m.editPhrase = true;
                    m.key = p.key;
                    m.lemma = p.key;
                    for (size_t k = i; k < j; ++k) {
                        m.surface += (k == i ? "" : " ") + t[k].surface;
                        if (!t[k].corrected.empty()) m.corrected += (m.corrected.empty() ? "" : " ") + t[k].corrected;
                        if (m.action.empty() && !t[k].action.empty() && p.key == t[k].action) {
                            m.action = t[k].action;
                            m.anchor = t[k].anchor;
                        }
                    }
                    out.push_back(m);
                    i = j;
                    merged = true;
                    break;
                }
                if (merged) break;
            }
        }
        if (!merged) out.push_back(t[i++]);
    }
    t = std::move(out);
}

// ---------------------------------------------------------------------------------------------
// [SECTION] clauses
// ---------------------------------------------------------------------------------------------

struct Clause {
    std::vector<int> toks;        // main words
    std::vector<int> replaced;    // "instead of Y": Y's words
    std::vector<int> windowToks;  // "while turning", "before standing up": the window clause
    std::string windowIntro;      // during | before | after
    bool replace = false;         // "instead, X" / "X instead"
};

bool isVerbish(const Ctx& c, const T& x) {
    if (x.brk) return false;
    if (!x.action.empty()) return true;
    auto v = c.E.verbs.find(x.key);
    return v != c.E.verbs.end() && v->second != "use";
}

bool isCue(const Ctx& c, const T& x) {
    return !x.brk && (c.E.cues.count(x.key) || c.E.styles.count(x.key) || c.E.magnitudes.count(x.key));
}

// Splits at punctuation, "then", and "and"/"but"/"or" unless they join two modifiers
// ("smaller and slower steps"). A window clause ("while waving") and "instead" are cut out.
std::vector<Clause> splitClauses(Ctx& c) {
    std::vector<std::vector<int>> segs;
    std::vector<int> cur;
    auto flush = [&] {
        if (!cur.empty()) segs.push_back(cur);
        cur.clear();
    };
    static const std::set<std::string> seq = {"then", "and_then", "after_that", "next", "afterwards_then", "followed_by", "subsequently", "thereafter"};
    static const std::set<std::string> conj = {"and", "but", "or", "plus", "nor", "also_and"};
    auto& t = c.t;
    for (size_t i = 0; i < t.size(); ++i) {
        T& x = t[i];
        if (x.brk) {
            // "smaller, slower steps": a comma between two modifiers joins them.
            bool joins = x.surface == "," && i > 0 && i + 1 < t.size() && isCue(c, t[i - 1]) && isCue(c, t[i + 1]) && !isVerbish(c, t[i + 1]);
            if (!joins) flush();
            continue;
        }
        if ((x.key == "finally" || x.key == "lastly") && !cur.empty()) {
            flush();  // the word starts the next clause and gives it its window
            cur.push_back(static_cast<int>(i));
            continue;
        }
        if (seq.count(x.key) && !(x.key == "next" && i + 1 < t.size() && matches(t[i + 1], "time"))) {
            x.role = "connective";
            x.detail = "new clause";
            x.used = true;
            flush();
            continue;
        }
        if (conj.count(x.key)) {
            // "instead of turning back and getting up": still what is replaced.
            bool inInstead = std::any_of(cur.begin(), cur.end(), [&](int g) { return t[static_cast<size_t>(g)].key == "instead_of"; });
            const std::string& nx = i + 1 < t.size() ? t[i + 1].surface : x.surface;
            if (inInstead && nx.size() > 4 && nx.compare(nx.size() - 3, 3, "ing") == 0) {
                x.role = "connective";
                x.used = true;
                x.detail = "joins what is replaced";
                cur.push_back(static_cast<int>(i));
                continue;
            }
            bool prevCue = i > 0 && isCue(c, t[i - 1]);
            size_t j = i + 1;
            while (j < t.size() && !t[j].brk && c.E.magnitudes.count(t[j].key)) ++j;
            bool nextCue = j < t.size() && isCue(c, t[j]);
            x.role = "connective";
            x.used = true;
            if (prevCue && nextCue && !isVerbish(c, t[j])) {
                x.detail = "joins modifiers";
                cur.push_back(static_cast<int>(i));
                continue;
            }
            x.detail = "new clause";
            flush();
            continue;
        }
        cur.push_back(static_cast<int>(i));
    }
    flush();

    std::vector<Clause> out;
    for (auto& s : segs) {
        // A plain "instead" inside a clause separates what is replaced from its replacement.
        std::vector<std::vector<int>> parts;
        std::vector<bool> replaceFlags;
        std::vector<int> part;
        bool flag = false;
        for (size_t k = 0; k < s.size(); ++k) {
            T& x = t[static_cast<size_t>(s[k])];
            if (x.key == "instead") {
                x.role = "connective";
                x.detail = "instead (replace)";
                x.used = true;
                if (part.empty()) {
                    flag = true;
                } else if (k + 1 == s.size()) {
                    flag = true;
                } else {
                    parts.push_back(part);
                    replaceFlags.push_back(flag);
                    part.clear();
                    flag = true;
                }
                continue;
            }
            part.push_back(s[k]);
        }
        if (!part.empty()) {
            parts.push_back(part);
            replaceFlags.push_back(flag);
        } else if (flag && !out.empty() && parts.empty()) {
            out.back().replace = true;
        }
        for (size_t pi = 0; pi < parts.size(); ++pi) {
            Clause cl;
            cl.replace = replaceFlags[pi];
            const auto& ps = parts[pi];
            // Window clause: from an intro word to the end ("..., while waving").
            for (size_t k = 0; k < ps.size(); ++k) {
                T& x = t[static_cast<size_t>(ps[k])];
                auto wi = c.E.windowIntro.find(x.key);
                if (wi == c.E.windowIntro.end() || !cl.windowToks.empty() || !cl.replaced.empty()) {
                    cl.toks.push_back(ps[k]);
                    continue;
                }
                bool last = k + 1 == ps.size();
                const T* next = last ? nullptr : &t[static_cast<size_t>(ps[k + 1])];
                // "twice as fast", "as high as": a comparison, not a window; "once" counts unless it leads.
                if (last || (x.key == "as" && next && (isCue(c, *next) || next->key == "like" || next->key == "much" || next->key == "well" || next->key == "if")) ||
                    (x.key == "once" && k > 0)) {
                    cl.toks.push_back(ps[k]);
                    continue;
                }
                cl.windowIntro = wi->second;
                x.role = "window";
                x.detail = wi->second;
                x.used = true;
                for (size_t q = k + 1; q < ps.size(); ++q) cl.windowToks.push_back(ps[q]);
                break;
            }
            // "instead of Y": Y runs through gerunds, parts, objects and fillers; a base-form
            // verb or a modifier starts the replacement again ("instead of throwing move arms").
            std::vector<int> main;
            for (size_t k = 0; k < cl.toks.size(); ++k) {
                T& x = t[static_cast<size_t>(cl.toks[k])];
                if (x.key != "instead_of" || !cl.replaced.empty()) {
                    main.push_back(cl.toks[k]);
                    continue;
                }
                x.role = "connective";
                x.detail = "instead of (replaced)";
                x.used = true;
                cl.replace = true;
                size_t q = k + 1;
                bool sawAction = false;
                for (; q < cl.toks.size(); ++q) {
                    const T& y = t[static_cast<size_t>(cl.toks[q])];
                    bool gerund = y.surface.size() > 4 && y.surface.compare(y.surface.size() - 3, 3, "ing") == 0;
                    bool verb = isVerbish(c, y) && !gerund && !y.comboPart && (y.anchor || y.action.empty());
                    bool verbWord = c.E.verbs.count(y.key) && !gerund;
                    if (sawAction && (verb || verbWord || c.E.magnitudes.count(y.key) || c.E.cues.count(y.key))) break;
                    if (!sawAction && q > k + 1 && verb && !c.V.parts.count(y.lemma)) break;
                    if (!y.action.empty() || gerund) sawAction = true;
                    cl.replaced.push_back(cl.toks[q]);
                }
                for (; q < cl.toks.size(); ++q) main.push_back(cl.toks[q]);
                break;
            }
            cl.toks = main;
            out.push_back(cl);
        }
    }
    // "instead of Y, X": the clause that is only "instead of Y" hands Y to the next one.
    for (size_t i = 0; i + 1 < out.size(); ++i) {
        bool onlyY = !out[i].replaced.empty() && std::all_of(out[i].toks.begin(), out[i].toks.end(), [&](int g) {
            const T& y = t[static_cast<size_t>(g)];
            return gapWords().count(y.key) || c.V.fillers.count(y.lemma);
        });
        if (onlyY && out[i + 1].replaced.empty()) {
            out[i + 1].replaced = out[i].replaced;
            out[i + 1].replace = true;
            out[i].replaced.clear();
        }
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] clause analysis
// ---------------------------------------------------------------------------------------------

struct PartHit {
    int tok = -1;
    PartSet parts = 0;
    std::string cls;     // arm, leg, head, spine, root, body
    bool sideGiven = false;
    bool otherSide = false;  // "the other hand", "opposite leg"
};

const std::set<std::string>& decreasing() {
    static const std::set<std::string> d = {"slower", "lower", "less", "narrower", "smaller", "shorter", "smaller_steps", "fewer"};
    return d;
}

PartSet classParts(const std::string& cls, std::optional<Side> side) {
    auto pick = [&](Part l, Part r) {
        if (!side || *side == Side::Both) return partBit(l) | partBit(r);
        return partBit(*side == Side::Left ? l : r);
    };
    if (cls == "arm") return pick(Part::LeftArm, Part::RightArm);
    if (cls == "leg") return pick(Part::LeftLeg, Part::RightLeg);
    if (cls == "head") return partBit(Part::Head);
    if (cls == "spine") return partBit(Part::Spine);
    if (cls == "root") return partBit(Part::Root);
    if (cls == "lower_body") return kLegsAndRoot;
    return 0;
}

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

    std::string partClass(size_t p) {
        const T& x = at(p);
        if (x.key == "body" || x.lemma == "body") {
            if (p > 0 && is(p - 1, {"upper"})) return "spine";
            if (p > 0 && is(p - 1, {"lower"})) return "lower_body";
            return "";
        }
        if (x.lemma == "upper body" || x.lemma == "upper torso") return "spine";
        if (x.lemma == "lower body") return "lower_body";
        if (x.key == "back" || x.lemma == "back") {
            bool owned = p > 0 && (gapWords().count(key(p - 1)) || is(p - 1, {"upper", "lower"}));
            return owned ? "spine" : "";
        }
        if (x.lemma == "shoulder" && p > 0 && is(p - 1, {"to", "at"})) return "";  // "to shoulder" is a height
        auto it = V.parts.find(x.lemma);
        if (it == V.parts.end()) it = V.parts.find(x.key);
        return it == V.parts.end() ? "" : it->second;
    }

    void findParts() {
        for (size_t p = 0; p < idx.size(); ++p) {
            std::string cls = partClass(p);
            if (cls.empty()) {
                // A merged phrase ("wave arms", "hand on your hip") names its part inside.
                std::vector<std::string> pieces = splitSpaces(at(p).surface);
                if (pieces.size() < 2 || at(p).editPhrase) continue;
                std::optional<Side> side;
                for (size_t k = 0; k < pieces.size(); ++k) {
                    std::string lk = V.lookup(pieces[k]).key;
                    if (lk == "left" || lk == "right" || lk == "both") side = lk == "left" ? Side::Left : lk == "right" ? Side::Right : Side::Both;
                    auto it = V.parts.find(lk);
                    if (it == V.parts.end()) continue;
                    if (!side && pieces[k].back() == 's') side = Side::Both;
                    PartHit h;
                    h.tok = static_cast<int>(p);
                    h.cls = it->second;
                    h.sideGiven = side && *side != Side::Both;
                    h.parts = classParts(h.cls, side);
                    parts.push_back(h);
                    break;
                }
                continue;
            }
            PartHit h;
            h.tok = static_cast<int>(p);
            h.cls = cls;
            std::optional<Side> side;
            for (long q = static_cast<long>(p) - 1; q >= 0 && q >= static_cast<long>(p) - 3; --q) {
                const T& y = at(static_cast<size_t>(q));
                if (is(static_cast<size_t>(q), {"upper", "lower", "raised", "extended", "free", "bent", "straight"})) continue;
                auto sw = E.sideWords.find(y.key);
                if (sw != E.sideWords.end() && (y.key == "left" || y.key == "right")) {
                    side = sw->second == "left" ? Side::Left : Side::Right;
                    mark(static_cast<size_t>(q), "side", sw->second);
                } else if (y.key == "both") {
                    side = Side::Both;
                    mark(static_cast<size_t>(q), "side", "both");
                } else if (E.other.count(y.key)) {
                    h.otherSide = true;
                }
                break;
            }
            const T& x = at(p);
            // "hands closer to the face", "left hand on the right shoulder": a later part after
            // a preposition is where the first one goes, not what moves.
            if (!parts.empty()) {
                static const std::set<std::string> preps = {"to", "towards", "toward", "near", "on", "at", "above", "over", "below", "behind", "next", "by", "beside",
                                                            "around", "against", "under", "in", "front_of", "from", "close", "closer", "touching", "touch", "onto", "into", "reach", "tap", "pat", "of"};
                bool target = false;
                for (long q = static_cast<long>(p) - 1; q >= 0 && q >= static_cast<long>(p) - 4; --q) {
                    const T& y = at(static_cast<size_t>(q));
                    if (preps.count(y.key) || preps.count(y.lemma)) {
                        target = true;
                        break;
                    }
                    if (!(gapWords().count(y.key) || E.sideWords.count(y.key) || y.key == "of" || y.key == "both" || E.other.count(y.key) || y.role == "side")) break;
                }
                if (target) {
                    std::string t = x.lemma;
                    if (side) t = std::string(*side == Side::Left ? "left_" : *side == Side::Right ? "right_" : "") + t;
                    targets.push_back({static_cast<int>(p), t});
                    mark(p, "part", "target " + t);
                    continue;
                }
            }
            bool plural = x.surface.size() > 1 && x.surface.back() == 's' && x.surface != x.lemma && x.surface != "hips";
            if (!side && (plural || x.lemma == "hip")) side = Side::Both;
            h.sideGiven = side.has_value() && *side != Side::Both;
            if (!side && (cls == "arm" || cls == "leg") && !h.otherSide && !bothNoted) {
                c.note("'" + x.surface + "' without a side: both " + cls + "s (the operator uses the one the clip moves)");
                bothNoted = true;
            }
            h.parts = classParts(cls, side);
            mark(p, "part", partSetToString(h.parts));
            parts.push_back(h);
        }
    }

    PartSet partSet() {
        PartSet s = 0;
        for (const auto& h : parts) s |= h.parts;
        return s;
    }

    // -- magnitudes --------------------------------------------------------------------------
    std::vector<bool> magUsed;

    Magnitude magnitudeFor(size_t p, bool decreasingDetail) {
        Magnitude m;
        float s = 1.4f;
        std::string words;
        auto take = [&](size_t q) {
            magUsed[q] = true;
            words += (words.empty() ? "" : " ") + at(q).surface;
            mark(q, "magnitude", "");
        };
        bool found = false;
        // Before the cue (within 3 words), then after it (within 2).
        for (long q = static_cast<long>(p) - 1; q >= 0 && q >= static_cast<long>(p) - 3 && !found; --q) {
            size_t u = static_cast<size_t>(q);
            if (magUsed[u]) break;
            const T& y = at(u);
            if (y.number && valid(q + 1) && E.repeatUnits.count(key(u + 1)) && u + 1 < p) {
                s = static_cast<float>(std::clamp(y.value, 1.0, 10.0));
                take(u);
                take(u + 1);
                found = true;
                break;
            }
            auto mg = E.magnitudes.find(y.key);
            if (mg != E.magnitudes.end() && y.key != "more") {
                s = mg->second;
                take(u);
                found = true;
                // "a bit more": the more belongs here too.
                if (u + 1 < p && key(u + 1) == "more") take(u + 1);
                break;
            }
            if (!(gapWords().count(y.key) || y.key == "as" || y.key == "more" || y.key == "even" || y.key == "just" || y.key == "the" || y.key == "bit")) break;
        }
        for (size_t q = p + 1; q < idx.size() && q <= p + 3 && !found; ++q) {
            if (magUsed[q]) break;
            auto mg = E.magnitudes.find(key(q));
            if (mg != E.magnitudes.end() && key(q) != "more" && key(q) != "twice" && key(q) != "half" && key(q) != "thrice") {
                s = mg->second;
                take(q);
                found = true;
            } else if (!gapWords().count(key(q)) && !E.directions.count(key(q)) && !E.sideWords.count(key(q)) && partClass(q).empty() && key(q) != "both" &&
                       !E.fillers.count(key(q))) {
                break;
            }
        }
        if (words.find("half") != std::string::npos && words.find("half") == 0) decreasingDetail = !decreasingDetail;
        m.factor = decreasingDetail ? 1.0f / s : s;
        m.words = words;
        // Lengths and angles anywhere in the clause.
        for (size_t q = 0; q < idx.size(); ++q) {
            const T& y = at(q);
            if (!y.number || !valid(static_cast<long>(q) + 1)) continue;
            auto u = V.units.find(key(q + 1));
            if (u == V.units.end()) u = V.units.find(at(q + 1).lemma);
            if (u == V.units.end()) continue;
            static const std::map<std::string, double> metres = {{"meter", 1.0}, {"centimeter", 0.01}, {"millimeter", 0.001}, {"foot", 0.3048}, {"yard", 0.9144}, {"inch", 0.0254}};
            if (auto mt = metres.find(u->second); mt != metres.end()) {
                m.meters = static_cast<float>(y.value * mt->second);
                mark(q, "magnitude", "meters");
                mark(q + 1, "magnitude", "meters");
            } else if (u->second == "degree") {
                m.degrees = static_cast<float>(y.value);
                mark(q, "magnitude", "degrees");
                mark(q + 1, "magnitude", "degrees");
            }
        }
        return m;
    }

    // -- operators ---------------------------------------------------------------------------
    EditOperator& emit(EditOp op, const std::string& detail, size_t cuePos, bool withParts = true) {
        EditOperator o;
        o.op = op;
        named(o, detail);
        o.parts = withParts ? partSet() : 0;
        o.magnitude = magnitudeFor(cuePos, decreasing().count(detail) > 0);
        o.words.push_back(at(cuePos).surface);
        if (!o.magnitude.words.empty()) o.words.insert(o.words.begin(), o.magnitude.words);
        std::string role = std::string(editOpName(op)) + (detail.empty() ? "" : " " + detail);
        mark(cuePos, "operator", role);
        ops.push_back(o);
        return ops.back();
    }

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
    std::string verbClassOf(size_t p) {
        const T& x = at(p);
        // Generic verbs keep their own class: "put"/"bring"/"move" + arm is a movement of the
        // arm, not a raise; "keep"/"hold" describe a state.
        std::string wc = wordVerbClass(p);
        if (!wc.empty()) return wc;
        // "to the side" is a direction even where the prompt parser made it a side step; "head
        // up" is the head, not "head (go) up".
        if (E.directions.count(x.key) || E.sideWords.count(x.key) || V.parts.count(x.lemma)) return "";
        if (!x.action.empty()) {
            if (auto a = E.actionClasses.find(x.action); a != E.actionClasses.end()) return a->second;
        }
        if (auto v = E.verbs.find(x.key); v != E.verbs.end()) return v->second;
        if (auto v = E.verbs.find(x.lemma); v != E.verbs.end()) return v->second;
        if (!x.action.empty()) return "action";
        return "";
    }

    std::optional<std::string> directionAt(size_t p) {
        const T& x = at(p);
        if (auto d = E.directions.find(x.key); d != E.directions.end()) {
            if (d->second == "backward" && x.key == "back" && partClass(p) == "spine") return std::nullopt;
            return d->second;
        }
        if (auto s = E.sideWords.find(x.key); s != E.sideWords.end()) return s->second;
        return std::nullopt;
    }

    ActionSpec specFor(size_t p) {
        const T& x = at(p);
        for (const auto& step : c.steps)
            for (const auto& a : step)
                if (a.action == x.action && std::find(a.words.begin(), a.words.end(), x.surface) != a.words.end()) return a;
        ActionSpec s;
        s.action = x.action;
        if (const ActionInfo* info = actionCatalog().find(x.action)) s.parts = actionCatalog().partsFor(*info, std::nullopt);
        s.words = {x.surface};
        return s;
    }

    void run(bool elliptic) {
        magUsed.assign(idx.size(), false);
        findParts();
        // Pronoun objects take the previous clause's parts ("lower them faster").
        bool hasVerb = false;
        for (size_t p = 0; p < idx.size(); ++p)
            if (!verbClassOf(p).empty() && verbClassOf(p) != "use") hasVerb = true;
        if (parts.empty() && prev.hasParts) {
            auto pronoun = [&](size_t p) {
                if (is(p, {"them", "it", "they", "those", "both"})) return true;
                for (const auto& w : splitSpaces(at(p).surface))
                    if (w == "them" || w == "it") return at(p).surface.find(' ') != std::string::npos;
                return false;
            };
            for (size_t p = 0; p < idx.size(); ++p)
                if (pronoun(p) && (p > 0 || !hasVerb || at(p).surface.find(' ') != std::string::npos)) {
                    PartHit h;
                    h.tok = static_cast<int>(p);
                    h.parts = prev.parts;
                    h.cls = "pronoun";
                    parts.push_back(h);
                    if (at(p).surface.find(' ') == std::string::npos) mark(p, "part", partSetToString(prev.parts) + " (from before)");
                    break;
                }
            if (parts.empty() && elliptic && !hasVerb) {
                PartHit h;
                h.parts = prev.parts;
                h.cls = "inherited";
                parts.push_back(h);
            }
        }
        state.parts = partSet();
        state.hasParts = !parts.empty();

        // Verb class and the action a modifier scopes to.
        std::string vclass;
        int vpos = -1;
        std::string scope;
        int scopePos = -1;
        bool keepSeen = false;
        for (size_t p = 0; p < idx.size(); ++p) {
            std::string vc = verbClassOf(p);
            if (vc == "keep") keepSeen = true;
            // "keep the arm extended": a state after keep/hold, not a verb of its own.
            const std::string& sf = at(p).surface;
            bool participle = sf.size() > 3 && sf.compare(sf.size() - 2, 2, "ed") == 0;
            if (keepSeen && (participle || E.straight.count(at(p).key) || E.still.count(at(p).key))) {
                at(p).action.clear();
                continue;
            }
            if (vc.empty() || vc == "use" || vc == "keep" || vc == "add" || vc == "start" || vc == "end" || vc == "repeat") continue;
            if (vc == "move" && !vclass.empty()) continue;
            if (vclass.empty() || vclass == "move") {
                vclass = vc;
                vpos = static_cast<int>(p);
            }
            if (!at(p).action.empty() && at(p).anchor && scope.empty() && at(p).action != "idle") {
                scope = at(p).action;
                scopePos = static_cast<int>(p);
            }
        }
        if (vclass.empty() && elliptic && !hasVerb) {
            vclass = prev.verbClass;
            scope = prev.scopeAction;
        }
        if ((vclass == "turn" || vclass == "travel") && limbOnly()) vclass = "extend";
        state.verbClass = vclass;
        state.scopeAction = scope;

        size_t before = ops.size();
        int negPos = -1;
        for (size_t p = 0; p < idx.size(); ++p)
            if (E.negations.count(key(p))) {
                negPos = static_cast<int>(p);
                mark(p, "negation", "");
                break;
            }
        bool limiter = false;
        if (negPos >= 0)
            for (size_t p = static_cast<size_t>(negPos) + 1; p < idx.size(); ++p)
                if (E.limiters.count(key(p)) && !(key(p) == "as" && valid(static_cast<long>(p) + 1) && key(p + 1) == "if")) {
                    limiter = true;
                    mark(p, "magnitude", "limits (less)");
                }
        auto negated = [&](size_t p) { return negPos >= 0 && static_cast<int>(p) > negPos; };
        // "don't sit down completely", "not so high": a negated comparative is its opposite.
        auto invert = [&](size_t p) { return negated(p); };

        bool strideNoun = false, speedNoun = false;
        for (size_t p = 0; p < idx.size(); ++p) {
            if (E.strideNouns.count(key(p)) || E.strideNouns.count(at(p).lemma) || key(p) == "stride") strideNoun = true;
            if (E.speedNouns.count(key(p))) speedNoun = true;
        }
        bool turnVerb = vclass == "turn";

        // Repetitions first: they claim numbers, "more" and "times".
        for (size_t p = 0; p < idx.size(); ++p) {
            T& x = at(p);
            if (x.used) continue;
            if (x.key == "one_more" || x.key == "more_times") {
                EditOperator& o = emit(EditOp::Repetitions, "add", p, false);
                o.magnitude.count = 1;
                if (valid(static_cast<long>(p) + 1) && (E.repeatUnits.count(key(p + 1)) || E.strideNouns.count(key(p + 1)))) mark(p + 1, "operator", "repetitions unit");
                continue;
            }
            if (x.key == "fewer_times") {
                EditOperator& o = emit(EditOp::Repetitions, "remove", p, false);
                o.magnitude.count = 1;
                continue;
            }
            if (x.number && valid(static_cast<long>(p) + 1) && (key(p + 1) == "more" || key(p + 1) == "extra" || key(p + 1) == "additional" || key(p + 1) == "less" || key(p + 1) == "fewer")) {
                bool add = key(p + 1) == "more" || key(p + 1) == "extra" || key(p + 1) == "additional";
                // "two more steps", "one more time", "2 more" - but not "one more step forward" as stride.
                EditOperator o;
                o.op = EditOp::Repetitions;
                o.detail = add ? RepetitionKind::Add : RepetitionKind::Remove;
                o.magnitude.count = static_cast<int>(std::clamp(std::round(x.value), 1.0, 100.0));
                o.words = {x.surface, at(p + 1).surface};
                mark(p, "magnitude", "count");
                mark(p + 1, "operator", "repetitions " + detailName(o));
                if (valid(static_cast<long>(p) + 2) && (E.repeatUnits.count(key(p + 2)) || E.strideNouns.count(key(p + 2)))) {
                    o.words.push_back(at(p + 2).surface);
                    mark(p + 2, "operator", "repetitions unit");
                }
                ops.push_back(o);
                continue;
            }
            bool countWord = x.key == "once" || x.key == "twice" || x.key == "thrice";
            bool timesAfter = x.number && valid(static_cast<long>(p) + 1) && (E.repeatUnits.count(key(p + 1)) || at(p + 1).lemma == "time");
            if (countWord || timesAfter) {
                // "twice as fast", "three times faster": a factor, left to the cue.
                size_t q = p + (timesAfter ? 2 : 1);
                if (valid(static_cast<long>(q)) && (key(q) == "as" || E.cues.count(key(q)) || E.styles.count(key(q)))) continue;
                if (x.key == "once" && negated(p)) continue;
                double n = countWord ? (x.key == "once" ? 1 : x.key == "twice" ? 2 : 3) : x.value;
                EditOperator o;
                o.op = EditOp::Repetitions;
                o.detail = RepetitionKind::Set;
                o.magnitude.count = static_cast<int>(std::clamp(std::round(n), 1.0, 100.0));
                o.words = {x.surface};
                mark(p, "operator", "repetitions set");
                if (timesAfter) {
                    o.words.push_back(at(p + 1).surface);
                    mark(p + 1, "operator", "repetitions set");
                }
                if (p > 0 && is(p - 1, {"only", "just"})) {
                    o.words.insert(o.words.begin(), at(p - 1).surface);
                    mark(p - 1, "operator", "repetitions set");
                }
                // "one more time" style leftovers: "more times" -> add.
                if (scopePos >= 0 && !turnVerb) {
                    o.window.kind = TimeWindow::Kind::During;
                    o.window.during = scope;
                    o.window.words = at(static_cast<size_t>(scopePos)).surface;
                }
                ops.push_back(o);
                continue;
            }
            if ((x.key == "more" || x.key == "extra" || x.key == "additional" || x.key == "fewer" || x.key == "less") && valid(static_cast<long>(p) + 1) &&
                (E.repeatUnits.count(key(p + 1)) || (E.strideNouns.count(key(p + 1)) && x.key != "less" && vclass != "travel" && false))) {
                bool add = x.key != "fewer" && x.key != "less";
                EditOperator& o = emit(EditOp::Repetitions, add ? "add" : "remove", p, false);
                o.magnitude.count = 1;
                o.magnitude.factor = 1.0f;
                mark(p + 1, "operator", "repetitions unit");
                continue;
            }
            if (x.key == "repeat" || (x.key == "again" && ops.size() == before && idx.size() <= 4)) {
                EditOperator& o = emit(EditOp::Repetitions, "add", p, false);
                o.magnitude.count = 1;
                o.magnitude.factor = 1.0f;
                continue;
            }
            if (x.key == "fewer" && !strideNoun) {
                EditOperator& o = emit(EditOp::Repetitions, "remove", p, false);
                o.magnitude.count = 1;
                o.magnitude.factor = 1.0f;
                continue;
            }
        }

        // Windows inside the clause: "at the end", "the second time", "first".
        for (size_t p = 0; p < idx.size(); ++p) {
            T& x = at(p);
            if (x.used && x.role != "window") continue;
            if (auto w = E.windows.find(x.key); w != E.windows.end()) {
                setWindow(w->second, x.surface);
                mark(p, "window", w->second);
                continue;
            }
            // The prompt parser merges "second time" into one word.
            if (auto sp = x.key.find(' '); sp != std::string::npos && E.ordinals.count(x.key.substr(0, sp)) && E.repeatUnits.count(x.key.substr(sp + 1))) {
                int n = E.ordinals.at(x.key.substr(0, sp));
                TimeWindow w;
                w.kind = n == -1 ? TimeWindow::Kind::End : TimeWindow::Kind::Occurrence;
                if (n == -1) w.from = 0.67f;
                w.occurrence = n;
                w.words = x.surface;
                window = w;
                windowSet = true;
                mark(p, "window", "occurrence");
                continue;
            }
            if (auto o = E.ordinals.find(x.key); o != E.ordinals.end()) {
                size_t q = p + 1;
                bool article = p > 0;  // "the second jump", "do second bow"; a leading "first" is a start
                if (valid(static_cast<long>(q)) && (E.repeatUnits.count(key(q)) || E.strideNouns.count(key(q)) || (!at(q).action.empty() && article) || key(q) == "one")) {
                    TimeWindow w;
                    w.kind = TimeWindow::Kind::Occurrence;
                    w.occurrence = o->second;
                    w.words = x.surface + " " + at(q).surface;
                    if (o->second == -1) {
                        w.kind = TimeWindow::Kind::End;
                        w.from = 0.67f;
                    }
                    if (!at(q).action.empty()) w.during = at(q).action;
                    window = w;
                    windowSet = true;
                    mark(p, "window", "occurrence");
                    if (at(q).action.empty()) mark(q, "window", "occurrence");
                    continue;
                }
                if (x.key == "first" && p == 0) {
                    setWindow("start", x.surface);
                    mark(p, "window", "start");
                }
                if ((x.key == "last" || x.key == "final") && p + 1 == idx.size()) {
                    setWindow("end", x.surface);
                    mark(p, "window", "end");
                }
            }
            // "start with/by X", "begin by", "end with", "finish by".
            std::string vc = verbClassOf(p);
            if ((vc == "start" || vc == "end") && valid(static_cast<long>(p) + 1) && is(p + 1, {"with", "by", "from", "in", "on"})) {
                setWindow(vc == "start" ? "start" : "end", x.surface + " " + at(p + 1).surface);
                mark(p, "window", vc);
                mark(p + 1, "window", vc);
            }
        }

        // "half the speed", "double the tempo", "at twice the pace".
        for (size_t p = 0; p < idx.size(); ++p) {
            if (!E.speedNouns.count(key(p)) || at(p).used) continue;
            for (long q = static_cast<long>(p) - 1; q >= 0 && q >= static_cast<long>(p) - 3; --q) {
                const std::string& k = key(static_cast<size_t>(q));
                if (k == "half" || k == "double" || k == "twice") {
                    bool faster = k != "half";
                    EditOperator& o = emit(EditOp::Speed, faster ? "faster" : "slower", p, false);
                    o.magnitude.factor = faster ? 2.0f : 0.5f;
                    if (std::find(o.words.begin(), o.words.end(), at(static_cast<size_t>(q)).surface) == o.words.end())
                        o.words.insert(o.words.begin(), at(static_cast<size_t>(q)).surface);
                    mark(static_cast<size_t>(q), "magnitude", faster ? "x2" : "x0.5");
                    break;
                }
                if (!gapWords().count(k)) break;
            }
        }

        // Cues: speed, height, amplitude, style, timing, generic more/less.
        for (size_t p = 0; p < idx.size(); ++p) {
            T& x = at(p);
            if (x.used) continue;
            if (!x.action.empty() && x.key != "lower" && x.key != "hold" && x.key != "pause" && x.key != "wait") continue;
            // "lower the arm": a verb (Height lower on what follows); "lower arms later" scopes.
            auto st = E.styles.find(x.key);
            if (st == E.styles.end() && !E.cues.count(x.key)) {
                if (auto ps = V.styles.find(x.lemma); ps != V.styles.end() && !E.cues.count(x.lemma)) {
                    EditOperator& o = emit(EditOp::Style, ps->second, p, false);
                    styleLess(o, p);
                }
                continue;
            }
            if (st != E.styles.end()) {
                // "more naturally", "less stiff"
                EditOperator& o = emit(EditOp::Style, st->second, p, false);
                styleLess(o, p);
                continue;
            }
            auto [op, detail] = E.cues.at(x.key);
            bool inv = invert(p);
            if (op == "speed") {
                std::string d = inv ? (detail == "faster" ? "slower" : "faster") : detail;
                EditOperator& o = emit(EditOp::Speed, d, p, false);
                if (x.key == "slow_motion") o.magnitude.factor = 0.4f;
                if (x.key == "very_fast") o.magnitude.factor = 1.8f;
                if (x.key == "very_slow") o.magnitude.factor = 1.0f / 1.8f;
                scoped(o, scope, scopePos, "");
                continue;
            }
            if (op == "height") {
                if (x.key == "lower" && isVerbUse(p)) {
                    vclass = vclass.empty() || vclass == "move" ? "lower" : vclass;
                    mark(p, "action", "lower (verb)");
                    at(p).used = false;
                    lowerVerb = static_cast<int>(p);
                    continue;
                }
                if (speedNoun && !strideNoun) {
                    EditOperator& o = emit(EditOp::Speed, detail == "higher" ? "faster" : "slower", p, false);
                    scoped(o, scope, scopePos, "");
                    continue;
                }
                std::string d = inv ? (detail == "higher" ? "lower" : "higher") : detail;
                if (verbNear(p).first == "look") {
                    EditOperator& o = emit(EditOp::Posture, d == "higher" ? "look_up" : "look_down", p);
                    o.parts = partBit(Part::Head);
                    markVerb("look");
                    continue;
                }
                if (turnVerb || (strideNoun && vclass == "travel")) {
                    EditOperator& o = emit(turnVerb ? EditOp::TurnScale : EditOp::Stride,
                                           turnVerb ? (d == "higher" ? "more" : "less") : (d == "higher" ? "longer_steps" : "smaller_steps"), p);
                    o.magnitude.factor = d == "higher" ? std::max(o.magnitude.factor, 1.0f / o.magnitude.factor) : std::min(o.magnitude.factor, 1.0f / o.magnitude.factor);
                    continue;
                }
                EditOperator& o = emit(EditOp::Height, d, p);
                scoped(o, scope, scopePos, "raise");
                continue;
            }
            if (op == "timing") {
                std::string d = detail;
                if (d == "hold" || d == "pause") {
                    holdCandidates.push_back(p);
                    continue;
                }
                bool stopVerb = vclass == "stop" || vclass == "end" || anyKey({"stop", "end", "finish", "halt"});
                if (d == "start_earlier" && stopVerb) d = "truncate";
                if (d == "start_later" && stopVerb) d = "end_later";  // "stop jumping later": it lasts longer
                EditOperator& o = emit(EditOp::Timing, d, p, true);
                scoped(o, scope, scopePos, "");
                continue;
            }
            if (op == "mirror") {
                emit(EditOp::Mirror, "", p, false);
                continue;
            }
            if (op == "direction") {
                directionCues.push_back(p);
                continue;
            }
            if (op == "amplitude" && detail == "narrower" && (x.key == "closer" || x.key == "nearer") && !parts.empty()) {
                const std::pair<int, std::string>* tgt = nullptr;
                for (const auto& t : targets)
                    if (t.first > static_cast<int>(p) && t.first <= static_cast<int>(p) + 4) tgt = &t;
                if (tgt) {
                    EditOperator& o = emit(EditOp::Posture, "place:" + tgt->second, p);
                    o.magnitude.factor = inv ? 1.0f / 1.4f : std::max(o.magnitude.factor, 1.0f / o.magnitude.factor);
                    o.words.push_back(at(static_cast<size_t>(tgt->first)).surface);
                    continue;
                }
            }
            if (op == "amplitude" || op == "generic") {
                // "more energetic", "less quickly": the next word carries the operator.
                if ((detail == "more" || detail == "less") && valid(static_cast<long>(p) + 1) &&
                    (E.styles.count(key(p + 1)) || V.styles.count(at(p + 1).lemma) || (E.cues.count(key(p + 1)) && E.cues.at(key(p + 1)).first != "generic"))) {
                    mark(p, "magnitude", detail == "less" ? "inverts the next word" : "");
                    if (detail == "less") lessBefore.insert(p + 1);
                    magUsed[p] = true;
                    continue;
                }
                std::string d = detail;
                bool dec = decreasing().count(d) > 0;
                if (lessBefore.count(p)) dec = !dec;
                if (inv) dec = !dec;
                if (d == "longer" || d == "shorter") {
                    bool longer = (d == "longer") != (lessBefore.count(p) > 0);
                    if (strideNoun || vclass == "travel") {
                        emit(EditOp::Stride, longer ? "longer_steps" : "shorter", p);
                    } else if (vclass == "keep" || anyVerbClass("keep") || anyKey({"hold", "stay", "pause", "wait", "remain"}) || !holdCandidates.empty()) {
                        emit(EditOp::Timing, longer ? "hold" : "truncate", p);
                    } else {
                        emit(EditOp::Amplitude, longer ? "more" : "less", p);
                    }
                    continue;
                }
                if (d == "fewer") continue;
                auto [nv, np] = verbNear(p);
                if (nv.empty()) {
                    nv = vclass;
                    np = vpos;
                }
                resolveGeneric(p, d, dec, nv, np, strideNoun, speedNoun, scope, scopePos);
                continue;
            }
        }

        // Verb-driven operators when no cue named the change: posture verbs, raise/lower
        // verbs, turns and travel with a direction, look.
        bool cueOps = std::any_of(ops.begin() + static_cast<long>(before), ops.end(), [](const EditOperator& o) { return o.op != EditOp::Repetitions; });
        verbOps(vclass, vpos, cueOps, negPos, scope, scopePos);

        // Side and direction words: other/opposite, switch, use the left hand, directions.
        sidesAndDirections(vclass, negPos);

        // keep / hold / stay + still | straight | up | down | height | place.
        keepOps(negPos);

        // Negation: suppress what follows (or reduce it: "don't move so much").
        if (negPos >= 0) negationOps(static_cast<size_t>(negPos), limiter, before, vclass);

        // Hold / pause words that named no other operator ("hold it", "pause in the middle").
        for (size_t p : holdCandidates) {
            if (at(p).used) continue;
            std::string d = E.cues.at(key(p)).second;
            bool otherOps = ops.size() > before;
            if (d == "hold" && otherOps) {
                mark(p, "filler", "light verb");
                continue;
            }
            EditOperator& o = emit(EditOp::Timing, d, p, true);
            scoped(o, "", -1, "");
        }

        // An action that no operator used: added ("and wave at the end", "add a jump").
        addActions(before, negPos, scopePos);

        // A generic verb in a clause that changed something is the clip's own movement.
        if (ops.size() > before)
            for (size_t p = 0; p < idx.size(); ++p)
                if (!at(p).used && (wordVerbClass(p) == "move" || wordVerbClass(p) == "travel" || wordVerbClass(p) == "keep"))
                    mark(p, "action", "the clip's movement");
        // Identical operators from repeated words ("apart at shoulder width") are one.
        for (size_t k = before + 1; k < ops.size();) {
            bool dup = false;
            for (size_t m = before; m < k && !dup; ++m)
                dup = ops[m].op == ops[k].op && ops[m].detail == ops[k].detail && ops[m].target == ops[k].target && ops[m].parts == ops[k].parts && ops[m].window.kind == ops[k].window.kind &&
                      ops[m].window.during == ops[k].window.during && (ops[m].action.has_value() == ops[k].action.has_value()) &&
                      (!ops[m].action || ops[m].action->action == ops[k].action->action);
            if (dup) {
                ops.erase(ops.begin() + static_cast<long>(k));
            } else {
                ++k;
            }
        }
        // The clause's window on everything it produced.
        if (windowSet)
            for (size_t k = before; k < ops.size(); ++k)
                if (ops[k].window.kind == TimeWindow::Kind::Whole || ops[k].window.kind == TimeWindow::Kind::During) {
                    // An explicit time ("at the end") wins over a verb's scope; the Occurrence of a
                    // named action keeps it ("the second jump").
                    if (ops[k].window.kind == TimeWindow::Kind::During && window.kind == TimeWindow::Kind::Occurrence && window.during.empty())
                        window.during = ops[k].window.during;
                    ops[k].window = window;
                }
    }

    ClauseState state;
    int lowerVerb = -1;
    std::vector<size_t> holdCandidates, directionCues;
    std::set<size_t> lessBefore;

    // The verb a comparative belongs to: the nearest one before it, else after it ("turn less,
    // bend down a bit more").
    std::pair<std::string, int> verbNear(size_t p) {
        auto ok = [&](size_t q) {
            std::string vc = verbClassOf(q);
            return !(vc.empty() || vc == "use" || vc == "keep" || vc == "add" || vc == "start" || vc == "end" || vc == "repeat" || vc == "switch" ||
                     vc == "mirror" || vc == "stop" || vc == "wait");
        };
        for (long q = static_cast<long>(p) - 1; q >= 0; --q)
            if (ok(static_cast<size_t>(q))) return {verbClassOf(static_cast<size_t>(q)), static_cast<int>(q)};
        for (size_t q = p + 1; q < idx.size(); ++q)
            if (ok(q)) return {verbClassOf(q), static_cast<int>(q)};
        return {"", -1};
    }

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

    void setWindow(const std::string& kind, const std::string& words) {
        TimeWindow w;
        if (kind == "start") {
            w.kind = TimeWindow::Kind::Start;
            w.to = 0.33f;
        } else if (kind == "end") {
            w.kind = TimeWindow::Kind::End;
            w.from = 0.67f;
        } else if (kind == "middle") {
            w.kind = TimeWindow::Kind::Middle;
            w.from = 0.33f;
            w.to = 0.67f;
        }
        w.words = words;
        window = w;
        windowSet = true;
    }

    void styleLess(EditOperator& o, size_t p) {
        if (lessBefore.count(p) || (p > 0 && key(p - 1) == "less")) {
            o.magnitude.factor = 1.0f / o.magnitude.factor;
            if (p > 0 && key(p - 1) == "less") {
                o.words.insert(o.words.begin(), at(p - 1).surface);
                mark(p - 1, "magnitude", "inverts the next word");
            }
        }
    }

    // A modifier of a verb ("stand up faster") applies while that action happens, unless the
    // verb is the operator's own kind ("raise higher": the raise is what changes).
    void scoped(EditOperator& o, const std::string& scope, int scopePos, const std::string& ownClass) {
        if (scope.empty() || scopePos < 0) return;
        std::string cls = verbClassOf(static_cast<size_t>(scopePos));
        if (!ownClass.empty() && cls == ownClass) return;
        // A generic verb ("raise your hand faster", "move arms wider") is the clip's movement
        // itself, not a phase of it; and a cue never scopes itself ("arms lower").
        static const std::set<std::string> generic = {"raise", "lift", "elevate", "extend", "stretch", "spread", "open", "move", "bring", "put", "place", "position",
                                                      "set", "shift", "take", "get", "hold", "keep", "lower", "drop", "reach", "hands_up", "put_down", "do", "make", "go"};
        const T& sv = at(static_cast<size_t>(scopePos));
        if (generic.count(sv.key) || generic.count(sv.lemma) || o.words.front() == sv.surface || E.strideNouns.count(sv.lemma) || E.strideNouns.count(sv.key)) {
            if (!sv.used) mark(static_cast<size_t>(scopePos), "action", scope + " (the clip's movement)");
            return;
        }
        if (std::find(o.words.begin(), o.words.end(), sv.surface) != o.words.end()) return;
        if (at(static_cast<size_t>(scopePos)).role == "unused" || at(static_cast<size_t>(scopePos)).role == "action") mark(static_cast<size_t>(scopePos), "action", scope + " (scope)");
        o.window.kind = TimeWindow::Kind::During;
        o.window.during = scope;
        o.window.words = at(static_cast<size_t>(scopePos)).surface;
        o.words.push_back(at(static_cast<size_t>(scopePos)).surface);
    }

    void resolveGeneric(size_t p, const std::string& d, bool dec, const std::string& vclass, int vpos, bool strideNoun, bool speedNoun,
                        const std::string& scope, int scopePos) {
        bool more = !dec;
        if (d == "wider" || d == "narrower" || d == "bigger" || d == "smaller") {
            bool grow = d == "wider" || d == "bigger";
            if (dec != (decreasing().count(d) > 0)) grow = !grow;
            if (vclass == "turn") {
                emit(EditOp::TurnScale, grow ? "more" : "less", p);
                fixFactor(grow);
                return;
            }
            if (strideNoun && (d == "bigger" || d == "smaller")) {
                emit(EditOp::Stride, grow ? "longer_steps" : "smaller_steps", p);
                fixFactor(grow);
                return;
            }
            EditOperator& o = emit(EditOp::Amplitude, grow ? (d == "narrower" ? "wider" : d == "smaller" ? "bigger" : d) : (d == "wider" ? "narrower" : d == "bigger" ? "smaller" : d), p);
            fixFactor(grow);
            scoped(o, scope, scopePos, "extend");
            return;
        }
        if (speedNoun) {
            EditOperator& o = emit(EditOp::Speed, more ? "faster" : "slower", p, false);
            fixFactor(more);
            scoped(o, scope, scopePos, "");
            return;
        }
        if (vclass == "bend" || (d == "deeper" && vclass != "turn")) {
            bool knees = anyPartClass("leg") && !anyPartClass("arm");
            EditOperator& o = emit(EditOp::Posture, knees ? "knees_bent" : "bend", p);
            fixFactor(more);
            if (vpos >= 0) consumeVerb(static_cast<size_t>(vpos), o);
            return;
        }
        if (vclass == "knees") {
            EditOperator& o = emit(EditOp::Posture, "knees_bent", p);
            fixFactor(more);
            if (vpos >= 0) consumeVerb(static_cast<size_t>(vpos), o);
            return;
        }
        if (vclass == "lean") {
            EditOperator& o = emit(EditOp::Posture, leanDetail(), p);
            fixFactor(more);
            if (vpos >= 0) consumeVerb(static_cast<size_t>(vpos), o);
            return;
        }
        if (vclass == "turn") {
            EditOperator& o = emit(EditOp::TurnScale, more ? "more" : "less", p);
            fixFactor(more);
            if (vpos >= 0) consumeVerb(static_cast<size_t>(vpos), o);
            return;
        }
        if (vclass == "raise" || vclass == "lower") {
            bool up = (vclass == "raise") == more;
            EditOperator& o = emit(EditOp::Height, up ? "higher" : "lower", p);
            o.magnitude.factor = up ? std::max(o.magnitude.factor, 1.0f / o.magnitude.factor) : std::min(o.magnitude.factor, 1.0f / o.magnitude.factor);
            if (vpos >= 0) consumeVerb(static_cast<size_t>(vpos), o);
            return;
        }
        bool limbSubject = !parts.empty() && !anyPartClass("leg") && !anyPartClass("lower_body") && !anyPartClass("root");
        if ((vclass == "travel" && !limbSubject) || strideNoun || (vclass == "jump" && d == "further")) {
            EditOperator& o = emit(EditOp::Stride, more ? "further" : "shorter", p);
            fixFactor(more);
            if (vpos >= 0 && vclass == "jump") scoped(o, scope, scopePos, "");
            return;
        }
        EditOperator& o = emit(EditOp::Amplitude, more ? "more" : "less", p);
        fixFactor(more);
        scoped(o, scope, scopePos, "extend");
    }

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

    std::string leanDetail() {
        for (size_t p = 0; p < idx.size(); ++p) {
            auto d = directionAt(p);
            if (!d) continue;
            if (*d == "backward") return "lean_back";
            if (*d == "left") return "lean_left";
            if (*d == "right") return "lean_right";
            if (*d == "forward" || *d == "down") return "lean_forward";
        }
        return "lean_forward";
    }

    void verbOps(std::string& vclass, int vpos, bool cueOps, int negPos, const std::string& scope, int scopePos) {
        (void)scope;
        (void)scopePos;
        if (vpos < 0 && lowerVerb < 0) {
            // "head down", "chin up": a posture without a verb.
            headPosture(cueOps, negPos);
            return;
        }
        if (lowerVerb >= 0 && !cueOps && !(negPos >= 0 && lowerVerb > negPos)) {
            EditOperator& o = emit(EditOp::Height, "lower", static_cast<size_t>(lowerVerb));
            (void)o;
            return;
        }
        if (vpos < 0) return;
        size_t p = static_cast<size_t>(vpos);
        if (negPos >= 0 && vpos > negPos) return;
        if (at(p).used && at(p).role == "operator") return;
        if (cueOps) return;
        if (vclass == "bend" || vclass == "knees") {
            bool knees = vclass == "knees" || (anyPartClass("leg") && !anyPartClass("arm"));
            emit(EditOp::Posture, knees ? "knees_bent" : "bend", p);
            return;
        }
        if (vclass == "lean") {
            emit(EditOp::Posture, leanDetail(), p);
            markDirections();
            return;
        }
        if (vclass == "straighten") {
            emit(EditOp::Posture, anyPartClass("spine") ? "back_straight" : "straighten", p);
            return;
        }
        if (vclass == "look") {
            // "palm facing right": the palm's orientation, not where the head looks.
            if (key(p) == "face" && std::any_of(parts.begin(), parts.end(), [&](const PartHit& h) { return h.tok < vpos && h.cls != "head"; })) return;
            for (size_t q = p + 1; q < idx.size(); ++q) {
                auto d = directionAt(q);
                if (!d) continue;
                std::string det = *d == "down" ? "look_down" : *d == "up" ? "look_up" : *d == "left" ? "look_left" : *d == "right" ? "look_right" : *d == "backward" ? "look_back" : "look_forward";
                EditOperator& o = emit(EditOp::Posture, det, p);
                o.parts = partBit(Part::Head);
                o.words.push_back(at(q).surface);
                mark(q, "direction", *d);
                return;
            }
            if (anyKey({"straight"})) {
                EditOperator& o = emit(EditOp::Posture, "look_forward", p);
                o.parts = partBit(Part::Head);
            }
            return;
        }
        if (replace && !at(p).action.empty() && (vclass == "raise" || vclass == "extend")) return;
        if ((vclass == "move" || vclass == "raise") && !targets.empty() && placement(p)) return;
        // "shift (the body / weight) slightly towards the right": a sideways lean.
        if (is(p, {"shift", "sway"}) && (parts.empty() || anyPartClass("spine") || anyPartClass("head"))) {
            for (size_t q = p + 1; q < idx.size(); ++q)
                if (auto d = directionAt(q); d && (*d == "left" || *d == "right")) {
                    EditOperator& o = emit(EditOp::Posture, "lean_" + *d, p);
                    if (anyPartClass("head")) {
                        named(o, "look_" + *d);
                        o.parts = partBit(Part::Head);
                    }
                    mark(q, "direction", *d);
                    o.words.push_back(at(q).surface);
                    return;
                }
        }
        if ((vclass == "raise" || vclass == "move" || vclass == "lower" || vclass == "extend") && !parts.empty()) {
            // "raise both hands", "move arms up", "put right arm down".
            std::optional<std::string> dir;
            size_t dpos = 0;
            for (size_t q = p + 1; q < idx.size(); ++q)
                if (auto d = directionAt(q); d && (*d == "up" || *d == "down" || *d == "out" || *d == "sideways")) {
                    dir = d;
                    dpos = q;
                    break;
                }
            if (vclass == "raise" && (!dir || *dir == "up")) {
                EditOperator& o = emit(EditOp::Height, "higher", p);
                if (dir) {
                    mark(dpos, "direction", *dir);
                    o.words.push_back(at(dpos).surface);
                }
                targetHeight(o);
                return;
            }
            if (vclass == "lower" || (dir && *dir == "down")) {
                EditOperator& o = emit(EditOp::Height, "lower", p);
                if (dir) {
                    mark(dpos, "direction", *dir);
                    o.words.push_back(at(dpos).surface);
                }
                return;
            }
            if (dir && *dir == "up") {
                EditOperator& o = emit(EditOp::Height, "higher", p);
                mark(dpos, "direction", *dir);
                o.words.push_back(at(dpos).surface);
                return;
            }
            if (dir && (*dir == "out" || *dir == "sideways") && vclass != "extend") {
                EditOperator& o = emit(EditOp::Amplitude, "wider", p);
                mark(dpos, "direction", *dir);
                o.words.push_back(at(dpos).surface);
                return;
            }
            if (vclass == "move" || vclass == "raise") placement(p);
            return;
        }
        if (vclass == "turn" || vclass == "travel") {
            // "turn 90 degrees": the angle; "45 degree crawl direction left": a heading.
            std::optional<float> deg;
            for (size_t q = 0; q < idx.size(); ++q)
                if (at(q).number && valid(static_cast<long>(q) + 1) && V.units.count(key(q + 1)) && V.units.at(key(q + 1)) == "degree") deg = static_cast<float>(at(q).value);
            std::optional<std::string> dir;
            size_t dpos = 0;
            for (size_t q = 0; q < idx.size(); ++q)
                if (auto d = directionAt(q); d && !at(q).used && *d != "up" && *d != "down" && *d != "out") {
                    dir = d;
                    dpos = q;
                    break;
                }
            if (vclass == "turn" && deg && !dir) {
                EditOperator& o = emit(EditOp::TurnScale, "set", p);
                o.magnitude.factor = 1.0f;
                return;
            }
            if (dir && replace && replacedToks.empty() && (*dir == "backward" || *dir == "forward")) {
                // "walk backwards instead"
                EditOperator& o = emit(EditOp::Direction, "reverse", dpos, false);
                o.magnitude.factor = 1.0f;
                replaceHandled = true;
                return;
            }
            if (dir && !replace) {
                std::string d = *dir == "sideways" ? "left" : *dir;
                EditOperator& o = emit(EditOp::Direction, d, dpos);
                o.words.push_back(at(p).surface);
                o.magnitude.factor = 1.0f;
                if (at(p).role == "unused") mark(p, "action", at(p).action.empty() ? at(p).key : at(p).action);
                return;
            }
        }
    }

    // The verb an operator was read from ("turn" in "turn the other way") is explained by it.
    void markVerb(const std::string& vclass) {
        if (vclass.empty()) return;
        for (size_t q = 0; q < idx.size(); ++q)
            if (verbClassOf(q) == vclass && !at(q).used) {
                mark(q, "action", (at(q).action.empty() ? at(q).key : at(q).action) + " (the clip's movement)");
                ops.back().words.push_back(at(q).surface);
                return;
            }
    }

    void markDirections() {
        for (size_t q = 0; q < idx.size(); ++q)
            if (auto d = directionAt(q); d && !at(q).used) mark(q, "direction", *d);
    }

    void headPosture(bool cueOps, int negPos) {
        if (cueOps) return;
        for (const auto& h : parts) {
            if (h.cls != "head" || h.tok < 0) continue;
            size_t p = static_cast<size_t>(h.tok);
            if (negPos >= 0 && h.tok > negPos) return;
            if (valid(static_cast<long>(p) + 1)) {
                auto d = directionAt(p + 1);
                if (d && (*d == "down" || *d == "up")) {
                    EditOperator& o = emit(EditOp::Posture, *d == "down" ? "look_down" : "look_up", p + 1);
                    o.parts = partBit(Part::Head);
                    o.words.insert(o.words.begin(), at(p).surface);
                    return;
                }
            }
        }
    }

    // "to shoulder height", "above the head": a target height for the raised parts.
    void targetHeight(EditOperator& o) {
        for (size_t q = 0; q < idx.size(); ++q) {
            const T& y = at(q);
            std::string h;
            if (y.key.size() > 7 && y.key.compare(y.key.size() - 7, 7, "_height") == 0) h = y.key.substr(0, y.key.size() - 7);
            else if (y.key == "overhead") h = "overhead";
            else if (auto th = V.heights.find(y.lemma); th != V.heights.end() && q > 0 && V.heightPrepositions.count(key(q - 1))) h = heightName(th->second);
            if (h.empty()) continue;
            if (h == "shoulder" && (o.parts == 0 || (o.parts & ~(partBit(Part::LeftArm) | partBit(Part::RightArm))) == 0)) {
                o.op = EditOp::Posture;
                named(o, "arms_shoulder_height");
            } else {
                named(o, "to_" + h);
            }
            if (std::find(o.words.begin(), o.words.end(), y.surface) == o.words.end()) o.words.push_back(y.surface);
            mark(q, "operator", detailName(o));
            return;
        }
    }

    // "put hands on hips", "keep the left hand on the right shoulder": the part is placed at a
    // body landmark (Posture "place:<target>").
    bool placement(size_t from) {
        if (parts.empty()) return false;
        for (const auto& [tp, name] : targets) {
            if (tp <= static_cast<int>(from)) continue;
            PartSet movers = 0;
            for (const auto& h : parts)
                if (h.tok < tp) movers |= h.parts;
            if (!movers) continue;
            EditOperator& o = emit(EditOp::Posture, "place:" + name, static_cast<size_t>(tp));
            o.parts = movers;
            o.magnitude.factor = 1.0f;
            return true;
        }
        static const std::set<std::string> preps = {"on", "to", "at", "near", "next", "by", "beside", "over", "behind", "above", "below", "in", "close", "towards", "toward", "against", "under", "touching", "touch", "around"};
        for (size_t q = from; q < idx.size(); ++q) {
            // "keep arms in front", "keep hands to the side": the merged phrase is the place.
            static const std::map<std::string, std::string> places = {{"front_of", "front"}, {"sideways", "side"}, {"behind", "back"}, {"from_behind", "back"}, {"overhead", "overhead"}};
            if (auto pl = places.find(key(q)); pl != places.end() && q > from) {
                PartSet movers = 0;
                for (const auto& h : parts)
                    if (h.tok < static_cast<int>(q)) movers |= h.parts;
                if (!movers) return false;
                EditOperator& o = emit(EditOp::Posture, "place:" + pl->second, q);
                o.parts = movers;
                o.magnitude.factor = 1.0f;
                return true;
            }
            if (q + 1 >= idx.size()) break;
            if (!preps.count(key(q)) && !preps.count(at(q).lemma)) continue;
            for (size_t r = q + 1; r < idx.size() && r <= q + 4; ++r) {
                std::string cls = partClass(r);
                std::string target;
                if (!cls.empty()) {
                    // The first part named is what moves; a later one is the target.
                    bool isMover = !parts.empty() && parts.front().tok == static_cast<int>(r);
                    if (isMover) break;
                    target = at(r).lemma;
                    if (r > 0 && (is(r - 1, {"left"}) || is(r - 1, {"right"}))) target = key(r - 1) + "_" + target;
                } else if (is(r, {"side", "sides", "front", "front_of", "back", "behind", "sideways"})) {
                    target = key(r) == "front_of" ? "front" : key(r) == "sides" ? "side" : key(r);
                } else if (auto th = V.heights.find(at(r).lemma); th != V.heights.end()) {
                    target = at(r).lemma;
                }
                if (target.empty()) {
                    if (gapWords().count(key(r)) || is(r, {"of", "the", "to", "left", "right", "both", "opposite", "other"})) continue;
                    break;
                }
                PartSet movers = 0;
                for (const auto& h : parts)
                    if (h.tok < static_cast<int>(r)) movers |= h.parts;
                if (!movers) return false;
                EditOperator& o = emit(EditOp::Posture, "place:" + target, q);
                o.parts = movers;
                o.magnitude.factor = 1.0f;
                o.words.push_back(at(r).surface);
                mark(r, "operator", "place target");
                return true;
            }
        }
        return false;
    }

    void sidesAndDirections(const std::string& vclass, int negPos) {
        bool turn = vclass == "turn";
        bool travel = vclass == "travel";
        // other / opposite (+ part, side, direction)
        for (size_t p = 0; p < idx.size(); ++p) {
            T& x = at(p);
            if (x.used && x.role != "part") {
                if (x.key != "other_way" && x.key != "other_side") continue;
            }
            if (x.key == "other_way") {
                if (turn) emit(EditOp::Direction, "turn_other_way", p, false);
                else if (travel) emit(EditOp::Direction, "reverse", p, false);
                else emit(EditOp::Mirror, "", p, false);
                ops.back().magnitude.factor = 1.0f;
                markVerb(vclass);
                continue;
            }
            if (x.key == "other_side" && turn) {
                emit(EditOp::Direction, "turn_other_way", p, false);
                ops.back().magnitude.factor = 1.0f;
                markVerb("turn");
                continue;
            }
            if (x.key == "other_side") {
                EditOperator& o = emit(EditOp::SideSwap, "swap", p);
                o.magnitude.factor = 1.0f;
                continue;
            }
            if (E.other.count(x.key) && x.role != "operator" && !(x.key == "reverse" && !parts.empty() && false)) {
                // "the other hand", "opposite leg", "the other direction"
                for (size_t q = p + 1; q < idx.size() && q <= p + 3; ++q) {
                    std::string cls = partClass(q);
                    if (!cls.empty()) {
                        EditOperator& o = emit(EditOp::SideSwap, "swap", p, false);
                        o.parts = classParts(cls, std::nullopt);
                        o.magnitude.factor = 1.0f;
                        o.words.push_back(at(q).surface);
                        break;
                    }
                    if (is(q, {"direction", "way"})) {
                        emit(turn ? EditOp::Direction : travel ? EditOp::Direction : EditOp::Mirror, turn ? "turn_other_way" : travel ? "reverse" : "", p, false);
                        ops.back().magnitude.factor = 1.0f;
                        mark(q, "operator", "direction");
                        break;
                    }
                    if (is(q, {"side", "sides", "one"})) {
                        EditOperator& o = emit(EditOp::SideSwap, "swap", p);
                        o.magnitude.factor = 1.0f;
                        break;
                    }
                }
            }
        }
        // switch / swap / change / mirror + sides / hands / legs / direction
        for (size_t p = 0; p < idx.size(); ++p) {
            if (at(p).used && at(p).role == "operator") continue;
            std::string vc = verbClassOf(p);
            if (vc != "switch" && vc != "mirror") continue;
            if (key(p) == "change" && anyKey({"position", "pose", "posture", "speed", "pace"})) continue;
            if (vc == "mirror") {
                emit(EditOp::Mirror, "", p, false);
                ops.back().magnitude.factor = 1.0f;
                continue;
            }
            for (size_t q = p + 1; q < idx.size() && q <= p + 4; ++q) {
                if (is(q, {"side", "sides", "hand", "hands", "arm", "arms", "leg", "legs", "foot", "feet", "left", "right", "leading"}) || !partClass(q).empty()) {
                    EditOperator& o = emit(EditOp::SideSwap, "swap", p, false);
                    std::string cls = partClass(q);
                    o.parts = cls.empty() ? 0 : classParts(cls, std::nullopt);
                    o.magnitude.factor = 1.0f;
                    o.words.push_back(at(q).surface);
                    if (at(q).role == "unused") mark(q, "operator", "side swap");
                    break;
                }
                if (is(q, {"direction", "directions", "way"})) {
                    emit(EditOp::Direction, turn ? "turn_other_way" : "reverse", p, false);
                    ops.back().magnitude.factor = 1.0f;
                    mark(q, "operator", "direction");
                    break;
                }
            }
        }
        // Contrast of sides/directions with the replaced words: "turn right instead of left".
        if (!replacedToks.empty()) contrast(vclass);
        // "backwards instead", "walk backwards".
        for (size_t p : directionCues) {
            if (at(p).used) continue;
            std::string d = E.cues.at(key(p)).second;
            if (replace || d == "reverse") emit(EditOp::Direction, "reverse", p, false);
            else if (travel || vclass.empty() || vclass == "move") emit(EditOp::Direction, d, p, false);
            else continue;
            ops.back().magnitude.factor = 1.0f;
        }
        // "use the right arm", "do it with the left leg": the side to use.
        bool otherOps = std::any_of(ops.begin() + static_cast<long>(opsBefore), ops.end(), [](const EditOperator& o) { return o.op != EditOp::SideSwap; });
        if (!otherOps || anyKey({"use", "using"})) {
            for (size_t p = 0; p < idx.size(); ++p) {
                if (verbClassOf(p) != "use" || (negPos >= 0 && static_cast<int>(p) > negPos)) continue;
                for (const auto& h : parts) {
                    if (h.tok <= static_cast<int>(p) || !h.sideGiven || h.tok > static_cast<int>(p) + 4) continue;
                    bool left = (h.parts & (partBit(Part::LeftArm) | partBit(Part::LeftLeg))) != 0;
                    bool already = std::any_of(ops.begin() + static_cast<long>(opsBefore), ops.end(), [](const EditOperator& o) { return o.op == EditOp::SideSwap; });
                    if (already) break;
                    EditOperator& o = emit(EditOp::SideSwap, left ? "to_left" : "to_right", p, false);
                    o.parts = classParts(h.cls, std::nullopt);
                    o.magnitude.factor = 1.0f;
                    o.words.push_back(at(static_cast<size_t>(h.tok)).surface);
                    break;
                }
            }
        }
    }

    std::vector<int> replacedToks;  // tokens of "instead of Y" (global indices)
    size_t opsBefore = 0;

    void contrast(const std::string& vclass) {
        std::optional<std::string> mine, theirs;
        size_t minePos = 0;
        for (size_t p = 0; p < idx.size(); ++p)
            if (auto d = directionAt(p); d && !mine) {
                mine = d;
                minePos = p;
            }
        for (int g : replacedToks) {
            const T& y = c.t[static_cast<size_t>(g)];
            std::string d;
            if (auto dd = E.directions.find(y.key); dd != E.directions.end()) d = dd->second;
            else if (auto s = E.sideWords.find(y.key); s != E.sideWords.end()) d = s->second;
            if (!d.empty()) {
                theirs = d;
                break;
            }
        }
        if (!mine || !theirs || *mine == *theirs) return;
        auto opp = [](const std::string& a, const std::string& b) {
            static const std::set<std::pair<std::string, std::string>> s = {{"left", "right"}, {"forward", "backward"}, {"up", "down"}, {"clockwise", "counterclockwise"}};
            return s.count({a, b}) || s.count({b, a});
        };
        if (!opp(*mine, *theirs)) return;
        for (int g : replacedToks) {
            T& y = c.t[static_cast<size_t>(g)];
            if (E.directions.count(y.key) || E.sideWords.count(y.key)) {
                y.role = "direction";
                y.detail = "replaced";
                y.used = true;
            }
        }
        bool lr = *mine == "left" || *mine == "right";
        if (vclass == "turn" || *mine == "clockwise" || *mine == "counterclockwise") {
            emit(EditOp::Direction, "turn_other_way", minePos, false);
            markVerb("turn");
        } else if (lr && !parts.empty()) {
            EditOperator& o = emit(EditOp::SideSwap, "to_" + *mine, minePos, false);
            o.parts = 0;
            for (const auto& h : parts) o.parts |= classParts(h.cls, std::nullopt);
        } else if (lr) {
            emit(vclass == "travel" || vclass.empty() || vclass == "move" ? EditOp::Mirror : EditOp::SideSwap, vclass == "travel" || vclass.empty() || vclass == "move" ? "" : "to_" + *mine, minePos, false);
        } else if (*mine == "up" || *mine == "down") {
            emit(EditOp::Height, *mine == "up" ? "higher" : "lower", minePos);
        } else {
            emit(EditOp::Direction, "reverse", minePos, false);
        }
        ops.back().magnitude.factor = ops.back().op == EditOp::Height ? ops.back().magnitude.factor : 1.0f;
        replaceHandled = true;
    }
    bool replaceHandled = false;

    void keepOps(int negPos) {
        for (size_t p = 0; p < idx.size(); ++p) {
            std::string vc = verbClassOf(p);
            bool keepVerb = vc == "keep" || at(p).key == "stand_still" || at(p).action == "idle";
            if (!keepVerb) continue;
            if (negPos >= 0 && static_cast<int>(p) > negPos) continue;
            if (at(p).used && at(p).role == "operator") continue;
            bool done = false;
            bool standStill = at(p).key == "stand_still" || at(p).lemma == "stand_still";
            bool straightStill = standStill && (at(p).surface.find("straight") != std::string::npos || at(p).surface.find("upright") != std::string::npos);
            for (size_t q = p; q < idx.size() && !done; ++q) {
                const T& y = at(q);
                if (q > p && y.used && y.role == "operator") {
                    done = true;  // "hold right arm higher": the cue did it
                    break;
                }
                bool stillWord = E.still.count(y.key) || E.still.count(y.lemma) || (q == p && standStill && !straightStill);
                bool straightWord = E.straight.count(y.key) || straightStill;
                if (stillWord && !(q == p && !standStill)) {
                    if (windowSet && window.kind == TimeWindow::Kind::End && parts.empty()) {
                        EditOperator& o = emit(EditOp::Timing, "stop_at_end", q, false);
                        o.magnitude.factor = 1.0f;
                    } else {
                        EditOperator& o = emit(EditOp::Suppress, "parts", q);
                        if (parts.empty()) o.parts = standStill ? kLegsAndRoot : 0;
                        o.magnitude.factor = 1.0f;
                    }
                    if (q != p) ops.back().words.insert(ops.back().words.begin(), at(p).surface);
                    if (at(p).role == "unused" || at(p).role == "action") mark(p, "operator", "keep");
                    done = true;
                } else if (straightWord && (q > p || straightStill)) {
                    EditOperator& o = emit(EditOp::Posture, anyPartClass("spine") || parts.empty() ? (anyPartClass("spine") ? "back_straight" : "straighten") : "straighten", q);
                    o.magnitude.factor = 1.0f;
                    if (q != p) o.words.insert(o.words.begin(), at(p).surface);
                    if (at(p).role == "unused" || at(p).role == "action") mark(p, "operator", "keep");
                    done = true;
                } else if (q > p && !parts.empty()) {
                    auto d = directionAt(q);
                    if (d && (*d == "out" || *d == "sideways") && !y.used) {
                        EditOperator& o = emit(EditOp::Amplitude, "wider", q);
                        o.words.insert(o.words.begin(), at(p).surface);
                        mark(p, "operator", "keep");
                        done = true;
                    } else if (d && (*d == "up" || *d == "down") && !y.used) {
                        EditOperator& o = emit(EditOp::Height, *d == "up" ? "higher" : "lower", q);
                        o.words.insert(o.words.begin(), at(p).surface);
                        mark(p, "operator", "keep");
                        done = true;
                    } else if (y.key.size() > 7 && y.key.compare(y.key.size() - 7, 7, "_height") == 0) {
                        EditOperator& o = emit(EditOp::Height, "higher", q);
                        targetHeight(o);
                        o.words.insert(o.words.begin(), at(p).surface);
                        mark(p, "operator", "keep");
                        done = true;
                    }
                }
            }
            if (!done && !parts.empty() && placement(p)) {
                ops.back().words.insert(ops.back().words.begin(), at(p).surface);
                mark(p, "operator", "keep");
            }
        }
    }

    void negationOps(size_t neg, bool limiter, size_t before, const std::string& vclass) {
        bool produced = false;
        for (size_t k = before; k < ops.size(); ++k) {
            // Operators whose cue lies in the negation's scope were inverted already.
            produced = produced || true;
        }
        (void)produced;
        bool inScopeOps = false;
        for (size_t p = neg + 1; p < idx.size(); ++p)
            if (at(p).role == "operator") inScopeOps = true;
        if (inScopeOps) return;
        if (limiter) {
            // "don't raise your leg too much", "do not move hands so actively".
            size_t lp = neg;
            for (size_t p = neg + 1; p < idx.size(); ++p)
                if (at(p).role == "magnitude") {
                    lp = p;
                    break;
                }
            bool raise = vclass == "raise";
            EditOperator& o = emit(raise ? EditOp::Height : vclass == "bend" ? EditOp::Posture : vclass == "turn" ? EditOp::TurnScale : EditOp::Amplitude,
                                   raise ? "lower" : vclass == "bend" ? "bend" : "less", lp);
            o.magnitude.factor = 1.0f / 1.4f;
            o.words.insert(o.words.begin(), at(neg).surface);
            for (size_t p = neg + 1; p < idx.size(); ++p)
                if (!at(p).action.empty() && at(p).role != "operator") {
                    mark(p, "action", at(p).action + " (reduced)");
                    o.words.push_back(at(p).surface);
                    break;
                }
            return;
        }
        // The first action after the negation is suppressed; "move" + parts suppresses the parts.
        for (size_t p = neg + 1; p < idx.size(); ++p) {
            T& x = at(p);
            std::string vc = verbClassOf(p);
            if (x.action.empty() && vc != "move" && vc != "stop") continue;
            if (x.action == "idle" && x.key != "stand_still") continue;
            bool generic = vc == "move" || x.comboPart;
            EditOperator o;
            o.op = EditOp::Suppress;
            o.parts = partSet();
            o.words = {at(neg).surface, x.surface};
            bool limbWalk = isLocomotion(x.action) && limbOnly();  // "don't cross the hands"
            if (!x.action.empty() && !(vc == "move" && !parts.empty()) && !limbWalk) {
                o.detail = SuppressKind::Action;
                o.action = specFor(p);
                mark(p, "action", x.action + " (suppressed)");
            } else if (!parts.empty() || generic) {
                o.detail = SuppressKind::Parts;
                mark(p, "operator", "suppress");
            } else {
                continue;
            }
            mark(neg, "negation", "suppress");
            o.magnitude.factor = 1.0f;
            ops.push_back(o);
            return;
        }
        // "no arms", "without the legs"
        if (!parts.empty()) {
            EditOperator o;
            o.op = EditOp::Suppress;
            o.detail = SuppressKind::Parts;
            o.parts = partSet();
            o.words = {at(neg).surface};
            ops.push_back(o);
            mark(neg, "negation", "suppress");
        }
    }

    void addActions(size_t before, int negPos, int scopePos) {
        bool otherOps = ops.size() > before;
        bool added = false;
        std::set<std::string> seen;
        for (size_t p = 0; p < idx.size(); ++p) {
            T& x = at(p);
            if (x.action.empty() || x.comboPart || !x.anchor) continue;
            if (x.used && x.role == "operator") continue;
            // "make circles": a path shape is not a walk in an edit; "place"/"put" + hand is placement.
            if (V.pathShapes.count(x.lemma) && x.action == "walk") continue;
            if (V.parts.count(x.lemma) && !E.verbs.count(x.key)) continue;
            if (wordVerbClass(p) == "move" || wordVerbClass(p) == "keep") continue;  // the action must be named, not "move"
            if (isLocomotion(x.action) && limbOnly()) continue;
            if (wordVerbClass(p) == "move" && std::any_of(idx.begin(), idx.end(), [&](int g) {
                    const T& y = c.t[static_cast<size_t>(g)];
                    return &y != &x && !y.action.empty() && y.anchor;
                }))
                continue;
            if (x.role == "action" && (x.detail.find("(scope)") != std::string::npos || x.detail.find("suppressed") != std::string::npos ||
                                       x.detail.find("reduced") != std::string::npos || x.detail == "lower (verb)"))
                continue;
            if (negPos >= 0 && static_cast<int>(p) > negPos) continue;
            if (x.action == "idle") continue;
            bool replacedAction = std::any_of(replacedToks.begin(), replacedToks.end(), [&](int g) { return !c.t[static_cast<size_t>(g)].action.empty(); });
            bool explicitAdd = anyVerbClass("add") || (replace && replacedAction);
            bool onlyReps = std::all_of(ops.begin() + static_cast<long>(before), ops.end(), [](const EditOperator& o) { return o.op == EditOp::Repetitions; });
            if (otherOps && !explicitAdd && !onlyReps) continue;
            if (otherOps && replaceHandled) continue;
            if (added) continue;  // one action per clause; later gerunds describe it ("with palms laying on ...")
            if (static_cast<int>(p) == scopePos && otherOps && !replace) continue;
            if (!seen.insert(x.action).second) continue;
            EditOperator o;
            o.op = EditOp::AddAction;
            o.detail = replace ? AddActionKind::Replace : AddActionKind::Add;
            o.action = specFor(p);
            o.parts = o.action->parts;
            o.words = o.action->words;
            o.magnitude.factor = 1.0f;
            if (o.action->params.count) o.magnitude.count = *o.action->params.count;
            // The prompt parser read the action's own modifiers ("raise both arms high"): the
            // same words are not a second operator.
            for (size_t k = before; k < ops.size();) {
                bool inSpec = (ops[k].op != EditOp::Repetitions || o.magnitude.count) && std::any_of(ops[k].words.begin(), ops[k].words.end(), [&](const std::string& w) {
                    return std::find(o.words.begin(), o.words.end(), w) != o.words.end() && w != x.surface;
                });
                if (inSpec && (ops[k].op == EditOp::Height || ops[k].op == EditOp::Amplitude || ops[k].op == EditOp::Speed || ops[k].op == EditOp::Style ||
                               ops[k].op == EditOp::Repetitions)) ops.erase(ops.begin() + static_cast<long>(k));
                else ++k;
            }
            added = true;
            mark(p, "operator", std::string("add_action ") + x.action);
            for (size_t q = 0; q < idx.size(); ++q)
                if (std::find(o.words.begin(), o.words.end(), at(q).surface) != o.words.end() && at(q).role == "unused") mark(q, "action", "part of " + x.action);
            ops.push_back(o);
        }
        // Add verbs with an action name as their object handled above; "add" alone is a filler.
        for (size_t p = 0; p < idx.size(); ++p)
            if (verbClassOf(p) == "add" && at(p).role == "unused") mark(p, "filler", "add");
    }
};

// ---------------------------------------------------------------------------------------------
// [SECTION] program assembly
// ---------------------------------------------------------------------------------------------

TimeWindow windowFromClause(Ctx& c, const Clause& cl) {
    TimeWindow w;
    std::string action;
    std::string words;
    for (int g : cl.windowToks) {
        T& y = c.t[static_cast<size_t>(g)];
        words += (words.empty() ? "" : " ") + y.surface;
        if (action.empty() && !y.action.empty() && !y.comboPart) action = y.action;
    }
    w.words = words;
    if (cl.windowIntro == "before" && (words == "the end" || words == "end" || words == "in_the_end")) return w;  // "until the end"
    if (action.empty()) {
        // "when you reach the top": no action to locate; the whole clip.
        if (words.find("end") != std::string::npos) {
            w.kind = TimeWindow::Kind::End;
            w.from = 0.67f;
        }
        return w;
    }
    w.kind = TimeWindow::Kind::During;
    w.during = cl.windowIntro == "during" ? action : cl.windowIntro + " " + action;
    return w;
}

EditAnalysis analyze(std::string_view text) {
    EditAnalysis out;
    EditProgram& prog = out.program;
    prog.input = std::string(text);
    const EditVocab& E = editVocab();
    Ctx c{vocabulary(), E, {}, {}, {}};
    if (!E.status) c.note(E.status.message());
    PromptAnalysis pa = analyzePrompt(text);
    c.steps = pa.plan.understood ? pa.plan.steps : std::vector<std::vector<ActionSpec>>{};
    for (const auto& n : pa.plan.notes)
        if (n.rfind("typo", 0) == 0 || n.rfind("joined", 0) == 0 || n.rfind("ignored", 0) == 0 || n.rfind("input is long", 0) == 0) c.note(n);
    readWords(c, text, pa);
    mergePhrases(c);

    std::vector<Clause> clauses = splitClauses(c);
    ClauseState prev;
    std::optional<TimeWindow> pendingWindow;
    size_t lastOpsStart = 0;
    for (size_t ci = 0; ci < clauses.size(); ++ci) {
        Clause& cl = clauses[ci];
        size_t before = prog.ops.size();
        bool elliptic = true;
        for (int g : cl.toks) {
            const T& y = c.t[static_cast<size_t>(g)];
            if (!y.action.empty()) elliptic = false;
        }
        Analyzer a(c, cl.toks, prog.ops);
        a.prev = prev;
        a.replace = cl.replace;
        a.replacedToks = cl.replaced;
        a.opsBefore = before;
        if (pendingWindow) {
            a.window = *pendingWindow;
            a.windowSet = true;
            pendingWindow.reset();
        }
        a.run(elliptic);
        if (a.state.hasParts || !a.state.verbClass.empty()) prev = a.state;
        // "instead of Y": Y's action is removed (what replaces it was added above).
        if (!cl.replaced.empty() && !a.replaceHandled) {
            for (int g : cl.replaced) {
                T& y = c.t[static_cast<size_t>(g)];
                if (y.action.empty() || y.action == "idle" || y.comboPart || !y.anchor) continue;
                if (a.wordVerbClassOf(y) == "move") continue;  // "instead of moving hands haphazardly"
                EditOperator o;
                o.op = EditOp::Suppress;
                o.detail = SuppressKind::Action;
                ActionSpec s;
                s.action = y.action;
                for (const auto& step : c.steps)
                    for (const auto& sp : step)
                        if (sp.action == y.action && std::find(sp.words.begin(), sp.words.end(), y.surface) != sp.words.end()) s = sp;
                if (s.words.empty()) {
                    s.words = {y.surface};
                    if (const ActionInfo* info = actionCatalog().find(y.action)) s.parts = actionCatalog().partsFor(*info, std::nullopt);
                }
                o.action = s;
                o.words = {"instead of", y.surface};
                o.magnitude.factor = 1.0f;
                if (a.windowSet) o.window = a.window;
                y.role = "action";
                y.detail = y.action + " (replaced)";
                y.used = true;
                prog.ops.push_back(o);
                break;
            }
        }
        // A window clause: "..., while turning" / "when picking".
        if (!cl.windowToks.empty()) {
            TimeWindow w = windowFromClause(c, cl);
            bool main = prog.ops.size() > before;
            // "walk while waving": a main clause that only names an action restates the clip's
            // movement; the action to add is the window's.
            if (main && w.kind == TimeWindow::Kind::During && cl.windowIntro == "during" &&
                std::all_of(prog.ops.begin() + static_cast<long>(before), prog.ops.end(),
                            [](const EditOperator& o) { return o.op == EditOp::AddAction && detailIs(o, AddActionKind::Add); })) {
                prog.ops.resize(before);
                prog.notes.push_back("the main clause restates the clip's movement; the 'while' action is added");
                main = false;
            }
            if (!main && w.kind == TimeWindow::Kind::During && cl.windowIntro == "during") {
                // Nothing to scope: the window's action is what the edit adds ("while waving").
                Analyzer wa(c, cl.windowToks, prog.ops);
                wa.prev = prev;
                wa.windowSet = false;
                wa.run(false);
                for (size_t k = before; k < prog.ops.size(); ++k)
                    if (prog.ops[k].op != EditOp::AddAction) {
                        prog.ops[k].window = w;
                        prog.ops[k].window.kind = TimeWindow::Kind::Whole;
                        prog.ops[k].window.during.clear();
                    }
            } else if (!main && ci + 1 < clauses.size() && cl.toks.empty()) {
                pendingWindow = w;
            } else {
                for (size_t k = before; k < prog.ops.size(); ++k)
                    if (w.kind != TimeWindow::Kind::Whole && (prog.ops[k].window.kind == TimeWindow::Kind::Whole || prog.ops[k].window.kind == TimeWindow::Kind::During))
                        prog.ops[k].window = w;
                for (int g : cl.windowToks) {
                    T& y = c.t[static_cast<size_t>(g)];
                    if (!y.used) {
                        y.role = y.action.empty() ? (c.V.fillers.count(y.lemma) || E.fillers.count(y.key) ? "filler" : "window") : "window";
                        y.detail = y.action.empty() ? "" : "during " + y.action;
                        y.used = true;
                    }
                }
            }
        } else if (prog.ops.size() == before && a.windowSet && ci + 1 < clauses.size()) {
            pendingWindow = a.window;  // "at the end, wave"
        } else if (prog.ops.size() == before && a.windowSet && ci > 0) {
            for (size_t k = lastOpsStart; k < prog.ops.size(); ++k)
                if (prog.ops[k].window.kind == TimeWindow::Kind::Whole) prog.ops[k].window = a.window;
        }
        if (prog.ops.size() > before) lastOpsStart = before;
    }

    prog.understood = !prog.ops.empty();
    bool empty = std::none_of(c.t.begin(), c.t.end(), [](const T& x) { return !x.brk; });
    std::set<std::string> seen;
    for (auto& x : c.t) {
        if (x.brk) continue;
        if (!x.used || x.role == "unused") {
            bool filler = c.V.fillers.count(x.lemma) || E.fillers.count(x.key) || gapWords().count(x.key) || c.V.gapWords.count(x.lemma) ||
                          (x.lemma == "#" && false);
            if (x.role == "connective" || x.role == "window") {
            } else if (filler && prog.understood) {
                x.role = "filler";
                x.detail = c.V.fillers.count(x.lemma) ? c.V.fillers.at(x.lemma) : "edit filler";
            } else if (!prog.understood && (filler || x.role == "negation")) {
                x.role = "filler";
            } else {
                x.role = "unused";
                if (x.detail.empty()) x.detail = x.known ? "no meaning here" : "unknown word";
            }
        }
        if (!prog.understood && x.role != "filler" && x.role != "connective") {
            x.role = "unused";
            x.detail = "not understood";
        }
        if (x.role == "unused" && seen.insert(x.surface).second) prog.unused.push_back(x.surface);
        EditWordInfo wi;
        wi.word = x.surface;
        wi.role = x.role;
        wi.detail = x.detail;
        wi.corrected = x.corrected;
        out.words.push_back(wi);
    }
    if (empty) c.note("empty edit");
    else if (!prog.understood) c.note("edit not understood: no operator recognised (the clip stays as it is)");
    prog.notes = c.notes;
    return out;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] output
// ---------------------------------------------------------------------------------------------

std::string printable(const std::string& s) {
    std::string out;
    for (char ch : s) {
        unsigned char u = static_cast<unsigned char>(ch);
        if (u >= 0x20 && u < 0x7F) out += ch;
        else if (u == '\t' || u == '\n' || u == '\r') out += ' ';
    }
    return out;
}

json partsJson(PartSet s) {
    json a = json::array();
    for (int i = 0; i < kNumParts; ++i)
        if (s & (1u << i)) a.push_back(partName(static_cast<Part>(i)));
    return a;
}

double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

// The ActionSpec as the prompt parser writes it (action, parts, params, words): reuse planToJson.
json actionJson(const ActionSpec& s) {
    ActionPlan p;
    p.steps = {{s}};
    try {
        json j = json::parse(planToJson(p));
        return j.at("steps").at(0).at(0);
    } catch (const std::exception&) {
        return json{{"action", s.action}};
    }
}

json programJson(const EditProgram& p) {
    json j;
    j["input"] = printable(p.input);
    j["understood"] = p.understood;
    json ops = json::array();
    for (const auto& o : p.ops) {
        json oj;
        oj["op"] = editOpName(o.op);
        oj["parts"] = partsJson(o.parts);
        json w;
        w["kind"] = windowKindName(o.window.kind);
        w["from"] = round3(o.window.from);
        w["to"] = round3(o.window.to);
        if (o.window.kind == TimeWindow::Kind::Occurrence) w["occurrence"] = o.window.occurrence;
        if (!o.window.during.empty()) w["during"] = o.window.during;
        if (!o.window.words.empty()) w["words"] = printable(o.window.words);
        oj["window"] = w;
        json m;
        m["factor"] = round3(o.magnitude.factor);
        if (o.magnitude.meters) m["meters"] = round3(*o.magnitude.meters);
        if (o.magnitude.degrees) m["degrees"] = round3(*o.magnitude.degrees);
        if (o.magnitude.count) m["count"] = *o.magnitude.count;
        oj["magnitude"] = m;
        oj["detail"] = detailName(o);
        if (o.action) oj["action"] = actionJson(*o.action);
        json words = json::array();
        for (const auto& s : o.words) words.push_back(printable(s));
        oj["words"] = words;
        ops.push_back(oj);
    }
    j["operators"] = ops;
    j["unused"] = p.unused;
    j["notes"] = p.notes;
    return j;
}

std::string dump(const json& j) {
    try {
        return j.dump(-1, ' ', false, json::error_handler_t::replace);
    } catch (const std::exception&) {
        return "{}";
    }
}

std::string describe(const EditOperator& o) {
    char buf[64];
    std::string s = editOpName(o.op);
    if (std::string d = detailName(o); !d.empty()) s += " " + d;
    if (o.action) s += " [" + o.action->action + "]";
    if (o.parts) s += " parts=" + partSetToString(o.parts);
    std::snprintf(buf, sizeof buf, " factor=%.3g", o.magnitude.factor);
    s += buf;
    if (o.magnitude.meters) {
        std::snprintf(buf, sizeof buf, " meters=%.3g", *o.magnitude.meters);
        s += buf;
    }
    if (o.magnitude.degrees) {
        std::snprintf(buf, sizeof buf, " degrees=%.3g", *o.magnitude.degrees);
        s += buf;
    }
    if (o.magnitude.count) s += " count=" + std::to_string(*o.magnitude.count);
    if (o.window.kind != TimeWindow::Kind::Whole) {
        s += std::string(" window=") + windowKindName(o.window.kind);
        if (o.window.kind == TimeWindow::Kind::Occurrence) s += "#" + std::to_string(o.window.occurrence);
        if (!o.window.during.empty()) s += "(" + o.window.during + ")";
    }
    return s;
}

}  // namespace

Status checkEditVocabulary(std::string_view json) { return parseEditVocab(json).status; }

EditAnalysis analyzeEdit(std::string_view text) {
    try {
        return analyze(text);
    } catch (const std::exception& e) {
        // No exception escapes core: an edit that cannot be read changes nothing.
        EditAnalysis a;
        a.program.input = std::string(text);
        a.program.notes.push_back(std::string("edit parser error: ") + e.what());
        return a;
    }
}

std::string editAnalysisToJson(const EditAnalysis& a) {
    json j = programJson(a.program);
    json words = json::array();
    for (const auto& w : a.words) {
        json x;
        x["word"] = printable(w.word);
        x["role"] = w.role;
        x["detail"] = w.detail;
        if (!w.corrected.empty()) x["corrected"] = w.corrected;
        words.push_back(x);
    }
    j["words"] = words;
    return dump(j);
}

std::string formatEditAnalysis(const EditAnalysis& a) {
    std::string out;
    size_t width = 4;
    for (const auto& w : a.words) width = std::max(width, std::min<size_t>(w.word.size(), 28));
    for (const auto& w : a.words) {
        std::string word = w.word.size() > 28 ? w.word.substr(0, 25) + "..." : w.word;
        word.resize(width, ' ');
        std::string role = w.role;
        role.resize(11, ' ');
        out += "  " + printable(word) + "  " + role + (w.detail.empty() ? "" : " " + w.detail);
        if (!w.corrected.empty()) out += "  [read as '" + w.corrected + "']";
        out += "\n";
    }
    const EditProgram& p = a.program;
    out += p.understood ? "operators:\n" : "not understood: the edit changes nothing\n";
    for (size_t i = 0; i < p.ops.size(); ++i) {
        out += "  " + std::to_string(i + 1) + ". " + describe(p.ops[i]) + "  <-";
        for (const auto& w : p.ops[i].words) out += " '" + printable(w) + "'";
        out += "\n";
    }
    if (!p.unused.empty()) {
        out += "unused:";
        for (size_t i = 0; i < p.unused.size(); ++i) out += (i ? ", " : " ") + printable(p.unused[i]);
        out += "\n";
    }
    for (const auto& n : p.notes) out += "note: " + printable(n) + "\n";
    return out;
}

}  // namespace text

EditProgram parseEdit(std::string_view text) { return text::analyzeEdit(text).program; }

std::string editProgramToJson(const EditProgram& p) { return text::dump(text::programJson(p)); }

}  // namespace mar
