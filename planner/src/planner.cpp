// plan(): from a request to a re-checked path.

#include "vam/planner/planner.hpp"

#include <atomic>
#include <memory>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Time.h>

#include "planner_internal.hpp"
#include "vam/kinematics/error.hpp"
#include "vam/planner/objective.hpp"
#include "vam/planner/roadmap.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace vam::planner {
namespace {

// Share of the samples with which OMPL's planners are offered a switch.
constexpr double kSwitchProposalRate = 0.1;

/// Counts its evaluations: planners evaluate the condition once per iteration, so
/// this bounds the work without a clock.
ob::PlannerTerminationCondition iteration_condition(std::size_t iterations) {
    auto count = std::make_shared<std::atomic<std::size_t>>(0);
    return ob::PlannerTerminationCondition([count, iterations] { return ++*count > iterations; });
}

/// OMPL reports re-seeding after earlier draws as an error, but re-seeding is exactly
/// what makes repeated plan() calls in one process reproducible: every generator
/// created afterwards is seeded from the new seed. Silence that one message.
void seed_ompl(std::uint32_t seed) {
    const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    ompl::msg::setLogLevel(level);
}

detail::PlannerRun run_ompl_planner(const PlanRequest& request, ModeSet start_modes, ModeSet goal_modes) {
    const PlanningSettings& settings = request.settings;
    const ob::SpaceInformationPtr si = make_space_information(settings);
    if (request.planner != "vamrm") {
        detail::use_switch_proposing_sampler(
            si, settings.planning_evaluator(),
            kSwitchProposalRate);
    }
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::State* s = si->allocState();
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (!start_modes.contains(m)) continue;
        ModeStateSpace::set(s, request.start, m);
        pdef->addStartState(s);
    }
    si->freeState(s);
    pdef->setGoal(detail::make_mode_goal(si, request.goal, goal_modes));
    pdef->setOptimizationObjective(make_objective(request.objective, si, settings.switch_cost));

    detail::PlannerRun run;
    ompl::time::point t0 = ompl::time::now();
    pdef->setIntermediateSolutionCallback([&run, &t0](const ob::Planner*, const std::vector<const ob::State*>&,
                                                      const ob::Cost) {
        if (run.time_to_first_s < 0.0) run.time_to_first_s = ompl::time::seconds(ompl::time::now() - t0);
    });

    ob::PlannerPtr planner = detail::make_ompl_planner(request.planner, si);
    if (!planner) throw Error(Error::Kind::Internal, "planner", "\"" + request.planner + "\" is not an OMPL planner");
    planner->setProblemDefinition(pdef);
    planner->setup();
    const ob::PlannerTerminationCondition ptc = request.iterations > 0
                                                    ? iteration_condition(request.iterations)
                                                    : ob::timedPlannerTerminationCondition(request.time_limit_s);
    t0 = ompl::time::now();
    const ob::PlannerStatus status = planner->solve(ptc);
    run.planning_time_s = ompl::time::seconds(ompl::time::now() - t0);

    run.solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
    if (!run.solved) {
        run.time_to_first_s = -1.0;
        run.reason = request.planner + " found no path within " +
                     (request.iterations > 0 ? std::to_string(request.iterations) + " iterations"
                                             : std::to_string(request.time_limit_s) + " s") +
                     " (" + status.asString() + ")";
        return run;
    }
    run.path = detail::to_mode_path(*pdef->getSolutionPath()->as<og::PathGeometric>());
    if (auto* roadmap = dynamic_cast<ModeSwitchingRoadmap*>(planner.get())) {
        run.time_to_first_s = roadmap->timeToFirstSolution();
    }
    // Planners that stop at their first solution report none in between.
    if (run.time_to_first_s < 0.0) run.time_to_first_s = run.planning_time_s;
    return run;
}

/// The path to return: simplified when that passes the exact re-check, else the
/// planner's own when that passes; never one that fails.
ModePath checked_path(const PlanRequest& request, const ModePath& raw, const ModeEvaluator& exact, bool simplify,
                      PathCheck& check, bool& simplified) {
    const double step = verification_step(request.settings.mechanism.characteristic_length());
    if (simplify) {
        ModePath better = detail::simplify_for_plan(raw, request.settings, request.seed);
        check = verify_path(exact, better, step, request.start, request.goal);
        if (check.ok) {
            simplified = true;
            return better;
        }
    }
    check = verify_path(exact, raw, step, request.start, request.goal);
    if (!check.ok) {
        throw Error(Error::Kind::Internal, "plan",
                    "the " + request.planner + " path failed the final re-check: " + check.reason);
    }
    simplified = false;
    return raw;
}

/// Re-checks a run's path and reports it; `simplify` is off when the path's shape is
/// the point (a given pose path, a clearance-seeking path).
PlanResult finish(const PlanRequest& request, const detail::PlannerRun& run, ModeSet start_modes,
                  ModeSet goal_modes, bool simplify) {
    const PlanningSettings& settings = request.settings;
    PlanResult result;
    result.planner = request.planner;
    result.seed = request.seed;
    result.switch_cost = settings.switch_cost;
    result.planning_time_s = run.planning_time_s;
    if (!run.solved) {
        result.reason = run.reason;
        return result;
    }
    const ModeEvaluator exact = settings.exact_evaluator();
    PathCheck check;
    result.path = checked_path(request, run.path, exact, simplify, check, result.simplified);
    const ModePath& path = result.path;
    if (!start_modes.contains(path.waypoints.front().mode) || !goal_modes.contains(path.waypoints.back().mode)) {
        throw Error(Error::Kind::Internal, "plan",
                    "the " + request.planner + " path starts or ends in a mode not asked for");
    }
    const double rho = settings.mechanism.characteristic_length();
    result.status = PlanStatus::Solved;
    result.length = path.length(rho);
    result.switches = path.switches();
    result.clutch_changes = path.clutch_changes();
    result.cost = path.cost(rho, settings.switch_cost);
    result.time_to_first_s = run.time_to_first_s;
    result.min_inv_kappa = check.min_inv_kappa;
    result.min_inv_kappa_at = check.min_inv_kappa_at;
    result.max_psi_deg = check.max_psi_deg;
    result.max_psi_at = check.max_psi_at;
    return result;
}

}  // namespace

PlanRequest demonstration_request() {
    PlanRequest r;
    r.start = Pose{4.2, 0.25, deg_to_rad(10.0)};
    r.goal = Pose{7.65, 3.6, deg_to_rad(10.0)};
    return r;
}

std::string to_string(PlanStatus status) { return status == PlanStatus::Solved ? "solved" : "no_path"; }

PlanResult plan(const PlanRequest& request) {
    request.validate();
    const PlanningSettings& settings = request.settings;
    const ModeSet start_modes = detail::endpoint_modes("start", request.start, request.start_mode, settings);
    const ModeSet goal_modes = detail::endpoint_modes("goal", request.goal, request.goal_mode, settings);

    // Before anything that draws: the space's samplers, the planner, its structures.
    seed_ompl(request.seed);
    const detail::PlannerRun run = request.planner == "lattice"
                                       ? detail::run_lattice(request, start_modes, goal_modes)
                                       : run_ompl_planner(request, start_modes, goal_modes);
    // Shortcutting towards the thresholds would undo what the clearance objective bought.
    return finish(request, run, start_modes, goal_modes, request.simplify && request.objective == "length");
}

PlanResult plan_along(const PlanRequest& request, const std::vector<Pose>& poses) {
    if (poses.size() < 2) throw_invalid("poses", "a pose path needs at least two poses");
    PlanRequest r = request;
    r.start = poses.front();
    r.goal = poses.back();
    r.planner = "schedule";
    r.validate_values();
    for (std::size_t i = 0; i < poses.size(); ++i) {
        const std::string what = "pose " + std::to_string(i + 1);
        const std::optional<ActuatingMode> mode =
            i == 0 ? r.start_mode : i + 1 == poses.size() ? r.goal_mode : std::nullopt;
        detail::endpoint_modes(what, poses[i], mode, r.settings);
    }
    const ModeSet start_modes = detail::endpoint_modes("start", r.start, r.start_mode, r.settings);
    const ModeSet goal_modes = detail::endpoint_modes("goal", r.goal, r.goal_mode, r.settings);
    return finish(r, detail::run_schedule(r, poses), start_modes, goal_modes, false);
}

}  // namespace vam::planner
