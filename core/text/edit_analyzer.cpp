// Clause analysis helpers: words, verbs, directions, operators (emit), scopes.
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
#include "core/text/edit_distance.h"
#include "core/text/edit_internal.h"
#include "core/text/numbers.h"
#include "core/text/tokenizer.h"

namespace mar::text::edit {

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

std::string Analyzer::partClass(size_t p) {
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

void Analyzer::findParts() {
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

Magnitude Analyzer::magnitudeFor(size_t p, bool decreasingDetail) {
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

EditOperator& Analyzer::emit(EditOp op, const std::string& detail, size_t cuePos, bool withParts) {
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

std::string Analyzer::verbClassOf(size_t p) {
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

std::optional<std::string> Analyzer::directionAt(size_t p) {
    const T& x = at(p);
    if (auto d = E.directions.find(x.key); d != E.directions.end()) {
        if (d->second == "backward" && x.key == "back" && partClass(p) == "spine") return std::nullopt;
        return d->second;
    }
    if (auto s = E.sideWords.find(x.key); s != E.sideWords.end()) return s->second;
    return std::nullopt;
}

ActionSpec Analyzer::specFor(size_t p) {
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

std::pair<std::string, int> Analyzer::verbNear(size_t p) {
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

void Analyzer::setWindow(const std::string& kind, const std::string& words) {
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

void Analyzer::styleLess(EditOperator& o, size_t p) {
    if (lessBefore.count(p) || (p > 0 && key(p - 1) == "less")) {
        o.magnitude.factor = 1.0f / o.magnitude.factor;
        if (p > 0 && key(p - 1) == "less") {
            o.words.insert(o.words.begin(), at(p - 1).surface);
            mark(p - 1, "magnitude", "inverts the next word");
        }
    }
}

void Analyzer::scoped(EditOperator& o, const std::string& scope, int scopePos, const std::string& ownClass) {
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

std::string Analyzer::leanDetail() {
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

void Analyzer::markVerb(const std::string& vclass) {
    if (vclass.empty()) return;
    for (size_t q = 0; q < idx.size(); ++q)
        if (verbClassOf(q) == vclass && !at(q).used) {
            mark(q, "action", (at(q).action.empty() ? at(q).key : at(q).action) + " (the clip's movement)");
            ops.back().words.push_back(at(q).surface);
            return;
        }
}

}  // namespace mar::text::edit
