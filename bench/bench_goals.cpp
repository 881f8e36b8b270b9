#include "bench/bench_goals.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>

extern char** environ;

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
    // Linux carries the parent's high-water mark across fork and exec into the child's ru_maxrss,
    // so a small command started by a large bench would report the bench's size. Our own commands
    // write their real peak (VmHWM) to this file at exit; other programs fall back to ru_maxrss.
    static std::atomic<int> serial{0};
    const std::string peakFile = (std::filesystem::temp_directory_path() /
                                  ("marionette-peak-" + std::to_string(::getpid()) + "-" + std::to_string(serial++)))
                                     .string();
    std::error_code ec;
    std::filesystem::remove(peakFile, ec);
    const std::string peakVar = std::string(kPeakFileEnv) + "=" + peakFile;
    std::vector<char*> env;
    for (char** e = environ; *e; ++e)
        if (std::string_view(*e).substr(0, std::char_traits<char>::length(kPeakFileEnv) + 1) != std::string(kPeakFileEnv) + "=") env.push_back(*e);
    env.push_back(const_cast<char*>(peakVar.c_str()));
    env.push_back(nullptr);
    auto t0 = std::chrono::steady_clock::now();
    pid_t pid = fork();
    if (pid == 0) {
        FILE* devnull = std::fopen("/dev/null", "w");
        FILE* out = stdoutPath.empty() ? devnull : std::fopen(stdoutPath.c_str(), "w");
        if (out) dup2(fileno(out), 1);
        if (devnull) dup2(fileno(devnull), 2);
        execvpe(a[0], a.data(), env.data());
        _exit(127);
    }
    if (pid < 0) return r;
    int status = 0;
    rusage ru{};
    if (wait4(pid, &status, 0, &ru) < 0) return r;
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    r.peakMiB = ru.ru_maxrss / 1024.0;
    if (std::ifstream in(peakFile); in) {
        double kib = 0;
        if (in >> kib && kib > 0) {
            r.peakMiB = kib / 1024.0;
            r.ownPeak = true;
        }
    }
    std::filesystem::remove(peakFile, ec);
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
