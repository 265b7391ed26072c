#pragma once
// A wall-clock deadline whose arithmetic cannot overflow: every time budget of the
// planners (vam plan --time, PlanRequest::time_limit_s) goes through it.
//
// std::chrono's steady clock counts nanoseconds in 64 bits, so "now + 1e10 s" wraps to a
// time in the past and a budget of 317 years would end at once. Deadline::after
// saturates instead: a budget the clock cannot represent (or an infinite one) never
// expires.

#include <chrono>
#include <cmath>

namespace vam {

class Deadline {
public:
    using Clock = std::chrono::steady_clock;

    /// The deadline `seconds` from `start` (now by default). NaN and budgets <= 0 are
    /// already expired; budgets beyond the clock's range never expire.
    static Deadline after(double seconds, Clock::time_point start = Clock::now()) {
        Deadline d;
        if (!(seconds > 0.0)) {
            d.end_ = start;
            return d;
        }
        // The time left before the clock's largest value, in seconds (as a double, which
        // cannot overflow); a budget at or above it saturates.
        const double headroom = std::chrono::duration<double>(Clock::time_point::max() - start).count();
        if (!(seconds < headroom) || std::isinf(seconds)) {
            d.end_ = Clock::time_point::max();
            return d;
        }
        const auto ticks = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
        // The conversion rounds: stay below the maximum.
        d.end_ = ticks >= Clock::time_point::max() - start ? Clock::time_point::max() : start + ticks;
        return d;
    }

    /// Whether the deadline has passed (never, when saturated).
    bool expired(Clock::time_point now = Clock::now()) const {
        return end_ != Clock::time_point::max() && now >= end_;
    }

    /// Seconds left (0 once expired, infinity when saturated).
    double remaining_s(Clock::time_point now = Clock::now()) const {
        if (end_ == Clock::time_point::max()) return HUGE_VAL;
        return now >= end_ ? 0.0 : std::chrono::duration<double>(end_ - now).count();
    }

    bool never_expires() const { return end_ == Clock::time_point::max(); }

private:
    Clock::time_point end_{};
};

}  // namespace vam
