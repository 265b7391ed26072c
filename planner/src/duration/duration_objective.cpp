// The duration objective (docs/planner.md, "Plans chosen by duration"): candidate plans
// from a search by a cheap time estimate and from the length objective at several switch
// costs under both schedules, each re-checked, timed exactly; the fastest is returned.

#include "vam/planner/duration.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <ctime>

#include "duration_internal.hpp"
#include "planner_internal.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/base/number_text.hpp"
#include "vam/base/deadline.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/duration_cache.hpp"
#include "vam/planner/plan_report.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/trajectory/time_schedule.hpp"

namespace ob = ompl::base;

namespace vam::planner {
namespace {

/// The most rough timings a refinement of the fastest candidate makes.
constexpr int kRefineTimings = 160;
/// The rough timing's grid spacing, in the request's: several times cheaper than the
/// exact timing, and within a few per cent of it.
constexpr double kRoughGridFactor = 2.0;
/// Under a wall-clock cap, the most of it the planner runs take together: the rest is
/// left to the timings and the refinement.
constexpr double kRunShareOfCap = 0.6;
/// Under a time budget, a search by the estimate's share of it against a sweep run's.
constexpr double kBoundRunWeight = 4.0;
/// With a torque limit, under a time budget: the shares of the search weighing the static
/// torques, of the plain search by the estimate and of each sweep run (together as many
/// as the four-to-one shares of two searches and four sweep runs). The search with
/// torques gives the fastest paths on the dynamic queries, and only after some hundred
/// milliseconds of search on the upright table-top (with a tenth of that it gives a path
/// twice as slow): it takes most of a short budget.
constexpr double kTorqueRunWeight = 8.0, kPlainRunWeight = 2.0, kSweepRunWeight = 0.5;

/// Under a wall-clock cap and a time budget, the first search's budget, s: a quick run that
/// ends at its first path (the planner's first path comes within a few milliseconds, at
/// most about 10 on the committed dynamic queries), which the coarse timing below times at
/// once: the first plan that can be returned. (Runs of 2, then 6, then 20 ms, each to its
/// end, lost the first runs' time where the first path took longer: 4 of the 54 dynamic
/// queries missed 10 ms so.)
constexpr double kFirstRunBudget = 0.02;
/// The coarse timing of that first path (duration_first_timing): the request's timing on
/// a grid of at least this spacing and at most this many points a rest-to-rest piece.
constexpr double kCoarseGridStep = 0.05;
constexpr int kCoarseGridPerMotion = 10;
/// Under a wall-clock cap, the refinement's moves stop this many exact timings of the
/// best path (wall-clock, as measured when it was timed) before the cap, so that the pass
/// under way is still timed exactly.
constexpr double kConfirmReserve = 2.0;
/// Under a wall-clock cap of at most kShortCapS and a time budget, the rough timing's grid: at least this
/// spacing, at most this many points a rest-to-rest piece (cheaper and less exact than
/// the rough timing above; a move it keeps is still confirmed by the exact timing).
constexpr double kShortCapS = 2.0;
constexpr double kShortCapRoughGridStep = 0.02;
constexpr int kShortCapRoughGridPerMotion = 20;

/// This thread's CPU time, s.
double thread_cpu_s() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// The actuated joints of `mode` at `pose`; false when the pose is not reachable.
bool mode_joints(const Mechanism& m, const Pose& pose, ActuatingMode mode, std::array<double, 3>& q) {
    Posture posture;
    if (!inverse_kinematics(m, pose, posture)) return false;
    q = actuated_joints(m, posture, mode);
    return true;
}

/// The joint change from a to b, each wrapped into (-pi, pi].
std::array<double, 3> joint_change(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    std::array<double, 3> d{};
    for (int i = 0; i < 3; ++i) d[i] = std::remainder(b[i] - a[i], 2.0 * M_PI);
    return d;
}

/// A lower bound of the duration of every schedule the schedule by time may return for
/// `path` (switch spacing 0: its runs start and end at the path's distinct poses, the
/// given schedule among them): the least, over every mode sequence of runs between those
/// poses (validity not checked: a relaxation), of what duration_lower_bound gives such a
/// path, each run's rest-to-rest time over its joints' net travel plus one hold per
/// switch. The rest-to-rest time is concave and 0 at 0, so one run never costs more
/// than the pieces it may be cut into. 0 when a pose is not reachable (no pruning).
double reschedule_lower_bound(const PlanningSettings& settings, const ModePath& path, const TrajectoryOptions& timing,
                              std::optional<ActuatingMode> start_mode, std::optional<ActuatingMode> goal_mode) {
    std::vector<Pose> poses;
    for (const Waypoint& w : path.waypoints) {
        const Pose& p = w.pose;
        if (!poses.empty() && poses.back().x == p.x && poses.back().y == p.y && poses.back().phi == p.phi) continue;
        poses.push_back(p);
    }
    const std::size_t n = poses.size();
    if (n < 2) return 0.0;
    const double v = deg_to_rad(timing.max_velocity_deg_s), a = deg_to_rad(timing.max_acceleration_deg_s2);
    constexpr double inf = std::numeric_limits<double>::infinity();
    // net[k][m][i]: joint i's travel in mode m from pose 0 to pose k (sums of wrapped steps).
    std::vector<std::array<std::array<double, 3>, 8>> net(n);
    std::array<std::array<double, 3>, 8> prev{};
    for (std::size_t k = 0; k < n; ++k) {
        Posture posture;
        if (!inverse_kinematics(settings.mechanism, poses[k], posture)) return 0.0;
        for (const ActuatingMode& m : all_actuating_modes()) {
            const std::size_t mi = static_cast<std::size_t>(m.number() - 1);
            const std::array<double, 3> q = actuated_joints(settings.mechanism, posture, m);
            for (int i = 0; i < 3; ++i)
                net[k][mi][i] = k == 0 ? 0.0 : net[k - 1][mi][i] + std::remainder(q[i] - prev[mi][i], 2.0 * M_PI);
            prev[mi] = q;
        }
    }
    // best[k][m]: the least bound of poses 0..k whose last run, in mode m, ends at k.
    std::vector<std::array<double, 8>> best(n);
    for (auto& b : best) b.fill(inf);
    for (std::size_t k = 1; k < n; ++k)
        for (std::size_t m = 0; m < 8; ++m)
            for (std::size_t j = 0; j < k; ++j) {
                double start = inf;
                if (j == 0) start = !start_mode || static_cast<std::size_t>(start_mode->number() - 1) == m ? 0.0 : inf;
                else
                    for (std::size_t p = 0; p < 8; ++p)
                        if (p != m) start = std::min(start, best[j][p] + timing.switch_duration_s);
                if (!(start < best[k][m])) continue;
                double run = 0.0;
                for (int i = 0; i < 3; ++i)
                    run = std::max(run, rest_to_rest_time(std::abs(net[k][m][i] - net[j][m][i]), v, a));
                best[k][m] = std::min(best[k][m], start + run);
            }
    double out = inf;
    for (std::size_t m = 0; m < 8; ++m)
        if (!goal_mode || static_cast<std::size_t>(goal_mode->number() - 1) == m) out = std::min(out, best[n - 1][m]);
    return out;
}

}  // namespace

const std::vector<double>& duration_sweep_switch_costs() {
    static const std::vector<double> costs{0.1, 1.0, 3.0, 10.0};
    return costs;
}

TrajectoryOptions duration_first_timing(const TrajectoryOptions& timing) {
    TrajectoryOptions t = timing;
    t.grid_step = std::max(timing.grid_step, kCoarseGridStep);
    t.grid_per_motion = std::min(timing.grid_per_motion, kCoarseGridPerMotion);
    return t;
}

double rest_to_rest_time(double distance, double v, double a) {
    if (!(distance > 0.0)) return 0.0;
    if (distance >= v * v / a) return distance / v + v / a;
    return 2.0 * std::sqrt(distance / a);
}

double duration_lower_bound(const PlanningSettings& settings, const ModePath& path, const TrajectoryOptions& timing) {
    if (path.waypoints.empty()) throw_invalid("path", "is empty");
    const Mechanism& m = settings.mechanism;
    // Each joint under its own limits.
    const std::array<double, 3> v_deg = timing.velocity_limits_deg_s(), a_deg = timing.acceleration_limits_deg_s2();
    double total = 0.0;
    std::array<double, 3> travel{};  // net travel of each joint along the current run
    std::array<double, 3> q_prev{};
    const auto joints = [&](const Waypoint& w) {
        std::array<double, 3> q{};
        if (!mode_joints(m, w.pose, w.mode, q)) throw_invalid("path", reachability(m, w.pose).describe());
        return q;
    };
    const auto close_run = [&] {
        double run = 0.0;
        for (int i = 0; i < 3; ++i)
            run = std::max(run, rest_to_rest_time(std::abs(travel[i]), deg_to_rad(v_deg[i]), deg_to_rad(a_deg[i])));
        total += run;
        travel = {};
    };
    q_prev = joints(path.waypoints.front());
    for (std::size_t k = 1; k < path.waypoints.size(); ++k) {
        const Waypoint& w = path.waypoints[k];
        if (w.mode != path.waypoints[k - 1].mode) {  // a switch: the run ends, the pose holds still
            close_run();
            total += timing.switch_duration_s;
            q_prev = joints(w);
            continue;
        }
        const std::array<double, 3> q = joints(w);
        const std::array<double, 3> d = joint_change(q_prev, q);
        for (int i = 0; i < 3; ++i) travel[i] += d[i];
        q_prev = q;
    }
    close_run();
    return total;
}

DurationBoundObjective::DurationBoundObjective(const ob::SpaceInformationPtr& si, const Mechanism& mechanism,
                                               const TrajectoryOptions& timing, bool torque_share)
    : ob::OptimizationObjective(si), mechanism_(mechanism) {
    if (!si || !dynamic_cast<const ModeStateSpace*>(si->getStateSpace().get()))
        throw_invalid("si", "needs a SpaceInformation on a ModeStateSpace");
    timing.validate();
    const std::array<double, 3> v = timing.velocity_limits_deg_s(), a = timing.acceleration_limits_deg_s2();
    double ramp = 0.0;  // the longest of the joints' stops from full speed
    for (int i = 0; i < 3; ++i) {
        v_[i] = deg_to_rad(v[i]);
        ramp = std::max(ramp, v_[i] / deg_to_rad(a[i]));
    }
    hold_ = timing.switch_duration_s + ramp;
    description_ = "estimated duration: joint travel / velocity limit, + hold and stops per switch";
    const std::optional<DynamicsParameters>& d = mechanism.geometry().dynamics;
    if (torque_share && d && d->max_torque) {
        dynamics_ = std::make_shared<const DynamicsModel>(mechanism_);
        max_torque_ = *d->max_torque;
    }
}

double DurationBoundObjective::torque_factor(const Pose& pose, ActuatingMode mode) const {
    if (!dynamics_) return 1.0;
    const ModeTorques t = static_torques(*dynamics_, data_, pose, mode, Eigen::Vector3d::Zero());
    if (!t.valid()) return 1.0;
    double share = 0.0;
    for (int i = 0; i < 3; ++i) share = std::max(share, std::abs(t.torque[i]) / max_torque_[i]);
    return 1.0 / std::sqrt(std::max(0.05, 1.0 - share));
}

ob::Cost DurationBoundObjective::stateCost(const ob::State*) const { return identityCost(); }

ob::Cost DurationBoundObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
    const ActuatingMode m1 = ModeStateSpace::mode(s1), m2 = ModeStateSpace::mode(s2);
    if (m1 != m2) return ob::Cost(hold_);
    std::array<double, 3> a{}, b{};
    // Sampled states are valid, hence reachable; an unreachable one costs as much as
    // nothing else can.
    if (!mode_joints(mechanism_, ModeStateSpace::pose(s1), m1, a) ||
        !mode_joints(mechanism_, ModeStateSpace::pose(s2), m1, b))
        return infiniteCost();
    double t = 0.0;
    const std::array<double, 3> d = joint_change(a, b);
    for (int i = 0; i < 3; ++i) t = std::max(t, std::abs(d[i]) / v_[i]);
    if (dynamics_ && t > 0.0)
        t *= std::max(torque_factor(ModeStateSpace::pose(s1), m1), torque_factor(ModeStateSpace::pose(s2), m1));
    return ob::Cost(t);
}

ob::Cost DurationBoundObjective::motionCostHeuristic(const ob::State* s1, const ob::State* s2) const {
    if (ModeStateSpace::mode(s1) != ModeStateSpace::mode(s2)) return ob::Cost(hold_);
    Posture p1, p2;
    if (!inverse_kinematics(mechanism_, ModeStateSpace::pose(s1), p1) ||
        !inverse_kinematics(mechanism_, ModeStateSpace::pose(s2), p2))
        return ob::Cost(0.0);
    double best = std::numeric_limits<double>::infinity();
    for (const ActuatingMode& m : all_actuating_modes()) {
        double t = 0.0;
        const std::array<double, 3> d = joint_change(actuated_joints(mechanism_, p1, m), actuated_joints(mechanism_, p2, m));
        for (int i = 0; i < 3; ++i) t = std::max(t, std::abs(d[i]) / v_[i]);
        best = std::min(best, t);
    }
    return ob::Cost(best);
}

namespace detail {

PlanResult plan_by_duration(const PlanRequest& request, const LengthPlanner& length_plan,
                            const BoundPlanner& bound_plan, int bound_searches) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    const TrajectoryOptions& timing = *request.timing;
    const PlanningSettings& settings = request.settings;
    const std::vector<double>& costs = duration_sweep_switch_costs();

    // Each run has the request's budget: the same iterations (so each sweep run is the
    // length objective's own run at that switch cost), or a share of the time: a search
    // by the estimate four times a sweep run's, as their paths win most often, and with a
    // torque limit the search with torques most of it (kTorqueRunWeight); under a
    // wall-clock cap the runs together take at most kRunShareOfCap of it, the rest left
    // to timing, rescheduling and refining the candidates.
    PlanRequest sub = request;
    sub.objective = Objective::Length;
    sub.timing.reset();
    const bool torque_search = bound_plan && bound_searches > 1;
    const auto search_weight = [&](int search) {
        if (!torque_search) return kBoundRunWeight;
        return search == bound_searches - 1 ? kTorqueRunWeight : kPlainRunWeight;
    };
    const double sweep_weight = torque_search ? kSweepRunWeight : 1.0;
    double weights = sweep_weight * static_cast<double>(costs.size());
    for (int search = 0; bound_plan && search < bound_searches; ++search) weights += search_weight(search);
    double run_time = request.time_limit_s;
    if (request.max_wall_time_s > 0.0) run_time = std::min(run_time, kRunShareOfCap * request.max_wall_time_s);
    if (request.iterations == 0) sub.time_limit_s = run_time / weights;
    const Deadline cap = Deadline::after(request.max_wall_time_s > 0.0 ? request.max_wall_time_s : HUGE_VAL);
    // Whether the wall-clock cap or the cancel flag ends the search before the next run;
    // the next run gets the cap's remainder.
    const auto stopped = [&] {
        if (request.cancel && request.cancel->load(std::memory_order_relaxed)) return true;
        if (request.max_wall_time_s > 0.0) {
            const double left = request.max_wall_time_s - elapsed();
            if (!(left > 0.0) || cap.expired()) return true;
            sub.max_wall_time_s = left;
        }
        return false;
    };

    PlanResult best, last;
    double best_duration = std::numeric_limits<double>::infinity();
    DurationChoice choice;
    double first_s = -1.0, memory_mb = 0.0;
    const double cpu0 = thread_cpu_s();
    std::size_t pruned = 0;
    std::string timing_failure;
    // Every candidate path is timed once: switch costs often agree on a path, and the
    // schedule by time times the path it is given and the one it returns.
    TimedPathCache durations(settings, timing);
    // The rough timing that guides the refinement and orders the candidates.
    TrajectoryOptions rough_timing = timing;
    rough_timing.grid_step = kRoughGridFactor * timing.grid_step;
    if (request.iterations == 0 && request.max_wall_time_s > 0.0 && request.max_wall_time_s <= kShortCapS) {
        // Under a short cap the refinement gets some tens of rough timings: coarser ones,
        // the more of them. (Not under an iteration budget, whose plan a cap that does not
        // bite leaves unchanged.)
        rough_timing.grid_step = std::max(rough_timing.grid_step, kShortCapRoughGridStep);
        rough_timing.grid_per_motion = std::min(timing.grid_per_motion, kShortCapRoughGridPerMotion);
    }
    TimedPathCache rough(settings, rough_timing);
    const auto rough_duration = [&](const ModePath& path) {
        try {
            return rough.duration(path);
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
            return std::numeric_limits<double>::infinity();
        }
    };
    // The first path's coarse timing (under a wall-clock cap only).
    const TrajectoryOptions coarse_timing = duration_first_timing(timing);
    // Whether the best so far is the first path timed coarsely.
    bool coarse_best = false;
    // The wall-clock time of the exact timing of the best path so far (of the last such
    // timing made), s: the refinement's moves keep a reserve of it before the cap.
    double best_timing_s = 0.0;
    // Paths already compared, and already rescheduled.
    std::set<std::string> seen, rescheduled;
    const auto key = [](const ModePath& path) {
        std::string k;
        for (const Waypoint& w : path.waypoints) {
            const double v[3] = {w.pose.x, w.pose.y, w.pose.phi};
            k.append(reinterpret_cast<const char*>(v), sizeof v);
            k.push_back(static_cast<char>(w.mode.number()));
        }
        return k;
    };
    const auto consider = [&](const PlanResult& r, const std::string& what) {
        if (r.status != PlanStatus::Solved) return;
        ++choice.candidates;
        // Past the wall-clock cap or the cancel flag, only a first solution is still timed.
        if (std::isfinite(best_duration) && stopped()) {
            ++choice.skipped;
            return;
        }
        if (!seen.insert(key(r.path)).second) {
            ++choice.skipped;
            return;
        }
        std::optional<double> d = durations.find(r.path);  // timed by the schedule by time
        if (!d && !(duration_lower_bound(settings, r.path, timing) < best_duration)) {
            ++choice.skipped;
            return;
        }
        double timing_s = -1.0;  // this exact timing's wall-clock time, when made now
        if (!d) {
            try {
                const double t = elapsed();
                d = durations.duration(r.path);
                timing_s = elapsed() - t;
            } catch (const Error& e) {
                if (e.kind() != Error::Kind::InvalidInput) throw;
                timing_failure = what + ": " + e.reason();
                return;
            }
        }
        ++choice.timed;
        if (choice.first_timed_s < 0.0) {
            choice.first_timed_s = elapsed();
            choice.first_timed_cpu_s = thread_cpu_s() - cpu0;
        }
        if (choice.first_duration_s < 0.0) {
            choice.first_duration_s = *d;
            choice.first_candidate = what;
        }
        if (*d < best_duration || (coarse_best && key(r.path) == key(best.path))) {
            // (The coarsely timed first path, now timed exactly: its cost is then the
            // duration of the trajectory time_parameterize gives it.)
            best_duration = *d;
            best = r;
            choice.candidate = what;
            coarse_best = false;
            if (timing_s >= 0.0) best_timing_s = timing_s;
        }
    };
    // The first path under a wall-clock cap, timed coarsely (a trajectory within every
    // limit): the first plan that can be returned; a later candidate replaces it only when
    // its exact duration is strictly shorter.
    const auto consider_first = [&](const PlanResult& r, const std::string& what) {
        if (r.status != PlanStatus::Solved) return false;
        ++choice.candidates;
        double d = 0.0;
        try {
            d = time_parameterize(settings, r.path, coarse_timing).duration;
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
            timing_failure = what + ": " + e.reason();
            return false;
        }
        ++choice.timed;
        choice.first_timed_s = elapsed();
        choice.first_timed_cpu_s = thread_cpu_s() - cpu0;
        choice.first_duration_s = d;
        best_duration = d;
        best = r;
        choice.candidate = what + ", coarse timing";
        choice.first_candidate = choice.candidate;
        coarse_best = true;
        return true;
    };
    // A path with its modes rescheduled by time (which times it), compared.
    const auto consider_rescheduled = [&](const PlanResult& r, const std::string& what) {
        if (r.status != PlanStatus::Solved || stopped() || !rescheduled.insert(key(r.path)).second) return;
        // Not when no schedule of the path's poses can beat the best so far.
        if (std::isfinite(best_duration) &&
            !(reschedule_lower_bound(settings, r.path, timing, request.start_mode, request.goal_mode) < best_duration))
            return;
        PlanResult by_time = r;
        try {
            // Stopped between two timings by the cap.
            if (!durations.reschedule(request.start_mode, request.goal_mode, by_time, stopped)) return;
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
            return;  // e.g. a path with more candidate poses than the schedule by time takes
        }
        consider(by_time, what + ", schedule time");
    };
    // The best candidate, its poses moved where the exact duration falls; kept only
    // when the exact re-check passes. Once per candidate that became the best.
    std::string refined_candidate;
    const auto refine_best = [&] {
        if (!std::isfinite(best_duration) || stopped() || refined_candidate == choice.candidate) return;
        refined_candidate = choice.candidate;
        ModePath path = best.path;
        double d = best_duration;
        // Under a wall-clock cap the moves stop in time for the pass under way to be
        // timed exactly.
        const auto stop_moves = [&] {
            if (stopped()) return true;
            return request.max_wall_time_s > 0.0 &&
                   elapsed() + kConfirmReserve * best_timing_s > request.max_wall_time_s;
        };
        if (!refine_by_time(settings, durations, rough, path, d, kRefineTimings, stop_moves, stopped)) return;
        const PathCheck check = verify_path(settings.exact_evaluator(), path, 0.0, path.waypoints.front().pose,
                                            path.waypoints.back().pose);
        if (!check.ok) return;
        best.take_checked_path(std::move(path), check, settings.mechanism.characteristic_length());
        best_duration = d;
        coarse_best = false;
        choice.candidate += ", refined by time";
        refined_candidate = choice.candidate;
    };
    const auto ran = [&](const PlanResult& r, double started) {
        last = r;
        memory_mb = std::max(memory_mb, planner_memory_mb(r));
        pruned = std::max(pruned, pruned_poses(r));
        if (r.status == PlanStatus::Solved && first_s < 0.0) first_s = started + r.time_to_first_s;
    };

    // The searches by the estimate first, the plain one (the quicker) first of all (the
    // last path of the first that solved, shortcut when the request simplifies, timed at
    // once: the first solution); the fastest of their paths by the rough timing (under a wall-clock
    // cap: of their shortcut paths, each timed exactly, so that no rough timing of a long
    // path as planned comes before the refinement) is timed and refined before the sweep
    // runs, as it wins most often and the refinement makes the most difference. Then every candidate by its rough duration, most promising first (the
    // best so far then skips most of the rest, and a wall-clock cap cuts the least
    // promising), as planned and rescheduled by time; a new fastest is refined too. Only
    // a strictly shorter duration replaces the best. Without a cap or a cancel, every
    // step is made: the plan depends on the seed and the budget alone.
    std::vector<std::pair<PlanResult, std::string>> found;
    const auto first_timed = [&] {
        if (found.size() == 1 && !std::isfinite(best_duration))
            consider(found.front().first, found.front().second + ", schedule switches");
    };
    // The candidates' indices by their rough durations (ties by the schedules' lower bound).
    const auto by_rough = [&] {
        std::vector<std::tuple<double, double, std::size_t>> order;
        for (std::size_t k = 0; k < found.size(); ++k) {
            const double d = stopped() ? std::numeric_limits<double>::infinity() : rough_duration(found[k].first.path);
            order.emplace_back(d,
                               reschedule_lower_bound(settings, found[k].first.path, timing, request.start_mode,
                                                      request.goal_mode),
                               k);
        }
        std::stable_sort(order.begin(), order.end(), [](const auto& x, const auto& y) {
            return std::get<0>(x) < std::get<0>(y) ||
                   (std::get<0>(x) == std::get<0>(y) && std::get<1>(x) < std::get<1>(y));
        });
        std::vector<std::size_t> out;
        for (const auto& entry : order) out.push_back(std::get<2>(entry));
        return out;
    };
    std::vector<std::size_t> shortcut;  // the found paths shortcut by the length simplifier
    if (request.max_wall_time_s > 0.0 && request.iterations == 0 && bound_plan) {
        // Under a wall-clock cap and a time budget: a quick first search that ends at its
        // first path, not simplified (the length simplifier's shortcuts cost tens of
        // milliseconds), the path timed coarsely at once, before the searches proper.
        // (Not under an iteration budget, whose plan depends on the seed and the
        // iterations alone.)
        if (!stopped()) {
            const double started = elapsed();
            PlanRequest b = sub;
            b.objective = Objective::Duration;
            b.timing = timing;
            b.simplify = false;
            b.time_limit_s = std::min(kFirstRunBudget, search_weight(0) * sub.time_limit_s);
            std::vector<std::pair<PlanResult, std::string>> first = bound_plan(b, 0, true);
            if (!first.empty()) ran(first.front().first, started);
            if (!first.empty() && first.front().first.status == PlanStatus::Solved) {
                PlanResult& r = first.front().first;
                const std::string what = first.front().second + ", first path";
                if (consider_first(r, what)) {
                    shortcut.push_back(found.size());  // timed exactly with the searches' paths
                    found.emplace_back(std::move(r), what);
                }
            }
        }
    }
    for (int search = 0; bound_plan && search < bound_searches && !stopped(); ++search) {
        const double started = elapsed();
        PlanRequest b = sub;
        b.objective = Objective::Duration;
        b.timing = timing;
        b.time_limit_s = search_weight(search) * sub.time_limit_s;
        bool solved = false;
        for (auto& [r, what] : bound_plan(b, search, false)) {
            ran(r, started);
            if (r.status != PlanStatus::Solved) continue;
            if (solved) shortcut.push_back(found.size());  // the first of a search's paths is as planned
            solved = true;
            found.emplace_back(std::move(r), what);
        }
        // The first solution: the last path of the first search that solved.
        if (solved && !std::isfinite(best_duration) && choice.timed == 0)
            consider(found.back().first, found.back().second + ", schedule switches");
    }
    if (!found.empty()) {
        // (Under a time budget only: under an iteration budget a cap that does not bite
        // leaves the plan as it is without one.)
        if (request.max_wall_time_s > 0.0 && request.iterations == 0 && !shortcut.empty()) {
            for (const std::size_t k : shortcut) consider(found[k].first, found[k].second + ", schedule switches");
        } else {
            const std::vector<std::size_t> early = by_rough();
            consider(found[early.front()].first, found[early.front()].second + ", schedule switches");
        }
        refine_best();
    }
    for (const double c : costs) {
        if (stopped()) break;
        PlanRequest l = sub;
        l.time_limit_s = sweep_weight * sub.time_limit_s;
        l.settings.switch_cost = c;
        const double started = elapsed();
        PlanResult r = length_plan(l);
        ran(r, started);
        if (r.status == PlanStatus::Solved) found.emplace_back(std::move(r), "length, switch cost " + number_text(c));
        first_timed();
    }
    const std::vector<std::size_t> order = by_rough();
    for (const std::size_t k : order) consider(found[k].first, found[k].second + ", schedule switches");
    refine_best();
    for (const std::size_t k : order) consider_rescheduled(found[k].first, found[k].second);
    refine_best();

    if (!std::isfinite(best_duration)) {
        PlanResult out = last;
        out.status = PlanStatus::NoPath;
        out.path = ModePath{};
        out.time_to_first_s = -1.0;
        if (!timing_failure.empty()) out.reason = "no candidate path could be timed (" + timing_failure + ")";
        else if (out.reason.empty())  // no run made: stopped before the first
            out.reason = request.cancel && request.cancel->load() ? "the duration search was cancelled"
                                                                  : "the duration search reached its wall-clock cap";
        if (out.planner.empty()) out.planner = to_string(request.planner);
        out.planning_time_s = elapsed();
        set_planner_memory_mb(out, memory_mb);
        set_pruned_poses(out, pruned);
        out.switch_cost = request.settings.switch_cost;
        set_duration_choice(out, choice);
        return out;
    }
    if (coarse_best) {
        // Still the first path as timed coarsely (the cap or a cancel came before its exact
        // timing): timed exactly now, one timing more, so that the cost is the duration of
        // the trajectory the request's timing gives the path, as for every other plan.
        try {
            best_duration = durations.duration(best.path);
            const std::string coarse_suffix = ", coarse timing";
            std::string& c = choice.candidate;
            if (c.size() >= coarse_suffix.size() && c.compare(c.size() - coarse_suffix.size(), coarse_suffix.size(), coarse_suffix) == 0)
                c.resize(c.size() - coarse_suffix.size());
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;  // kept as timed coarsely
        }
    }
    best.cost = best_duration;
    best.switch_cost = request.settings.switch_cost;
    best.planning_time_s = elapsed();
    best.time_to_first_s = first_s;
    set_planner_memory_mb(best, memory_mb);
    set_pruned_poses(best, pruned);
    set_duration_choice(best, choice);
    return best;
}

}  // namespace detail
}  // namespace vam::planner
