#pragma once
// The clocks the benchmark programs read: wall time since a start, this thread's CPU
// time (less disturbed than the wall clock on a machine shared with other work, where
// wall times also hold the waits for a core) and the process's peak resident memory.

#include <chrono>
#include <ctime>

#include <sys/resource.h>

namespace vam::bench {

using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// CPU time of the calling thread, s.
inline double thread_cpu_s() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Peak resident memory of the process so far, kB (getrusage).
inline long peak_rss_kb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}

}  // namespace vam::bench
