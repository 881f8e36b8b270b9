// Edit grammar front end: words (prompt analysis + alignment), phrases, clauses.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "core/plan/catalog.h"
#include "core/text/clauses.h"
#include "core/text/edit_distance.h"
#include "core/text/edit_internal.h"
#include "core/text/numbers.h"
#include "core/text/tokenizer.h"

namespace mar::text::edit {

// ---------------------------------------------------------------------------------------------
// [SECTION] words
// ---------------------------------------------------------------------------------------------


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
        const uint64_t mask = charMask(w);
        for (size_t ci = 0; ci < c.E.typoTargets.size(); ++ci) {
            const std::string& cand = c.E.typoTargets[ci];
            if ((w.size() <= 5 || w.size() >= 9) && cand[0] != w[0]) continue;
            // Candidates certainly beyond the limit never change best or tie (skip the table).
            if (!maybeWithin(mask, c.E.typoMasks[ci], limit)) continue;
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
                    auto word = [&p](const T& x, size_t k) { return matches(x, p.words[k]); };
                    auto gap = [](const T& x) { return gapWords().count(x.lemma) > 0; };
                    auto hit = matchPhrase(t, i, p.words.size(), word, word, gap, true);
                    if (!hit) continue;
                    const size_t j = hit->end;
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


bool isVerbish(const Ctx& c, const T& x) {
    if (x.brk) return false;
    if (!x.action.empty()) return true;
    auto v = c.E.verbs.find(x.key);
    return v != c.E.verbs.end() && v->second != "use";
}

bool isCue(const Ctx& c, const T& x) {
    return !x.brk && (c.E.cues.count(x.key) || c.E.styles.count(x.key) || c.E.magnitudes.count(x.key));
}

// The word runs between breaks: punctuation, "then", and "and"/"but"/"or" unless they join two
// modifiers ("smaller and slower steps").
std::vector<std::vector<int>> segments(Ctx& c) {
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
    return segs;
}

// One segment's clauses: "instead" separates what is replaced from its replacement; a window
// clause ("while waving") and "instead of Y" are cut out.
void clausesOfSegment(Ctx& c, std::vector<int>& s, std::vector<Clause>& out) {
    auto& t = c.t;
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

// Splits at punctuation, "then", and "and"/"but"/"or" unless they join two modifiers
// ("smaller and slower steps"). A window clause ("while waving") and "instead" are cut out.
std::vector<Clause> splitClauses(Ctx& c) {
    auto& t = c.t;
    std::vector<Clause> out;
    for (auto& s : segments(c)) clausesOfSegment(c, s, out);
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

}  // namespace mar::text::edit
