// The one task runner of the baker and the writer: runs tasks 0..count-1 on up to `threads` threads (the
// calling one included; threads for this call only, no pool kept), and rethrows the first failure (in task
// order) after all have finished. Used for the writer's textures, the rasterizer's bands of rows and the
// batch's inputs: a few coarse tasks each, for which starting threads costs microseconds against stages of
// tenths of seconds (README, dependencies: why not oneTBB).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace city::detail {

inline unsigned defaultThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

inline void runTasks(size_t count, unsigned threads, const std::function<void(size_t)>& task) {
    std::vector<std::exception_ptr> failures(count);
    std::atomic<size_t> next{0};
    auto worker = [&] {
        for (size_t k = next++; k < count; k = next++) {
            try {
                task(k);
            } catch (...) {
                failures[k] = std::current_exception();
            }
        }
    };
    const size_t helpers = std::min<size_t>(std::max(1u, threads), count) - (count > 0 ? 1 : 0);
    std::vector<std::thread> pool;
    for (size_t t = 0; t < helpers; ++t)
        pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool)
        t.join();
    for (const std::exception_ptr& failure : failures)
        if (failure)
            std::rethrow_exception(failure);
}

} // namespace city::detail
