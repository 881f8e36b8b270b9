// The action catalog (assets/actions/catalog.json): every action id the library can
// generate, with its body parts, default duration and BABEL category. The parser maps words
// onto these ids; the synthesiser implements each one.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/plan/action_plan.h"
#include "core/util/result.h"

namespace mar {

struct ActionInfo {
    std::string id;
    PartSet parts = 0;               // parts besides the arms for side-dependent actions
    // Parts the action drives only when nothing else claims them (a punch steps into its
    // stance alone, but over a walk the walk keeps its legs): not counted as its parts in
    // composition (SINC ownership), filled in by the generator when the action is on its own.
    PartSet optionalParts = 0;
    bool sideParts = false;          // the arm(s) named by the side are added to `parts`
    Side defaultSide = Side::Right;
    float duration = 2.0f;           // natural default duration, seconds
    std::string category;
    std::string description;
    // Strikes (kick, punch, throw) turn joints faster than the general joint-rate
    // bound allows: their own speed bound, degrees per frame at 30 fps; 0 = the general one.
    // Measured on real strikes (../shared/data/bvh): a kick's knee 39.2, a jab's elbow 51.6.
    float jointRateDeg = 0.0f;
};

class ActionCatalog {
public:
    static Result<ActionCatalog> fromJson(const std::string& text);
    const std::vector<ActionInfo>& actions() const { return actions_; }
    const ActionInfo* find(const std::string& id) const;
    // Parts the action drives given the side the prompt asked for (or its default side).
    PartSet partsFor(const ActionInfo& a, std::optional<Side> side) const;

private:
    std::vector<ActionInfo> actions_;
};

// The embedded catalog, parsed once (it is part of the binary; a broken one is a build bug).
const ActionCatalog& actionCatalog();

}  // namespace mar
