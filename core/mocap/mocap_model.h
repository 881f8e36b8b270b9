// The data-driven model (DESIGN §5b): locomotion by motion matching over the motion database
// (trajectory built from the plan, inertialized jumps, foot locking), discrete actions by
// selecting a labelled segment, time-warping it and aligning it to the start pose.
#pragma once
#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

#include "core/mocap/database.h"
#include "core/model/motion_model.h"

namespace mar::mocap {

struct MatchOptions {
    int searchEvery = 5;            // frames between searches
    float blendTime = 0.25f;        // inertialization decay, seconds
    // Most a hip, knee or ankle turns in one 30 fps frame (0 = no limit): the captured runs'
    // largest one-frame knee change is 20.7 deg (02_03), the walks' 31 deg.
    float maxLegStepDeg = 20.0f;
};

class MocapModel final : public model::MotionModel {
public:
    // A loaded database (tests, benches).
    explicit MocapModel(std::shared_ptr<const Database> db, MatchOptions opt = {});
    // Lazy: `index` (clip names, segments, hash) answers covers() and naturalDuration(); the
    // frames are read from `file` on the first generate(), so prompts the library does not
    // cover never pay for loading it.
    MocapModel(std::shared_ptr<const Database> index, std::filesystem::path file, MatchOptions opt = {});
    std::string id() const override { return "mocap"; }
    std::string description() const override;
    std::string cacheKey() const override { return "mocap:" + index_->hash; }
    bool covers(const ActionSpec& spec) const override;
    float naturalDuration(const ActionSpec& spec) const override;
    Result<model::StepMotion> generate(const model::StepRequest& req) const override;

    // Statistics of the last locomotion generate on this thread (bench, tests).
    struct Stats {
        int searches = 0, jumps = 0;
        double searchMs = 0;
        std::vector<int> played;  // per output frame: the database's global frame it plays
    };
    static Stats lastStats();

private:
    const Database* full() const;  // nullptr (loadError_ says why) when the file cannot be read
    Result<model::StepMotion> locomotion(const Database& db, const model::StepRequest& req, float duration) const;
    Result<model::StepMotion> segment(const Database& db, const model::StepRequest& req, float duration) const;
    std::shared_ptr<const Database> index_;
    std::filesystem::path file_;
    mutable std::once_flag once_;
    mutable std::shared_ptr<const Database> full_;
    mutable std::string loadError_;
    MatchOptions opt_;
};

// The database the built-in set uses: `path` when given (an error when it cannot be read), else
// $MARIONETTE_LIBRARY ("none" disables), next to the executable (mocap/cmu.mdb, ../share/
// marionette/mocap/cmu.mdb), then the source tree's assets/mocap/cmu.mdb. Loaded once per path
// and mode (`indexOnly`: see readDatabase); *found names the file. nullptr with *note saying why
// when none is found.
std::shared_ptr<const Database> loadLibrary(const std::filesystem::path& path, std::string* note, bool indexOnly = false,
                                            std::filesystem::path* found = nullptr);

}  // namespace mar::mocap
