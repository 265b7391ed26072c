// vam::parallel_for and parallel_for_ranges: every item exactly once, workers numbered
// within the thread count, the first failure rethrown, progress ending at 1.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "vam/base/error.hpp"
#include "vam/base/parallel.hpp"

namespace test_parallel {

using namespace vam;

TEST_CASE("parallel_for runs every item exactly once on at most the threads asked for", "[parallel]") {
    for (const int threads : {1, 2, 3, 8}) {
        for (const std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
            std::vector<std::atomic<int>> runs(count);
            std::atomic<int> max_worker{-1}, min_worker{1000};
            parallel_for(count, ParallelOptions{threads, {}}, [&](std::size_t i, int worker) {
                runs[i].fetch_add(1);
                int m = max_worker.load();
                while (worker > m && !max_worker.compare_exchange_weak(m, worker)) {}
                int n = min_worker.load();
                while (worker < n && !min_worker.compare_exchange_weak(n, worker)) {}
            });
            for (std::size_t i = 0; i < count; ++i) REQUIRE(runs[i].load() == 1);
            if (count > 0) {
                CHECK(min_worker.load() >= 0);
                CHECK(max_worker.load() < std::min<int>(threads, static_cast<int>(count)));
            }
        }
    }
}

TEST_CASE("parallel_for reports progress on the caller's thread, rising to 1", "[parallel]") {
    std::vector<double> seen;  // written by worker 0 only: the caller's thread
    parallel_for(50, ParallelOptions{2, [&](double f) { seen.push_back(f); }}, [](std::size_t, int) {});
    REQUIRE(!seen.empty());
    CHECK(std::is_sorted(seen.begin(), seen.end()));
    CHECK(seen.front() > 0.0);
    CHECK(seen.back() == 1.0);
}

TEST_CASE("parallel_for rethrows a body's exception after the workers return", "[parallel]") {
    // One thread: the hand-out stops at the failure, so no later item runs.
    std::atomic<int> after{0};
    REQUIRE_THROWS_WITH(parallel_for(10000, ParallelOptions{1, {}},
                                     [&](std::size_t i, int) {
                                         if (i == 17) throw std::runtime_error("item 17 failed");
                                         if (i > 17) after.fetch_add(1);
                                     }),
                        "item 17 failed");
    CHECK(after.load() == 0);
    // Two threads: how many items the other worker takes before it sees the failure
    // depends on timing, but every item it started has finished when the call returns.
    std::atomic<int> started{0}, finished{0};
    REQUIRE_THROWS_WITH(parallel_for(10000, ParallelOptions{2, {}},
                                     [&](std::size_t i, int) {
                                         if (i == 17) throw std::runtime_error("item 17 failed");
                                         if (i < 17) return;
                                         started.fetch_add(1);
                                         std::this_thread::sleep_for(std::chrono::microseconds(50));
                                         finished.fetch_add(1);
                                     }),
                        "item 17 failed");
    CHECK(started.load() == finished.load());
}

TEST_CASE("parallel_for refuses a thread count outside 1 to 256", "[parallel]") {
    for (const int threads : {0, -1, 257}) {
        REQUIRE_THROWS_AS(parallel_for(3, ParallelOptions{threads, {}}, [](std::size_t, int) {}), Error);
    }
    REQUIRE_THROWS_AS(parallel_for_ranges(3, 2, 0, [](std::size_t, std::size_t, int) {}), Error);
}

TEST_CASE("parallel_for_ranges covers 0 to count - 1 with disjoint ranges, one per thread that pays", "[parallel]") {
    for (const int threads : {1, 2, 4}) {
        for (const std::size_t count : {std::size_t{0}, std::size_t{5}, std::size_t{4096}, std::size_t{10001}}) {
            std::vector<std::atomic<int>> covered(count);
            std::atomic<int> ranges{0};
            parallel_for_ranges(count, threads, 2048, [&](std::size_t begin, std::size_t end, int) {
                ranges.fetch_add(1);
                for (std::size_t i = begin; i < end; ++i) covered[i].fetch_add(1);
            });
            for (std::size_t i = 0; i < count; ++i) REQUIRE(covered[i].load() == 1);
            CHECK(ranges.load() <= std::max<int>(1, std::min<int>(threads, static_cast<int>(count / 2048))));
        }
    }
}

}  // namespace test_parallel
