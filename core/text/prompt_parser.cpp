// [SECTION] index: words (lookup, typos, numbers, phrases) · clauses · clause analysis ·
// finishing actions · plan assembly · fallback and suggestions · JSON and text output.
#include "core/text/prompt_parser.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "core/plan/catalog.h"
#include "core/text/analysis_output.h"
#include "core/text/clauses.h"
#include "core/text/edit_distance.h"
#include "core/text/numbers.h"
#include "core/text/tokenizer.h"
#include "core/text/vocabulary.h"

namespace mar {
namespace text {
namespace {

// ---------------------------------------------------------------------------------------------
// [SECTION] words
// ---------------------------------------------------------------------------------------------

struct W {
    std::string surface;  // as typed, lower-case
    std::string key;      // vocabulary key
    std::string suffix;   // "", "s", "ing", "ed"
    std::string corrected;
    bool known = false;
    bool number = false;
    bool digits = false;  // written with digits
    double value = 0.0;
    bool brk = false;
    WordRole role = WordRole::Unused;
    std::string detail;
};

std::string fmtNum(double v) {
    char buf[32];
    if (std::fabs(v - std::round(v)) < 1e-6) std::snprintf(buf, sizeof buf, "%.0f", v);
    else std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

struct Ctx {
    const Vocabulary& V;
    std::vector<W> w;
    std::vector<std::string> notes;

    bool isFillerCat(size_t i, const char* cat) const {
        auto it = V.fillers.find(w[i].key);
        return it != V.fillers.end() && it->second == cat;
    }
    bool isFiller(size_t i) const { return V.fillers.count(w[i].key) > 0; }
};

void readWords(Ctx& c, const Tokenized& tk) {
    const auto& V = c.V;
    const auto& t = tk.tokens;
    for (size_t i = 0; i < t.size(); ++i) {
        W x;
        x.surface = t[i].text;
        if (t[i].kind == Token::Kind::Break) {
            x.brk = true;
            x.known = true;
            x.role = WordRole::Connective;
            c.w.push_back(x);
            continue;
        }
        if (t[i].kind == Token::Kind::Number) {
            x.number = x.digits = x.known = true;
            x.value = t[i].value;
            x.key = "#";
            c.w.push_back(x);
            continue;
        }
        auto l = V.lookup(t[i].text);
        bool nextWord = i + 1 < t.size() && t[i + 1].kind == Token::Kind::Word;
        auto join = [&](const std::string& joined, const std::string& as) {
            x.surface = t[i].text + " " + t[i + 1].text;
            l = V.lookup(as);
            x.corrected = as;
            c.notes.push_back("joined '" + x.surface + "' into '" + as + "'");
            ++i;
            (void)joined;
        };
        if (nextWord && (!l.known || !V.isKnown(t[i + 1].text))) {
            std::string cat = t[i].text + t[i + 1].text;
            if (V.isKnown(cat)) join(cat, cat);
        }
        if (!l.known) {
            std::string fix = V.correctTypo(t[i].text);
            if (!fix.empty()) {
                l = V.lookup(fix);
                x.corrected = fix;
                c.notes.push_back("typo: read '" + t[i].text + "' as '" + fix + "'");
            } else if (nextWord && !V.isKnown(t[i + 1].text)) {
                std::string cat = t[i].text + t[i + 1].text;
                std::string fix2 = cat.size() >= 8 ? V.correctTypo(cat) : "";
                if (!fix2.empty()) join(cat, fix2);
            }
        } else if (!l.corrected.empty() && x.corrected.empty()) {
            x.corrected = l.corrected;
            c.notes.push_back("typo: read '" + t[i].text + "' as '" + l.corrected + "'");
        }
        x.key = l.key;
        x.suffix = l.suffix;
        x.known = l.known;
        c.w.push_back(x);
    }
}

void readNumbers(Ctx& c) {
    std::vector<NumberToken> nt;
    for (const auto& x : c.w) nt.push_back({x.brk ? std::string(".") : x.key, x.digits, x.value});
    std::vector<W> out;
    for (size_t i = 0; i < c.w.size();) {
        const W& x = c.w[i];
        if (!x.brk && (x.digits || c.V.numbers.count(x.key))) {
            if (auto m = matchNumber(nt, i, c.V.numbers); m && m->length > 0) {
                W n = x;
                n.number = true;
                n.known = true;
                n.value = m->value;
                for (size_t k = 1; k < m->length; ++k) {
                    n.surface += " " + c.w[i + k].surface;
                    if (!c.w[i + k].corrected.empty()) n.corrected += c.w[i + k].corrected;
                }
                if (m->length > 1) n.key = "#";
                out.push_back(n);
                i += m->length;
                continue;
            }
        }
        out.push_back(x);
        ++i;
    }
    c.w = std::move(out);
}

// A phrase word written inflected ("right handed") only matches that inflection.
bool suffixOk(const Phrase& p, size_t k, const W& x) {
    if (k >= p.exact.size() || p.exact[k].empty()) return true;
    return x.surface == p.exact[k] || x.corrected == p.exact[k];
}

// Two passes: phrases that rewrite words one for one ("left food" -> left foot) first, so
// that merging phrases ("on the left") see the corrected words.
void mergePhrases(Ctx& c, bool rewriteOnly) {
    const auto& V = c.V;
    std::vector<W> out;
    auto& w = c.w;
    for (size_t i = 0; i < w.size();) {
        if (w[i].brk) {
            out.push_back(w[i++]);
            continue;
        }
        bool merged = false;
        if (auto it = V.phrasesByFirst.find(w[i].key); it != V.phrasesByFirst.end()) {
            for (const Phrase& p : it->second) {
                bool rewrite = p.keys.size() == p.words.size() && p.keys.size() > 1;
                if (rewrite != rewriteOnly) continue;
                if (!suffixOk(p, 0, w[i])) continue;
                auto hit = matchPhrase(
                    w, i, p.words.size(), [&p](const W& x, size_t k) { return x.key == p.words[k]; },
                    [&p](const W& x, size_t k) { return !x.brk && x.key == p.words[k] && suffixOk(p, k, x); },
                    [&V](const W& x) { return V.gapWords.count(x.key) > 0; }, false);
                if (!hit || (rewrite && hit->gaps > 0)) continue;
                const size_t j = hit->end;
                const int gaps = hit->gaps;
                // "hand on hip height" is a height, not hands on hips.
                if (j < w.size() && V.heightMarkers.count(w[j].key) && V.heights.count(p.words.back())) continue;
                // "hands over the head" is a height, not handing something over.
                if (p.words.back() == "over") {
                    size_t q = j;
                    while (q < w.size() && !w[q].brk && V.gapWords.count(w[q].key)) ++q;
                    if (q < w.size() && (V.heights.count(w[q].key) || V.parts.count(w[q].key))) continue;
                }
                // "to the right hand" is a hand, not a direction.
                if (p.keys.size() == 1 && j < w.size() && V.parts.count(w[j].key) && V.directions.count(p.keys[0]) &&
                    (p.words.back() == "left" || p.words.back() == "right"))
                    continue;
                if (p.keys.size() == p.words.size() && gaps == 0 && p.keys.size() > 1) {
                    for (size_t k = 0; k < p.keys.size(); ++k) {
                        W x = w[i + k];
                        if (x.key != p.keys[k]) {
                            c.notes.push_back("read '" + x.surface + "' as '" + p.keys[k] + "' here");
                            x.corrected = p.keys[k];
                            x.key = p.keys[k];
                        }
                        out.push_back(x);
                    }
                } else {
                    W m;
                    m.known = true;
                    m.key = p.keys[0];
                    for (size_t k = i; k < j; ++k) {
                        m.surface += (k == i ? "" : " ") + w[k].surface;
                        if (!w[k].corrected.empty()) m.corrected += (m.corrected.empty() ? "" : " ") + w[k].corrected;
                    }
                    // A phrase like "one time" keeps nothing numeric: its key ("once") says it all.
                    out.push_back(m);
                }
                i = j;
                merged = true;
                break;
            }
        }
        if (!merged) out.push_back(w[i++]);
    }
    w = std::move(out);
}

// "a person backs up then walks", "back up the same amount": "back up" opening a clause is
// walking backwards; after a verb ("stands back up", "gets back up") it means "again".
void backingUp(Ctx& c) {
    auto& w = c.w;
    for (size_t i = 0; i + 1 < w.size(); ++i) {
        if (w[i].brk || w[i].key != "back" || w[i + 1].key != "up") continue;
        bool opens = i == 0 || w[i - 1].brk || c.V.connectives.count(w[i - 1].key) ||
                     (c.V.fillers.count(w[i - 1].key) && c.V.fillers.at(w[i - 1].key) == "subject");
        if (!opens) continue;
        W m = w[i];
        m.key = "walk_backward";
        m.known = true;
        m.surface += " " + w[i + 1].surface;
        w[i] = m;
        w.erase(w.begin() + static_cast<long>(i) + 1);
    }
}

// ---------------------------------------------------------------------------------------------
// [SECTION] clauses
// ---------------------------------------------------------------------------------------------

struct Segment {
    std::vector<int> toks;           // word indices (breaks and boundary connectives excluded)
    ConnectiveKind link = ConnectiveKind::Sequence;
    bool hasLink = false;            // false for the first clause without a leading connective
};

int linkPriority(ConnectiveKind k) {
    switch (k) {
        case ConnectiveKind::Before:
        case ConnectiveKind::After: return 4;
        case ConnectiveKind::Simultaneous:
        case ConnectiveKind::As: return 3;
        case ConnectiveKind::Sequence: return 2;
        case ConnectiveKind::And:
        case ConnectiveKind::Or: return 1;
    }
    return 0;
}

const char* linkName(ConnectiveKind k) {
    switch (k) {
        case ConnectiveKind::Sequence: return "sequence";
        case ConnectiveKind::And: return "and (sequence)";
        case ConnectiveKind::Or: return "or (sequence)";
        case ConnectiveKind::Simultaneous: return "simultaneous";
        case ConnectiveKind::As: return "as (simultaneous)";
        case ConnectiveKind::Before: return "before";
        case ConnectiveKind::After: return "after";
    }
    return "?";
}

std::vector<Segment> splitClauses(Ctx& c) {
    std::vector<Segment> segs;
    Segment cur;
    bool hasPending = false;
    ConnectiveKind pending = ConnectiveKind::Sequence;
    auto flush = [&] {
        if (cur.toks.empty()) return;
        segs.push_back(cur);
        cur = Segment();
    };
    for (size_t i = 0; i < c.w.size(); ++i) {
        W& x = c.w[i];
        std::optional<ConnectiveKind> k;
        if (x.brk) {
            k = x.surface == "/" ? ConnectiveKind::Or : ConnectiveKind::Sequence;
        } else if (auto it = c.V.connectives.find(x.key); it != c.V.connectives.end()) {
            k = it->second;
            // "after two steps", "after a few meters": an offset that still describes the previous
            // clause, then a plain sequence (no reordering).
            if ((*k == ConnectiveKind::After || *k == ConnectiveKind::Before) && i + 1 < c.w.size() &&
                (c.w[i + 1].number || c.V.quantities.count(c.w[i + 1].key) || c.w[i + 1].key == "some" || c.w[i + 1].key == "a")) {
                size_t u = i + 1;
                while (u < c.w.size() && u <= i + 4 && !c.w[u].brk && !c.V.units.count(c.w[u].key)) ++u;
                x.role = WordRole::Connective;
                x.detail = "sequence (after an amount)";
                if (u < c.w.size() && u <= i + 4 && c.V.units.count(c.w[u].key) && (!cur.toks.empty() || !segs.empty())) {
                    std::vector<int>& into = cur.toks.empty() ? segs.back().toks : cur.toks;
                    for (size_t q = i; q <= u; ++q) into.push_back(static_cast<int>(q));
                    i = u;
                    flush();
                    if (!hasPending) pending = ConnectiveKind::Sequence;
                    hasPending = true;
                    continue;
                }
                k = ConnectiveKind::Sequence;
            }
            x.role = WordRole::Connective;
            if (x.detail.empty()) x.detail = linkName(*k);
        }
        if (k) {
            flush();
            if (!hasPending || linkPriority(*k) > linkPriority(pending)) pending = *k;
            hasPending = true;
            continue;
        }
        if (cur.toks.empty() && hasPending) {
            cur.link = pending;
            cur.hasLink = true;
            hasPending = false;
        }
        cur.toks.push_back(static_cast<int>(i));
    }
    flush();
    return segs;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] clause analysis
// ---------------------------------------------------------------------------------------------

enum class Field { Side, Direction, Angle, Count, Speed, Amplitude, Height, Style, Duration, Object, Distance, Part, Path, Tag };

struct PartMention {
    std::string cls;  // arm, leg, head, spine, root
    std::optional<Side> side;
};

struct Event {
    int tok = -1;
    Field field = Field::Tag;
    Side side = Side::Right;
    Direction dir = Direction::Forward;
    int prio = 0;
    bool fromDir = false;  // "from the left": the push comes from there
    double num = 0.0;
    TargetHeight height = TargetHeight::Waist;
    std::string str;
    PartMention part;
    std::vector<int> extraToks;  // other words of the same parameter ("4" in "4 steps")
};

Event makeEvent(int tok, Field f) {
    Event e;
    e.tok = tok;
    e.field = f;
    return e;
}

struct Act {
    std::string id;
    int anchor = -1;           // token that named it (-1: implied)
    bool weak = false, combo = false, comparison = false, implied = false, opposite = false;
    std::string how;           // detail for the anchor word
    std::vector<int> toks;
    ActionParams p;
    int dirPrio = -100;
    bool fromDir = false;
    double distanceM = 0.0;
    bool sideExplicit = false;
    bool path = false;
    std::vector<PartMention> mentions;
};

struct SegResult {
    std::vector<Act> acts;
    Act floating;               // parameters when the clause names no action
    bool hasParams = false;
    bool simMarker = false;
    bool implicitWalk = false;  // a path shape ("in a circle") without an action
    bool implicitStep = false;  // "one step to the right"
    std::vector<int> toks;
};

bool isLocomotion(const std::string& id) {
    static const std::set<std::string> s = {"walk", "run", "jog", "march", "sneak", "limp", "skip", "side_step", "climb_stairs", "crawl"};
    return s.count(id) > 0;
}
bool isRotational(const std::string& id) {
    static const std::set<std::string> s = {"turn", "spin", "jump", "hop", "twist", "cartwheel", "dance", "look"};
    return s.count(id) > 0;
}

struct Analyzer {
    Ctx& c;
    const Vocabulary& V;
    const ActionCatalog& cat;
    const std::vector<int>& idx;  // the clause's tokens
    std::vector<bool> used;       // per position in idx: consumed as part of another word's meaning
    std::vector<bool> comboWord;
    int ignoreAfter = -1;         // words after a dropped comparison ("kneels like a dog") are not parameters

    Analyzer(Ctx& ctx, const std::vector<int>& t) : c(ctx), V(ctx.V), cat(actionCatalog()), idx(t), used(t.size()), comboWord(t.size()) {}

    W& at(size_t p) { return c.w[static_cast<size_t>(idx[p])]; }
    const std::string& key(size_t p) { return at(p).key; }
    bool valid(long p) const { return p >= 0 && p < static_cast<long>(idx.size()); }

    bool isAdjectiveLike(size_t p) {
        const std::string& k = key(p);
        return V.amplitudes.count(k) || V.speeds.count(k) || V.intensifiers.count(k) || V.styles.count(k) || V.directions.count(k) ||
               k == "left" || k == "right" || k == "both" || V.fractions.count(k) || V.units.count(k) || at(p).number ||
               (V.fillers.count(k) && V.fillers.at(k) == "generic");
    }
    // A noun reading: an article, possessive, number or preposition (not "to") precedes it,
    // possibly with adjectives in between ("a sharp right bend", "his head").
    bool nounUse(size_t p) {
        for (long q = static_cast<long>(p) - 1; q >= 0; --q) {
            const W& x = at(static_cast<size_t>(q));
            if (x.number) return true;
            if (isAdjectiveLike(static_cast<size_t>(q))) continue;
            auto f = V.fillers.find(x.key);
            if (f == V.fillers.end()) return false;
            if (f->second == "article" || f->second == "pronoun") return true;
            if (f->second == "preposition") return x.key != "to";
            return false;
        }
        return false;
    }
    bool numberBefore(size_t p) {
        for (long q = static_cast<long>(p) - 1; q >= 0 && q >= static_cast<long>(p) - 4; --q) {
            const W& x = at(static_cast<size_t>(q));
            if (x.number || V.quantities.count(x.key)) return true;
            if (!isAdjectiveLike(static_cast<size_t>(q))) return false;
        }
        return false;
    }
    bool auxBefore(size_t p) {
        for (long q = static_cast<long>(p) - 1; q >= 0 && q >= static_cast<long>(p) - 3; --q) {
            const std::string& k = key(static_cast<size_t>(q));
            if (k == "be" || k == "get") return true;
            if (!(V.amplitudes.count(k) || V.speeds.count(k) || V.intensifiers.count(k) || k == "just" || k == "also" || k == "then")) return false;
        }
        return false;
    }
    bool subjectAfter(size_t p) {
        if (!valid(static_cast<long>(p) + 1)) return false;
        const std::string& k = key(p + 1);
        static const std::set<std::string> state = {"position", "posture", "stance", "pose", "person", "style", "fight_stance"};
        return (V.fillers.count(k) && V.fillers.at(k) == "subject") || state.count(k);
    }

    // A combo whose part word has "left" or "right" before it ("the right arm").
    std::optional<Side> namesOneSide(const Act& a) const {
        std::vector<int> toks = a.toks;
        toks.push_back(a.anchor);
        for (int t : toks) {
            if (t <= 0 || t >= static_cast<int>(c.w.size())) continue;
            const std::string& k = c.w[static_cast<size_t>(t)].key;
            if (!V.parts.count(k) && k != "hands_up") continue;
            const std::string& s = c.w[static_cast<size_t>(t - 1)].key;
            if (s == "left" || s == "right") return s == "left" ? Side::Left : Side::Right;
        }
        return std::nullopt;
    }

    // -- actions -----------------------------------------------------------------------------
    void findCombos(std::vector<Act>& acts) {
        for (const Combo& cb : V.combos) {
            std::vector<size_t> pick;
            std::vector<bool> taken(idx.size());
            bool ok = true;
            for (const auto& g : cb.groups) {
                bool found = false;
                for (size_t p = 0; p < idx.size() && !found; ++p) {
                    if (taken[p] || comboWord[p] || at(p).brk) continue;
                    if (std::find(g.begin(), g.end(), key(p)) != g.end()) {
                        pick.push_back(p);
                        taken[p] = true;
                        found = true;
                    }
                }
                if (!found) ok = false;
                if (!ok) break;
            }
            if (!ok) continue;
            Act a;
            a.id = cb.action;
            a.combo = true;
            a.opposite = cb.oppositeSide;
            a.anchor = idx[pick[0]];
            // "arm up" (hands_up) keeps what its own word implies when it names the same action.
            if (auto aw = V.actions.find(key(pick[0])); aw != V.actions.end() && aw->second.action == cb.action) {
                a.p = aw->second.defaults;
                if (a.p.direction) a.dirPrio = -1;
            }
            std::string words;
            for (size_t k = 1; k < pick.size(); ++k) words += (words.empty() ? "" : " + ") + at(pick[k]).surface;
            a.how = cb.action + " (with " + words + ")";
            for (size_t p : pick) {
                comboWord[p] = true;
                a.toks.push_back(idx[p]);
            }
            acts.push_back(a);
        }
    }

    std::optional<Act> actionAt(size_t p) {
        const W& x = at(p);
        if (x.brk || x.number) return std::nullopt;
        const std::string& k = x.key;
        Act a;
        a.anchor = idx[p];
        if (auto ps = V.passive.find(k); ps != V.passive.end()) {
            bool participle = x.suffix == "ed" || x.surface == k;
            bool pushLike = k == "push" || k == "shove";
            // "is pushed", "gets hit", "pushed from the left", "a strong push"
            if ((participle && auxBefore(p)) || (x.suffix == "ed" && pushLike) || (pushLike && x.suffix.empty() && nounUse(p))) {
                a.id = ps->second;
                a.how = ps->second + " (passive '" + x.surface + "')";
                return a;
            }
        }
        auto it = V.actions.find(k);
        if (it == V.actions.end()) return std::nullopt;
        const ActionWord& aw = it->second;
        if (aw.verbOnly && nounUse(p) && x.suffix != "ing") return std::nullopt;  // "a pointing gesture" still points
        if (aw.nounOnly && !nounUse(p)) return std::nullopt;
        if (V.units.count(k) && numberBefore(p)) return std::nullopt;
        if ((x.suffix == "ing" || x.suffix == "ed") && subjectAfter(p) && nounUse(p)) return std::nullopt;  // "a standing person"
        if (x.suffix == "ing" && p > 0 && key(p - 1) == "from") return std::nullopt;  // "gets up from kneeling": the start posture
        a.id = aw.action;
        a.weak = aw.weak;
        a.p = aw.defaults;
        if (aw.defaults.direction) a.dirPrio = -1;
        a.how = aw.action;
        return a;
    }

    void reduce(std::vector<Act>& acts, int cmpPos) {
        auto absorb = [&](Act& into, const Act& from) {
            for (int t : from.toks) into.toks.push_back(t);
            if (from.anchor >= 0) {
                into.toks.push_back(from.anchor);
                W& x = c.w[static_cast<size_t>(from.anchor)];
                x.role = WordRole::Action;
                x.detail = "part of " + into.id + (from.id != into.id ? " (not " + from.id + ")" : "");
            }
            // Keep parameters the absorbed word implied ("sprint" speed) when the survivor has none.
            const ActionParams& q = from.p;
            ActionParams& p = into.p;
            if (!p.speed && q.speed) p.speed = q.speed;
            if (!p.amplitude && q.amplitude) p.amplitude = q.amplitude;
            if (!p.angleDeg && q.angleDeg) p.angleDeg = q.angleDeg;
            if (!p.style && q.style) p.style = q.style;
            if (!p.object && q.object) p.object = q.object;
            if (!p.side && q.side) p.side = q.side;
            if (q.direction && from.dirPrio > into.dirPrio) {
                p.direction = q.direction;
                into.dirPrio = from.dirPrio;
            }
        };
        auto nearestKeep = [&](const std::vector<Act>& keep, const Act& a) -> size_t {
            size_t best = 0;
            int bd = 1 << 30;
            for (size_t k = 0; k < keep.size(); ++k) {
                int d = std::abs(keep[k].anchor - a.anchor);
                if (d < bd) {
                    bd = d;
                    best = k;
                }
            }
            return best;
        };
        // Comparisons ("like wiping a table"): they name the action only when the clause has no
        // better one of its own (just a light verb, a weak word or a generic combo).
        if (cmpPos >= 0) {
            for (auto& a : acts) a.comparison = a.anchor > cmpPos;
            bool strongBefore = std::any_of(acts.begin(), acts.end(), [](const Act& a) { return !a.comparison && !a.weak && !a.combo; });
            // "jumps like a jumping jack": the comparison is the more specific action.
            for (const auto& cmp : acts) {
                if (!cmp.comparison) continue;
                auto ab = V.absorbs.find(cmp.id);
                if (ab == V.absorbs.end()) continue;
                for (const auto& a : acts)
                    if (!a.comparison && std::find(ab->second.begin(), ab->second.end(), a.id) != ab->second.end()) strongBefore = false;
            }
            bool anyAfter = std::any_of(acts.begin(), acts.end(), [](const Act& a) { return a.comparison && !a.weak; });
            std::vector<Act> keep, drop;
            for (auto& a : acts) {
                bool k = strongBefore ? !a.comparison : (anyAfter ? a.comparison : true);
                (k ? keep : drop).push_back(a);
            }
            for (auto& d : drop) {
                if (d.anchor >= 0) {
                    W& x = c.w[static_cast<size_t>(d.anchor)];
                    x.role = d.comparison ? WordRole::Unused : WordRole::Action;
                    x.detail = d.comparison ? "comparison (" + d.id + "), not used" : "replaced by the comparison";
                }
                for (int t : d.toks) {
                    if (t != d.anchor) c.w[static_cast<size_t>(t)].role = WordRole::Unused;
                }
            }
            acts = keep;
        }
        // Weak words yield to any other action.
        if (std::any_of(acts.begin(), acts.end(), [](const Act& a) { return !a.weak; })) {
            std::vector<Act> keep, weak;
            for (auto& a : acts) (a.weak ? weak : keep).push_back(a);
            for (auto& a : weak) absorb(keep[nearestKeep(keep, a)], a);
            acts = keep;
        }
        // Absorption ("walks up the stairs": climb_stairs swallows walk) and duplicates.
        bool changed = true;
        while (changed && acts.size() > 1) {
            changed = false;
            for (size_t i = 0; i < acts.size() && !changed; ++i)
                for (size_t j = 0; j < acts.size() && !changed; ++j) {
                    if (i == j) continue;
                    auto ab = V.absorbs.find(acts[i].id);
                    bool eats = acts[i].id == acts[j].id ||
                                (ab != V.absorbs.end() && std::find(ab->second.begin(), ab->second.end(), acts[j].id) != ab->second.end());
                    if (acts[i].id == acts[j].id && j < i) continue;  // keep the first of duplicates
                    if (!eats) continue;
                    // "stretches the right arm up": one named arm reaches up, the other stays.
                    if (acts[i].id == "stretch" && acts[j].id == "raise_arm") {
                        if (auto sd = namesOneSide(acts[j])) {
                            acts[j].p.side = *sd;
                            std::swap(i, j);
                        }
                    }
                    absorb(acts[i], acts[j]);
                    if (acts[j].combo && !acts[i].combo) {
                        acts[i].opposite = acts[i].opposite || acts[j].opposite;
                    }
                    acts.erase(acts.begin() + static_cast<long>(j));
                    changed = true;
                }
        }
    }

    // -- parameters --------------------------------------------------------------------------
    int dirPriority(const std::string& k, Direction d) {
        if (V.weakDirections.count(k)) return 0;
        switch (d) {
            case Direction::Clockwise:
            case Direction::CounterClockwise: return 5;
            case Direction::Left:
            case Direction::Right: return 4;
            case Direction::Backward: return 3;
            case Direction::Around: return 1;
            default: return 2;
        }
    }

    bool isSided(const std::string& id) {
        const ActionInfo* info = cat.find(id);
        return (info && info->sideParts) || V.legSided.count(id);
    }

    // Nearest action to token position p (ties: the preceding one).
    Act* nearest(std::vector<Act>& acts, int tok) {
        Act* best = nullptr;
        int bd = 1 << 30;
        for (auto& a : acts) {
            int ap = a.anchor >= 0 ? a.anchor : (idx.empty() ? 0 : idx[0]);
            int d = std::abs(ap - tok) * 2 + (ap > tok ? 1 : 0);
            if (d < bd) {
                bd = d;
                best = &a;
            }
        }
        return best;
    }

    void mark(size_t p, WordRole r, const std::string& d) {
        at(p).role = r;
        at(p).detail = d;
        used[p] = true;
    }

    // Finds the unit or shape a number counts: "4 (slow) steps", "90 degrees", "7/8 circle".
    std::optional<size_t> unitAfter(size_t p, bool shapes) {
        for (size_t q = p + 1; q < idx.size() && q <= p + 4; ++q) {
            const std::string& k = key(q);
            if (V.units.count(k) || (shapes && (V.pathShapes.count(k) || k == "turn" || k == "u_turn" || k == "spin" || k == "rotation" ||
                                                 k == "revolution" || k == "pirouette" || k == "turn_around")))
                return q;
            if (at(q).brk && shapes) continue;  // "a quarter, right sided circle"
            if (at(q).brk || at(q).number) return std::nullopt;
            if (!(isAdjectiveLike(q) || k == "of" || k == "a" || k == "an" || k == "the" || k == "more" || k == "further" || k == "additional" ||
                  k == "other" || k == "another" || k == "left_side" || k == "right_side" || k == "clockwise" || k == "counterclockwise"))
                return std::nullopt;
        }
        return std::nullopt;
    }

    // Numbers and the units they count ("three steps", "90 degrees", "two and a half meters"). True when the word was used (the next word comes).
    bool numberEvent(size_t p, std::vector<Event>& ev, SegResult& r, bool rotational) {
        W& x = at(p);
        const int tok = idx[p];
        const std::string& k = x.key;
        auto push = [&](Event e) { ev.push_back(std::move(e)); };
        if (x.number || V.quantities.count(k)) {
            double v = x.number ? x.value : V.quantities.at(k);
            if (!x.number && V.countWords.count(k)) {
                Event e = makeEvent(tok, Field::Count);
                e.num = v;
                push(e);
                mark(p, WordRole::Parameter, "count=" + fmtNum(v));
                return true;
            }
            // "three quarter circle": number x fraction
            if (valid(static_cast<long>(p) + 1) && V.fractions.count(key(p + 1))) {
                if (auto s = unitAfter(p + 1, true)) {
                    double f = v * V.fractions.at(key(p + 1));
                    Event e = makeEvent(tok, Field::Angle);
                    e.num = f * 360.0;
                    e.extraToks = {idx[p + 1]};
                    push(e);
                    mark(p, WordRole::Parameter, "angle=" + fmtNum(e.num));
                    mark(p + 1, WordRole::Parameter, "angle=" + fmtNum(e.num));
                    return true;
                }
            }
            if (auto u = unitAfter(p, true)) {
                const std::string& uk = key(*u);
                Event e = makeEvent(tok, Field::Tag);
                std::string unit = V.units.count(uk) ? V.units.at(uk) : "shape";
                std::string d;
                if (unit == "step" || unit == "time") {
                    e.field = Field::Count;
                    e.num = std::max(1.0, std::round(v));
                    d = "count=" + fmtNum(e.num);
                    if (unit == "step") r.implicitStep = true;
                } else if (unit == "degree") {
                    e.field = Field::Angle;
                    e.num = v;
                    d = "angle=" + fmtNum(v);
                } else if (unit == "second" || unit == "minute") {
                    e.field = Field::Duration;
                    e.num = unit == "minute" ? v * 60.0 : v;
                    d = "duration=" + fmtNum(e.num) + "s";
                } else if (unit == "shape") {
                    e.field = Field::Angle;
                    e.num = v < 1.0 ? v * 360.0 : v <= 10.0 ? v * 360.0 : v;
                    d = "angle=" + fmtNum(e.num);
                } else {
                    static const std::map<std::string, double> metres = {
                        {"meter", 1.0}, {"centimeter", 0.01}, {"millimeter", 0.001}, {"foot", 0.3048}, {"yard", 0.9144}, {"inch", 0.0254}};
                    auto m = metres.find(unit);
                    e.field = Field::Distance;
                    e.num = v * (m != metres.end() ? m->second : 1.0);
                    d = "distance=" + fmtNum(e.num) + "m";
                }
                if (unit != "shape") {
                    e.extraToks = {idx[*u]};
                    mark(*u, WordRole::Parameter, d);
                }
                push(e);
                mark(p, WordRole::Parameter, d);
                return true;
            }
            if (x.number && rotational && v >= 30.0 && v <= 1080.0) {
                Event e = makeEvent(tok, Field::Angle);
                e.num = v;
                push(e);
                mark(p, WordRole::Parameter, "angle=" + fmtNum(v));
                return true;
            }
            if (v >= 1.0 && v <= 100.0) {
                Event e = makeEvent(tok, Field::Count);
                e.num = std::round(v);
                push(e);
                mark(p, WordRole::Parameter, "count=" + fmtNum(e.num));
                return true;
            }
            mark(p, WordRole::Unused, "number without a unit");
            return true;
        }
        return false;
    }

    // Left / right / both: a side of the action or a direction. True when the word was used (the next word comes).
    bool sideEvent(size_t p, std::vector<Act>& acts, std::vector<Event>& ev) {
        const int tok = idx[p];
        const std::string& k = at(p).key;
        auto push = [&](Event e) { ev.push_back(std::move(e)); };
        if (k == "left" || k == "right" || k == "both") {
            size_t q = p + 1;
            while (valid(static_cast<long>(q)) && (key(q) == "upper" || key(q) == "lower")) ++q;
            if (valid(static_cast<long>(q)) && V.parts.count(key(q))) {
                return true;  // the part word takes its side
            }
            Side s = k == "left" ? Side::Left : k == "right" ? Side::Right : Side::Both;
            bool asSide = k == "both";
            if (!asSide && p > 0 && (key(p - 1) == "with" || key(p - 1) == "use" || key(p - 1) == "by")) asSide = true;
            if (!asSide) {
                Act* a = nullptr;
                if (valid(static_cast<long>(p) + 1))
                    for (auto& b : acts)
                        if (b.anchor == idx[p + 1]) a = &b;
                if (!a) a = nearest(acts, tok);
                if (a && isSided(a->id) && !V.directional.count(a->id)) asSide = true;
                if (a && a->id == "kick" && valid(static_cast<long>(p) + 1) && a->anchor == idx[p + 1]) asSide = true;  // "a right kick"
            }
            if (asSide) {
                Event e = makeEvent(tok, Field::Side);
                e.side = s;
                push(e);
                mark(p, WordRole::Parameter, std::string("side=") + sideName(s));
            } else {
                Event e = makeEvent(tok, Field::Direction);
                e.dir = s == Side::Left ? Direction::Left : Direction::Right;
                e.prio = 4;
                push(e);
                mark(p, WordRole::Parameter, std::string("direction=") + directionName(e.dir));
            }
            return true;
        }
        return false;
    }

    // Body parts (or heights: "to chest height", "above his head"). True when the word was used (the next word comes).
    bool partEvent(size_t p, std::vector<Event>& ev) {
        W& x = at(p);
        const int tok = idx[p];
        const std::string& k = x.key;
        auto push = [&](Event e) { ev.push_back(std::move(e)); };
        bool partWord = V.parts.count(k) > 0 && !(k == "back");
        if (k == "back" && p > 0 && (V.fillers.count(key(p - 1)) && (V.fillers.at(key(p - 1)) == "pronoun" || V.fillers.at(key(p - 1)) == "article")))
            partWord = true;
        if (partWord || V.heights.count(k)) {
            std::optional<Side> side;
            bool qualified = false;
            for (long q = static_cast<long>(p) - 1; q >= 0 && q >= static_cast<long>(p) - 2; --q) {
                const std::string& qk = key(static_cast<size_t>(q));
                if (qk == "upper" || qk == "lower") continue;
                if (qk == "left" || qk == "right" || qk == "both") {
                    side = qk == "left" ? Side::Left : qk == "right" ? Side::Right : Side::Both;
                    qualified = true;
                    mark(static_cast<size_t>(q), WordRole::Parameter, std::string("side=") + sideName(*side));
                }
                break;
            }
            bool heightCtx = false;
            if (V.heights.count(k) && !qualified) {
                if (!partWord) heightCtx = true;
                if (valid(static_cast<long>(p) + 1) && V.heightMarkers.count(key(p + 1))) heightCtx = true;
                for (long q = static_cast<long>(p) - 1; q >= 0 && q >= static_cast<long>(p) - 3; --q) {
                    const std::string& qk = key(static_cast<size_t>(q));
                    if (V.gapWords.count(qk) || qk == "of" || V.heightMarkers.count(qk)) {
                        if (V.heightMarkers.count(qk)) heightCtx = true;
                        continue;
                    }
                    if (V.heightPrepositions.count(qk)) heightCtx = true;
                    break;
                }
            }
            if (heightCtx) {
                TargetHeight h = V.heights.at(k);
                if (h == TargetHeight::Head && p > 0) {
                    for (long q = static_cast<long>(p) - 1; q >= 0 && q >= static_cast<long>(p) - 3; --q) {
                        const std::string& qk = key(static_cast<size_t>(q));
                        if (qk == "above" || qk == "over") h = TargetHeight::Overhead;
                        if (!V.gapWords.count(qk)) break;
                    }
                }
                Event e = makeEvent(tok, Field::Height);
                e.height = h;
                if (valid(static_cast<long>(p) + 1) && V.heightMarkers.count(key(p + 1))) {
                    e.extraToks = {idx[p + 1]};
                    mark(p + 1, WordRole::Parameter, std::string("height=") + heightName(h));
                }
                push(e);
                mark(p, WordRole::Parameter, std::string("height=") + heightName(h));
                return true;
            }
            if (partWord) {
                Event e = makeEvent(tok, Field::Part);
                e.part.cls = k == "back" ? "spine" : V.parts.at(k);
                if (!side && x.suffix == "s" && (e.part.cls == "arm" || e.part.cls == "leg")) side = Side::Both;
                e.part.side = side;
                push(e);
                std::string d = e.part.cls;
                if (e.part.cls == "arm" || e.part.cls == "leg")
                    d = (side ? std::string(*side == Side::Both ? "both" : sideName(*side)) + "_" : std::string("")) + e.part.cls + (side == Side::Both ? "s" : "");
                mark(p, WordRole::Part, d);
                return true;
            }
        }
        return false;
    }

    // Speed, amplitude, style, object, height and path words: parameters of the nearest action. True when the word was used (the next word comes).
    bool parameterEvent(size_t p, std::vector<Event>& ev, SegResult& r) {
        W& x = at(p);
        const int tok = idx[p];
        const std::string& k = x.key;
        auto push = [&](Event e) { ev.push_back(std::move(e)); };
        std::string detail;
        bool any = false;
        auto intensity = [&]() {
            if (p > 0 && V.intensifiers.count(key(p - 1))) {
                used[p - 1] = true;
                at(p - 1).role = WordRole::Parameter;
                at(p - 1).detail = "intensifies '" + x.surface + "'";
                return V.intensifiers.at(key(p - 1));
            }
            return 1.0f;
        };
        if (auto s = V.speeds.find(k); s != V.speeds.end()) {
            Event e = makeEvent(tok, Field::Speed);
            float f = intensity();
            e.num = std::clamp(1.0f + (s->second - 1.0f) * f, 0.25f, 2.5f);
            push(e);
            detail += "speed=" + fmtNum(e.num);
            any = true;
        }
        if (auto a = V.amplitudes.find(k); a != V.amplitudes.end() && !(k == "full" && any)) {
            Event e = makeEvent(tok, Field::Amplitude);
            float f = intensity();
            e.num = std::clamp(1.0f + (a->second - 1.0f) * f, 0.2f, 2.5f);
            push(e);
            detail += std::string(any ? ", " : "") + "amplitude=" + fmtNum(e.num);
            any = true;
        }
        if (auto s = V.styles.find(k); s != V.styles.end()) {
            Event e = makeEvent(tok, Field::Style);
            e.str = s->second;
            push(e);
            detail += std::string(any ? ", " : "") + "style=" + s->second;
            any = true;
        }
        if (auto o = V.objects.find(k); o != V.objects.end()) {
            Event e = makeEvent(tok, Field::Object);
            e.str = o->second;
            push(e);
            detail += std::string(any ? ", " : "") + "object=" + o->second;
            any = true;
        }
        if (auto h = V.heights.find(k); h != V.heights.end() && !any) {
            Event e = makeEvent(tok, Field::Height);
            e.height = h->second;
            push(e);
            detail += std::string("height=") + heightName(h->second);
            any = true;
        }
        if (auto s = V.pathShapes.find(k); s != V.pathShapes.end() && !any) {
            Event e = makeEvent(tok, Field::Path);
            e.num = s->second;
            push(e);
            detail += "path=" + k;
            r.implicitWalk = true;
            any = true;
        }
        if (any) {
            mark(p, WordRole::Parameter, detail);
            return true;
        }
        return false;
    }
    // Every word of the clause, rule by rule: what it adds to the actions (events).
    void collectEvents(std::vector<Act>& acts, std::vector<Event>& ev, SegResult& r) {
        auto push = [&](Event e) { ev.push_back(std::move(e)); };
        bool rotational = std::any_of(acts.begin(), acts.end(), [&](const Act& a) { return isRotational(a.id); });
        for (size_t p = 0; p < idx.size(); ++p) {
            W& x = at(p);
            const int tok = idx[p];
            const std::string& k = x.key;
            if (x.brk) continue;
            if (V.pathShapes.count(k) && (used[p] || comboWord[p])) {
                // "circle" named the walk (or a combo) and still gives its path.
                Event e = makeEvent(tok, Field::Path);
                e.num = V.pathShapes.at(k);
                push(e);
                r.implicitWalk = r.implicitWalk || !comboWord[p];
                continue;
            }
            if (used[p]) continue;
            if (ignoreAfter >= 0 && tok > ignoreAfter && !V.fillers.count(k)) {
                mark(p, WordRole::Unused, "in a comparison");
                continue;
            }
            bool isAnchor = std::any_of(acts.begin(), acts.end(), [&](const Act& a) { return a.anchor == tok; });
            // "half way around", "halfway round": half a full turn, not a smaller amplitude.
            if ((k == "half way" || k == "halfway" || k == "half") && valid(static_cast<long>(p) + 1) &&
                (key(p + 1) == "around" || key(p + 1) == "round")) {
                Event e = makeEvent(tok, Field::Angle);
                e.num = 180.0;
                push(e);
                mark(p, WordRole::Parameter, "angle=180");
                continue;
            }
            // Numbers and the units they count.
            if (numberEvent(p, ev, r, rotational)) continue;
            if (V.fractions.count(k)) {
                if (auto s = unitAfter(p, true); s && !V.units.count(key(*s))) {
                    Event e = makeEvent(tok, Field::Angle);
                    e.num = V.fractions.at(k) * 360.0;
                    push(e);
                    mark(p, WordRole::Parameter, "angle=" + fmtNum(e.num));
                    continue;
                }
            }
            // Left / right / both.
            if (sideEvent(p, acts, ev)) continue;
            if (k == "left_handed" || k == "right_handed") {
                Event e = makeEvent(tok, Field::Side);
                e.side = k == "left_handed" ? Side::Left : Side::Right;
                push(e);
                mark(p, WordRole::Parameter, std::string("side=") + sideName(e.side));
                continue;
            }
            // Body parts (or heights: "to chest height", "above his head").
            if (partEvent(p, ev)) continue;
            if (auto d = V.directions.find(k); d != V.directions.end()) {
                Event e = makeEvent(tok, Field::Direction);
                e.dir = d->second;
                e.prio = dirPriority(k, d->second);
                e.fromDir = k.rfind("from_", 0) == 0;
                if (e.fromDir) e.prio = 0;
                push(e);
                mark(p, WordRole::Parameter, std::string("direction=") + directionName(e.dir) + (e.fromDir ? " (from)" : ""));
                continue;
            }
            if (isAnchor) continue;
            if (V.actions.count(k) && (((x.suffix == "ing" || x.suffix == "ed") && subjectAfter(p) && nounUse(p)) ||
                                       (x.suffix == "ing" && p > 0 && key(p - 1) == "from"))) {
                mark(p, WordRole::Filler, "describes the subject or posture");
                continue;
            }
            if (parameterEvent(p, ev, r)) continue;
            if (auto m = V.markers.find(k); m != V.markers.end()) {
                if (m->second == "simultaneous") {
                    r.simMarker = true;
                    mark(p, WordRole::Connective, "simultaneous");
                } else if (m->second == "comparison") {
                    mark(p, WordRole::Filler, "comparison");
                } else if (m->second == "in_place") {
                    Event e = makeEvent(tok, Field::Tag);
                    e.str = "in place";
                    push(e);
                    mark(p, WordRole::Parameter, "in place");
                } else {
                    mark(p, WordRole::Unused, "no parameter for '" + m->second + "'");
                }
                continue;
            }
            if (V.heightMarkers.count(k) || V.intensifiers.count(k)) {
                if (!V.fillers.count(k)) {
                    mark(p, WordRole::Unused, "");
                    continue;
                }
            }
            if (auto f = V.fillers.find(k); f != V.fillers.end()) {
                mark(p, WordRole::Filler, f->second == "light_verb" ? "light verb" : f->second);
                continue;
            }
            if (V.connectives.count(k)) {
                mark(p, WordRole::Connective, "joins parameters");
                continue;
            }
            mark(p, WordRole::Unused, x.known ? "no meaning here" : "unknown word");
        }
    }

    void apply(Act& a, const Event& e) {
        ActionParams& p = a.p;
        a.toks.push_back(e.tok);
        for (int t : e.extraToks) a.toks.push_back(t);
        switch (e.field) {
            case Field::Side:
                if (!a.sideExplicit) {
                    p.side = e.side;
                    a.sideExplicit = true;
                }
                break;
            case Field::Direction:
                if (e.prio > a.dirPrio || (e.fromDir && a.dirPrio < 0)) {
                    p.direction = e.dir;
                    a.dirPrio = e.prio;
                    a.fromDir = e.fromDir;
                }
                break;
            case Field::Angle:
                if (!p.angleDeg || a.dirPrio == -1) p.angleDeg = static_cast<float>(std::clamp(e.num, 1.0, 1080.0));
                break;
            case Field::Count:
                if (!p.count) p.count = static_cast<int>(std::clamp(e.num, 1.0, 100.0));
                break;
            case Field::Speed:
                if (!p.speed) p.speed = static_cast<float>(e.num);
                break;
            case Field::Amplitude:
                if (!p.amplitude) p.amplitude = static_cast<float>(e.num);
                break;
            case Field::Height:
                if (!p.height) p.height = e.height;
                break;
            case Field::Style:
                if (!p.style) p.style = e.str;
                break;
            case Field::Duration:
                if (!p.durationS) p.durationS = static_cast<float>(std::clamp(e.num, 0.1, 600.0));
                break;
            case Field::Object:
                if (!p.object) p.object = e.str;
                break;
            case Field::Distance:
                if (a.distanceM == 0.0) a.distanceM = e.num;
                break;
            case Field::Part:
                a.mentions.push_back(e.part);
                break;
            case Field::Path:
                a.path = a.path || e.num >= 0;  // -1: slalom, zigzag: not a circle
                if (e.num > 0 && !p.angleDeg) p.angleDeg = static_cast<float>(e.num);
                break;
            case Field::Tag: break;
        }
    }

    SegResult run(const std::string& inherit) {
        SegResult r;
        r.toks = idx;
        for (size_t p = 0; p < idx.size(); ++p) {
            W& x = at(p);
            if (!x.brk && x.role != WordRole::Connective) {
                x.role = WordRole::Unused;
                x.detail.clear();
            }
            if (x.role == WordRole::Connective && !x.brk && V.connectives.count(x.key)) x.detail = "joins parameters";
        }
        int cmpPos = -1;
        for (size_t p = 0; p < idx.size(); ++p)
            if (auto m = V.markers.find(key(p)); m != V.markers.end() && m->second == "comparison") {
                cmpPos = idx[p];
                break;
            }
        std::vector<Act> acts;
        findCombos(acts);
        for (size_t p = 0; p < idx.size(); ++p) {
            if (comboWord[p]) continue;
            if (auto a = actionAt(p)) acts.push_back(*a);
        }
        std::sort(acts.begin(), acts.end(), [](const Act& a, const Act& b) { return a.anchor < b.anchor; });
        std::set<int> anchors;
        for (const auto& a : acts) anchors.insert(a.anchor);
        reduce(acts, cmpPos);
        if (cmpPos >= 0 && std::none_of(acts.begin(), acts.end(), [&](const Act& a) { return a.anchor > cmpPos; })) ignoreAfter = cmpPos;
        // Anchors absorbed by another action stay explained ("part of walk"); dropped
        // comparisons were marked unused by reduce().
        for (size_t p = 0; p < idx.size(); ++p)
            if (anchors.count(idx[p]) && at(p).role == WordRole::Action) used[p] = true;
        if (acts.empty() && !inherit.empty()) {
            Act a;
            a.id = inherit;
            a.implied = true;
            a.anchor = -1;
            acts.push_back(a);
        }
        for (auto& a : acts)
            if (a.anchor >= 0) {
                W& x = c.w[static_cast<size_t>(a.anchor)];
                x.role = WordRole::Action;
                x.detail = a.how;
                for (size_t p = 0; p < idx.size(); ++p)
                    if (idx[p] == a.anchor) used[p] = true;
            }
        std::vector<Event> ev;
        collectEvents(acts, ev, r);
        // Combination words that are not also parts or parameters ("side" in "open ... side").
        for (size_t p = 0; p < idx.size(); ++p) {
            if (!comboWord[p] || at(p).role != WordRole::Unused) continue;
            at(p).role = WordRole::Action;
            at(p).detail = "part of a combination";
        }
        if (acts.empty()) {
            for (const auto& e : ev) apply(r.floating, e);
            r.hasParams = !ev.empty();
        } else {
            for (const auto& e : ev) {
                Act* a = nullptr;
                if (e.field == Field::Path) {
                    // A path shape belongs to the nearest locomotion, if any.
                    int bd = 1 << 30;
                    for (auto& b : acts)
                        if (isLocomotion(b.id) || b.id == "turn") {
                            int d = std::abs(b.anchor - e.tok);
                            if (d < bd) {
                                bd = d;
                                a = &b;
                            }
                        }
                }
                if (!a) a = nearest(acts, e.tok);
                apply(*a, e);
            }
        }
        r.acts = acts;
        return r;
    }
};

// ---------------------------------------------------------------------------------------------
// [SECTION] finishing actions
// ---------------------------------------------------------------------------------------------

Side opposite(Side s) { return s == Side::Left ? Side::Right : s == Side::Right ? Side::Left : Side::Both; }

// Out and back: "walk forward, turn around and walk back", "sprint to the wall, turn and sprint
// home". After a turn, going "back" / "home" is a return: forward in the new facing (not a walk
// backwards, which would carry on away), and a bare "turn" between going out and coming back
// is an about-face.
void outAndBack(Ctx& c, std::vector<std::vector<ActionSpec>>& steps) {
    const bool home = std::any_of(c.w.begin(), c.w.end(), [](const W& x) { return x.key == "home"; });
    auto said = [](const ActionSpec& a, std::initializer_list<const char*> ws) {
        for (const auto& w : a.words)
            for (const char* x : ws)
                if (w == x || w.find(std::string(x) + " ") == 0 || w.find(" " + std::string(x)) != std::string::npos) return true;
        return false;
    };
    for (size_t i = 1; i + 1 < steps.size(); ++i) {
        if (steps[i].size() != 1 || steps[i][0].action != "turn" || steps[i + 1].size() != 1) continue;
        ActionSpec& turn = steps[i][0];
        ActionSpec& next = steps[i + 1][0];
        if (!isLocomotion(next.action)) continue;
        bool returning = (home || said(next, {"back", "home", "return", "returns", "returning"})) &&
                         !said(next, {"backward", "backwards", "backwords", "backward."});
        if (!returning) continue;
        if (!turn.params.angleDeg && !turn.params.direction) {
            turn.params.angleDeg = 180.0f;
            turn.params.direction = Direction::Around;
        }
        if (next.params.direction == Direction::Backward) next.params.direction.reset();
    }
    // A leg that goes back after the body went somewhere ("... and walks back to where they
    // started", "comes back the same way", "turn and sprint home") ends at the start: the
    // composer gives it the distance and direction the body actually is from there.
    // "back up the same amount" after counted steps takes the same count.
    const bool same = std::any_of(c.w.begin(), c.w.end(), [](const W& x) { return x.key == "same"; });
    bool moved = false;
    for (size_t i = 0; i < steps.size(); ++i) {
        if (steps[i].size() != 1) {
            moved = moved || std::any_of(steps[i].begin(), steps[i].end(), [](const ActionSpec& a) { return isLocomotion(a.action); });
            continue;
        }
        ActionSpec& a = steps[i][0];
        const bool loco = isLocomotion(a.action) || a.action == "step";
        if (moved && loco && (home || same || said(a, {"back", "home", "return", "returns", "returning"}))) {
            if (same && !a.params.count && i > 0 && steps[i - 1].size() == 1 && steps[i - 1][0].params.count) {
                a.params.count = steps[i - 1][0].params.count;
                if (a.action == "step" && *a.params.count > 1) a.action = "walk";
            }
            if (a.action != "step" && a.action != "side_step" && a.action != "climb_stairs" && a.action != "crawl") a.returnToStart = true;
        }
        moved = moved || loco;
    }
}

// A turn performed together with a jump or hop is the jump's rotation in the air ("a half-turn
// jump to the left", "spin a full turn in the air"): one jump with the angle, its sign as
// clockwise / counterclockwise (left = counterclockwise), so the flight and the turn both happen.
void foldTurningJumps(Ctx& c, std::vector<std::vector<ActionSpec>>& steps, std::vector<std::string>& notes) {
    // "spin a full turn in the air": a turn in the air is a jump.
    bool inAir = std::any_of(c.w.begin(), c.w.end(), [](const W& x) { return x.key == "air" || x.key == "midair"; });
    for (auto& step : steps) {
        if (inAir && step.size() == 1 && (step[0].action == "turn" || step[0].action == "spin")) {
            ActionSpec j;
            j.action = "jump";
            j.parts = kAllParts;
            if (const ActionInfo* info = actionCatalog().find("jump")) j.parts = actionCatalog().partsFor(*info, std::nullopt);
            step.push_back(j);
        }
        auto jump = std::find_if(step.begin(), step.end(), [](const ActionSpec& a) { return a.action == "jump" || a.action == "hop"; });
        auto turn = std::find_if(step.begin(), step.end(), [](const ActionSpec& a) { return a.action == "turn" || a.action == "spin"; });
        if (jump == step.end() || turn == step.end()) continue;
        ActionParams& j = jump->params;
        const ActionParams& t = turn->params;
        // The angle may have gone to the jump ("jump with three quarters of a turn").
        float angle = t.angleDeg   ? *t.angleDeg
                      : j.angleDeg ? *j.angleDeg
                                   : (turn->action == "spin" ? 360.0f : t.direction == Direction::Around ? 180.0f : 90.0f);
        std::optional<Direction> d = t.direction;
        if (!d || *d == Direction::Around) d = j.direction;  // "a half-turn jump to the left": the side is the turn's
        bool right = d == Direction::Right || d == Direction::Clockwise;
        j.angleDeg = angle;
        j.direction = right ? Direction::Clockwise : Direction::CounterClockwise;
        jump->parts |= turn->parts;
        for (const auto& w : turn->words) jump->words.push_back(w);
        notes.push_back("turn folded into the " + jump->action + " (" + std::to_string(static_cast<int>(angle)) + " deg in the air)");
        step.erase(turn);
    }
}

// One body walks one path: two copies of a gait in the same step ("curve a quarter of a circle
// to the right while walking": the path's implicit walk and the named one) are one gait, and a
// gait while turning ("walks forward while gradually turning to the left") walks a curve: the
// turn's side and angle (a quarter circle by default) become the gait's.
void foldSimultaneousGaits(std::vector<std::vector<ActionSpec>>& steps, std::vector<std::string>& notes) {
    auto gaitLike = [](const std::string& id) { return id == "walk" || id == "run" || id == "jog" || id == "march" || id == "sneak"; };
    for (auto& step : steps) {
        for (size_t i = 0; i < step.size(); ++i)
            for (size_t j = i + 1; j < step.size();) {
                if (step[j].action != step[i].action || !gaitLike(step[i].action)) {
                    ++j;
                    continue;
                }
                ActionParams& a = step[i].params;
                const ActionParams& b = step[j].params;
                auto fill = [](auto& x, const auto& y) {
                    if (!x && y) x = y;
                };
                fill(a.direction, b.direction), fill(a.angleDeg, b.angleDeg), fill(a.count, b.count), fill(a.speed, b.speed);
                fill(a.style, b.style), fill(a.durationS, b.durationS), fill(a.object, b.object);
                step[i].parts |= step[j].parts;
                for (const auto& w : step[j].words) step[i].words.push_back(w);
                step.erase(step.begin() + static_cast<long>(j));
                notes.push_back("one " + step[i].action + " for the step (named twice)");
            }
        auto gait = std::find_if(step.begin(), step.end(), [&](const ActionSpec& a) { return gaitLike(a.action); });
        auto turn = std::find_if(step.begin(), step.end(), [](const ActionSpec& a) { return a.action == "turn"; });
        if (gait == step.end() || turn == step.end()) continue;
        const ActionParams& t = turn->params;
        ActionParams& g = gait->params;
        if (g.direction && g.direction != Direction::Forward) continue;  // a side or backward walk keeps its way
        const bool right = t.direction == Direction::Right || t.direction == Direction::Clockwise;
        g.direction = right ? Direction::Clockwise : Direction::CounterClockwise;
        if (!g.angleDeg) g.angleDeg = t.angleDeg ? *t.angleDeg : t.direction == Direction::Around ? 180.0f : 90.0f;
        for (const auto& w : turn->words) gait->words.push_back(w);
        notes.push_back(gait->action + " while turning: a curve of " + std::to_string(static_cast<int>(*g.angleDeg)) + " deg");
        step.erase(turn);
    }
}

// "repeatedly", "over and over", "keeps jumping": at least a few repetitions of an action that
// repeats (not locomotion or turns, whose steps are not repetitions), unless a count is given.
// "remains in a deep knee bend", "stays crouched", "hold a deep squat": the body goes down and
// stays there for the clip (a crouch held for a few seconds, not a squat that comes back up).
void holdWhenAsked(Ctx& c, std::vector<std::vector<ActionSpec>>& steps) {
    bool hold = std::any_of(c.w.begin(), c.w.end(), [](const W& x) {
        return x.key == "stay" || x.key == "remain" || x.key == "hold" || x.surface == "stays" || x.surface == "remains" ||
               x.surface == "holds" || x.surface == "staying" || x.surface == "remaining" || x.surface == "holding";
    });
    if (!hold) return;
    for (auto& step : steps)
        for (auto& a : step) {
            if ((a.action == "squat" || a.action == "crouch") && !a.params.count) {
                a.action = "crouch";
                if (!a.params.durationS) a.params.durationS = 4.0f;
            } else if ((a.action == "kneel" || a.action == "sit_down" || a.action == "lunge") && !a.params.durationS) {
                a.params.durationS = 4.0f;
            }
        }
}

// "both hands waving", "a person waves both arms", "with both of their hands": a one-arm
// gesture named with both hands or arms is done with both, in any word order.
void bothHandsWhenSaid(Ctx& c, std::vector<std::vector<ActionSpec>>& steps) {
    std::vector<std::string> t;  // words (a recognised phrase may hold several)
    for (const auto& x : c.w) {
        std::string::size_type a = 0;
        while (a < x.surface.size()) {
            auto b = x.surface.find(' ', a);
            if (b == std::string::npos) b = x.surface.size();
            t.push_back(x.surface.substr(a, b - a));
            a = b + 1;
        }
    }
    bool both = false;
    for (size_t i = 0; i < t.size(); ++i)
        if (t[i] == "both" || t[i] == "two")
            for (size_t k = i + 1; k < t.size() && k <= i + 3; ++k) both = both || t[k] == "hands" || t[k] == "arms";
    if (!both) return;
    const PartSet arms = partBit(Part::LeftArm) | partBit(Part::RightArm);
    for (auto& step : steps)
        for (auto& a : step) {
            if (!(a.parts & arms) || (a.parts & arms) == arms || (a.params.side && *a.params.side != Side::Both)) continue;
            a.params.side = Side::Both;
            a.parts |= arms;
        }
}

void repeatWhenAsked(Ctx& c, std::vector<std::vector<ActionSpec>>& steps) {
    bool asked = false;
    for (size_t i = 0; i < c.w.size(); ++i) {
        const std::string& k = c.w[i].key;
        asked = asked || k == "repeatedly" || k == "continuously" || k == "constantly" || k == "keep" || k == "repeat" ||
                (k == "over" && i + 2 < c.w.size() && c.w[i + 1].key == "and" && c.w[i + 2].key == "over");
    }
    if (!asked) return;
    for (auto& step : steps)
        for (auto& a : step)
            if (!a.params.count && !isLocomotion(a.action) && a.action != "turn" && a.action != "spin" && a.action != "idle") a.params.count = 3;
}

ActionSpec finish(Ctx& c, Act a) {
    const Vocabulary& V = c.V;
    const ActionCatalog& cat = actionCatalog();
    ActionSpec s;
    ActionParams& p = a.p;
    // N steps -> walk.
    if (a.id == "step" && p.count && *p.count >= 2) {
        c.notes.push_back(fmtNum(*p.count) + " steps read as walk with count " + fmtNum(*p.count));
        a.id = "walk";
    }
    if (a.distanceM > 0.0) {
        double stride = a.id == "run" ? 1.4 : a.id == "jog" ? 1.0 : 0.7;
        if (isLocomotion(a.id) || a.id == "step" || a.id == "stumble") {
            if (!p.count) {
                p.count = static_cast<int>(std::clamp(std::round(a.distanceM / stride), 1.0, 100.0));
                c.notes.push_back("distance " + fmtNum(a.distanceM) + " m read as about " + std::to_string(*p.count) + " steps");
            }
        } else if (a.id == "jump" || a.id == "hop") {
            if (!p.amplitude) {
                p.amplitude = static_cast<float>(std::clamp(a.distanceM / 0.3, 0.3, 3.0));
                c.notes.push_back("jump distance " + fmtNum(a.distanceM) + " m read as amplitude " + fmtNum(*p.amplitude));
            }
        } else {
            c.notes.push_back("distance " + fmtNum(a.distanceM) + " m ignored for " + a.id);
        }
    }
    // Circles: left/right become counterclockwise/clockwise for locomotion.
    if (a.path && isLocomotion(a.id)) {
        if (p.direction == Direction::Left) p.direction = Direction::CounterClockwise;
        else if (p.direction == Direction::Right) p.direction = Direction::Clockwise;
        else if (p.direction != Direction::Clockwise && p.direction != Direction::CounterClockwise) {
            p.direction = Direction::CounterClockwise;
            c.notes.push_back("circle or curve without a side: counterclockwise by default");
        }
    }
    // Pushes: "pushed from the left" moves the body to the right.
    if (a.fromDir && p.direction && (a.id == "stumble" || a.id == "fall")) {
        Direction d = *p.direction;
        if (d == Direction::Left) d = Direction::Right;
        else if (d == Direction::Right) d = Direction::Left;
        else if (d == Direction::Forward) d = Direction::Backward;
        else if (d == Direction::Backward) d = Direction::Forward;
        p.direction = d;
    }
    const ActionInfo* info = cat.find(a.id);
    // Side from the body parts named: the arm for arm actions, the leg for leg actions and for
    // locomotion / turns (leading or pivot foot); otherwise any limb named with a side.
    if (!a.sideExplicit && !p.side) {
        std::string want = (info && info->sideParts) || V.oneArmOk.count(a.id) ? "arm"
                           : (V.legSided.count(a.id) || isLocomotion(a.id) || a.id == "turn" || a.id == "step" || a.id == "spin") ? "leg"
                                                                                                                                    : "";
        for (const auto& m : a.mentions)
            if (m.side && (want.empty() || m.cls == want)) {
                p.side = m.side;
                break;
            }
        if (!p.side && want.empty())
            for (const auto& m : a.mentions)
                if (m.side && (m.cls == "arm" || m.cls == "leg")) {
                    p.side = m.side;
                    break;
                }
    }
    if (a.opposite && p.side) p.side = opposite(*p.side);
    s.action = a.id;
    s.params = p;
    if (info) {
        s.parts = cat.partsFor(*info, p.side);
        const PartSet arms = partBit(Part::LeftArm) | partBit(Part::RightArm);
        if (V.oneArmOk.count(a.id) && p.side && *p.side != Side::Both && (s.parts & arms) == arms) {
            bool armNamed = std::any_of(a.mentions.begin(), a.mentions.end(), [](const PartMention& m) { return m.cls == "arm" && m.side; });
            if (armNamed) s.parts = (s.parts & ~arms) | partBit(*p.side == Side::Left ? Part::LeftArm : Part::RightArm);
        }
    }
    std::vector<int> toks = a.toks;
    if (a.anchor >= 0) toks.push_back(a.anchor);
    std::sort(toks.begin(), toks.end());
    toks.erase(std::unique(toks.begin(), toks.end()), toks.end());
    for (int t : toks) s.words.push_back(c.w[static_cast<size_t>(t)].surface);
    return s;
}

bool conflicts(const ActionParams& a, const ActionParams& b) {
    auto diff = [](const auto& x, const auto& y) { return x && y && *x != *y; };
    return diff(a.side, b.side) || diff(a.direction, b.direction) || diff(a.angleDeg, b.angleDeg) || diff(a.count, b.count) ||
           diff(a.height, b.height) || diff(a.durationS, b.durationS) || diff(a.object, b.object);
}

// ---------------------------------------------------------------------------------------------
// [SECTION] plan assembly
// ---------------------------------------------------------------------------------------------

struct Clause {
    Segment seg;
    SegResult res;
};

std::vector<std::string> suggest(Ctx& c);

// Implicit actions: a path alone is a walk ("in a small circle clockwise"), counted steps alone
// are a step ("one step to the right"; two or more become walk).
SegResult implied(Ctx& c, const std::vector<int>& toks, const SegResult& r) {
    std::string id = r.implicitWalk ? "walk" : "step";
    c.notes.push_back(id == "walk" ? "a path without a verb is read as walk" : "counted steps without a verb are read as step");
    return Analyzer(c, toks).run(id);
}

PromptAnalysis analyze(std::string_view text) {
    PromptAnalysis out;
    ActionPlan& plan = out.plan;
    plan.input = std::string(text);
    const Vocabulary& V = vocabulary();
    Ctx c{V, {}, {}};
    if (!vocabularyStatus()) c.notes.push_back("vocabulary failed to load: " + vocabularyStatus().message());

    Tokenized tk = tokenize(text);
    if (tk.truncated) c.notes.push_back("input is long: only the first " + std::to_string(kMaxTokens) + " tokens were read");
    if (tk.ignoredBytes) c.notes.push_back("ignored " + std::to_string(tk.ignoredBytes) + " non-ASCII or control bytes");
    readWords(c, tk);
    readNumbers(c);
    mergePhrases(c, true);
    mergePhrases(c, false);
    backingUp(c);

    std::vector<Segment> segs = splitClauses(c);
    std::vector<Clause> clauses;
    std::vector<int> pending;
    std::optional<ConnectiveKind> pendingLink;
    for (size_t si = 0; si < segs.size(); ++si) {
        Segment seg = segs[si];
        if (!pending.empty()) {
            std::vector<int> t = pending;
            t.insert(t.end(), seg.toks.begin(), seg.toks.end());
            seg.toks = t;
            if (pendingLink) {
                seg.link = *pendingLink;
                seg.hasLink = true;
            }
            pending.clear();
        }
        SegResult r = Analyzer(c, seg.toks).run("");
        if (!r.acts.empty()) {
            clauses.push_back({seg, r});
            continue;
        }
        if (clauses.empty()) {
            // Leading clause without an action: an implicit action of its own, or it applies to
            // the next clause's action.
            bool last = si + 1 == segs.size();
            if (r.implicitStep || r.implicitWalk) {
                clauses.push_back({seg, implied(c, seg.toks, r)});
            } else if (last) {
                clauses.push_back({seg, r});
            } else {
                pending = seg.toks;
                if (seg.hasLink) pendingLink = seg.link;
            }
            continue;
        }
        Clause& prev = clauses.back();
        if (prev.res.acts.empty() || (!r.hasParams && !r.implicitWalk)) {
            // Nothing to add but words: fold into the previous clause.
            std::vector<int> t = prev.seg.toks;
            t.insert(t.end(), seg.toks.begin(), seg.toks.end());
            prev.seg.toks = t;
            prev.res = Analyzer(c, prev.seg.toks).run("");
            continue;
        }
        const Act& last = prev.res.acts.back();
        bool sim = seg.link == ConnectiveKind::Simultaneous || seg.link == ConnectiveKind::As;
        if (!sim && (r.implicitStep || r.implicitWalk) && !isLocomotion(last.id) && last.id != "step") {
            // "turns 180 degrees and makes two steps forward": the steps are an action of their own.
            clauses.push_back({seg, implied(c, seg.toks, r)});
            continue;
        }
        // An unknown verb ("stroking with his right hand") is not a reason to repeat the action.
        bool unknownVerb = std::any_of(seg.toks.begin(), seg.toks.end(), [&](int t) {
            const W& x = c.w[static_cast<size_t>(t)];
            return !x.known && x.surface.size() > 5 && x.surface.compare(x.surface.size() - 3, 3, "ing") == 0;
        });
        if (!sim && !unknownVerb && conflicts(r.floating.p, last.p)) {
            SegResult again = Analyzer(c, seg.toks).run(last.id);
            c.notes.push_back("repeated " + last.id + " for '" + c.w[static_cast<size_t>(seg.toks[0])].surface + " ...' (new parameters)");
            clauses.push_back({seg, again});
        } else {
            std::vector<int> t = prev.seg.toks;
            t.insert(t.end(), seg.toks.begin(), seg.toks.end());
            prev.seg.toks = t;
            prev.res = Analyzer(c, prev.seg.toks).run("");
        }
    }
    if (!pending.empty()) {
        Segment seg;
        seg.toks = pending;
        clauses.push_back({seg, Analyzer(c, seg.toks).run("")});
    }
    // Implicit actions: a path alone is a walk ("in a small circle clockwise"), a counted step
    // alone is a step ("one step to the right").
    for (auto& cl : clauses)
        if (cl.res.acts.empty() && (cl.res.implicitWalk || cl.res.implicitStep)) cl.res = implied(c, cl.seg.toks, cl.res);
    // Simultaneity markers: "A and B at the same time", "simultaneously A and B".
    for (size_t i = 0; i < clauses.size(); ++i) {
        if (!clauses[i].res.simMarker) continue;
        if (i > 0 && (clauses[i].seg.link == ConnectiveKind::And || clauses[i].seg.link == ConnectiveKind::Sequence)) clauses[i].seg.link = ConnectiveKind::Simultaneous;
        else if (i == 0 && clauses.size() > 1 && clauses[1].seg.link == ConnectiveKind::And) clauses[1].seg.link = ConnectiveKind::Simultaneous;
    }

    // Steps, with "after" moving a clause before the previous one.
    std::vector<std::vector<ActionSpec>> steps;
    size_t cursor = 0;
    bool leadingBefore = false, leadingSim = false;
    for (size_t i = 0; i < clauses.size(); ++i) {
        std::vector<ActionSpec> acts;
        for (auto& a : clauses[i].res.acts) acts.push_back(finish(c, a));
        if (acts.empty()) continue;
        ConnectiveKind link = clauses[i].seg.link;
        if (steps.empty()) {
            steps.push_back(acts);
            cursor = 0;
            leadingBefore = clauses[i].seg.hasLink && link == ConnectiveKind::Before;
            leadingSim = clauses[i].seg.hasLink && (link == ConnectiveKind::Simultaneous || link == ConnectiveKind::As);
            continue;
        }
        if (leadingSim && steps.size() == 1) {
            link = ConnectiveKind::Simultaneous;
            leadingSim = false;
        }
        if (leadingBefore && steps.size() == 1) {
            steps.insert(steps.begin(), acts);
            cursor = 0;
            leadingBefore = false;
            continue;
        }
        switch (link) {
            case ConnectiveKind::Simultaneous:
            case ConnectiveKind::As:
                for (auto& a : acts) steps[cursor].push_back(a);
                break;
            case ConnectiveKind::After:
                steps.insert(steps.begin() + static_cast<long>(cursor), acts);
                break;
            default:
                steps.push_back(acts);
                cursor = steps.size() - 1;
                break;
        }
    }
    // Consecutive identical single actions ("gets pushed and stumbles") are one.
    for (size_t i = 1; i < steps.size();) {
        if (steps[i].size() == 1 && steps[i - 1].size() == 1 && steps[i][0].action == steps[i - 1][0].action &&
            !conflicts(steps[i][0].params, steps[i - 1][0].params) && steps[i][0].action != "step" && steps[i][0].action != "jump" &&
            // Defaults reset per step: "back up a few steps, then walk" walks forward second.
            steps[i][0].params.direction.has_value() == steps[i - 1][0].params.direction.has_value()) {
            ActionSpec& a = steps[i - 1][0];
            const ActionSpec& b = steps[i][0];
            auto fill = [](auto& x, const auto& y) {
                if (!x && y) x = y;
            };
            fill(a.params.side, b.params.side);
            fill(a.params.direction, b.params.direction);
            fill(a.params.angleDeg, b.params.angleDeg);
            fill(a.params.count, b.params.count);
            fill(a.params.speed, b.params.speed);
            fill(a.params.amplitude, b.params.amplitude);
            fill(a.params.height, b.params.height);
            fill(a.params.style, b.params.style);
            fill(a.params.durationS, b.params.durationS);
            fill(a.params.object, b.params.object);
            a.parts |= b.parts;
            for (const auto& w : b.words) a.words.push_back(w);
            c.notes.push_back("merged two consecutive " + a.action + " steps into one");
            steps.erase(steps.begin() + static_cast<long>(i));
        } else {
            ++i;
        }
    }
    foldTurningJumps(c, steps, c.notes);
    foldSimultaneousGaits(steps, c.notes);
    outAndBack(c, steps);
    repeatWhenAsked(c, steps);
    holdWhenAsked(c, steps);
    bothHandsWhenSaid(c, steps);
    plan.steps = steps;
    plan.understood = !steps.empty();

    bool empty = std::none_of(c.w.begin(), c.w.end(), [](const W& x) { return !x.brk; });
    if (!plan.understood) {
        // Nothing recognised: every content word is unused; suggest the closest actions.
        for (auto& x : c.w)
            if (!x.brk && (x.role == WordRole::Parameter || x.role == WordRole::Part || x.role == WordRole::Action)) {
                x.role = WordRole::Unused;
                x.detail = "no action to attach to";
            }
        plan.fallback = true;
        ActionSpec idle;
        idle.action = "idle";
        if (const ActionInfo* info = actionCatalog().find("idle")) idle.parts = actionCatalog().partsFor(*info, std::nullopt);
        plan.steps = {{idle}};
        if (empty) c.notes.push_back("empty prompt");
        else {
            plan.suggestions = suggest(c);
            c.notes.push_back("no known action recognised: using idle");
        }
    }
    std::set<std::string> seen;
    for (const auto& x : c.w) {
        if (x.brk) continue;
        if (x.role == WordRole::Unused && seen.insert(x.surface).second) plan.unused.push_back(x.surface);
        WordInfo wi;
        wi.word = x.surface;
        wi.lemma = x.key;
        wi.role = x.role;
        wi.detail = x.detail;
        wi.corrected = x.corrected;
        out.words.push_back(wi);
    }
    // Keep notes unique and in order.
    std::set<std::string> ns;
    for (auto& n : c.notes)
        if (ns.insert(n).second) plan.notes.push_back(n);
    return out;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] fallback and suggestions
// ---------------------------------------------------------------------------------------------

std::vector<std::string> suggest(Ctx& c) {
    std::vector<std::string> words;
    for (const auto& x : c.w)
        if (!x.brk && !x.number && x.role == WordRole::Unused && x.surface.size() >= 2) words.push_back(x.surface);
    if (words.empty())
        for (const auto& x : c.w)
            if (!x.brk && !x.number && x.surface.size() >= 3 && !c.V.fillers.count(x.key)) words.push_back(x.surface);
    std::vector<std::pair<double, std::string>> scored;
    if (!words.empty()) {
        // A repeated word cannot change a minimum.
        std::vector<std::string> uniq;
        for (const auto& w : words)
            if (std::find(uniq.begin(), uniq.end(), w) == uniq.end()) uniq.push_back(w);
        std::vector<uint64_t> masks;
        for (const auto& w : uniq) masks.push_back(charMask(w));
        for (const auto& [id, list] : c.V.actionWordList) {
            if (id == "idle") continue;
            double best = 1e9;
            for (const auto& a : list) {
                const uint64_t am = charMask(a);
                for (size_t wi = 0; wi < uniq.size(); ++wi) {
                    const std::string& w = uniq[wi];
                    // Only a distance whose ratio beats `best` matters: search up to the largest
                    // such d (editDistance stops early beyond it); the minimum is unchanged.
                    const int len = static_cast<int>(std::max(w.size(), a.size()));
                    const double den = static_cast<double>(len);
                    int lim = best * den < len ? static_cast<int>(std::ceil(best * den)) : len;
                    while (lim >= 0 && lim / den >= best) --lim;
                    if (lim < 0 || !maybeWithin(masks[wi], am, lim)) continue;
                    int d = editDistance(w, a, lim);
                    if (d <= lim) best = std::min(best, d / den);
                }
            }
            scored.push_back({best, id});
        }
        std::sort(scored.begin(), scored.end());
    } else {
        for (const char* id : {"walk", "wave", "sit_down"}) scored.push_back({0.0, id});
        c.notes.push_back("no content words: suggesting common actions");
    }
    std::vector<std::string> out;
    for (size_t i = 0; i < scored.size() && out.size() < 3; ++i) out.push_back(scored[i].second);
    return out;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] JSON and text output
// ---------------------------------------------------------------------------------------------

nlohmann::json paramsJson(const ActionParams& p) {
    nlohmann::json j = nlohmann::json::object();
    auto round3 = [](float v) { return std::round(v * 1000.0) / 1000.0; };
    if (p.side) j["side"] = sideName(*p.side);
    if (p.direction) j["direction"] = directionName(*p.direction);
    if (p.angleDeg) j["angle_deg"] = round3(*p.angleDeg);
    if (p.count) j["count"] = *p.count;
    if (p.speed) j["speed"] = round3(*p.speed);
    if (p.amplitude) j["amplitude"] = round3(*p.amplitude);
    if (p.height) j["height"] = heightName(*p.height);
    if (p.style) j["style"] = *p.style;
    if (p.durationS) j["duration_s"] = round3(*p.durationS);
    if (p.object) j["object"] = *p.object;
    return j;
}

std::string partList(PartSet s) {
    std::string out;
    for (int i = 0; i < kNumParts; ++i)
        if (s & (1u << i)) out += (out.empty() ? "" : ",") + std::string(partName(static_cast<Part>(i)));
    return out;
}

nlohmann::json planJson(const ActionPlan& plan) {
    nlohmann::json j;
    // Invalid UTF-8 in the input must not make the JSON writer throw: keep printable ASCII.
    std::string in;
    for (char ch : plan.input) {
        unsigned char u = static_cast<unsigned char>(ch);
        if (u >= 0x20 && u < 0x7F) in += ch;
        else if (u == '\t' || u == '\n') in += ' ';
    }
    j["input"] = in;
    j["understood"] = plan.understood;
    j["fallback"] = plan.fallback;
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& step : plan.steps) {
        nlohmann::json s = nlohmann::json::array();
        for (const auto& a : step) {
            nlohmann::json aj;
            aj["action"] = a.action;
            nlohmann::json parts = nlohmann::json::array();
            for (int i = 0; i < kNumParts; ++i)
                if (a.parts & (1u << i)) parts.push_back(partName(static_cast<Part>(i)));
            aj["parts"] = parts;
            aj["params"] = paramsJson(a.params);
            aj["words"] = a.words;
            s.push_back(aj);
        }
        steps.push_back(s);
    }
    j["steps"] = steps;
    j["unused"] = plan.unused;
    j["suggestions"] = plan.suggestions;
    j["notes"] = plan.notes;
    return j;
}

}  // namespace

const char* roleName(WordRole r) {
    switch (r) {
        case WordRole::Action: return "action";
        case WordRole::Part: return "part";
        case WordRole::Parameter: return "parameter";
        case WordRole::Connective: return "connective";
        case WordRole::Filler: return "filler";
        case WordRole::Unused: return "unused";
    }
    return "?";
}

PromptAnalysis analyzePrompt(std::string_view text) {
    try {
        return analyze(text);
    } catch (const std::exception& e) {
        // No exception escapes core: report and fall back.
        PromptAnalysis a;
        a.plan.input = std::string(text);
        a.plan.fallback = true;
        ActionSpec idle;
        idle.action = "idle";
        idle.parts = kAllParts;
        a.plan.steps = {{idle}};
        a.plan.notes.push_back(std::string("parser error: ") + e.what());
        return a;
    }
}

std::string analysisToJson(const PromptAnalysis& a) {
    nlohmann::json j = planJson(a.plan);
    nlohmann::json words = nlohmann::json::array();
    for (const auto& w : a.words) {
        nlohmann::json x;
        x["word"] = w.word;
        x["lemma"] = w.lemma;
        x["role"] = roleName(w.role);
        x["detail"] = w.detail;
        if (!w.corrected.empty()) x["corrected"] = w.corrected;
        words.push_back(x);
    }
    j["words"] = words;
    return dumpJson(j);
}

std::string formatAnalysis(const PromptAnalysis& a) {
    std::vector<WordRow> rows;
    for (const auto& w : a.words) rows.push_back({w.word, roleName(w.role), w.detail, w.corrected});
    std::string out = formatWordRows(rows);
    const ActionPlan& p = a.plan;
    out += std::string(p.understood ? "plan:" : "not understood, fallback plan:") + "\n";
    for (size_t i = 0; i < p.steps.size(); ++i) {
        out += "  step " + std::to_string(i + 1) + ":";
        for (size_t k = 0; k < p.steps[i].size(); ++k) {
            const ActionSpec& s = p.steps[i][k];
            out += (k ? "  +  " : " ") + s.action;
            std::string params;
            const nlohmann::json pj = paramsJson(s.params);
            for (auto it = pj.begin(); it != pj.end(); ++it)
                params += (params.empty() ? "" : ", ") + it.key() + "=" + (it->is_string() ? it->get<std::string>() : it->dump());
            if (!params.empty()) out += " (" + params + ")";
            out += " [" + partList(s.parts) + "]";
        }
        out += "\n";
    }
    auto list = [&](const char* title, const std::vector<std::string>& v) {
        if (v.empty()) return;
        out += std::string(title) + ":";
        for (const auto& s : v) out += " " + s + (&s == &v.back() ? "" : ",");
        out += "\n";
    };
    list("unused", p.unused);
    list("suggestions", p.suggestions);
    for (const auto& n : p.notes) out += "note: " + n + "\n";
    return out;
}

}  // namespace text

ActionPlan parsePrompt(std::string_view text) { return text::analyzePrompt(text).plan; }

std::string planToJson(const ActionPlan& plan) { return text::dumpJson(text::planJson(plan)); }

}  // namespace mar
