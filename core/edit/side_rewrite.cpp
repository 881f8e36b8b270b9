#include "core/edit/side_rewrite.h"

#include <cctype>

namespace mar::edit {

EditProgram rewriteSides(const EditProgram& program, const EditContext& ctx) {
    const PartSet arms = ctx.sourceParts & (partBit(Part::LeftArm) | partBit(Part::RightArm));
    if (!arms) return program;
    std::vector<std::string> t;
    std::string cur;
    for (char ch : program.input + " ") {
        if (std::isalpha(static_cast<unsigned char>(ch))) cur += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        else if (!cur.empty()) t.push_back(cur), cur.clear();
    }
    bool trigger = false;
    int named = -1, excluded = -1;  // 0 left, 1 right
    for (size_t i = 0; i < t.size(); ++i) {
        if (t[i] == "instead" || t[i] == "only" || t[i] == "just" || t[i] == "rather") trigger = true;
        if (t[i] != "left" && t[i] != "right") continue;
        // A side of a limb: "left hand", "right one", "the left arm"; not "turn left".
        bool limb = i + 1 < t.size() && (t[i + 1] == "hand" || t[i + 1] == "arm" || t[i + 1] == "one" || t[i + 1] == "fist" ||
                                         t[i + 1] == "instead" || t[i + 1] == "hands" || t[i + 1] == "arms");
        if (!limb) continue;
        int s = t[i] == "left" ? 0 : 1;
        bool negated = (i >= 1 && t[i - 1] == "not") || (i >= 2 && t[i - 2] == "not" && t[i - 1] == "the");
        if (negated) {
            excluded = s;
            trigger = true;
        } else {
            named = s;
        }
    }
    if (named < 0 && excluded >= 0) named = 1 - excluded;
    if (!trigger || named < 0) return program;
    const Part keep = named == 0 ? Part::LeftArm : Part::RightArm, other = named == 0 ? Part::RightArm : Part::LeftArm;
    EditProgram out = program;
    out.ops.clear();
    for (const auto& op : program.ops)
        if (op.op != EditOp::SideSwap && op.op != EditOp::Suppress && op.op != EditOp::Mirror) out.ops.push_back(op);
    EditOperator o;
    o.window = TimeWindow{};
    o.words = {named == 0 ? "left" : "right"};
    if (arms == (partBit(keep) | partBit(other))) {
        o.op = EditOp::Suppress;
        o.detail = SuppressKind::Parts;
        o.parts = partBit(other);
    } else if (arms == partBit(other)) {
        o.op = EditOp::SideSwap;
        o.detail = named == 0 ? SideSwapKind::ToLeft : SideSwapKind::ToRight;
        o.parts = partBit(keep) | partBit(other);
    } else {
        return program;  // the named arm already does it
    }
    out.ops.insert(out.ops.begin(), o);
    out.understood = true;
    return out;
}

}  // namespace mar::edit
