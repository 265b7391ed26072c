// PlanRequest's wall-clock cap and cancel flag: the cap ends a plan with an iteration
// budget, the flag ends one from another thread whatever its budget, and neither
// changes a plan they do not end.

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "vam/base/error.hpp"
#include "vam/planner/planner.hpp"

namespace test_plan_cancel {

using namespace vam;
using namespace vam::planner;

namespace {

double seconds_of(const std::function<void()>& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("the wall-clock cap ends a plan whose iteration budget would run far longer") {
    PlanRequest request = demonstration_request();
    request.iterations = 50'000'000;  // minutes of work on the demonstration query
    request.max_wall_time_s = 0.3;
    PlanResult result;
    const double elapsed = seconds_of([&] { result = plan(request); });
    CHECK(result.planning_time_s < 1.5);
    CHECK(elapsed < 10.0);  // the cap, then simplification and the re-check
}

TEST_CASE("a cancel flag set before planning ends it at once, named in the reason") {
    PlanRequest request = demonstration_request();
    request.iterations = 50'000'000;
    auto cancel = std::make_shared<std::atomic<bool>>(true);
    request.cancel = cancel;
    const PlanResult result = plan(request);
    CHECK(result.status == PlanStatus::NoPath);
    CHECK(result.reason.find("cancelled") != std::string::npos);
    CHECK(result.planning_time_s < 1.0);

    request.planner = PlannerKind::Lattice;
    const PlanResult lattice = plan(request);
    CHECK(lattice.status == PlanStatus::NoPath);
    CHECK(lattice.reason.find("cancelled") != std::string::npos);
}

TEST_CASE("a cancel flag set by another thread ends a plan with an unbounded time") {
    PlanRequest request = demonstration_request();
    request.time_limit_s = 1e300;  // never expires (vam::Deadline saturates)
    auto cancel = std::make_shared<std::atomic<bool>>(false);
    request.cancel = cancel;
    std::thread stopper([cancel] {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        *cancel = true;
    });
    PlanResult result;
    const double elapsed = seconds_of([&] { result = plan(request); });
    stopper.join();
    CHECK(result.planning_time_s >= 0.25);
    CHECK(result.planning_time_s < 2.0);
    CHECK(elapsed < 10.0);
}

TEST_CASE("a cap and a flag that do not fire leave a seeded plan as it was") {
    PlanRequest request = demonstration_request();
    request.iterations = 400;
    request.seed = 5;
    const PlanResult plain = plan(request);
    request.max_wall_time_s = 1e6;
    request.cancel = std::make_shared<std::atomic<bool>>(false);
    const PlanResult hooked = plan(request);
    REQUIRE(plain.status == hooked.status);
    CHECK(plain.cost == hooked.cost);
    CHECK(plain.path.waypoints.size() == hooked.path.waypoints.size());
    for (std::size_t i = 0; i < plain.path.waypoints.size() && i < hooked.path.waypoints.size(); ++i) {
        CHECK(plain.path.waypoints[i].pose.x == hooked.path.waypoints[i].pose.x);
        CHECK(plain.path.waypoints[i].mode == hooked.path.waypoints[i].mode);
    }
}

TEST_CASE("the wall-clock cap must be a finite number of seconds at least 0") {
    for (const double bad : {-1.0, std::nan(""), HUGE_VAL}) {
        PlanRequest request = demonstration_request();
        request.max_wall_time_s = bad;
        try {
            request.validate();
            FAIL("accepted max_wall_time_s " << bad);
        } catch (const Error& e) {
            CHECK(e.field() == "max_wall_time_s");
        }
    }
}

}  // namespace test_plan_cancel
