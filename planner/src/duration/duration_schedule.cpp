// The duration objective's schedule by time that a deadline can stop (duration_cache.hpp):
// the dynamic programming of schedule_by_time (docs/dynamics.md, "Mode choice by time")
// at the path's own poses, each single-mode run timed through the cache of timed paths.

#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "vam/base/error.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/duration_cache.hpp"

namespace vam::planner {
namespace {

/// The longest run timed, in motions (schedule_by_time's window).
constexpr std::size_t kScheduleRunWindow = 8;
/// The most poses a schedule takes (schedule_by_time's bound).
constexpr std::size_t kScheduleMaxPoses = 1000;

}  // namespace

std::optional<TimeSchedule> TimedPathCache::reschedule(std::optional<ActuatingMode> start_mode,
                                                       std::optional<ActuatingMode> goal_mode, PlanResult& result,
                                                       const std::function<bool()>& stopped) {
    settings_.validate();
    timing_.validate();
    const ModePath& given = result.path;
    if (given.waypoints.size() < 2) throw_invalid("path", "needs at least two waypoints to schedule");
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (stopped()) return std::nullopt;
    TimeSchedule out;
    out.given_duration = duration(given);
    std::vector<Pose> poses;
    for (const Waypoint& w : given.waypoints)
        if (poses.empty() || !(poses.back().x == w.pose.x && poses.back().y == w.pose.y && poses.back().phi == w.pose.phi))
            poses.push_back(w.pose);
    const std::size_t n = poses.size();
    if (n > kScheduleMaxPoses)
        throw_invalid("path", "has " + std::to_string(n) + " candidate switch poses; the schedule by time takes at most " +
                                  std::to_string(kScheduleMaxPoses));
    const double rho = settings_.mechanism.characteristic_length();
    if (n < 2) {
        out.path = given;
        out.duration = out.given_duration;
    } else {
        out.candidate_poses = static_cast<int>(n);
        const ModeEvaluator ev = settings_.planning_evaluator();
        std::vector<ModeSet> along(n - 1);
        for (std::size_t k = 0; k + 1 < n; ++k)
            along[k] = motion::motion_valid_modes(ev, poses[k], poses[k + 1],
                                                  ev.valid_modes(poses[k]) & ev.valid_modes(poses[k + 1]), rho,
                                                  settings_.check_step);
        // Each run's duration, +inf when it cannot be timed; a stop ends the search.
        std::map<std::tuple<std::size_t, std::size_t, int>, double> runs_memo;
        bool halted = false;
        const auto run_time = [&](std::size_t j, std::size_t i, ActuatingMode mode) {
            const auto key = std::make_tuple(j, i, mode.number());
            if (const auto it = runs_memo.find(key); it != runs_memo.end()) return it->second;
            ModePath run;
            for (std::size_t k = j; k <= i; ++k) run.waypoints.push_back(Waypoint{poses[k], mode});
            double d = inf;
            if (const std::optional<double> kept = find(run)) {
                d = *kept;
            } else {
                if (stopped()) {
                    halted = true;
                    return inf;
                }
                try {
                    d = duration(run);
                } catch (const Error& e) {
                    if (e.kind() != Error::Kind::InvalidInput) throw;
                }
            }
            return runs_memo[key] = d;
        };
        const bool joins = n > kScheduleRunWindow + 1;
        std::vector<std::array<double, 8>> best(n);
        std::vector<std::array<std::pair<std::size_t, int>, 8>> from(n);
        for (auto& b : best) b.fill(inf);
        for (std::size_t i = 1; i < n && !halted; ++i) {
            for (ActuatingMode m : all_actuating_modes()) {
                const int mi = m.number() - 1;
                for (std::size_t j = i; j-- > 0 && i - j <= kScheduleRunWindow;) {
                    if (!along[j].contains(m)) break;
                    double start = inf;
                    int prev = 0;
                    if (j == 0) {
                        if (!start_mode || *start_mode == m) start = 0.0;
                    } else {
                        for (ActuatingMode p : all_actuating_modes()) {
                            const bool join = p == m;
                            if ((join && !joins) || !(best[j][p.number() - 1] < inf)) continue;
                            const double c = best[j][p.number() - 1] + (join ? 0.0 : timing_.switch_duration_s);
                            if (c < start) start = c, prev = p.number();
                        }
                    }
                    if (!(start < inf)) continue;
                    const double total = start + run_time(j, i, m);
                    if (halted) return std::nullopt;
                    if (total < best[i][mi]) {
                        best[i][mi] = total;
                        from[i][mi] = {j, prev};
                    }
                }
            }
        }
        out.runs_timed = static_cast<int>(runs_memo.size());
        int last = 0;
        double total = inf;
        for (ActuatingMode m : all_actuating_modes()) {
            if (goal_mode && *goal_mode != m) continue;
            if (best[n - 1][m.number() - 1] < total) total = best[n - 1][m.number() - 1], last = m.number();
        }
        if (last == 0) {
            out.path = given;
            out.duration = out.given_duration;
        } else {
            std::vector<std::tuple<std::size_t, std::size_t, int>> runs;
            for (std::size_t i = n - 1; last != 0;) {
                const auto [j, prev] = from[i][last - 1];
                runs.emplace_back(j, i, last);
                last = prev;
                i = j;
            }
            for (auto it = runs.rbegin(); it != runs.rend(); ++it) {
                const auto [j, i, mode] = *it;
                // A join (the next run in the same mode) is no switch: its pose is written once.
                const bool joined_before = it != runs.rbegin() && std::get<2>(*std::prev(it)) == mode;
                for (std::size_t k = j; k <= i; ++k) {
                    if (k == j && joined_before) continue;
                    out.path.waypoints.push_back(Waypoint{poses[k], ActuatingMode::from_number(mode)});
                }
            }
            if (stopped() && !find(out.path)) return std::nullopt;
            out.duration = duration(out.path);
            if (out.duration > out.given_duration) {  // the given schedule is a candidate
                out.path = given;
                out.duration = out.given_duration;
            }
        }
    }
    const PathCheck check = verify_path(settings_.exact_evaluator(), out.path, 0.0, out.path.waypoints.front().pose,
                                        out.path.waypoints.back().pose);
    if (!check.ok) throw Error(Error::Kind::Internal, "schedule", "the time schedule failed the re-check: " + check.reason);
    result.cost = out.path.cost(rho, settings_.switch_cost);
    result.take_checked_path(out.path, check, rho);
    return out;
}

}  // namespace vam::planner
