// The procedural action library (DESIGN §5) behind the MotionModel interface.
#pragma once
#include "core/model/motion_model.h"

namespace mar::synth {

class ProceduralModel final : public model::MotionModel {
public:
    std::string id() const override { return "procedural"; }
    std::string description() const override;
    bool covers(const ActionSpec& spec) const override;
    float naturalDuration(const ActionSpec& spec) const override;
    Result<model::StepMotion> generate(const model::StepRequest& req) const override;
};

}  // namespace mar::synth
