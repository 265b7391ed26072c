#include "bench_run.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "vam/planner/objective.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/roadmap.hpp"
#include "vam/planner/simplify.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"
#include "vam/path/verify.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace vam::bench {
namespace {

using planner::ModeStateSpace;

const char* const kStatusNames[] = {"solved", "no_path", "not_applicable", "error", "crash"};

// Keeps a checker's answer to the states of one mode: the roadmap, asking the checker
// mode by mode, then builds vertices of that mode only and never switches.
class OneModeChecker : public ob::StateValidityChecker {
public:
    OneModeChecker(ob::SpaceInformation* si, ob::StateValidityCheckerPtr inner, ActuatingMode mode)
        : ob::StateValidityChecker(si), inner_(std::move(inner)), mode_(mode) {}
    bool isValid(const ob::State* s) const override { return ModeStateSpace::mode(s) == mode_ && inner_->isValid(s); }
    double clearance(const ob::State* s) const override { return inner_->clearance(s); }

private:
    ob::StateValidityCheckerPtr inner_;
    ActuatingMode mode_;
};

double resident_mb() {
    std::ifstream statm("/proc/self/statm");
    long size = 0, resident = 0;
    statm >> size >> resident;
    return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

/// Default settings with the query's scene, if it has one.
vam::PlanningSettings query_settings(const Query& q) {
    vam::PlanningSettings settings;
    if (!q.scene_path.empty()) settings.scene = std::make_shared<const Scene>(Scene::load(q.scene_path));
    return settings;
}

void set_message(RunRecord& r, const std::string& text) {
    std::snprintf(r.message, sizeof r.message, "%s", text.c_str());
}

// The vamrm planner with every state kept to one mode, on the space, checkers and
// objective plan() uses; simplified and re-checked like plan()'s paths.
vam::PlanResult plan_one_mode(const Query& q, ActuatingMode mode, std::uint32_t seed, double time_limit_s) {
    const vam::PlanningSettings settings = query_settings(q);
    const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    ompl::msg::setLogLevel(level);
    const ob::SpaceInformationPtr si = planner::make_space_information(settings);
    si->setStateValidityChecker(std::make_shared<OneModeChecker>(si.get(), si->getStateValidityChecker(), mode));
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si), goal(si);
    ModeStateSpace::set(start.get(), q.start, mode);
    ModeStateSpace::set(goal.get(), q.goal, mode);
    pdef->setStartAndGoalStates(start, goal);
    pdef->setOptimizationObjective(planner::make_objective("length", si, settings.switch_cost));
    auto roadmap = std::make_shared<planner::ModeSwitchingRoadmap>(si);
    roadmap->setProblemDefinition(pdef);
    roadmap->setup();
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = roadmap->solve(ob::timedPlannerTerminationCondition(time_limit_s));
    vam::PlanResult r;
    r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) return r;
    const auto& states = pdef->getSolutionPath()->as<og::PathGeometric>()->getStates();
    for (const ob::State* s : states) r.path.waypoints.push_back({ModeStateSpace::pose(s), ModeStateSpace::mode(s)});
    const vam::ModePath simplified = planner::simplify_path(settings, r.path);
    const ModeEvaluator exact = settings.exact_evaluator();
    if (vam::verify_path(exact, simplified, 0.0, q.start, q.goal).ok) r.path = simplified;
    const double rho = settings.mechanism.characteristic_length();
    r.status = vam::PlanStatus::Solved;
    r.cost = r.path.cost(rho, settings.switch_cost);
    r.length = r.path.length(rho);
    r.switches = r.path.switches();
    r.clutch_changes = r.path.clutch_changes();
    r.time_to_first_s = roadmap->timeToFirstSolution();
    return r;
}

RunRecord run_here(const Query& q, const PlannerConfig& config, std::uint32_t seed, double time_limit_s) {
    RunRecord rec;
    const double base_mb = resident_mb();
    const auto t0 = std::chrono::steady_clock::now();
    try {
        vam::PlanResult r;
        if (config.single_mode) {
            if (!(q.start_modes & q.goal_modes).contains(*config.single_mode)) {
                rec.status = RunStatus::NotApplicable;
                set_message(rec, "the mode is not valid at both ends");
                return rec;
            }
            r = plan_one_mode(q, *config.single_mode, seed, time_limit_s);
        } else {
            planner::PlanRequest req;
            req.start = q.start;
            req.goal = q.goal;
            req.planner = config.planner;
            req.time_limit_s = time_limit_s;
            req.seed = seed;
            req.settings = query_settings(q);
            r = planner::plan(req);
        }
        rec.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rec.status = r.status == vam::PlanStatus::Solved ? RunStatus::Solved : RunStatus::NoPath;
        if (rec.status == RunStatus::Solved) {
            // vam-bench's own re-check of every path a planner emits, at the step of
            // docs/conventions.md section 5.
            const vam::PlanningSettings settings = query_settings(q);
            const ModeEvaluator exact = settings.exact_evaluator();
            const vam::PathCheck check = vam::verify_path(exact, r.path, 0.0, q.start, q.goal);
            rec.verified = check.ok && (!config.single_mode || r.switches == 0);
            if (!check.ok) set_message(rec, "re-check failed: " + check.reason);
            rec.first_s = r.time_to_first_s;
            rec.cost = r.cost;
            rec.length = r.length;
            rec.switches = r.switches;
            rec.clutch_changes = r.clutch_changes;
        }
    } catch (const std::exception& e) {
        rec.status = RunStatus::Error;
        set_message(rec, e.what());
    }
    struct rusage usage {};
    getrusage(RUSAGE_SELF, &usage);
    rec.memory_mb = std::max(0.0, static_cast<double>(usage.ru_maxrss) / 1024.0 - base_mb);
    return rec;
}

}  // namespace

const char* to_string(RunStatus status) { return kStatusNames[static_cast<int>(status)]; }

RunRecord run_isolated(const Query& query, const PlannerConfig& config, std::uint32_t seed, double time_limit_s) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        close(fds[0]);
        alarm(static_cast<unsigned>(std::ceil(3.0 * time_limit_s)) + 60);  // a hang ends as a crash
        const RunRecord rec = run_here(query, config, seed, time_limit_s);
        const ssize_t n = write(fds[1], &rec, sizeof rec);
        _exit(n == static_cast<ssize_t>(sizeof rec) ? 0 : 1);
    }
    close(fds[1]);
    RunRecord rec;
    std::size_t got = 0;
    auto* bytes = reinterpret_cast<char*>(&rec);
    while (got < sizeof rec) {
        const ssize_t n = read(fds[0], bytes + got, sizeof rec - got);
        if (n <= 0) break;
        got += static_cast<std::size_t>(n);
    }
    close(fds[0]);
    int status = 0;
    struct rusage usage {};
    wait4(pid, &status, 0, &usage);
    if (got != sizeof rec || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        rec = RunRecord{};
        rec.status = RunStatus::Crash;
        set_message(rec, WIFSIGNALED(status) ? std::string("killed by signal ") + strsignal(WTERMSIG(status))
                                             : std::string("the run's process failed"));
    }
    return rec;
}

}  // namespace vam::bench
