#include "app/batch.h"

#include <algorithm>
#include <atomic>
#include <thread>

#include "app/cli.h"
#include "core/io/motion_file.h"

namespace mar::app {

Result<Shard> parseShard(const std::string& s) {
    auto slash = s.find('/');
    if (slash == std::string::npos) return Result<Shard>::error(Code::InvalidArgument, "--shard must look like k/n (e.g. 3/16), got '" + s + "'");
    auto n = parseInt(s.substr(slash + 1), "shard count", 1, 100000);
    if (!n) return n.status();
    auto k = parseInt(s.substr(0, slash), "shard index", 1, *n);
    if (!k) return k.status();
    return Shard{*k, *n};
}

Result<std::filesystem::path> outputFor(const std::filesystem::path& in, const std::filesystem::path& out,
                                        const std::string& ext, size_t inputs) {
    using R = Result<std::filesystem::path>;
    std::error_code ec;
    bool isDir = std::filesystem::is_directory(out, ec);
    if (inputs == 1 && !isDir && !fileExtension(out).empty()) return out;
    if (!isDir && !fileExtension(out).empty())
        return R::error(Code::InvalidArgument, "several inputs need an output folder, not the file '" + out.string() + "'");
    if (ext.empty()) return R::error(Code::InvalidArgument, "an output folder needs --format EXT (json, bvh, glb, fbx, npz)");
    std::filesystem::create_directories(out, ec);
    if (ec) return R::error(Code::Io, "cannot create output folder '" + out.string() + "': " + ec.message());
    return out / (in.stem().string() + "." + ext);
}

void parallelFor(size_t n, int jobs, const std::function<void(size_t)>& fn) {
    if (n == 0) return;
    size_t workers = jobs > 0 ? static_cast<size_t>(jobs) : std::max(1u, std::thread::hardware_concurrency());
    workers = std::min(workers, n);
    std::atomic<size_t> next{0};
    auto run = [&] {
        for (size_t i; (i = next.fetch_add(1)) < n;) fn(i);
    };
    std::vector<std::thread> pool;
    for (size_t w = 1; w < workers; ++w) pool.emplace_back(run);
    run();
    for (auto& t : pool) t.join();
}

Concurrency concurrency(const std::vector<std::pair<double, double>>& spans) {
    std::vector<std::pair<double, int>> ev;
    for (const auto& [a, b] : spans)
        if (b > a) ev.push_back({a, +1}), ev.push_back({b, -1});
    std::sort(ev.begin(), ev.end());  // at equal times the end (-1) sorts first: touching spans do not overlap
    Concurrency c;
    int running = 0;
    for (size_t i = 0; i < ev.size(); ++i) {
        running += ev[i].second;
        c.peak = std::max(c.peak, running);
        if (running >= 2 && i + 1 < ev.size()) c.severalSecs += ev[i + 1].first - ev[i].first;
    }
    return c;
}

Result<int> parseJobs(const std::string& s) {
    if (s.empty()) return 0;
    return parseInt(s, "--jobs", 1, 256);
}

}  // namespace mar::app
