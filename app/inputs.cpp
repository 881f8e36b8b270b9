#include "app/inputs.h"

#include <fstream>
#include <sstream>

#include "core/io/motion_file.h"
#include "core/models/builtin.h"
#include "core/timeline/composer.h"
#include "core/timeline/project_json.h"
#include "core/timeline/stmc_text.h"
#include "core/timeline/validate.h"

namespace mar::app {

OptionSpec modelOption() {
    return {"--model", true,
            "motion model: auto (default: the motion capture database where it covers an action, the procedural "
            "library elsewhere), mocap, procedural; --library FILE.mdb picks the database"};
}

Result<model::ModelSet> modelsFromArgs(const Args& args) {
    model::ModelSet set = models::defaultModels();  // shares the loaded models; the copy only reorders
    if (auto name = args.get("--model"))
        if (!set.setDefault(*name)) {
            std::string why = models::libraryNote().empty() ? "" : " (" + models::libraryNote() + ")";
            return Result<model::ModelSet>::error(Code::NotFound, "unknown --model '" + *name + "' (known: " + set.namesText() + ")" + why);
        }
    return set;
}

bool isTimelineFile(const std::filesystem::path& p) {
    std::string ext = fileExtension(p);
    if (ext == "txt") return true;
    if (ext != "json") return false;
    std::ifstream in(p, std::ios::binary);
    char head[256] = {};
    in.read(head, sizeof head - 1);
    return std::string(head).find("marionette-project") != std::string::npos;
}

Result<timeline::Document> loadTimeline(const std::filesystem::path& p) {
    if (fileExtension(p) == "json") return timeline::loadProject(p);
    std::ifstream in(p, std::ios::binary);
    if (!in) return Result<timeline::Document>::error(Code::Io, "cannot read '" + p.string() + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    std::vector<timeline::StmcIssue> issues;
    auto d = timeline::importStmc(ss.str(), &issues);
    if (!d) return Result<timeline::Document>::error(d.code(), d.message() + (issues.empty() ? "" : " (" + issues.front().message + ")"));
    return d;
}

Result<Motion> loadMotionOrTimeline(const std::filesystem::path& p, const model::ModelSet& models) {
    if (!isTimelineFile(p)) return readMotionFile(p);
    auto doc = loadTimeline(p);
    if (!doc) return doc.status();
    for (const auto& issue : timeline::validate(*doc))
        if (issue.error) return Result<Motion>::error(Code::InvalidArgument, "invalid timeline: " + issue.message);
    timeline::Composer c(models);
    return c.compose(*doc).motion;
}

}  // namespace mar::app
