// plan_along(): the modes of a given pose path, scheduled and re-checked, without a planner.

#include "vam/path/along.hpp"

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>

#include "vam/base/error.hpp"
#include "vam/path/schedule.hpp"
#include "vam/path/verify.hpp"

namespace vam {
namespace {

// The modes may switch between the given poses too, at this spacing (path metric).
constexpr double kAlongSegment = 0.05;

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

PlanResult plan_along(const PlanQuery& query, const PlanningSettings& settings) {
    query.validate();
    if (query.along.empty()) throw_invalid("along", "is empty: the modes are scheduled along a pose path of at least two poses");
    if (query.seed == 0) throw_invalid("seed", "must be at least 1 (OMPL's generator cannot be seeded with 0)");
    settings.validate();
    const std::vector<Pose>& poses = query.along;
    for (std::size_t i = 0; i < poses.size(); ++i) {
        const std::optional<ActuatingMode> mode =
            i == 0 ? query.start_mode : i + 1 == poses.size() ? query.goal_mode : std::nullopt;
        endpoint_modes("pose " + std::to_string(i + 1), poses[i], mode, settings);
    }
    const ModeSet start_modes = endpoint_modes("start", query.start, query.start_mode, settings);
    const ModeSet goal_modes = endpoint_modes("goal", query.goal, query.goal_mode, settings);

    ScheduleOptions options;
    options.max_segment = kAlongSegment;
    options.start_mode = query.start_mode;
    options.goal_mode = query.goal_mode;
    const auto t0 = std::chrono::steady_clock::now();
    ScheduleResult schedule = schedule_modes(settings, poses, options);

    PlanResult result;
    result.planner = "schedule";
    result.seed = query.seed;
    result.switch_cost = settings.switch_cost;
    result.planning_time_s = seconds_since(t0);
    if (!schedule.ok) {
        result.reason = schedule.failure.reason;
        return result;
    }
    // The exact re-check, as every planner's path gets before it is returned.
    const double rho = settings.mechanism.characteristic_length();
    const PathCheck check = verify_path(settings.exact_evaluator(), schedule.path, verification_step(rho), query.start,
                                        query.goal);
    if (!check.ok) throw Error(Error::Kind::Internal, "plan", "the schedule path failed the final re-check: " + check.reason);
    if (!start_modes.contains(schedule.path.waypoints.front().mode) ||
        !goal_modes.contains(schedule.path.waypoints.back().mode))
        throw Error(Error::Kind::Internal, "plan", "the schedule path starts or ends in a mode not asked for");
    result.status = PlanStatus::Solved;
    result.cost = schedule.path.cost(rho, settings.switch_cost);
    result.time_to_first_s = result.planning_time_s;
    result.simplified = false;
    result.take_checked_path(std::move(schedule.path), check, rho);
    return result;
}

}  // namespace vam
