#include "core/compose/workers.h"

#include <condition_variable>
#include <exception>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include <time.h>
#include <unistd.h>

namespace mar::compose {
namespace {

constexpr int kMaxWorkers = 7;

double threadCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

// Never destroyed: idle workers wait on it until the process exits.
struct Pool {
    std::mutex busy;  // held by the call being served
    std::mutex m;
    std::condition_variable wake, done;
    const std::function<void(int)>* task = nullptr;
    int next = 0, total = 0, running = 0;
    std::exception_ptr error;
    double otherCpuMs = 0;  // CPU of the items the workers ran
    std::vector<std::thread> threads;
    const pid_t owner = getpid();

    // Takes items until none is left; called with m held.
    void drain(std::unique_lock<std::mutex>& lock, bool worker) {
        while (task && next < total) {
            const int i = next++;
            ++running;
            const auto* t = task;
            lock.unlock();
            std::exception_ptr e;
            const double c0 = worker ? threadCpuMs() : 0.0;
            try {
                (*t)(i);
            } catch (...) {
                e = std::current_exception();
            }
            const double used = worker ? threadCpuMs() - c0 : 0.0;
            lock.lock();
            otherCpuMs += used;
            if (e && !error) error = e;
            if (--running == 0 && next >= total) done.notify_all();
        }
    }
    void loop() {
        std::unique_lock<std::mutex> lock(m);
        for (;;) {
            wake.wait(lock, [&] { return task && next < total; });
            drain(lock, true);
        }
    }
};

Pool& pool() {
    static Pool* p = new Pool;
    return *p;
}

double runOwnThreads(int n, const std::function<void(int)>& task) {
    std::vector<std::future<double>> rest;
    for (int i = 1; i < n; ++i)
        rest.push_back(std::async(std::launch::async, [&task, i] {
            const double c0 = threadCpuMs();
            task(i);  // an exception leaves its CPU uncounted
            return threadCpuMs() - c0;
        }));
    std::exception_ptr error;
    try {
        task(0);
    } catch (...) {
        error = std::current_exception();
    }
    double other = 0;
    for (auto& r : rest) {
        try {
            other += r.get();
        } catch (...) {
            if (!error) error = std::current_exception();
        }
    }
    if (error) std::rethrow_exception(error);
    return other;
}

}  // namespace

double runParallel(int n, const std::function<void(int)>& task) {
    if (n <= 0) return 0.0;
    if (n == 1) {
        task(0);
        return 0.0;
    }
    Pool& p = pool();
    std::unique_lock<std::mutex> busy(p.busy, std::try_to_lock);
    if (!busy || p.owner != getpid()) return runOwnThreads(n, task);
    std::unique_lock<std::mutex> lock(p.m);
    while (static_cast<int>(p.threads.size()) < std::min(n - 1, kMaxWorkers)) p.threads.emplace_back([&p] { p.loop(); });
    p.task = &task;
    p.next = 1;
    p.total = n;
    p.error = nullptr;
    p.otherCpuMs = 0;
    lock.unlock();
    p.wake.notify_all();
    std::exception_ptr error;
    try {
        task(0);
    } catch (...) {
        error = std::current_exception();
    }
    lock.lock();
    p.drain(lock, false);
    p.done.wait(lock, [&] { return p.running == 0 && p.next >= p.total; });
    p.task = nullptr;
    if (!error) error = p.error;
    p.error = nullptr;
    const double other = p.otherCpuMs;
    lock.unlock();
    if (error) std::rethrow_exception(error);
    return other;
}

}  // namespace mar::compose
