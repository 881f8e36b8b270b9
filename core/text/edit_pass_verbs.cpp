// Verb-driven operators (bend, lean, raise, turn, look ...) and target heights.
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

void Analyzer::verbOps(std::string& vclass, int vpos, bool cueOps, int negPos, const std::string& scope, int scopePos) {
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

void Analyzer::headPosture(bool cueOps, int negPos) {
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

void Analyzer::targetHeight(EditOperator& o) {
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

}  // namespace mar::text::edit
