#include "vam/base/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vam/base/error.hpp"

namespace vam {

namespace {

void require_threads(int threads) {
    if (threads < 1 || threads > 256) throw_invalid("threads", "must lie in [1, 256], got " + std::to_string(threads));
}

}  // namespace

void parallel_for(std::size_t count, const ParallelOptions& options,
                  const std::function<void(std::size_t, int)>& body) {
    require_threads(options.threads);
    std::atomic<std::size_t> next{0}, done{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    const auto work = [&](int worker) {
        try {
            for (std::size_t i; (i = next.fetch_add(1)) < count;) {
                body(i, worker);
                const std::size_t d = done.fetch_add(1) + 1;
                if (worker == 0 && options.progress) options.progress(static_cast<double>(d) / static_cast<double>(count));
            }
        } catch (...) {
            std::lock_guard<std::mutex> lock(failure_mutex);
            if (!failure) failure = std::current_exception();
            next.store(count);
        }
    };
    const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(options.threads, count));
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    try {
        for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work, static_cast<int>(t));
    } catch (...) {
        // A thread that cannot be started: the ones running finish the items between them.
    }
    work(0);
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    if (options.progress) options.progress(1.0);
}

void parallel_for_ranges(std::size_t count, int threads, std::size_t min_per_thread,
                         const std::function<void(std::size_t, std::size_t, int)>& body) {
    require_threads(threads);
    if (min_per_thread < 1) throw_invalid("min_per_thread", "must be at least 1");
    const std::size_t parts = std::max<std::size_t>(1, std::min<std::size_t>(threads, count / min_per_thread));
    if (parts == 1) {
        body(0, count, 0);
        return;
    }
    const std::size_t chunk = (count + parts - 1) / parts;
    parallel_for(parts, ParallelOptions{static_cast<int>(parts), {}}, [&](std::size_t part, int worker) {
        const std::size_t begin = std::min(count, part * chunk), end = std::min(count, begin + chunk);
        if (begin < end) body(begin, end, worker);
    });
}

}  // namespace vam
