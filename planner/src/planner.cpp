// plan(): from a request to a re-checked path.

#include "vam/planner/planner.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <utility>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Time.h>

#include "planner_internal.hpp"
#include "vam/base/error.hpp"
#include "vam/base/number_text.hpp"
#include "vam/path/along.hpp"
#include "vam/base/deadline.hpp"
#include "vam/planner/duration.hpp"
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
/// Ends at the deadline `seconds` from now; unlike OMPL's timed condition, whose
/// now + seconds overflows the clock beyond ~292 years, a huge budget never ends early.
ob::PlannerTerminationCondition deadline_condition(double seconds) {
    const Deadline deadline = Deadline::after(seconds);
    return ob::PlannerTerminationCondition([deadline] { return deadline.expired(); });
}

ob::PlannerTerminationCondition iteration_condition(std::size_t iterations) {
    auto count = std::make_shared<std::atomic<std::size_t>>(0);
    return ob::PlannerTerminationCondition([count, iterations] { return ++*count > iterations; });
}

/// What ended a run early: its wall-clock cap or its cancel flag (PlanRequest).
enum class EarlyStop { None, WallCap, Cancelled };

/// The request's budget (its iterations, or its time), ended earlier by its wall-clock
/// cap or its cancel flag, which `stop` records. Without either it is the budget alone.
ob::PlannerTerminationCondition budget_condition(const PlanRequest& request,
                                                 const std::shared_ptr<std::atomic<EarlyStop>>& stop) {
    ob::PlannerTerminationCondition budget = request.iterations > 0 ? iteration_condition(request.iterations)
                                                                    : deadline_condition(request.time_limit_s);
    if (!request.cancel && !(request.max_wall_time_s > 0.0)) return budget;
    const Deadline cap = Deadline::after(request.max_wall_time_s > 0.0 ? request.max_wall_time_s : HUGE_VAL);
    return ob::PlannerTerminationCondition([budget, cap, cancel = request.cancel, stop] {
        if (cancel && cancel->load(std::memory_order_relaxed)) {
            *stop = EarlyStop::Cancelled;
            return true;
        }
        if (cap.expired()) {
            *stop = EarlyStop::WallCap;
            return true;
        }
        return budget.eval();
    });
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

// Raw solutions up to this factor above the best simplified cost are still simplified:
// shortcuts take a few per cent off a roadmap path, so one a little above can still end
// below (on the demonstration query 1.0 gave 5.822, 1.02 and 1.05 give 5.809); far
// above, they only cost time (every one simplified: 16 s after a 1 s budget on scene
// query s14; with 1.05, 3.3 s; with 1.02, 1.1 s).
constexpr double kSimplifyWindow = 1.02;

/// Whether plan() simplifies the request's path: shortcutting towards the thresholds
/// would undo what the clearance objective bought.
bool simplifies(const PlanRequest& request) { return request.simplify && request.objective == Objective::Length; }

/// `torque_share`: under the duration objective, the search cost that also weighs each
/// mode's static torque share (DurationBoundObjective). `until_first`: the run ends at its
/// first solution (the planner's first improving solution, or an exact one in the problem
/// definition), or at the request's budget.
detail::PlannerRun run_ompl_planner(const PlanRequest& request, ModeSet start_modes, ModeSet goal_modes,
                                    bool torque_share = false, bool until_first = false) {
    const PlanningSettings& settings = request.settings;
    const ob::SpaceInformationPtr si = make_space_information(settings);
    if (!planner_info(request.planner).plans_switches) {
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
    if (request.objective == Objective::Duration) {
        pdef->setOptimizationObjective(
            std::make_shared<DurationBoundObjective>(si, settings.mechanism, *request.timing, torque_share));
    } else {
        pdef->setOptimizationObjective(make_objective(request.objective, si, settings.switch_cost));
    }

    detail::PlannerRun run;
    ompl::time::point t0 = ompl::time::now();
    // vamrm (whose callback lists start to goal): each improving solution is simplified as
    // it arrives, within the planning budget, unless its raw cost is kSimplifyWindow or
    // more times the best simplified cost so far. That rule depends only on the run's history, so a longer
    // run (same seed) makes the same choices over a shorter run's solutions and then
    // more: its best simplified cost is never higher (checked_path).
    const bool simplify_improvements = request.planner == PlannerKind::Vamrm && simplifies(request);
    const auto first_found = std::make_shared<std::atomic<bool>>(false);
    const double rho = settings.mechanism.characteristic_length();
    double best_simplified = std::numeric_limits<double>::infinity();
    pdef->setIntermediateSolutionCallback([&](const ob::Planner*, const std::vector<const ob::State*>& states,
                                              const ob::Cost) {
        if (run.time_to_first_s < 0.0) run.time_to_first_s = ompl::time::seconds(ompl::time::now() - t0);
        first_found->store(true, std::memory_order_relaxed);
        if (!simplify_improvements) return;
        ModePath path;
        for (const ob::State* s : states) path.waypoints.push_back({ModeStateSpace::pose(s), ModeStateSpace::mode(s)});
        if (!(path.cost(rho, settings.switch_cost) < kSimplifyWindow * best_simplified)) return;
        ModePath simplified = detail::simplify_for_plan(path, settings, request.seed);
        best_simplified = std::min(best_simplified, simplified.cost(rho, settings.switch_cost));
        run.improvements.push_back(std::move(simplified));
    });

    ob::PlannerPtr planner = detail::make_ompl_planner(request.planner, si);
    if (!planner) throw Error(Error::Kind::Internal, "planner", "\"" + to_string(request.planner) + "\" is not an OMPL planner");
    // The memory budget is vamrm's declared parameter; an explicit planner parameter wins.
    if (planner->params().hasParam("max_memory_mb")) {
        planner->params().setParam("max_memory_mb", number_text(request.max_memory_mb));  // reads back exactly
    }
    detail::apply_planner_params(*planner, request.planner_params);
    planner->setProblemDefinition(pdef);
    planner->setup();
    const auto stop = std::make_shared<std::atomic<EarlyStop>>(EarlyStop::None);
    const ob::PlannerTerminationCondition budget = budget_condition(request, stop);
    const ob::PlannerTerminationCondition ptc =
        until_first ? ob::PlannerTerminationCondition([budget, first_found, pdef] {
            return first_found->load(std::memory_order_relaxed) || pdef->hasExactSolution() || budget.eval();
        })
                    : budget;
    t0 = ompl::time::now();
    const ob::PlannerStatus status = planner->solve(ptc);
    run.planning_time_s = ompl::time::seconds(ompl::time::now() - t0);

    if (auto* roadmap = dynamic_cast<ModeSwitchingRoadmap*>(planner.get())) {
        run.memory_mb = static_cast<double>(roadmap->peakMemoryBytes()) / 1e6;
        run.pruned_poses = roadmap->prunedPoseCount();
    }
    run.solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
    if (!run.solved) {
        run.time_to_first_s = -1.0;
        const EarlyStop early = *stop;
        run.reason = to_string(request.planner) + " found no path " +
                     (early == EarlyStop::Cancelled ? std::string("before it was cancelled")
                      : early == EarlyStop::WallCap ? "within the cap of " + number_text(request.max_wall_time_s) + " s"
                                                    : "within " + (request.iterations > 0
                                                                       ? std::to_string(request.iterations) + " iterations"
                                                                       : number_text(request.time_limit_s) + " s")) +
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

/// The path to return: the cheapest simplified candidate that passes the exact re-check,
/// else the planner's own when that passes; never one that fails. The candidates are
/// the planner's final path simplified and, for vamrm, the improving solutions it
/// simplified while planning: the simplifier is greedy, so a cheaper raw path can
/// simplify to a costlier one, and taking the best of them makes a longer budget (same
/// seed) never end worse, since it passes through every solution a shorter one found.
ModePath checked_path(const PlanRequest& request, const std::string& name, const detail::PlannerRun& run,
                      const ModeEvaluator& exact, bool simplify, PathCheck& check, bool& simplified) {
    const ModePath& raw = run.path;
    const double step = verification_step(request.settings.mechanism.characteristic_length());
    if (simplify) {
        const double rho = request.settings.mechanism.characteristic_length();
        const double switch_cost = request.settings.switch_cost;
        std::vector<std::pair<double, ModePath>> better;
        if (run.improvements.empty()) {
            ModePath s = detail::simplify_for_plan(raw, request.settings, request.seed);
            better.emplace_back(s.cost(rho, switch_cost), std::move(s));
        }
        for (const ModePath& p : run.improvements) better.emplace_back(p.cost(rho, switch_cost), p);
        std::stable_sort(better.begin(), better.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& [cost, path] : better) {
            check = verify_path(exact, path, step, request.start, request.goal);
            if (check.ok) {
                simplified = true;
                return path;
            }
        }
    }
    check = verify_path(exact, raw, step, request.start, request.goal);
    if (!check.ok) {
        throw Error(Error::Kind::Internal, "plan",
                    "the " + name + " path failed the final re-check: " + check.reason);
    }
    simplified = false;
    return raw;
}

}  // namespace

namespace detail {

PlanResult finish(const PlanRequest& request, const std::string& name, const detail::PlannerRun& run,
                  ModeSet start_modes, ModeSet goal_modes, bool simplify) {
    const PlanningSettings& settings = request.settings;
    PlanResult result;
    result.planner = name;
    result.seed = request.seed;
    result.switch_cost = settings.switch_cost;
    result.planning_time_s = run.planning_time_s;
    set_planner_memory_mb(result, run.memory_mb);
    result.max_memory_mb = request.max_memory_mb;
    set_pruned_poses(result, run.pruned_poses);
    if (run.lattice) set_lattice_spacing(result, *run.lattice);
    if (!run.solved) {
        result.reason = run.reason;
        return result;
    }
    const ModeEvaluator exact = settings.exact_evaluator();
    PathCheck check;
    ModePath path = checked_path(request, name, run, exact, simplify, check, result.simplified);
    if (!start_modes.contains(path.waypoints.front().mode) || !goal_modes.contains(path.waypoints.back().mode)) {
        throw Error(Error::Kind::Internal, "plan",
                    "the " + name + " path starts or ends in a mode not asked for");
    }
    const double rho = settings.mechanism.characteristic_length();
    result.status = PlanStatus::Solved;
    result.cost = path.cost(rho, settings.switch_cost);
    result.time_to_first_s = run.time_to_first_s;
    result.take_checked_path(std::move(path), check, rho);
    return result;
}

}  // namespace detail

PlanRequest demonstration_request() {
    PlanRequest r;
    r.start = Pose{4.2, 0.25, deg_to_rad(10.0)};
    r.goal = Pose{7.65, 3.6, deg_to_rad(10.0)};
    return r;
}


namespace {

/// The modes of a given pose path (request.along), scheduled rather than planned: the
/// path layer's plan_along(), which needs no planner; the request's memory budget is
/// reported as every plan's.
PlanResult schedule_along(const PlanRequest& r) {
    if (!r.planner_params.empty()) {
        throw_invalid("planner_params." + r.planner_params.begin()->first,
                      "a pose path is scheduled, not planned: planner parameters do not apply");
    }
    PlanResult result = plan_along(r, r.settings);
    result.max_memory_mb = r.max_memory_mb;
    return result;
}

}  // namespace

PlanResult plan(const PlanRequest& request) {
    request.validate();
    if (!request.along.empty()) return schedule_along(request);
    const PlanningSettings& settings = request.settings;
    const ModeSet start_modes = detail::endpoint_modes("start", request.start, request.start_mode, settings);
    const ModeSet goal_modes = detail::endpoint_modes("goal", request.goal, request.goal_mode, settings);
    if (request.objective == Objective::Duration) {
        // OMPL's planners (vamrm among them) also search by the duration estimate, and
        // with a torque limit by the estimate that weighs the static torques too; the
        // lattice only contributes its length plans.
        detail::BoundPlanner bound;
        const auto& dynamics = settings.mechanism.geometry().dynamics;
        const bool torque_limit = dynamics && dynamics->max_torque;
        if (request.planner != PlannerKind::Lattice) {
            bound = [&](const PlanRequest& r, int search, bool until_first) {
                const bool torque_share = search == 1;
                seed_ompl(r.seed);
                const detail::PlannerRun run = run_ompl_planner(r, start_modes, goal_modes, torque_share, until_first);
                const std::string name = to_string(r.planner);
                const std::string what = torque_share ? "duration estimate with torques" : "duration estimate";
                std::vector<std::pair<PlanResult, std::string>> out;
                out.emplace_back(detail::finish(r, name, run, start_modes, goal_modes, false), what);
                if (r.simplify && run.solved) {  // shortcut by length, then timed like the rest
                    PlanRequest by_length = r;
                    by_length.objective = Objective::Length;
                    out.emplace_back(detail::finish(by_length, name, run, start_modes, goal_modes, true),
                                     what + ", simplified");
                }
                return out;
            };
        }
        return detail::plan_by_duration(request, [](const PlanRequest& r) { return plan(r); }, bound,
                                        torque_limit ? 2 : 1);
    }

    // Before anything that draws: the space's samplers, the planner, its structures.
    seed_ompl(request.seed);
    const detail::PlannerRun run = request.planner == PlannerKind::Lattice
                                       ? detail::run_lattice(request, start_modes, goal_modes)
                                       : run_ompl_planner(request, start_modes, goal_modes);
    return detail::finish(request, to_string(request.planner), run, start_modes, goal_modes, simplifies(request));
}

}  // namespace vam::planner
