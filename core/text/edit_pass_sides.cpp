// Sides and directions: other/opposite, use the left hand, contrasts with "instead of".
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

void Analyzer::sidesAndDirections(const std::string& vclass, int negPos) {
    bool turn = vclass == "turn";
    bool travel = vclass == "travel";
    // other / opposite (+ part, side, direction)
    for (size_t p = 0; p < idx.size(); ++p) {
        T& x = at(p);
        if (x.used && x.role != "part") {
            if (x.key != "other_way" && x.key != "other_side") continue;
        }
        if (x.key == "other_way") {
            // "reverse the direction", "the opposite direction": the way it goes, not a mirror.
            const bool direction = x.surface.find("direction") != std::string::npos || x.surface.find("revers") != std::string::npos;
            if (turn) emit(EditOp::Direction, "turn_other_way", p, false);
            else if (travel || direction) emit(EditOp::Direction, "reverse", p, false);
            else emit(EditOp::Mirror, "", p, false);
            ops.back().magnitude.factor = 1.0f;
            markVerb(vclass);
            continue;
        }
        if (x.key == "other_side" && turn) {
            emit(EditOp::Direction, "turn_other_way", p, false);
            ops.back().magnitude.factor = 1.0f;
            markVerb("turn");
            continue;
        }
        if (x.key == "other_side") {
            EditOperator& o = emit(EditOp::SideSwap, "swap", p);
            o.magnitude.factor = 1.0f;
            continue;
        }
        if (E.other.count(x.key) && x.role != "operator" && !(x.key == "reverse" && !parts.empty() && false)) {
            // "the other hand", "opposite leg", "the other direction"
            for (size_t q = p + 1; q < idx.size() && q <= p + 3; ++q) {
                std::string cls = partClass(q);
                if (!cls.empty()) {
                    EditOperator& o = emit(EditOp::SideSwap, "swap", p, false);
                    o.parts = classParts(cls, std::nullopt);
                    o.magnitude.factor = 1.0f;
                    o.words.push_back(at(q).surface);
                    break;
                }
                if (is(q, {"direction", "way"})) {
                    emit(turn ? EditOp::Direction : travel ? EditOp::Direction : EditOp::Mirror, turn ? "turn_other_way" : travel ? "reverse" : "", p, false);
                    ops.back().magnitude.factor = 1.0f;
                    mark(q, "operator", "direction");
                    break;
                }
                if (is(q, {"side", "sides", "one"})) {
                    EditOperator& o = emit(EditOp::SideSwap, "swap", p);
                    o.magnitude.factor = 1.0f;
                    break;
                }
            }
        }
    }
    // switch / swap / change / mirror + sides / hands / legs / direction
    for (size_t p = 0; p < idx.size(); ++p) {
        if (at(p).used && at(p).role == "operator") continue;
        std::string vc = verbClassOf(p);
        if (vc != "switch" && vc != "mirror") continue;
        if (key(p) == "change" && anyKey({"position", "pose", "posture", "speed", "pace"})) continue;
        if (vc == "mirror") {
            emit(EditOp::Mirror, "", p, false);
            ops.back().magnitude.factor = 1.0f;
            continue;
        }
        for (size_t q = p + 1; q < idx.size() && q <= p + 4; ++q) {
            if (is(q, {"side", "sides", "hand", "hands", "arm", "arms", "leg", "legs", "foot", "feet", "left", "right", "leading"}) || !partClass(q).empty()) {
                EditOperator& o = emit(EditOp::SideSwap, "swap", p, false);
                std::string cls = partClass(q);
                o.parts = cls.empty() ? 0 : classParts(cls, std::nullopt);
                o.magnitude.factor = 1.0f;
                o.words.push_back(at(q).surface);
                if (at(q).role == "unused") mark(q, "operator", "side swap");
                break;
            }
            if (is(q, {"direction", "directions", "way"})) {
                emit(EditOp::Direction, turn ? "turn_other_way" : "reverse", p, false);
                ops.back().magnitude.factor = 1.0f;
                mark(q, "operator", "direction");
                break;
            }
        }
    }
    // Contrast of sides/directions with the replaced words: "turn right instead of left".
    if (!replacedToks.empty()) contrast(vclass);
    // "backwards instead", "walk backwards".
    for (size_t p : directionCues) {
        if (at(p).used) continue;
        std::string d = E.cues.at(key(p)).second;
        if (replace || d == "reverse") emit(EditOp::Direction, "reverse", p, false);
        else if (travel || vclass.empty() || vclass == "move") emit(EditOp::Direction, d, p, false);
        else continue;
        ops.back().magnitude.factor = 1.0f;
    }
    // A bare direction ("to the right", "go right instead") on a clip that goes some way: that
    // way (the operator turns or mirrors the clip when it goes the other way, or says it already does).
    if (ops.size() == before && parts.empty() && negPos < 0 && (vclass.empty() || travel || turn || vclass == "move")) {
        for (size_t p = 0; p < idx.size(); ++p) {
            auto d = at(p).used ? std::nullopt : directionAt(p);
            if (!d || (*d != "left" && *d != "right" && *d != "forward" && *d != "backward")) continue;
            emit(EditOp::Direction, *d, p, false);
            ops.back().magnitude.factor = 1.0f;
            markVerb(vclass);
            break;
        }
    }
    // "use the right arm", "do it with the left leg": the side to use.
    bool otherOps = std::any_of(ops.begin() + static_cast<long>(opsBefore), ops.end(), [](const EditOperator& o) { return o.op != EditOp::SideSwap; });
    if (!otherOps || anyKey({"use", "using"})) {
        for (size_t p = 0; p < idx.size(); ++p) {
            if (verbClassOf(p) != "use" || (negPos >= 0 && static_cast<int>(p) > negPos)) continue;
            for (const auto& h : parts) {
                if (h.tok <= static_cast<int>(p) || !h.sideGiven || h.tok > static_cast<int>(p) + 4) continue;
                bool left = (h.parts & (partBit(Part::LeftArm) | partBit(Part::LeftLeg))) != 0;
                bool already = std::any_of(ops.begin() + static_cast<long>(opsBefore), ops.end(), [](const EditOperator& o) { return o.op == EditOp::SideSwap; });
                if (already) break;
                EditOperator& o = emit(EditOp::SideSwap, left ? "to_left" : "to_right", p, false);
                o.parts = classParts(h.cls, std::nullopt);
                o.magnitude.factor = 1.0f;
                o.words.push_back(at(static_cast<size_t>(h.tok)).surface);
                break;
            }
        }
    }
}

void Analyzer::contrast(const std::string& vclass) {
    std::optional<std::string> mine, theirs;
    size_t minePos = 0;
    for (size_t p = 0; p < idx.size(); ++p)
        if (auto d = directionAt(p); d && !mine) {
            mine = d;
            minePos = p;
        }
    for (int g : replacedToks) {
        const T& y = c.t[static_cast<size_t>(g)];
        std::string d;
        if (auto dd = E.directions.find(y.key); dd != E.directions.end()) d = dd->second;
        else if (auto s = E.sideWords.find(y.key); s != E.sideWords.end()) d = s->second;
        if (!d.empty()) {
            theirs = d;
            break;
        }
    }
    if (!mine || !theirs || *mine == *theirs) return;
    auto opp = [](const std::string& a, const std::string& b) {
        static const std::set<std::pair<std::string, std::string>> s = {{"left", "right"}, {"forward", "backward"}, {"up", "down"}, {"clockwise", "counterclockwise"}};
        return s.count({a, b}) || s.count({b, a});
    };
    if (!opp(*mine, *theirs)) return;
    for (int g : replacedToks) {
        T& y = c.t[static_cast<size_t>(g)];
        if (E.directions.count(y.key) || E.sideWords.count(y.key)) {
            y.role = "direction";
            y.detail = "replaced";
            y.used = true;
        }
    }
    bool lr = *mine == "left" || *mine == "right";
    if (vclass == "turn" || *mine == "clockwise" || *mine == "counterclockwise") {
        emit(EditOp::Direction, "turn_other_way", minePos, false);
        markVerb("turn");
    } else if (lr && !parts.empty()) {
        EditOperator& o = emit(EditOp::SideSwap, "to_" + *mine, minePos, false);
        o.parts = 0;
        for (const auto& h : parts) o.parts |= classParts(h.cls, std::nullopt);
    } else if (lr) {
        emit(vclass == "travel" || vclass.empty() || vclass == "move" ? EditOp::Mirror : EditOp::SideSwap, vclass == "travel" || vclass.empty() || vclass == "move" ? "" : "to_" + *mine, minePos, false);
    } else if (*mine == "up" || *mine == "down") {
        emit(EditOp::Height, *mine == "up" ? "higher" : "lower", minePos);
    } else {
        emit(EditOp::Direction, "reverse", minePos, false);
    }
    ops.back().magnitude.factor = ops.back().op == EditOp::Height ? ops.back().magnitude.factor : 1.0f;
    replaceHandled = true;
}

}  // namespace mar::text::edit
