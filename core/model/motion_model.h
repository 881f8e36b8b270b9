// MotionModel: the seam between "what is asked" (an ActionSpec from the plan layer) and "how a body
// does it". The procedural action library (core/synth) and the motion-capture database (core/mocap)
// are implementations; the planner, the timeline composer and the edit operators only see this
// interface, and a model's id() is part of every cache key, so two models never share a result.
//
// Contract of generate(): one plan step's action, as a 30 fps Motion that continues from
// `start` (world pose; none = neutral stance at the origin facing +Z): it begins where the body is,
// facing where it faces, holds the start pose on parts it does not drive, blends the driven parts
// in over `blendIn`, and fills foot contacts. Same request -> the same motion (seeded).
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/motion/motion.h"
#include "core/plan/action_plan.h"
#include "core/util/result.h"

namespace mar::model {

struct StepRequest {
    ActionSpec spec;                       // the action and its parameters (plan layer)
    std::optional<float> duration;         // seconds; none: the model's natural duration
    uint32_t seed = 1;
    std::optional<Pose> start;             // the previous motion's last pose (world)
    std::vector<Pose> past;                // up to the last 5 frames before `start` (velocity hints)
    float blendIn = 0.25f;                 // seconds over which driven parts leave the start pose
    std::string text;                      // the step's raw words, for models that read text
};

struct StepMotion {
    Motion motion;                         // 30 fps, contacts filled
    PartSet parts = 0;                     // parts the action drives
    std::vector<std::string> notes;        // e.g. "started sitting: stood up first"
    std::string model;                     // id of the model that made it (a router names the one it chose)
};

class MotionModel {
public:
    virtual ~MotionModel() = default;
    // Stable identifier: selects the model by name and keys caches ("procedural", "mocap", ...).
    // A model whose output depends on data (a motion library) includes the data's hash.
    virtual std::string id() const = 0;
    virtual std::string description() const = 0;
    // Whether the model can produce this action (the planner asks before routing a step).
    virtual bool covers(const ActionSpec& spec) const = 0;
    // Natural duration of the action with its parameters (count, speed, explicit duration), seconds.
    virtual float naturalDuration(const ActionSpec& spec) const = 0;
    // Identity for caches: id() plus whatever the output depends on (a router: its models' keys).
    virtual std::string cacheKey() const { return id(); }
    // The model that would make this step (itself, or the one a router picks).
    virtual std::string chooses(const ActionSpec& spec) const { (void)spec; return id(); }
    virtual Result<StepMotion> generate(const StepRequest& req) const = 0;
};

using ModelPtr = std::shared_ptr<const MotionModel>;

// Models selectable by name. The first one added is the default.
class ModelSet {
public:
    void add(ModelPtr m);
    // The model named `name` ("" = the default); nullptr when unknown.
    const MotionModel* find(const std::string& name) const;
    ModelPtr get(const std::string& name) const;
    std::vector<std::string> names() const;
    const MotionModel* defaultModel() const { return models_.empty() ? nullptr : models_.front().get(); }
    bool empty() const { return models_.empty(); }
    // Makes `name` the default; false (and no change) when no model has that name.
    bool setDefault(const std::string& name);
    // "a, b, c": for messages naming the choices.
    std::string namesText() const;

private:
    std::vector<ModelPtr> models_;
};

// A router: each step goes to the first model in `order` that covers its action ("auto").
class FirstCovering final : public MotionModel {
public:
    FirstCovering(std::string id, std::vector<ModelPtr> order);
    std::string id() const override { return id_; }
    std::string description() const override;
    std::string cacheKey() const override;
    bool covers(const ActionSpec& spec) const override;
    float naturalDuration(const ActionSpec& spec) const override;
    std::string chooses(const ActionSpec& spec) const override;
    Result<StepMotion> generate(const StepRequest& req) const override;

private:
    const MotionModel* pick(const ActionSpec& spec) const;
    std::string id_;
    std::vector<ModelPtr> order_;
};

}  // namespace mar::model
