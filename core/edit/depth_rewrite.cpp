#include "core/edit/depth_rewrite.h"

#include <algorithm>
#include <set>

#include "core/plan/catalog.h"

namespace mar::edit {
namespace {

bool hasWord(const std::vector<std::string>& words, const std::set<std::string>& any) {
    for (const auto& w : words) {
        std::string::size_type a = 0;
        while (a < w.size()) {  // words may hold phrases ("dont so far bend")
            auto b = w.find(' ', a);
            if (b == std::string::npos) b = w.size();
            if (any.count(w.substr(a, b - a))) return true;
            a = b + 1;
        }
    }
    return false;
}

}  // namespace

EditProgram rewriteDepth(const EditProgram& program, const EditContext& ctx) {
    if (!ctx.sourceAction) return program;
    static const std::set<std::string> lowActions = {"squat", "lunge", "crouch", "sit_down", "sit", "kneel", "pick_up"};
    static const std::set<std::string> bendActions = {"bow", "bend"};
    const std::string& a = ctx.sourceAction->action;
    const bool low = lowActions.count(a) > 0, bend = bendActions.count(a) > 0;
    if (!low && !bend) return program;
    static const std::set<std::string> lessWords = {"less", "shallower", "shallow", "smaller", "not", "dont", "don't", "higher", "lighter"};
    static const std::set<std::string> depthWords = {"deeper", "deep", "lower", "low", "further", "farther", "bent", "bend", "down",
                                                     "shallower", "shallow", "bow", "squat", "lunge", "knees", "far"};
    EditProgram out = program;
    out.ops.clear();
    bool depth = false, less = false;
    std::vector<std::string> words;
    for (const auto& op : program.ops) {
        bool bendOp = op.op == EditOp::Posture && std::holds_alternative<PostureKind>(op.detail) &&
                      (std::get<PostureKind>(op.detail) == PostureKind::Bend || std::get<PostureKind>(op.detail) == PostureKind::KneesBent);
        bool heightOp = op.op == EditOp::Height && op.parts == 0 && hasWord(op.words, {"lower", "low", "higher", "high"}) && (low || bend);
        bool ampOp = op.op == EditOp::Amplitude && hasWord(op.words, depthWords) ;
        bool strideOp = op.op == EditOp::Stride && hasWord(program.unused, {"down"});
        if (bendOp || heightOp || ampOp || strideOp) {
            depth = true;
            less = less || hasWord(op.words, lessWords) || (ampOp && std::holds_alternative<AmplitudeKind>(op.detail) &&
                                                             (std::get<AmplitudeKind>(op.detail) == AmplitudeKind::Less ||
                                                              std::get<AmplitudeKind>(op.detail) == AmplitudeKind::Smaller));
            if (heightOp && std::holds_alternative<HeightDir>(op.detail) && std::get<HeightDir>(op.detail) == HeightDir::Higher) less = true;
            for (const auto& w : op.words) words.push_back(w);
            continue;
        }
        out.ops.push_back(op);
    }
    if (!depth) return program;
    less = less || hasWord({program.input}, lessWords);
    EditOperator amp;
    amp.op = EditOp::Amplitude;
    amp.detail = less ? AmplitudeKind::Less : AmplitudeKind::More;
    amp.magnitude.factor = 1.5f;
    amp.words = words;
    // The action's own parts: the pelvis depth of a squat comes from root and legs, a bow's from
    // the spine and the hip hinge.
    amp.parts = bend ? partBit(Part::Spine) | partBit(Part::Root) | partBit(Part::Head)
                     : partBit(Part::Root) | partBit(Part::LeftLeg) | partBit(Part::RightLeg) | partBit(Part::Spine);
    out.ops.insert(out.ops.begin(), amp);
    return out;
}

}  // namespace mar::edit
