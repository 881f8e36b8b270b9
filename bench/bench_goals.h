// The Goals of the performance issue as one table at the end of `marionette bench`: each figure
// next to its goal, "ok" or "MISS" (never a failure: figures are printed, not asserted).
#pragma once
#include <string>
#include <vector>

namespace mar::app {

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

// A whole command run as a child: its wall time and its own peak RSS (wait4), quiet.
struct ChildRun {
    double ms = 0;
    double peakMiB = 0;
    double cpuMs = 0;  // user + system CPU of the child and its waited-for children
    bool ok = false;
};
// stdoutPath: where the child's output goes (default: nowhere).
ChildRun runChild(const std::vector<std::string>& argv, const std::string& stdoutPath = "");
ChildRun medianChild(int reps, const std::vector<std::string>& argv);  // median wall time; ok when all were

std::string fmt(const char* format, double v);  // snprintf of one number

}  // namespace mar::app
