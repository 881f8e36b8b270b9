// `marionette bench --semantics` (bench/bench_semantics.cpp): the semantic checker's calibration
// on real captures, then the pass rate per category of tests/semantics/{prompts,edits}.tsv for
// each seed and the failing lines with the predicates that failed.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/model/motion_model.h"

namespace mar::app {

struct SemanticsBenchOptions {
    std::string casesDir;                 // holds prompts.tsv and edits.tsv
    std::string dataDir;                  // ../shared/data (calibration), "" = skip
    std::vector<uint32_t> seeds{1, 2, 3};
    int every = 1;                        // run every n-th case
    const model::MotionModel* model = nullptr;
    std::string modelName;
};
int runSemanticsBench(const SemanticsBenchOptions& opt);

}  // namespace mar::app
