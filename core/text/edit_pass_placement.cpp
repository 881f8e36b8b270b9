// Placement: parts moved to / kept at a body landmark.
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

bool Analyzer::placement(size_t from) {
    if (parts.empty()) return false;
    for (const auto& [tp, name] : targets) {
        if (tp <= static_cast<int>(from)) continue;
        PartSet movers = 0;
        for (const auto& h : parts)
            if (h.tok < tp) movers |= h.parts;
        if (!movers) continue;
        EditOperator& o = emit(EditOp::Posture, "place:" + name, static_cast<size_t>(tp));
        o.parts = movers;
        o.magnitude.factor = 1.0f;
        return true;
    }
    static const std::set<std::string> preps = {"on", "to", "at", "near", "next", "by", "beside", "over", "behind", "above", "below", "in", "close", "towards", "toward", "against", "under", "touching", "touch", "around"};
    for (size_t q = from; q < idx.size(); ++q) {
        // "keep arms in front", "keep hands to the side": the merged phrase is the place.
        static const std::map<std::string, std::string> places = {{"front_of", "front"}, {"sideways", "side"}, {"behind", "back"}, {"from_behind", "back"}, {"overhead", "overhead"}};
        if (auto pl = places.find(key(q)); pl != places.end() && q > from) {
            PartSet movers = 0;
            for (const auto& h : parts)
                if (h.tok < static_cast<int>(q)) movers |= h.parts;
            if (!movers) return false;
            EditOperator& o = emit(EditOp::Posture, "place:" + pl->second, q);
            o.parts = movers;
            o.magnitude.factor = 1.0f;
            return true;
        }
        if (q + 1 >= idx.size()) break;
        if (!preps.count(key(q)) && !preps.count(at(q).lemma)) continue;
        for (size_t r = q + 1; r < idx.size() && r <= q + 4; ++r) {
            std::string cls = partClass(r);
            std::string target;
            if (!cls.empty()) {
                // The first part named is what moves; a later one is the target.
                bool isMover = !parts.empty() && parts.front().tok == static_cast<int>(r);
                if (isMover) break;
                target = at(r).lemma;
                if (r > 0 && (is(r - 1, {"left"}) || is(r - 1, {"right"}))) target = key(r - 1) + "_" + target;
            } else if (is(r, {"side", "sides", "front", "front_of", "back", "behind", "sideways"})) {
                target = key(r) == "front_of" ? "front" : key(r) == "sides" ? "side" : key(r);
            } else if (auto th = V.heights.find(at(r).lemma); th != V.heights.end()) {
                target = at(r).lemma;
            }
            if (target.empty()) {
                if (gapWords().count(key(r)) || is(r, {"of", "the", "to", "left", "right", "both", "opposite", "other"})) continue;
                break;
            }
            PartSet movers = 0;
            for (const auto& h : parts)
                if (h.tok < static_cast<int>(r)) movers |= h.parts;
            if (!movers) return false;
            EditOperator& o = emit(EditOp::Posture, "place:" + target, q);
            o.parts = movers;
            o.magnitude.factor = 1.0f;
            o.words.push_back(at(r).surface);
            mark(r, "operator", "place target");
            return true;
        }
    }
    return false;
}

}  // namespace mar::text::edit
