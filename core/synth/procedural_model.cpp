#include "core/synth/procedural_model.h"

#include "core/synth/synth.h"

namespace mar::synth {

std::string ProceduralModel::description() const {
    return "procedural action library: gait cycles, key poses with floor anchors, minimum-jerk gestures, IK";
}

bool ProceduralModel::covers(const ActionSpec& spec) const { return findGenerator(spec.action) != nullptr; }

float ProceduralModel::naturalDuration(const ActionSpec& spec) const { return defaultDuration(spec); }

Result<model::StepMotion> ProceduralModel::generate(const model::StepRequest& req) const {
    SynthRequest s;
    s.spec = req.spec;
    s.duration = req.duration;
    s.seed = req.seed;
    s.start = req.start;
    s.past = req.past;
    s.blendIn = req.blendIn;
    auto r = synthesize(s);
    if (!r) return r.status();
    model::StepMotion out;
    out.motion = std::move(r->motion);
    out.parts = r->parts;
    out.notes = std::move(r->notes);
    out.model = id();
    return out;
}

}  // namespace mar::synth
