// Generic more/less/wider cues: resolved by the verb near them.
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

void Analyzer::resolveGeneric(size_t p, const std::string& d, bool dec, const std::string& vclass, int vpos, bool strideNoun, bool speedNoun, const std::string& scope, int scopePos) {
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

}  // namespace mar::text::edit
