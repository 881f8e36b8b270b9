// The semantic test set (issue 13): prompts and edit instructions, each with the predicates any
// correct motion must satisfy (semantic_predicates.h), run through parser, model and editor.
// Files (tests/semantics/*.tsv), one case a line, '#' comments:
//   prompts.tsv  CATEGORY <tab> PROMPT <tab> PREDICATES
//   edits.tsv    CATEGORY <tab> SOURCE PROMPT <tab> EDIT <tab> PREDICATES
// A case passes when every predicate holds; edit predicates see the source motion for d./r.
#pragma once
#include <string>
#include <vector>

#include "core/metrics/semantic_predicates.h"
#include "core/model/motion_model.h"

namespace mar::metrics {

struct SemanticCase {
    std::string category, prompt, edit;   // edit empty for prompt cases
    std::vector<Predicate> predicates;
    int line = 0;
};

// Errors: unreadable file, a line without the right number of fields or with a bad predicate
// (the message names the line).
Result<std::vector<SemanticCase>> loadSemanticCases(const std::string& path, bool edits);

struct SemanticOutcome {
    bool pass = false;
    std::vector<PredicateOutcome> predicates;
    std::string error;                      // parse / generation / edit failure ("" when it ran)
};

// Generates the case's motion (and edit) with `model` (nullptr: the default model) and seed.
SemanticOutcome runSemanticCase(const SemanticCase& c, uint32_t seed, const model::MotionModel* model = nullptr);

}  // namespace mar::metrics

namespace mar::metrics {

// Calibration on real captures (the `../shared/data` layout: bvh/*.bvh, cmu/NNN/*.amc): for each
// clip, predicates that real motion of its kind must satisfy and ones that it must not.
struct CalibrationRow {
    std::string clip, kind;                 // file relative to the data folder, what it is
    SemanticFeatures features;
    std::vector<std::pair<PredicateOutcome, bool>> checks;  // outcome, expected pass
    std::string error;                      // import failure ("" when read)
    bool ok() const {
        if (!error.empty()) return false;
        for (const auto& [o, want] : checks)
            if (o.pass != want) return false;
        return true;
    }
};
// Rows for the clips found under `dataDir` (missing ones are left out).
std::vector<CalibrationRow> calibrateOnCaptures(const std::string& dataDir);

}  // namespace mar::metrics
