// Cue words: speed, height, amplitude, style, timing, generic more/less; and operator de-duplication.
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

// Cues: speed, height, amplitude, style, timing, generic more/less.
void Analyzer::cuesPass() {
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
}

// Identical operators from repeated words ("apart at shoulder width") are one.
void Analyzer::dedupeOps() {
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
}

}  // namespace mar::text::edit
