#include "core/metrics/semantic_suite.h"

#include <fstream>
#include <sstream>

#include "core/compose/plan_motion.h"
#include "core/edit/operators.h"
#include "core/text/edit_parser.h"
#include "core/text/prompt_parser.h"

namespace mar::metrics {

Result<std::vector<SemanticCase>> loadSemanticCases(const std::string& path, bool edits) {
    using R = Result<std::vector<SemanticCase>>;
    std::ifstream in(path);
    if (!in) return R::error(Code::NotFound, "cannot read '" + path + "'");
    std::vector<SemanticCase> out;
    std::string line;
    const size_t fields = edits ? 4 : 3;
    for (int no = 1; std::getline(in, line); ++no) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string t; std::getline(ss, t, '\t');) f.push_back(t);
        std::string where = path + ":" + std::to_string(no) + ": ";
        if (f.size() != fields) return R::error(Code::Parse, where + "expected " + std::to_string(fields) + " tab-separated fields");
        SemanticCase c;
        c.line = no;
        c.category = f[0];
        c.prompt = f[1];
        if (edits) c.edit = f[2];
        auto p = parsePredicates(f.back());
        if (!p) return R::error(Code::Parse, where + p.message());
        c.predicates = std::move(*p);
        out.push_back(std::move(c));
    }
    if (out.empty()) return R::error(Code::Parse, "'" + path + "' holds no case");
    return out;
}

SemanticOutcome runSemanticCase(const SemanticCase& c, uint32_t seed, const model::MotionModel* model) {
    SemanticOutcome o;
    ActionPlan plan = parsePrompt(c.prompt);
    if (!plan.understood || plan.fallback) {
        o.error = "prompt not understood";
        return o;
    }
    compose::PlanOptions po;
    po.seed = seed;
    po.model = model;
    auto pm = compose::motionFromPlan(plan, po);
    if (!pm) {
        o.error = "generation failed: " + pm.message();
        return o;
    }
    SemanticFeatures source = semanticFeatures(pm->motion), result = source;
    if (!c.edit.empty()) {
        PartSet parts = 0;
        for (const auto& st : pm->steps) parts |= st.parts;
        edit::EditContext ctx = edit::contextFromPlan(plan, parts);
        ctx.seed = seed;
        ctx.model = model;
        EditProgram prog = parseEdit(c.edit);
        auto r = edit::applyEdit(pm->motion, prog, 1.0f, ctx);
        if (!r) {
            o.error = "edit failed: " + r.message();
            return o;
        }
        result = semanticFeatures(r->motion);
    }
    o.pass = true;
    for (const auto& p : c.predicates) {
        o.predicates.push_back(evaluatePredicate(p, result, c.edit.empty() ? nullptr : &source));
        o.pass = o.pass && o.predicates.back().pass;
    }
    return o;
}

}  // namespace mar::metrics
