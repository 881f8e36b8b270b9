// The CMU label file (assets/mocap/cmu_labels.json) the motion database is built from: it
// parses, every segment names a catalog action with valid side/direction/quality/parts and sane
// times, and (when the shared CMU data is present) every trial exists and no segment runs past it.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/plan/catalog.h"
#include "support.h"

using namespace mar;

namespace {

nlohmann::json loadLabels() {
    std::ifstream in(std::filesystem::path(MARIONETTE_SOURCE_DIR) / "assets/mocap/cmu_labels.json");
    REQUIRE(in.good());
    std::stringstream ss;
    ss << in.rdbuf();
    auto j = nlohmann::json::parse(ss.str(), nullptr, /*allow_exceptions=*/false);
    REQUIRE_FALSE(j.is_discarded());
    return j;
}

// A nullable string field must be null or one of `allowed`.
bool nullOrOneOf(const nlohmann::json& v, const std::set<std::string>& allowed) {
    return v.is_null() || (v.is_string() && allowed.count(v.get<std::string>()) == 1);
}

// trials.tsv: trial name -> duration_s (columns found by header name).
std::map<std::string, double> trialDurations(const std::filesystem::path& tsv) {
    std::map<std::string, double> out;
    std::ifstream in(tsv);
    std::string line;
    if (!std::getline(in, line)) return out;
    auto split = [](const std::string& s) {
        std::vector<std::string> f;
        std::stringstream ss(s);
        std::string x;
        while (std::getline(ss, x, '\t')) f.push_back(x);
        return f;
    };
    auto header = split(line);
    size_t trialCol = header.size(), durCol = header.size();
    for (size_t i = 0; i < header.size(); ++i) {
        if (header[i] == "trial") trialCol = i;
        if (header[i] == "duration_s") durCol = i;
    }
    REQUIRE(trialCol < header.size());
    REQUIRE(durCol < header.size());
    while (std::getline(in, line)) {
        auto f = split(line);
        if (f.size() > std::max(trialCol, durCol)) out[f[trialCol]] = std::stod(f[durCol]);
    }
    return out;
}

}  // namespace

TEST_CASE("CMU labels: format, catalog ids and field values") {
    auto j = loadLabels();
    CHECK(j.value("format", "") == "marionette-mocap-labels");
    CHECK(j.value("version", 0) == 1);
    CHECK(j.value("source", "").find("mocap.cs.cmu.edu") != std::string::npos);
    REQUIRE(j.contains("segments"));
    REQUIRE(j["segments"].is_array());
    CHECK(j["segments"].size() >= 150);

    const auto& catalog = actionCatalog();
    const std::set<std::string> directions = {"forward", "backward", "left", "right", "clockwise",
                                              "counterclockwise"};
    const std::set<std::string> sides = {"left", "right", "both"};
    const std::set<std::string> qualities = {"good", "ok", "poor"};
    const std::set<std::string> parts = {"root", "spine", "head", "left_arm", "right_arm", "left_leg",
                                         "right_leg"};
    for (const auto& s : j["segments"]) {
        const std::string trial = s.value("trial", "");
        CAPTURE(trial);
        CAPTURE(s.dump());
        REQUIRE(s.is_object());
        CHECK_FALSE(trial.empty());
        REQUIRE(s.contains("action"));
        REQUIRE(s["action"].is_string());
        CHECK_MESSAGE(catalog.find(s["action"].get<std::string>()) != nullptr, "unknown action id");
        REQUIRE(s["start"].is_number());
        REQUIRE(s["end"].is_number());
        const double a = s["start"].get<double>(), b = s["end"].get<double>();
        CHECK(std::isfinite(a));
        CHECK(std::isfinite(b));
        CHECK(a >= 0.0);
        CHECK(a < b);
        CHECK(nullOrOneOf(s["side"], sides));
        CHECK(nullOrOneOf(s["direction"], directions));
        REQUIRE(s["quality"].is_string());
        CHECK(qualities.count(s["quality"].get<std::string>()) == 1);
        CHECK(s["notes"].is_string());
        if (!s["parts"].is_null()) {
            REQUIRE(s["parts"].is_array());
            CHECK_FALSE(s["parts"].empty());
            for (const auto& p : s["parts"]) CHECK((p.is_string() && parts.count(p.get<std::string>()) == 1));
        }
    }
}

TEST_CASE("CMU labels: trials exist and segments fit inside them") {
    std::optional<std::filesystem::path> dir;
    // MARIONETTE_SHARED_DATA points at shared/data from a checkout that has no ../shared beside it.
    if (const char* env = std::getenv("MARIONETTE_SHARED_DATA")) dir = std::filesystem::path(env) / "cmu";
    else if (auto data = test::sharedDataDir()) dir = *data / "cmu";
    if (!dir || !std::filesystem::exists(*dir / "trials.tsv")) {
        MESSAGE("skipped: ../shared/data/cmu is absent (or set MARIONETTE_SHARED_DATA)");
        return;
    }
    auto durations = trialDurations(*dir / "trials.tsv");
    REQUIRE(durations.size() > 0);
    auto j = loadLabels();
    for (const auto& s : j["segments"]) {
        const std::string trial = s.value("trial", "");
        CAPTURE(trial);
        auto it = durations.find(trial);
        REQUIRE_MESSAGE(it != durations.end(), "trial not in trials.tsv");
        CHECK(s["end"].get<double>() <= it->second + 0.1);
    }
}
