#include "core/plan/catalog.h"

#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "core/util/embedded_assets.h"

namespace mar {

const char* sideName(Side s) {
    switch (s) {
        case Side::Left: return "left";
        case Side::Right: return "right";
        case Side::Both: return "both";
    }
    return "?";
}

const char* directionName(Direction d) {
    switch (d) {
        case Direction::Forward: return "forward";
        case Direction::Backward: return "backward";
        case Direction::Left: return "left";
        case Direction::Right: return "right";
        case Direction::Up: return "up";
        case Direction::Down: return "down";
        case Direction::Clockwise: return "clockwise";
        case Direction::CounterClockwise: return "counterclockwise";
        case Direction::Around: return "around";
        case Direction::In: return "in";
        case Direction::Out: return "out";
    }
    return "?";
}

const char* heightName(TargetHeight h) {
    switch (h) {
        case TargetHeight::Floor: return "floor";
        case TargetHeight::Knee: return "knee";
        case TargetHeight::Waist: return "waist";
        case TargetHeight::Chest: return "chest";
        case TargetHeight::Shoulder: return "shoulder";
        case TargetHeight::Head: return "head";
        case TargetHeight::Overhead: return "overhead";
    }
    return "?";
}

Result<ActionCatalog> ActionCatalog::fromJson(const std::string& text) {
    using R = Result<ActionCatalog>;
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("actions") || !j["actions"].is_array())
        return R::error("action catalog is not a JSON object with an 'actions' array");
    ActionCatalog c;
    for (const auto& a : j["actions"]) {
        if (!a.is_object() || !a.contains("id") || !a["id"].is_string()) return R::error("action catalog entry without an id");
        ActionInfo info;
        info.id = a["id"].get<std::string>();
        if (a.contains("parts") && a["parts"].is_array())
            for (const auto& p : a["parts"]) {
                auto part = p.is_string() ? partFromName(p.get<std::string>()) : std::nullopt;
                if (!part) return R::error("action '" + info.id + "' names an unknown part");
                info.parts |= partBit(*part);
            }
        if (a.contains("optional_parts") && a["optional_parts"].is_array())
            for (const auto& p : a["optional_parts"]) {
                auto part = p.is_string() ? partFromName(p.get<std::string>()) : std::nullopt;
                if (!part) return R::error("action '" + info.id + "' names an unknown optional part");
                info.optionalParts |= partBit(*part);
            }
        info.optionalParts &= ~info.parts;
        info.sideParts = a.value("side_parts", false);
        std::string side = a.value("default_side", std::string("right"));
        info.defaultSide = side == "left" ? Side::Left : side == "both" ? Side::Both : Side::Right;
        info.duration = a.value("duration", 2.0f);
        if (!(info.duration > 0.0f && info.duration < 600.0f)) return R::error("action '" + info.id + "' has a bad duration");
        info.category = a.value("category", std::string());
        info.description = a.value("description", std::string());
        info.jointRateDeg = a.value("joint_rate_deg", 0.0f);
        if (!(info.jointRateDeg >= 0.0f && info.jointRateDeg <= 90.0f)) return R::error("action '" + info.id + "' has a bad joint_rate_deg");
        if (c.find(info.id)) return R::error("action '" + info.id + "' is listed twice");
        c.actions_.push_back(std::move(info));
    }
    if (c.actions_.empty()) return R::error("action catalog is empty");
    return c;
}

const ActionInfo* ActionCatalog::find(const std::string& id) const {
    for (const auto& a : actions_)
        if (a.id == id) return &a;
    return nullptr;
}

PartSet ActionCatalog::partsFor(const ActionInfo& a, std::optional<Side> side) const {
    PartSet p = a.parts;
    if (a.sideParts) {
        Side s = side.value_or(a.defaultSide);
        if (s != Side::Right) p |= partBit(Part::LeftArm);
        if (s != Side::Left) p |= partBit(Part::RightArm);
    }
    return p;
}

const ActionCatalog& actionCatalog() {
    static const ActionCatalog c = [] {
        const char* text = embeddedAsset("actions/catalog.json");
        auto r = ActionCatalog::fromJson(text ? text : "");
        if (!r) {
            std::fprintf(stderr, "marionette: built-in action catalog is broken: %s\n", r.message().c_str());
            std::abort();  // programmer error: the asset is compiled in
        }
        return std::move(r).value();
    }();
    return c;
}

}  // namespace mar
