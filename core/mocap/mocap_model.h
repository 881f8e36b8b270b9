// The data-driven model (DESIGN §5b): locomotion by motion matching over the motion database
// (trajectory built from the plan, inertialized jumps, foot locking), discrete actions by
// selecting a labelled segment, time-warping it and aligning it to the start pose.
#pragma once
#include <filesystem>
#include <memory>

#include "core/mocap/database.h"
#include "core/model/motion_model.h"

namespace mar::mocap {

struct MatchOptions {
    int searchEvery = 5;            // frames between searches
    float blendTime = 0.25f;        // inertialization decay, seconds
};

class MocapModel final : public model::MotionModel {
public:
    explicit MocapModel(std::shared_ptr<const Database> db, MatchOptions opt = {});
    std::string id() const override { return "mocap"; }
    std::string description() const override;
    std::string cacheKey() const override { return "mocap:" + db_->hash; }
    bool covers(const ActionSpec& spec) const override;
    float naturalDuration(const ActionSpec& spec) const override;
    Result<model::StepMotion> generate(const model::StepRequest& req) const override;
    const Database& database() const { return *db_; }

    // Statistics of the last locomotion generate on this thread (bench, tests).
    struct Stats { int searches = 0, jumps = 0; double searchMs = 0; };
    static Stats lastStats();

private:
    Result<model::StepMotion> locomotion(const model::StepRequest& req, float duration) const;
    Result<model::StepMotion> segment(const model::StepRequest& req, float duration) const;
    std::vector<int> candidates(const ActionSpec& spec) const;
    std::shared_ptr<const Database> db_;
    MatchOptions opt_;
};

// The database the built-in set uses: `path` when given (an error when it cannot be read), else
// $MARIONETTE_LIBRARY ("none" disables), next to the executable (mocap/cmu.mdb, ../share/
// marionette/mocap/cmu.mdb), then the source tree's assets/mocap/cmu.mdb. Loaded once per path.
// nullptr with *note saying why when none is found.
std::shared_ptr<const Database> loadLibrary(const std::filesystem::path& path, std::string* note);

}  // namespace mar::mocap
