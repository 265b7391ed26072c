// vam::Deadline: a time budget whose arithmetic cannot overflow the clock.

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <limits>

#include "vam/base/deadline.hpp"

namespace test_deadline {

TEST_CASE("Deadline: budgets beyond the clock's range never expire", "[path][deadline]") {
    using Clock = vam::Deadline::Clock;
    const Clock::time_point now = Clock::now();
    // now + 1e10 s in 64-bit nanoseconds wraps (about 292 years fit): OMPL's timed
    // condition then ended at once.
    for (double s : {1e10, 1e300, std::numeric_limits<double>::infinity()}) {
        INFO(s);
        const vam::Deadline d = vam::Deadline::after(s, now);
        CHECK(d.never_expires());
        CHECK_FALSE(d.expired(now));
        CHECK_FALSE(d.expired(now + std::chrono::hours(24 * 365 * 100)));
        CHECK(std::isinf(d.remaining_s(now)));
    }
    // Within the range: exact to the clock's tick.
    const vam::Deadline day = vam::Deadline::after(86400.0, now);
    CHECK_FALSE(day.never_expires());
    CHECK_FALSE(day.expired(now + std::chrono::seconds(86399)));
    CHECK(day.expired(now + std::chrono::seconds(86400)));
    CHECK(day.remaining_s(now) == Approx(86400.0));
    // Nothing left, or no number: already over.
    for (double s : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
        INFO(s);
        CHECK(vam::Deadline::after(s, now).expired(now));
    }
    // Near the clock's end a modest budget saturates rather than wraps.
    const Clock::time_point late = Clock::time_point::max() - std::chrono::seconds(1);
    CHECK(vam::Deadline::after(10.0, late).never_expires());
}

}  // namespace test_deadline
