#include "core/compose/workers.h"

#include <condition_variable>
#include <exception>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include <unistd.h>

namespace mar::compose {
namespace {

constexpr int kMaxWorkers = 7;

// Never destroyed: idle workers wait on it until the process exits.
struct Pool {
    std::mutex busy;  // held by the call being served
    std::mutex m;
    std::condition_variable wake, done;
    const std::function<void(int)>* task = nullptr;
    int next = 0, total = 0, running = 0;
    std::exception_ptr error;
    std::vector<std::thread> threads;
    const pid_t owner = getpid();

    // Takes items until none is left; called with m held.
    void drain(std::unique_lock<std::mutex>& lock) {
        while (task && next < total) {
            const int i = next++;
            ++running;
            const auto* t = task;
            lock.unlock();
            std::exception_ptr e;
            try {
                (*t)(i);
            } catch (...) {
                e = std::current_exception();
            }
            lock.lock();
            if (e && !error) error = e;
            if (--running == 0 && next >= total) done.notify_all();
        }
    }
    void loop() {
        std::unique_lock<std::mutex> lock(m);
        for (;;) {
            wake.wait(lock, [&] { return task && next < total; });
            drain(lock);
        }
    }
};

Pool& pool() {
    static Pool* p = new Pool;
    return *p;
}

void runOwnThreads(int n, const std::function<void(int)>& task) {
    std::vector<std::future<void>> rest;
    for (int i = 1; i < n; ++i) rest.push_back(std::async(std::launch::async, task, i));
    std::exception_ptr error;
    try {
        task(0);
    } catch (...) {
        error = std::current_exception();
    }
    for (auto& r : rest) {
        try {
            r.get();
        } catch (...) {
            if (!error) error = std::current_exception();
        }
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace

void runParallel(int n, const std::function<void(int)>& task) {
    if (n <= 0) return;
    if (n == 1) {
        task(0);
        return;
    }
    Pool& p = pool();
    std::unique_lock<std::mutex> busy(p.busy, std::try_to_lock);
    if (!busy || p.owner != getpid()) {
        runOwnThreads(n, task);
        return;
    }
    std::unique_lock<std::mutex> lock(p.m);
    while (static_cast<int>(p.threads.size()) < std::min(n - 1, kMaxWorkers)) p.threads.emplace_back([&p] { p.loop(); });
    p.task = &task;
    p.next = 1;
    p.total = n;
    p.error = nullptr;
    lock.unlock();
    p.wake.notify_all();
    std::exception_ptr error;
    try {
        task(0);
    } catch (...) {
        error = std::current_exception();
    }
    lock.lock();
    p.drain(lock);
    p.done.wait(lock, [&] { return p.running == 0 && p.next >= p.total; });
    p.task = nullptr;
    if (!error) error = p.error;
    p.error = nullptr;
    lock.unlock();
    if (error) std::rethrow_exception(error);
}

}  // namespace mar::compose
