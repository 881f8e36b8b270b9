// Repetitions ("one more time", "only twice", "three times"): first, they claim numbers and "more".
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

// Repetitions first: they claim numbers, "more" and "times".
void Analyzer::repetitionsPass() {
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
        // "one jump less", "two squats fewer": a count of the action removed.
        if (x.number && valid(static_cast<long>(p) + 2) && (key(p + 2) == "less" || key(p + 2) == "fewer") && !at(p + 1).used) {
            EditOperator o;
            o.op = EditOp::Repetitions;
            o.detail = RepetitionKind::Remove;
            o.magnitude.count = static_cast<int>(std::clamp(std::round(x.value), 1.0, 100.0));
            o.words = {x.surface, at(p + 1).surface, at(p + 2).surface};
            mark(p, "magnitude", "count");
            mark(p + 1, "operator", "repetitions unit");
            mark(p + 2, "operator", "repetitions remove");
            ops.push_back(o);
            continue;
        }
        // "only two of them", "just one squat", "only 3": the count the clip keeps.
        if (x.number && p > 0 && is(p - 1, {"only", "just"}) &&
            !(valid(static_cast<long>(p) + 1) && (key(p + 1) == "more" || key(p + 1) == "less" || key(p + 1) == "fewer" || key(p + 1) == "as" ||
                                                 E.repeatUnits.count(key(p + 1)) || at(p + 1).lemma == "time" || at(p + 1).lemma == "degree" ||
                                                 at(p + 1).lemma == "step" || at(p + 1).lemma == "meter" || at(p + 1).lemma == "cm"))) {
            EditOperator o;
            o.op = EditOp::Repetitions;
            o.detail = RepetitionKind::Set;
            o.magnitude.count = static_cast<int>(std::clamp(std::round(x.value), 1.0, 100.0));
            o.words = {at(p - 1).surface, x.surface};
            mark(p - 1, "operator", "repetitions set");
            mark(p, "magnitude", "count");
            for (size_t q = p + 1; valid(static_cast<long>(q)) && q <= p + 2; ++q)
                if (is(q, {"of", "them"}) || (!at(q).used && q == p + 1 && !at(q).number)) {
                    if (is(q, {"of"}) && !(valid(static_cast<long>(q) + 1) && is(q + 1, {"them", "those", "these"}))) break;
                    mark(q, "operator", "repetitions unit");
                    o.words.push_back(at(q).surface);
                }
            ops.push_back(o);
            continue;
        }
        // "add another", "another one", "do another squat": one more repetition.
        if (x.key == "another" && !(valid(static_cast<long>(p) + 1) && is(p + 1, {"way", "direction", "side", "hand", "arm", "leg", "foot"}))) {
            EditOperator& o = emit(EditOp::Repetitions, "add", p, false);
            o.magnitude.count = 1;
            o.magnitude.factor = 1.0f;
            if (valid(static_cast<long>(p) + 1) && !at(p + 1).used && !at(p + 1).number) mark(p + 1, "operator", "repetitions unit");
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
}

}  // namespace mar::text::edit
