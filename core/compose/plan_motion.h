// Turning a parsed ActionPlan into one motion: each step's simultaneous actions are generated
// by the motion model (PlanOptions::model) from the same start pose and stitched by SINC; steps follow each other by TEACH.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/compose/sinc.h"
#include "core/model/motion_model.h"
#include "core/plan/action_plan.h"

namespace mar::compose {

struct PlanOptions {
    uint32_t seed = 1;
    std::optional<float> totalDuration;   // stretch/split the plan to this length (seconds)
    int transitionFrames = 8;
    std::optional<Pose> start;            // continue from this pose
    const model::MotionModel* model = nullptr;  // who makes each step; none: models::defaultModel()
};

struct PlanMotion {
    Motion motion;
    struct StepInfo {
        int firstFrame = 0, numFrames = 0;
        std::vector<std::string> actions;
        std::vector<std::string> models;  // per action: the model that made it
        PartSet parts = 0;
        float transitionBefore = 0, transitionAfter = 0;   // TEACH distances at the step's start
    };
    std::vector<StepInfo> steps;
    std::vector<Conflict> conflicts;
    std::vector<std::string> notes;
};

Result<PlanMotion> motionFromPlan(const ActionPlan& plan, const PlanOptions& opt = {});

}  // namespace mar::compose
