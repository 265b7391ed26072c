#include "vam/trajectory/time_schedule.hpp"

#include <array>
#include <cmath>
#include <iterator>
#include <map>
#include <tuple>
#include <vector>

#include "vam/base/error.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/path/verify.hpp"

#include "infinity.hpp"

namespace vam {
namespace {

using trajectory_detail::kInf;
// At most this many pieces per motion, whatever the spacing.
constexpr int kMaxPiecesPerMotion = 16;
// The longest run the search times, in motions between candidate poses (docs/dynamics.md,
// "Mode choice by time"): it times at most 8 x kRunWindow runs per candidate pose.
constexpr std::size_t kRunWindow = 8;
// The most candidate poses a search takes (each costs up to 8 x kRunWindow timed runs).
constexpr std::size_t kMaxCandidatePoses = 1000;

// The candidate switch poses; original[k] says whether pose k is one of the path's own.
std::vector<Pose> switch_poses(const ModePath& path, double rho, double switch_spacing, std::vector<char>* original) {
    std::vector<Pose> out;
    for (const Waypoint& w : path.waypoints) {
        if (!out.empty() && out.back().x == w.pose.x && out.back().y == w.pose.y && out.back().phi == w.pose.phi)
            continue;
        if (!out.empty() && switch_spacing > 0.0 && std::isfinite(switch_spacing)) {
            // Equal pieces of at most switch_spacing along the motion (interpolate: the
            // motion's own straight line in x, y and the shortest arc in phi).
            const Pose from = out.back();
            const double pieces = std::ceil(pose_distance(from, w.pose, rho) / switch_spacing);
            const int n = pieces < kMaxPiecesPerMotion ? static_cast<int>(pieces) : kMaxPiecesPerMotion;
            for (int k = 1; k < n; ++k) {
                out.push_back(interpolate(from, w.pose, static_cast<double>(k) / n));
                if (original) original->push_back(0);
            }
        }
        out.push_back(w.pose);
        if (original) original->push_back(1);
    }
    return out;
}

}  // namespace

std::vector<Pose> schedule_switch_poses(const ModePath& path, double rho, double switch_spacing) {
    return switch_poses(path, rho, switch_spacing, nullptr);
}

namespace {

// The duration of the single-mode run poses[j..i] in `mode`, memoised; +inf if it cannot
// be timed; empty (and halted()) once `duration_of` stopped.
class RunTimer {
public:
    RunTimer(const std::vector<Pose>& poses, const ScheduleDuration& duration_of)
        : poses_(poses), duration_of_(duration_of) {}
    std::optional<double> operator()(std::size_t j, std::size_t i, ActuatingMode mode) {
        const auto key = std::make_tuple(j, i, mode.number());
        if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
        ModePath run;
        for (std::size_t k = j; k <= i; ++k) run.waypoints.push_back(Waypoint{poses_[k], mode});
        double d = kInf;
        try {
            const std::optional<double> t = duration_of_(run);
            if (!t) return std::nullopt;
            d = *t;
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
        }
        return cache_[key] = d;
    }
    int timed() const { return static_cast<int>(cache_.size()); }

private:
    const std::vector<Pose>& poses_;
    const ScheduleDuration& duration_of_;
    std::map<std::tuple<std::size_t, std::size_t, int>, double> cache_;
};

}  // namespace

TimeSchedule schedule_by_time(const PlanningSettings& settings, const ModePath& given, const TrajectoryOptions& timing,
                              std::optional<ActuatingMode> start_mode, std::optional<ActuatingMode> goal_mode,
                              double switch_spacing) {
    const ScheduleDuration timed = [&](const ModePath& path) -> std::optional<double> {
        return time_parameterize(settings, path, timing).duration;
    };
    return *schedule_by_time(settings, given, timing, start_mode, goal_mode, switch_spacing, timed);
}

std::optional<TimeSchedule> schedule_by_time(const PlanningSettings& settings, const ModePath& given,
                                             const TrajectoryOptions& timing, std::optional<ActuatingMode> start_mode,
                                             std::optional<ActuatingMode> goal_mode, double switch_spacing,
                                             const ScheduleDuration& duration_of) {
    settings.validate();
    timing.validate();
    if (given.waypoints.size() < 2) throw_invalid("path", "needs at least two waypoints to schedule");
    if (!(switch_spacing >= 0.0))  // also NaN; +infinity: the given poses only
        throw_invalid("switch_spacing", "must be >= 0 (0: switch only at the given poses)");
    TimeSchedule out;
    std::vector<char> original;
    const std::vector<Pose> poses =
        switch_poses(given, settings.mechanism.characteristic_length(), switch_spacing, &original);
    const std::size_t n = poses.size();
    if (n > kMaxCandidatePoses)
        throw_invalid("path", "has " + std::to_string(n) + " candidate switch poses; the schedule by time takes at most " +
                                  std::to_string(kMaxCandidatePoses) + " (the schedule by switches takes any number)");
    const std::optional<double> given_duration = duration_of(given);
    if (!given_duration) return std::nullopt;
    out.given_duration = *given_duration;
    if (n < 2) {  // switches at one pose only: the first and last modes decide
        out.path = given;
        out.duration = out.given_duration;
        return out;
    }
    const ModeEvaluator ev = settings.planning_evaluator();
    const double rho = settings.mechanism.characteristic_length();
    out.candidate_poses = static_cast<int>(n);
    std::vector<ModeSet> along(n - 1);
    for (std::size_t k = 0; k + 1 < n; ++k)
        along[k] = motion::motion_valid_modes(ev, poses[k], poses[k + 1], ev.valid_modes(poses[k]) & ev.valid_modes(poses[k + 1]),
                                              rho, settings.check_step);

    RunTimer run_time(poses, duration_of);
    // Runs span at most kRunWindow motions, so that the search times O(n) runs of bounded
    // length, not O(n^2) runs of any length. On a longer path a mode may also be kept
    // across a candidate pose without a switch (a join): the run's cost then counts a stop
    // there, which the returned path does not make (its runs are timed whole at the end).
    const bool joins = n > kRunWindow + 1;
    // best[i][m]: the shortest schedule of poses 0..i whose last run, in mode m, ends at i.
    std::vector<std::array<double, 8>> best(n);
    std::vector<std::array<std::pair<std::size_t, int>, 8>> from(n);  // (run start j, previous mode or 0)
    for (auto& b : best) b.fill(kInf);
    for (std::size_t i = 1; i < n; ++i) {
        for (ActuatingMode m : all_actuating_modes()) {
            const int mi = m.number() - 1;
            // Runs j..i in m, longest valid first: j goes down while every motion is valid in m.
            for (std::size_t j = i; j-- > 0 && i - j <= kRunWindow;) {
                if (!along[j].contains(m)) break;
                double start = kInf;
                int prev = 0;
                if (j == 0) {
                    if (!start_mode || *start_mode == m) start = 0.0;
                } else {
                    for (ActuatingMode p : all_actuating_modes()) {
                        const bool join = p == m;
                        if ((join && !joins) || !(best[j][p.number() - 1] < kInf)) continue;
                        const double c = best[j][p.number() - 1] + (join ? 0.0 : timing.switch_duration_s);
                        if (c < start) start = c, prev = p.number();
                    }
                }
                if (!(start < kInf)) continue;
                const std::optional<double> run = run_time(j, i, m);
                if (!run) return std::nullopt;
                const double total = start + *run;
                if (total < best[i][mi]) {
                    best[i][mi] = total;
                    from[i][mi] = {j, prev};
                }
            }
        }
    }
    int last = 0;
    double total = kInf;
    for (ActuatingMode m : all_actuating_modes()) {
        if (goal_mode && *goal_mode != m) continue;
        if (best[n - 1][m.number() - 1] < total) total = best[n - 1][m.number() - 1], last = m.number();
    }
    if (last == 0) {  // never expected: the given schedule is a candidate
        out.path = given;
        out.duration = out.given_duration;
        out.runs_timed = run_time.timed();
        return out;
    }
    // Runs back from the end; then the path, each switch as a duplicated pose.
    std::vector<std::tuple<std::size_t, std::size_t, int>> runs;
    for (std::size_t i = n - 1; last != 0;) {
        const auto [j, prev] = from[i][last - 1];
        runs.emplace_back(j, i, last);
        last = prev;
        i = j;
    }
    for (auto it = runs.rbegin(); it != runs.rend(); ++it) {
        const auto [j, i, mode] = *it;
        const auto next = std::next(it);
        // A join (the next run in the same mode) is no switch: its pose is written once,
        // and an added candidate there not at all.
        const bool joined_before = it != runs.rbegin() && std::get<2>(*std::prev(it)) == mode;
        const bool joined_after = next != runs.rend() && std::get<2>(*next) == mode;
        // The path's own poses, and the added candidates only where a run starts or ends
        // (at a switch).
        for (std::size_t k = j; k <= i; ++k) {
            if (k == j && joined_before) continue;
            const bool at_switch = (k == j && !joined_before) || (k == i && !joined_after);
            if (original[k] || at_switch) out.path.waypoints.push_back(Waypoint{poses[k], ActuatingMode::from_number(mode)});
        }
    }
    const std::optional<double> duration = duration_of(out.path);
    if (!duration) return std::nullopt;
    out.duration = *duration;
    out.runs_timed = run_time.timed();
    if (joins && switch_spacing > 0.0 && std::isfinite(switch_spacing)) {
        // The windowed search over the added candidates costs a long single-mode stretch
        // with a stop every kRunWindow pieces, which can make it lose to switching at
        // the given poses alone (fewer, longer pieces): that schedule is a candidate too.
        std::optional<TimeSchedule> at_given_or =
            schedule_by_time(settings, given, timing, start_mode, goal_mode, 0.0, duration_of);
        if (!at_given_or) return std::nullopt;
        TimeSchedule& at_given = *at_given_or;
        at_given.runs_timed += out.runs_timed;
        at_given.candidate_poses = out.candidate_poses;
        if (at_given.duration < out.duration) return at_given;
        out.runs_timed = at_given.runs_timed;
    }
    if (out.duration > out.given_duration) {  // the given schedule is a candidate: keep it on a tie of rounding
        out.path = given;
        out.duration = out.given_duration;
    }
    return out;
}

TimeSchedule reschedule_by_time(const PlanningSettings& settings, const TrajectoryOptions& timing,
                                std::optional<ActuatingMode> start_mode, std::optional<ActuatingMode> goal_mode,
                                PlanResult& result, double switch_spacing) {
    TimeSchedule t = schedule_by_time(settings, result.path, timing, start_mode, goal_mode, switch_spacing);
    const ModePath& path = t.path;
    const PathCheck check = verify_path(settings.exact_evaluator(), path, 0.0, path.waypoints.front().pose,
                                        path.waypoints.back().pose);
    if (!check.ok) throw Error(Error::Kind::Internal, "schedule", "the time schedule failed the re-check: " + check.reason);
    const double rho = settings.mechanism.characteristic_length();
    result.cost = path.cost(rho, settings.switch_cost);
    result.take_checked_path(path, check, rho);
    return t;
}

}  // namespace vam
