// The clause pass order (Analyzer::run) and the facts the passes share (verb, negation).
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

// One clause, pass by pass; each pass claims the words it uses (mark), so the order matters.
void Analyzer::run(bool elliptic) {
    magUsed.assign(idx.size(), false);
    findParts();
    // Pronoun objects take the previous clause's parts ("lower them faster").
    bool hasVerb = inheritParts(elliptic);
    // Verb class and the action a modifier scopes to.
    findVerb(elliptic, hasVerb);
    findNegation();
    repetitionsPass();
    windowsPass();
    speedPhrasesPass();
    cuesPass();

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
    holdsPass();

    // An action that no operator used: added ("and wave at the end", "add a jump").
    addActions(before, negPos, scopePos);

    // A generic verb in a clause that changed something is the clip's own movement.
    if (ops.size() > before)
        for (size_t p = 0; p < idx.size(); ++p)
            if (!at(p).used && (wordVerbClass(p) == "move" || wordVerbClass(p) == "travel" || wordVerbClass(p) == "keep"))
                mark(p, "action", "the clip's movement");
    // Identical operators from repeated words ("apart at shoulder width") are one.
    dedupeOps();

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

// Parts of the previous clause for pronouns ("lower them"); true when the clause has a verb.
bool Analyzer::inheritParts(bool elliptic) {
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
    return hasVerb;
}

// The clause's verb class and the action a modifier scopes to (an elliptic clause inherits them).
void Analyzer::findVerb(bool elliptic, bool hasVerb) {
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
}

// Negation, limiters ("not so much"), stride and speed nouns.
void Analyzer::findNegation() {
    before = ops.size();
    for (size_t p = 0; p < idx.size(); ++p)
        if (E.negations.count(key(p))) {
            negPos = static_cast<int>(p);
            mark(p, "negation", "");
            break;
        }
    if (negPos >= 0)
        for (size_t p = static_cast<size_t>(negPos) + 1; p < idx.size(); ++p)
            if (E.limiters.count(key(p)) && !(key(p) == "as" && valid(static_cast<long>(p) + 1) && key(p + 1) == "if")) {
                limiter = true;
                mark(p, "magnitude", "limits (less)");
            }

    for (size_t p = 0; p < idx.size(); ++p) {
        if (E.strideNouns.count(key(p)) || E.strideNouns.count(at(p).lemma) || key(p) == "stride") strideNoun = true;
        if (E.speedNouns.count(key(p))) speedNoun = true;
    }
    turnVerb = vclass == "turn";
}

}  // namespace mar::text::edit
