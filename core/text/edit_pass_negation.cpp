// Keep X still / straight, and negations ("don't", "without").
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

void Analyzer::keepOps(int negPos) {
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

void Analyzer::negationOps(size_t neg, bool limiter, size_t before, const std::string& vclass) {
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

}  // namespace mar::text::edit
