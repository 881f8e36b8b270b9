// The Goals of the performance issue as one table at the end of `marionette bench`: each figure
// next to its goal, "ok" or "MISS" (never a failure: figures are printed, not asserted).
#pragma once
#include <string>
#include <vector>

namespace mar::app {

// Set by runChild: a marionette command writes its peak RSS in KiB (VmHWM, and its waited-for
// children's) to the file this names when it exits.
inline constexpr const char* kPeakFileEnv = "MARIONETTE_PEAK_FILE";

struct GoalTable {
    struct Row {
        std::string figure, value, goal;
        bool ok = false;
    };
    std::vector<Row> rows;
    void add(std::string figure, std::string value, std::string goal, bool ok) {
        rows.push_back({std::move(figure), std::move(value), std::move(goal), ok});
    }
    void print() const;  // "figure  value  goal  ok/MISS", aligned
};

// A whole command run as a child: its wall time and its own peak RSS, quiet.
struct ChildRun {
    double ms = 0;
    double peakMiB = 0;  // the child's own VmHWM when it reported one (ownPeak), else wait4's ru_maxrss
    bool ownPeak = false;
    double cpuMs = 0;  // user + system CPU of the child and its waited-for children
    bool ok = false;
};
// stdoutPath: where the child's output goes (default: nowhere).
ChildRun runChild(const std::vector<std::string>& argv, const std::string& stdoutPath = "");
ChildRun medianChild(int reps, const std::vector<std::string>& argv);  // median wall time; ok when all were

std::string fmt(const char* format, double v);  // snprintf of one number

}  // namespace mar::app
