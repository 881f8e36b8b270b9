#include "bench/bench_goals.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace mar::app {

void GoalTable::print() const {
    size_t wf = 6, wv = 5, wg = 4;
    for (const Row& r : rows) {
        wf = std::max(wf, r.figure.size());
        wv = std::max(wv, r.value.size());
        wg = std::max(wg, r.goal.size());
    }
    std::printf("\nissue 17 goals (this run, this machine)\n");
    std::printf("  %-*s  %-*s  %-*s  %s\n", static_cast<int>(wf), "figure", static_cast<int>(wv), "value", static_cast<int>(wg), "goal", "ok/MISS");
    for (const Row& r : rows)
        std::printf("  %-*s  %-*s  %-*s  %s\n", static_cast<int>(wf), r.figure.c_str(), static_cast<int>(wv), r.value.c_str(),
                    static_cast<int>(wg), r.goal.c_str(), r.ok ? "ok" : "MISS");
}

ChildRun runChild(const std::vector<std::string>& argv, const std::string& stdoutPath) {
    ChildRun r;
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    auto t0 = std::chrono::steady_clock::now();
    pid_t pid = fork();
    if (pid == 0) {
        FILE* devnull = std::fopen("/dev/null", "w");
        FILE* out = stdoutPath.empty() ? devnull : std::fopen(stdoutPath.c_str(), "w");
        if (out) dup2(fileno(out), 1);
        if (devnull) dup2(fileno(devnull), 2);
        execvp(a[0], a.data());
        _exit(127);
    }
    if (pid < 0) return r;
    int status = 0;
    rusage ru{};
    if (wait4(pid, &status, 0, &ru) < 0) return r;
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    r.peakMiB = ru.ru_maxrss / 1024.0;
    r.cpuMs = 1000.0 * static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-3 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    return r;
}

ChildRun medianChild(int reps, const std::vector<std::string>& argv) {
    std::vector<ChildRun> runs;
    for (int i = 0; i < std::max(1, reps); ++i) runs.push_back(runChild(argv));
    std::sort(runs.begin(), runs.end(), [](const ChildRun& a, const ChildRun& b) { return a.ms < b.ms; });
    ChildRun m = runs[runs.size() / 2];
    for (const auto& r : runs) m.ok = m.ok && r.ok;
    return m;
}

std::string fmt(const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

}  // namespace mar::app
