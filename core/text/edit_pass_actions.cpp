// Actions added to the clip ("while waving", "X instead").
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

void Analyzer::addActions(size_t before, int negPos, int scopePos) {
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

}  // namespace mar::text::edit
