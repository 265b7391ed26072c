#include "vam/path/schedule.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>

#include "vam/elastostatics/compliance.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/path/verify.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/pose_text.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace vam {
namespace {

/// Lexicographic schedule cost: switches, then clutch changes.
struct ScheduleCost {
    int switches = 0;
    int clutches = 0;
    friend bool operator<(const ScheduleCost& a, const ScheduleCost& b) {
        return a.switches != b.switches ? a.switches < b.switches : a.clutches < b.clutches;
    }
    friend ScheduleCost operator+(const ScheduleCost& a, const ScheduleCost& b) {
        constexpr int kMax = std::numeric_limits<int>::max();
        if (a.switches == kMax || b.switches == kMax) return ScheduleCost{kMax, kMax};
        return ScheduleCost{a.switches + b.switches, a.clutches + b.clutches};
    }
};

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                    boost::property<boost::edge_weight_t, ScheduleCost>>;

std::string describe(const Pose& p) { return pose_text(p); }

std::string why_no_mode(const ModeEvaluator& ev, const Pose& p) {
    const Reachability r = reachability(ev.mechanism(), p);
    if (!r.reachable) return "not reachable: " + r.describe();
    if (const Feasibility* f = ev.feasibility()) {
        const FeasibilityReport fr = f->check(p);
        if (!fr.feasible()) return "infeasible: " + fr.cause;
    }
    PoseEvaluation e;
    ev.evaluate(p, e);
    double best_k = 0.0, best_psi = 90.0;
    for (const ModeIndices& m : e.modes) {
        best_k = std::max(best_k, m.inv_kappa);
        best_psi = std::min(best_psi, m.psi_deg());
    }
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "reachable but valid in no actuating mode (best kappa_F^-1 %.4g, need > %.4g; best psi %.4g deg, "
                  "need < %.4g deg, planning margins included)",
                  best_k, ev.thresholds().min_inv_kappa, best_psi, ev.thresholds().max_psi_deg);
    std::string why = buf;
    // The per-mode criteria (static torques, deflection bound): what fails in each mode.
    for (const ActuatingMode& m : all_actuating_modes()) {
        for (const auto& criterion : ev.criteria()) {
            const std::string fails = criterion->why_fails(p, m);
            if (fails.empty()) continue;
            why += "; mode " + std::to_string(m.number()) + ": " + fails;
            break;
        }
    }
    return why;
}

/// The stiffness schedule's weights, metres: the deflection of pose i in mode m (vertex),
/// and the largest over the motion i -> i+1's samples in m (motion; both ends included).
/// +infinity where the mode is not valid there (or C is unbounded).
struct StiffnessWeights {
    std::vector<std::array<double, 8>> vertex, motion;
    double length_unit = 1.0;
};

constexpr double kScheduleInfinity = std::numeric_limits<double>::infinity();

StiffnessWeights stiffness_weights(const PlanningSettings& settings, const std::vector<Pose>& poses,
                                   const std::vector<ModeSet>& valid, const std::vector<ModeSet>& along) {
    const ElastostaticModel model(settings.mechanism);
    ElastostaticData data;
    const Eigen::Vector3d wrench = *settings.process_wrench;
    const double rho = settings.mechanism.characteristic_length();
    const auto translations = [&](const Pose& p) {
        std::array<double, 8> t{};
        const auto& d = deflections(model, data, p, wrench);
        for (int m = 0; m < 8; ++m) t[m] = d[m].translation();
        return t;
    };
    const std::size_t n = poses.size();
    StiffnessWeights w;
    w.length_unit = model.length_unit();
    w.vertex.assign(n, {});
    w.motion.assign(n, {});
    for (std::size_t i = 0; i < n; ++i) {
        const std::array<double, 8> t = translations(poses[i]);
        for (int m = 0; m < 8; ++m) w.vertex[i][m] = valid[i].contains(ActuatingMode::from_number(m + 1)) ? t[m] : kScheduleInfinity;
        w.motion[i].fill(kScheduleInfinity);
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
        std::array<double, 8> peak{};
        for (int m = 0; m < 8; ++m) peak[m] = std::max(w.vertex[i][m], w.vertex[i + 1][m]);
        const int steps = motion::segment_count(pose_distance(poses[i], poses[i + 1], rho), settings.check_step);
        for (int j = 1; j < steps; ++j) {
            const std::array<double, 8> t = translations(motion::motion_sample(poses[i], poses[i + 1], j, steps));
            for (int m = 0; m < 8; ++m) peak[m] = std::max(peak[m], t[m]);
        }
        for (int m = 0; m < 8; ++m)
            w.motion[i][m] = along[i].contains(ActuatingMode::from_number(m + 1)) ? peak[m] : kScheduleInfinity;
    }
    return w;
}

/// The smallest peak weight over the schedules from the first pose to the last: a
/// bottleneck pass layer by layer. best[m] is the smallest peak that reaches pose i in
/// mode m; a switch at pose i into m' costs max(best over the modes, vertex(i, m')); a
/// motion max(best[m], motion(i, m)). NaN when no schedule joins the ends.
double smallest_peak(const StiffnessWeights& w, const std::vector<ModeSet>& valid, const std::vector<ModeSet>& along,
                     const std::optional<ActuatingMode>& start_mode, const std::optional<ActuatingMode>& goal_mode) {
    const std::size_t n = w.vertex.size();
    std::array<double, 8> best;
    best.fill(kScheduleInfinity);
    std::array<bool, 8> reached{};
    for (int m = 0; m < 8; ++m) {
        const ActuatingMode a = ActuatingMode::from_number(m + 1);
        if (valid[0].contains(a) && (!start_mode || *start_mode == a)) {
            best[m] = w.vertex[0][m];
            reached[m] = true;
        }
    }
    for (std::size_t i = 0;; ++i) {
        double low = kScheduleInfinity;
        bool any = false;
        for (int m = 0; m < 8; ++m)
            if (reached[m]) {
                low = std::min(low, best[m]);
                any = true;
            }
        if (!any) return std::numeric_limits<double>::quiet_NaN();
        for (int m = 0; m < 8; ++m) {  // switches at pose i
            if (!valid[i].contains(ActuatingMode::from_number(m + 1))) continue;
            const double via = std::max(low, w.vertex[i][m]);
            if (!reached[m] || via < best[m]) best[m] = via;
            reached[m] = true;
        }
        if (i + 1 == n) break;
        std::array<double, 8> next;
        next.fill(kScheduleInfinity);
        std::array<bool, 8> next_reached{};
        for (int m = 0; m < 8; ++m) {
            if (!reached[m] || !along[i].contains(ActuatingMode::from_number(m + 1))) continue;
            next[m] = std::max({best[m], w.motion[i][m], w.vertex[i + 1][m]});
            next_reached[m] = true;
        }
        best = next;
        reached = next_reached;
    }
    double peak = std::numeric_limits<double>::quiet_NaN();
    for (int m = 0; m < 8; ++m) {
        const ActuatingMode a = ActuatingMode::from_number(m + 1);
        if (!reached[m] || (goal_mode && *goal_mode != a)) continue;
        if (!(peak <= best[m])) peak = best[m];
    }
    return peak;
}

}  // namespace

void ScheduleOptions::validate() const {
    require_finite("schedule.max_segment", max_segment);
    if (max_segment < 0.0) throw_invalid("schedule.max_segment", "must not be negative");
}

ScheduleResult schedule_modes(const PlanningSettings& settings, const std::vector<Pose>& given,
                              const ScheduleOptions& options) {
    settings.validate();
    options.validate();
    if (given.size() < 2) throw_invalid("poses", "needs at least two poses");
    for (std::size_t i = 0; i < given.size(); ++i) {
        const std::string f = "poses[" + std::to_string(i) + "]";
        require_finite(f + ".x", given[i].x);
        require_finite(f + ".y", given[i].y);
        require_finite(f + ".phi", given[i].phi);
    }
    if (options.criterion == ScheduleCriterion::Stiffness && !settings.process_wrench)
        throw_invalid("schedule.criterion", "stiffness needs settings.process_wrench, the load whose deflection it weighs");
    const ModeEvaluator ev = settings.planning_evaluator();
    const double rho = settings.mechanism.characteristic_length();

    // Subdivide; origin[i] is the given pose a subdivided pose follows (or is).
    std::vector<Pose> poses{given[0]};
    std::vector<int> origin{0};
    std::vector<bool> is_given{true};
    for (std::size_t i = 0; i + 1 < given.size(); ++i) {
        const int n = options.max_segment > 0.0
                          ? motion::segment_count(pose_distance(given[i], given[i + 1], rho), options.max_segment)
                          : 1;
        for (int j = 1; j <= n; ++j) {
            poses.push_back(motion::motion_sample(given[i], given[i + 1], j, n));
            origin.push_back(j == n ? static_cast<int>(i) + 1 : static_cast<int>(i));
            is_given.push_back(j == n);
        }
    }

    ScheduleResult result;
    const std::size_t n = poses.size();
    std::vector<ModeSet> valid(n);
    for (std::size_t i = 0; i < n; ++i) {
        valid[i] = ev.valid_modes(poses[i]);
        if (valid[i].empty()) {
            result.failure = ScheduleFailure{is_given[i] ? origin[i] : -1, is_given[i] ? -1 : origin[i], poses[i],
                                             "pose " + describe(poses[i]) + " is " + why_no_mode(ev, poses[i])};
            return result;
        }
    }
    auto fixed = [&](const std::optional<ActuatingMode>& m, std::size_t i, const char* which) {
        if (m && !valid[i].contains(*m)) {
            result.failure = ScheduleFailure{origin[i], -1, poses[i],
                                             std::string("the ") + which + " pose " + describe(poses[i]) +
                                                 " is not valid in mode " + std::to_string(m->number()) +
                                                 " (valid in " + valid[i].str() + ")"};
            return false;
        }
        return true;
    };
    if (!fixed(options.start_mode, 0, "first") || !fixed(options.goal_mode, n - 1, "last")) return result;

    // The modes that keep each motion valid (a motion no mode serves is named).
    std::vector<ModeSet> along(n);
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const ModeSet both = valid[i] & valid[i + 1];
        along[i] = motion::motion_valid_modes(ev, poses[i], poses[i + 1], both, rho, settings.check_step);
        if (along[i].empty()) {
            // Name the motion and, for each mode valid at both ends, where it fails.
            std::string why = "no actuating mode keeps the motion from " + describe(poses[i]) + " to " +
                              describe(poses[i + 1]) + " valid";
            Pose first_bad = poses[i + 1];
            bool have_bad = false;
            if (both.empty()) why += " (no mode is valid at both ends: " + valid[i].str() + " and " + valid[i + 1].str() +
                                     "; ScheduleOptions::max_segment allows switches in between)";
            for (ActuatingMode m : all_actuating_modes()) {
                if (!both.contains(m)) continue;
                const double t = motion::last_valid_fraction(ev, poses[i], poses[i + 1], m, rho, settings.check_step);
                const int steps = motion::segment_count(pose_distance(poses[i], poses[i + 1], rho), settings.check_step);
                const Pose bad = interpolate(poses[i], poses[i + 1], std::min(1.0, t + 1.0 / steps));
                if (!have_bad) first_bad = bad;
                have_bad = true;
                char buf[96];
                std::snprintf(buf, sizeof buf, "; mode %d fails after t = %.4g at ", m.number(), t);
                why += buf + describe(bad);
            }
            result.failure = ScheduleFailure{-1, origin[i], first_bad, why};
            return result;
        }
    }

    // By stiffness: the vertices and motions that weigh more than the smallest peak drop out.
    std::vector<std::uint8_t> keep_vertex(n, 0xFF), keep_motion(n, 0xFF);
    if (options.criterion == ScheduleCriterion::Stiffness) {
        const StiffnessWeights w = stiffness_weights(settings, poses, valid, along);
        const double peak = smallest_peak(w, valid, along, options.start_mode, options.goal_mode);
        if (!(peak <= std::numeric_limits<double>::infinity())) {
            result.failure = ScheduleFailure{-1, -1, poses.back(), "no schedule joins the first and last pose"};
            return result;
        }
        for (std::size_t i = 0; i < n; ++i) {
            keep_vertex[i] = keep_motion[i] = 0;
            for (int m = 0; m < 8; ++m) {
                if (w.vertex[i][m] <= peak) keep_vertex[i] |= static_cast<std::uint8_t>(1u << m);
                if (i + 1 < n && w.motion[i][m] <= peak) keep_motion[i] |= static_cast<std::uint8_t>(1u << m);
            }
        }
        result.peak_deflection = peak / w.length_unit;
    }

    // Layered graph: vertex i * 8 + (m - 1) is pose i in mode m; then source and sink.
    const std::size_t source = 8 * n, sink = 8 * n + 1;
    Graph g(8 * n + 2);
    for (std::size_t i = 0; i < n; ++i) {
        const ModeSet here = valid[i] & ModeSet(keep_vertex[i]);
        for (ActuatingMode a : all_actuating_modes()) {
            if (!here.contains(a)) continue;
            const std::size_t va = 8 * i + (a.number() - 1);
            for (ActuatingMode b : all_actuating_modes())
                if (b != a && here.contains(b))
                    boost::add_edge(va, 8 * i + (b.number() - 1), ScheduleCost{1, a.clutch_changes_to(b)}, g);
            if (i == 0 && (!options.start_mode || *options.start_mode == a)) boost::add_edge(source, va, ScheduleCost{}, g);
            if (i + 1 == n && (!options.goal_mode || *options.goal_mode == a)) boost::add_edge(va, sink, ScheduleCost{}, g);
        }
        if (i + 1 == n) break;
        const ModeSet motions = along[i] & ModeSet(keep_motion[i]) & here & ModeSet(keep_vertex[i + 1]);
        for (ActuatingMode m : all_actuating_modes())
            if (motions.contains(m))
                boost::add_edge(8 * i + (m.number() - 1), 8 * (i + 1) + (m.number() - 1), ScheduleCost{}, g);
    }

    std::vector<std::size_t> pred(boost::num_vertices(g));
    std::vector<ScheduleCost> dist(boost::num_vertices(g));
    const ScheduleCost inf{std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
    boost::dijkstra_shortest_paths(
        g, source,
        boost::predecessor_map(pred.data())
            .distance_map(dist.data())
            .distance_compare(std::less<ScheduleCost>())
            .distance_combine(std::plus<ScheduleCost>())
            .distance_inf(inf)
            .distance_zero(ScheduleCost{}));
    if (pred[sink] == sink) {
        result.failure = ScheduleFailure{-1, -1, poses.back(), "no schedule joins the first and last pose"};
        return result;
    }
    std::vector<std::size_t> chain;
    for (std::size_t v = pred[sink]; v != source; v = pred[v]) chain.push_back(v);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        const std::size_t i = *it / 8;
        const ActuatingMode m = ActuatingMode::from_number(static_cast<int>(*it % 8) + 1);
        const bool switch_here = it + 1 != chain.rend() && *(it + 1) / 8 == i;
        const bool switched_in = it != chain.rbegin() && *(it - 1) / 8 == i;
        // Subdivision poses stay only where a switch happens.
        if (is_given[i] || switch_here || switched_in) result.path.waypoints.push_back(Waypoint{poses[i], m});
    }
    result.ok = true;
    return result;
}

double schedule_peak_deflection(const PlanningSettings& settings, const ModePath& path) {
    if (!settings.process_wrench)
        throw_invalid("settings.process_wrench", "is needed to weigh a path's deflection");
    const ElastostaticModel model(settings.mechanism);
    ElastostaticData data;
    const Eigen::Vector3d wrench = *settings.process_wrench;
    const double rho = settings.mechanism.characteristic_length();
    double peak = 0.0;
    const auto weigh = [&](const Pose& p, ActuatingMode m) {
        peak = std::max(peak, deflection(model, data, p, m, wrench).translation());
    };
    const std::vector<Waypoint>& w = path.waypoints;
    for (std::size_t k = 0; k < w.size(); ++k) {
        weigh(w[k].pose, w[k].mode);
        if (k + 1 == w.size() || w[k].mode != w[k + 1].mode) continue;
        const int steps = motion::segment_count(pose_distance(w[k].pose, w[k + 1].pose, rho), settings.check_step);
        for (int j = 1; j < steps; ++j) weigh(motion::motion_sample(w[k].pose, w[k + 1].pose, j, steps), w[k].mode);
    }
    return peak / model.length_unit();
}

/// The stiffness schedule may switch every 0.05 in the path metric between a planned
/// path's waypoints (as a given pose path is scheduled, planner_bridges.cpp): a planned
/// motion is often one long straight segment, and the stiffest mode changes along it.
constexpr double kStiffnessSegment = 0.05;

StiffnessSchedule reschedule_by_stiffness(const PlanningSettings& settings, std::optional<ActuatingMode> start_mode,
                                          std::optional<ActuatingMode> goal_mode, PlanResult& result) {
    if (!settings.process_wrench)
        throw_invalid("schedule", "stiffness needs settings.process_wrench, the load whose deflection it weighs");
    StiffnessSchedule out;
    out.given_peak_deflection = schedule_peak_deflection(settings, result.path);
    out.peak_deflection = out.given_peak_deflection;
    std::vector<Pose> poses;
    for (const Waypoint& w : result.path.waypoints)
        if (poses.empty() || !motion::same_pose(poses.back(), w.pose)) poses.push_back(w.pose);
    if (poses.size() < 2) {
        out.reason = "the path has a single pose";
        return out;
    }
    ScheduleOptions options;
    options.max_segment = kStiffnessSegment;
    options.start_mode = start_mode;
    options.goal_mode = goal_mode;
    options.criterion = ScheduleCriterion::Stiffness;
    const ScheduleResult schedule = schedule_modes(settings, poses, options);
    if (!schedule.ok) {
        out.reason = "no schedule by stiffness: " + schedule.failure.reason;
        return out;
    }
    const ModePath& path = schedule.path;
    const double peak = schedule_peak_deflection(settings, path);
    if (peak > out.given_peak_deflection) {  // the given schedule weighs less (its motions were checked otherwise)
        out.reason = "the given schedule's peak is the smallest";
        return out;
    }
    const PathCheck check = verify_path(settings.exact_evaluator(), path, 0.0, path.waypoints.front().pose,
                                        path.waypoints.back().pose);
    if (!check.ok) {
        out.reason = "the schedule by stiffness failed the re-check: " + check.reason;
        return out;
    }
    const double rho = settings.mechanism.characteristic_length();
    result.cost = path.cost(rho, settings.switch_cost);
    result.take_checked_path(path, check, rho);
    out.ok = true;
    out.peak_deflection = peak;
    return out;
}

}  // namespace vam
