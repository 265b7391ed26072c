#include "vam/base/number_text.hpp"
#include "vam/trajectory/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "sample_torques.hpp"
#include "curve_timing.hpp"
#include "trajectory_timing.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/pose_text.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/jacobian.hpp"
#include "vam/trajectory/curve_validator.hpp"

namespace vam {
namespace {

void require_positive(const std::string& field, double v) {
    require_finite(field, v);
    if (!(v > 0.0)) throw_invalid(field, "must be positive");
}

std::string describe(const Pose& p, ActuatingMode mode) {
    return pose_text(p) + " in mode " + std::to_string(mode.number());
}

// One item of the timeline: a timed curve or a switch hold.
struct Item {
    double t0 = 0.0, duration = 0.0;
    const SmoothCurve* curve = nullptr;
    TimeScaling scaling;
    const SwitchEvent* hold = nullptr;
};

// Re-checks a curve at the validator's step (the re-check of docs/conventions.md section 5 applied to the
// curve) and folds its extremes into `out`.
void recheck(const CurveValidator& v, const SmoothCurve& c, Trajectory& out) {
    const auto bad = first_invalid_sample(v, c, [&](const Pose& p) {
        const ModeIndices m = v.indices(p, c.mode());
        out.min_inv_kappa = std::min(out.min_inv_kappa, m.inv_kappa);
        out.max_psi_deg = std::max(out.max_psi_deg, m.psi_deg());
        if (const auto d = v.min_distance(p)) out.min_distance = std::min(out.min_distance.value_or(*d), *d);
    });
    if (bad) {
        const std::string why = v.why_invalid(*bad, c.mode());
        throw Error(Error::Kind::InvalidInput, "path",
                    "the smoothed path is not valid at " + describe(*bad, c.mode()) +
                        (why.empty() ? " (a straight piece of the given path, or a singularity crossed)" : ": " + why));
    }
}

double unwrap(double value, double previous) {
    return value + 2.0 * kPi * std::round((previous - value) / (2.0 * kPi));
}

// The platform's motion along a timed curve at time t of the item (zero during a hold).
struct PlatformMotion {
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero(), acceleration = Eigen::Vector3d::Zero();
};

PlatformMotion motion_on(const SmoothCurve& curve, const TimeScaling& scaling, double t) {
    // xdot = x' sdot, xddot = x'' sdot^2 + x' sddot (chain rule along x(s(t))).
    double sdot = 0.0, sddot = 0.0;
    scaling.rates_at(t, sdot, sddot);
    Eigen::Vector3d d1, d2;
    curve.derivatives(scaling.s_at(t), d1, d2);
    return {d1 * sdot, d2 * (sdot * sdot) + d1 * sddot};
}

TrajectorySample make_sample(const Mechanism& m, double t, const Pose& pose, ActuatingMode mode,
                             const PlatformMotion& motion, const TrajectorySample* prev,
                             const std::optional<Eigen::Vector3d>& wrench, const DynamicsModel* dynamics) {
    TrajectorySample s;
    s.t = t;
    s.pose = pose;
    s.mode = mode;
    for (int k = 0; k < 3; ++k) {
        s.velocity[k] = motion.velocity[k];
        s.acceleration[k] = motion.acceleration[k];
    }
    Posture q;
    if (!inverse_kinematics(m, pose, q)) throw Error(Error::Kind::InvalidInput, "path", reachability(m, pose).describe());
    const JointAngles ja = joint_angles(m, q);
    for (int leg = 0; leg < 3; ++leg) {
        s.alpha[leg] = prev ? unwrap(ja.alpha[leg], prev->alpha[leg]) : ja.alpha[leg];
        s.delta[leg] = prev ? unwrap(ja.delta[leg], prev->delta[leg]) : ja.delta[leg];
        s.theta[leg] = prev ? unwrap(ja.absolute_distal[leg], prev->theta[leg]) : ja.absolute_distal[leg];
        s.q[leg] = mode.drives_delta(leg) ? s.delta[leg] : s.alpha[leg];
    }
    if (dynamics) {
        s.torque = detail::sample_torques(*dynamics, pose, mode, motion.velocity, motion.acceleration,
                                          wrench.value_or(Eigen::Vector3d::Zero()));
    } else if (wrench) {
        // Static balance by virtual work: tau^T qdot = w^T t with t = J qdot, so tau = J^T w.
        const auto j = kinematic_jacobian(m, q, mode);
        if (!j) throw Error(Error::Kind::InvalidInput, "path", "passes through a parallel singularity");
        const Eigen::Vector3d tau = j->transpose() * *wrench;
        for (int leg = 0; leg < 3; ++leg) s.torque[leg] = tau[leg];
    }
    return s;
}

}  // namespace

std::array<double, 3> TrajectoryOptions::velocity_limits_deg_s() const {
    return max_joint_velocity_deg_s.value_or(std::array<double, 3>{max_velocity_deg_s, max_velocity_deg_s, max_velocity_deg_s});
}

std::array<double, 3> TrajectoryOptions::acceleration_limits_deg_s2() const {
    const double a = max_acceleration_deg_s2;
    return max_joint_acceleration_deg_s2.value_or(std::array<double, 3>{a, a, a});
}

std::array<double, 3> TrajectoryOptions::jerk_limits_deg_s3() const {
    return max_joint_jerk_deg_s3.value_or(std::array<double, 3>{max_jerk_deg_s3, max_jerk_deg_s3, max_jerk_deg_s3});
}

bool TrajectoryOptions::has_jerk_limit() const {
    const std::array<double, 3> j = jerk_limits_deg_s3();
    return j[0] > 0.0 && j[1] > 0.0 && j[2] > 0.0;
}

void TrajectoryOptions::set_velocity_limit(double deg_s) {
    max_velocity_deg_s = deg_s;
    max_joint_velocity_deg_s.reset();
}

void TrajectoryOptions::set_acceleration_limit(double deg_s2) {
    max_acceleration_deg_s2 = deg_s2;
    max_joint_acceleration_deg_s2.reset();
}

void TrajectoryOptions::set_jerk_limit(double deg_s3) {
    max_jerk_deg_s3 = deg_s3;
    max_joint_jerk_deg_s3.reset();
}

void TrajectoryOptions::validate() const {
    // A per-joint limit replaces its scalar, which is then not checked (it is unused).
    const auto joints = [](const char* field, const std::array<double, 3>& v, bool jerk) {
        for (int i = 0; i < 3; ++i) {
            const std::string f = std::string(field) + "[" + std::to_string(i) + "]";
            require_finite(f, v[i]);
            if (!jerk) require_positive(f, v[i]);
            else if (v[i] < 0.0) throw_invalid(f, "must not be negative (0: no jerk limit)");
        }
        // One jerk-limited timing serves the three joints: no limit on one joint beside
        // limits on the others (0 for all three: none).
        if (jerk && (v[0] > 0.0 || v[1] > 0.0 || v[2] > 0.0)) {
            for (int i = 0; i < 3; ++i)
                if (v[i] == 0.0)
                    throw_invalid(std::string(field) + "[" + std::to_string(i) + "]",
                                  "must be positive when another joint has a jerk limit (0 for all three: none)");
        }
    };
    if (max_joint_velocity_deg_s) joints("max_joint_velocity_deg_s", *max_joint_velocity_deg_s, false);
    else require_positive("max_velocity_deg_s", max_velocity_deg_s);
    if (max_joint_acceleration_deg_s2) joints("max_joint_acceleration_deg_s2", *max_joint_acceleration_deg_s2, false);
    else require_positive("max_acceleration_deg_s2", max_acceleration_deg_s2);
    if (max_joint_jerk_deg_s3) {
        joints("max_joint_jerk_deg_s3", *max_joint_jerk_deg_s3, true);
    } else {
        require_finite("max_jerk_deg_s3", max_jerk_deg_s3);
        if (max_jerk_deg_s3 < 0.0) throw_invalid("max_jerk_deg_s3", "must not be negative (0: no jerk limit)");
    }
    require_finite("switch_duration_s", switch_duration_s);
    if (switch_duration_s < 0.0) throw_invalid("switch_duration_s", "must not be negative");
    require_positive("dt", dt);
    // Rest instants closer than 1e-9 s are merged: a shorter period would lose samples.
    if (dt < 1e-6) {
        throw_invalid("dt", "must be at least 1e-6 s, got " + short_number_text(dt));
    }
    if (blend) {
        require_finite("blend", *blend);
        if (*blend < 0.0) throw_invalid("blend", "must not be negative (0: stop at every corner)");
    }
    require_positive("limit_fraction", limit_fraction);
    if (limit_fraction > 1.0) throw_invalid("limit_fraction", "must not exceed 1");
    if (grid_per_motion < 10 || grid_per_motion > 1000000) throw_invalid("grid_per_motion", "must lie in [10, 1e6]");
    require_positive("grid_step", grid_step);
    if (grid_step < 1e-6) throw_invalid("grid_step", "must be at least 1e-6");
}

namespace {

// The waypoints of a path to time: finite and reachable.
void require_waypoints(const Mechanism& m, const ModePath& path) {
    const auto& w = path.waypoints;
    for (std::size_t i = 0; i < w.size(); ++i) {
        const std::string field = "path.waypoints[" + std::to_string(i) + "]";
        require_finite(field + ".x", w[i].pose.x);
        require_finite(field + ".y", w[i].pose.y);
        require_finite(field + ".phi", w[i].pose.phi);
        // Reachable waypoints bound every segment by the workspace, hence the samples of
        // every check below.
        const Reachability r = reachability(m, w[i].pose);
        if (!r.reachable) throw_invalid(field, "is not reachable: " + r.describe());
    }
}

// The timeline of curves and switch holds, back to back, before it is timed.
struct Timeline {
    std::vector<SmoothCurve> curves;
    std::vector<std::optional<TimeScaling>> timed;               // per curve, when timed while smoothing
    std::vector<std::pair<std::size_t, StopReason>> stop_after;  // curve index, reason
    std::vector<std::pair<bool, std::size_t>> order;             // (is curve, index)
};

// The runs between switches, smoothed; the switches, the blends and the extremes of the
// curves checked while smoothing go to `out`.
Timeline smoothed_timeline(const CurveValidator& validator, const detail::CurveTiming& timing, const ModePath& path,
                           const TrajectoryOptions& o, Trajectory& out) {
    const auto& w = path.waypoints;
    Timeline timeline;
    auto& curves = timeline.curves;
    auto& timed = timeline.timed;
    auto& stop_after = timeline.stop_after;
    auto& order = timeline.order;
    out.switches.reserve(w.size());
    std::vector<Pose> run{w[0].pose};
    // Under a jerk limit each curve with blends is also timed as the rest-to-rest motions
    // along the segments of the polyline it replaces (exactly as blend = 0 times them),
    // and the faster of the two is kept: smoothing never loses to stopping
    // (docs/planner.md, "Jerk").
    const bool compare_stops = o.has_jerk_limit() && !(o.blend && *o.blend == 0.0);
    auto close_run = [&](ActuatingMode mode) {
        SmoothRun r = smooth_run(validator, run, mode, o.blend);
        std::optional<SmoothRun> stopping;
        if (compare_stops && r.blends > 0) {
            stopping = smooth_run(validator, run, mode, 0.0);
            std::size_t total = 0;
            for (const std::size_t n : r.segments) total += n;
            if (stopping->curves.size() != total) stopping.reset();  // never expected: the same cleaned polyline
        }
        std::size_t segment = 0;
        for (std::size_t k = 0; k < r.curves.size(); ++k) {
            const std::size_t spans = r.segments[k];
            bool replaced = false;
            if (stopping && spans > 1) {
                Trajectory blended_extremes;
                recheck(validator, r.curves[k], blended_extremes);
                TimeScaling blended = timing.time(r.curves[k]);
                Trajectory stop_extremes;
                std::vector<TimeScaling> pieces;
                double stop_duration = 0.0;
                try {
                    for (std::size_t q = 0; q < spans; ++q) {
                        const SmoothCurve& c = stopping->curves[segment + q];
                        recheck(validator, c, stop_extremes);
                        pieces.push_back(timing.time(c));
                        stop_duration += pieces.back().duration();
                    }
                } catch (const Error& e) {
                    // A segment the blends avoid may fail the curve validator (a corner of
                    // given poses): then only the blended curve is valid.
                    if (e.kind() != Error::Kind::InvalidInput) throw;
                    stop_duration = std::numeric_limits<double>::infinity();
                }
                replaced = stop_duration < blended.duration();
                const Trajectory& kept = replaced ? stop_extremes : blended_extremes;
                out.min_inv_kappa = std::min(out.min_inv_kappa, kept.min_inv_kappa);
                out.max_psi_deg = std::max(out.max_psi_deg, kept.max_psi_deg);
                if (kept.min_distance) out.min_distance = std::min(out.min_distance.value_or(*kept.min_distance), *kept.min_distance);
                if (replaced) {
                    for (std::size_t q = 0; q < spans; ++q) {
                        curves.push_back(std::move(stopping->curves[segment + q]));
                        timed.push_back(std::move(pieces[q]));
                        order.emplace_back(true, curves.size() - 1);
                        if (q + 1 < spans) stop_after.emplace_back(curves.size() - 1, StopReason::Faster);
                    }
                    const auto& p = r.curves[k].pieces();
                    r.blends -= static_cast<int>(std::count_if(p.begin(), p.end(), [](const auto& x) { return x.blend; }));
                    r.shrunk -= r.shrunk_in[k];
                } else {
                    curves.push_back(std::move(r.curves[k]));
                    timed.push_back(std::move(blended));
                    order.emplace_back(true, curves.size() - 1);
                }
            } else {
                curves.push_back(std::move(r.curves[k]));
                timed.emplace_back();
                order.emplace_back(true, curves.size() - 1);
            }
            if (k < r.stops.size()) stop_after.emplace_back(curves.size() - 1, r.stops[k]);
            segment += spans;
        }
        out.blends += r.blends;
        out.shrunk_blends += r.shrunk;
    };
    for (std::size_t i = 1; i < w.size(); ++i) {
        if (w[i].mode == w[i - 1].mode) {
            run.push_back(w[i].pose);
            continue;
        }
        close_run(w[i - 1].mode);
        out.switches.push_back(SwitchEvent{0.0, 0.0, w[i - 1].mode, w[i].mode, w[i].pose});
        order.emplace_back(false, out.switches.size() - 1);
        run.assign(1, w[i].pose);
    }
    close_run(w.back().mode);
    return timeline;
}

// The re-check of the curves not checked while smoothing, and the extremes of the indices
// at the switch poses (or at the one pose of a path that does not move), into `out`.
void record_extremes(const CurveValidator& validator, const Timeline& timeline, const ModePath& path,
                     Trajectory& out) {
    const auto& w = path.waypoints;
    const auto& curves = timeline.curves;
    const auto& timed = timeline.timed;
    for (std::size_t k = 0; k < curves.size(); ++k)
        if (!timed[k]) recheck(validator, curves[k], out);  // the others were checked while smoothing
    for (const SwitchEvent& e : out.switches) {
        for (const ActuatingMode mode : {e.from, e.to}) {
            if (!validator.pose_valid(e.pose, mode))
                throw Error(Error::Kind::InvalidInput, "path", "the switch pose " + describe(e.pose, mode) + " is not valid");
            const ModeIndices idx = validator.indices(e.pose, mode);
            out.min_inv_kappa = std::min(out.min_inv_kappa, idx.inv_kappa);
            out.max_psi_deg = std::max(out.max_psi_deg, idx.psi_deg());
        }
    }
    if (w.size() == 1 || (curves.empty() && out.switches.empty())) {
        const ModeIndices idx = validator.indices(w[0].pose, w[0].mode);
        out.min_inv_kappa = idx.inv_kappa;
        out.max_psi_deg = idx.psi_deg();
    }
}

// The timed timeline: each curve timed (or its timing while smoothing kept) and kept
// within the torque limit between its grid points, each hold switch_duration_s long; the
// switch and stop times go to `out`, the total to out.duration.
std::vector<Item> lay_out(const detail::CurveTiming& timing, const Timeline& timeline, const TrajectoryOptions& o,
                          Trajectory& out) {
    const auto& curves = timeline.curves;
    const auto& timed = timeline.timed;
    const auto& stop_after = timeline.stop_after;
    std::vector<Item> items;
    double t = 0.0;
    std::size_t next_stop = 0;
    for (const auto& [is_curve, index] : timeline.order) {
        Item it;
        it.t0 = t;
        if (is_curve) {
            it.curve = &curves[index];
            it.scaling = timed[index] ? *timed[index] : timing.time(curves[index]);
            it.scaling = timing.between_grid_points(curves[index], it.scaling);  // between grid points
            it.duration = it.scaling.duration();
        } else {
            SwitchEvent& e = out.switches[index];
            e.t_start = t;
            e.t_end = t + o.switch_duration_s;
            it.hold = &e;
            it.duration = o.switch_duration_s;
        }
        t += it.duration;
        items.push_back(std::move(it));
        if (is_curve && next_stop < stop_after.size() && stop_after[next_stop].first == index) {
            const SmoothCurve& c = curves[index];
            out.stops.push_back(StopEvent{t, c.pose(c.length()), c.mode(), stop_after[next_stop].second});
            ++next_stop;
        }
    }
    out.duration = t;
    return items;
}

// `times` with every rest instant of the timeline (each item's start and end, and the
// end t), sorted, instants closer than a nanosecond merged.
std::vector<double> with_rest_instants(std::vector<double> times, const std::vector<Item>& items, double t) {
    for (const Item& it : items) {
        times.push_back(it.t0);
        times.push_back(it.t0 + it.duration);
    }
    times.push_back(t);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end(), [](double x, double y) { return y - x < 1e-9; }),
                times.end());
    return times;
}

}  // namespace

Trajectory time_parameterize(const PlanningSettings& settings, const ModePath& path, const TrajectoryOptions& o) {
    o.validate();
    if (path.waypoints.empty()) throw_invalid("path", "has no waypoints");
    const CurveValidator validator = make_curve_validator(settings);
    const Mechanism& m = settings.mechanism;
    require_waypoints(m, path);
    const detail::CurveTiming timing(m, o, settings.wrench());  // the dynamics model built once
    const auto& w = path.waypoints;

    // The phases: the smoothed timeline, its checks, its timing, its samples.
    Trajectory out;
    const Timeline timeline = smoothed_timeline(validator, timing, path, o, out);
    record_extremes(validator, timeline, path, out);
    const std::vector<Item> items = lay_out(timing, timeline, o, out);
    const double t = out.duration;
    out.payload_wrench = settings.payload_wrench;
    // With a dynamics object every sample carries the full torques (docs/dynamics.md).
    const DynamicsModel* dynamics = timing.dynamics_model();  // the timing's own
    if (m.geometry().dynamics) {
        out.dynamic_torques = true;
        if (const auto& limit = m.geometry().dynamics->max_torque) out.max_torque = *limit;
    }

    // Sample times: the uniform grid plus every rest instant.
    std::vector<double> times;
    // At most kMaxSamples samples (about 1 KB of memory each with the output's text);
    // compared as a double first, so that no conversion overflows.
    constexpr double kMaxSamples = 5e5;
    const double sample_count = std::floor(t / o.dt);
    if (!(sample_count <= kMaxSamples)) {
        char reason[200];
        std::snprintf(reason, sizeof reason,
                      "gives %.4g samples over the trajectory's %.6g s, above the bound of %.0f samples (memory); "
                      "lower the rate",
                      sample_count, t, kMaxSamples);
        throw_invalid("dt", reason);
    }
    const auto steps = static_cast<long long>(sample_count);
    for (long long j = 0; j <= steps; ++j) times.push_back(j * o.dt);
    times = with_rest_instants(std::move(times), items, t);

    // At a shared boundary the later item speaks, so a hold's end shows the new mode and
    // a curve's start its own mode.
    const auto sample_at = [&](double ti, const TrajectorySample* prev) {
        Pose pose = w.back().pose;
        ActuatingMode mode = w.back().mode;
        PlatformMotion motion;
        const auto it = std::upper_bound(items.begin(), items.end(), ti + 1e-12,
                                         [](double x, const Item& p) { return x < p.t0; });
        if (it == items.begin() && !items.empty()) {
            pose = w.front().pose;
            mode = w.front().mode;
        } else if (it != items.begin()) {
            const Item& p = *(it - 1);
            if (p.curve) {
                pose = p.curve->pose(p.scaling.s_at(ti - p.t0));
                mode = p.curve->mode();
                motion = motion_on(*p.curve, p.scaling, ti - p.t0);
            } else {
                pose = p.hold->pose;
                mode = ti < p.hold->t_end - 1e-12 ? p.hold->from : p.hold->to;
            }
        }
        return make_sample(m, ti, pose, mode, motion, prev, settings.payload_wrench, dynamics);
    };
    for (double ti : times) {
        const TrajectorySample s = sample_at(ti, out.samples.empty() ? nullptr : &out.samples.back());
        const Pose& pose = s.pose;
        const ActuatingMode mode = s.mode;
        const ModeIndices idx = validator.indices(pose, mode);
        if (!validator.exactly_valid(pose, mode))
            throw Error(Error::Kind::Internal, "trajectory", "the sample at t = " + std::to_string(ti) + " s, " +
                                                                 describe(pose, mode) + ", fails the thresholds");
        out.min_inv_kappa = std::min(out.min_inv_kappa, idx.inv_kappa);
        out.max_psi_deg = std::max(out.max_psi_deg, idx.psi_deg());
        for (int leg = 0; leg < 3; ++leg) {
            out.peak_torque[leg] = std::max(out.peak_torque[leg], std::abs(s.torque[leg]));
            if (out.max_torque && !(std::abs(s.torque[leg]) <= (*out.max_torque)[leg]))
                throw Error(Error::Kind::Internal, "trajectory",
                            "the sample at t = " + std::to_string(ti) + " s, " + describe(pose, mode) +
                                ", exceeds the torque limit on actuator " + std::to_string(leg + 1));
        }
        out.samples.push_back(s);
    }
    // The same evaluation on a finer grid for plots (the torque plot): the output grid
    // divided by the smallest whole k that gives at least kPlotSamples points or one
    // every kPlotStep, whichever is fewer, so that every output sample is also a plot
    // point; plus every rest instant. None when the output is already as fine.
    constexpr double kPlotSamples = 1000.0, kPlotStep = 1e-3;
    const double target = std::max(t / kPlotSamples, kPlotStep);
    const double split = std::ceil(o.dt / target - 1e-9);
    if (o.plot_samples && split >= 2.0 && t > 0.0) {
        const double fine_dt = o.dt / split;
        std::vector<double> fine;
        const auto n = static_cast<long long>(std::floor(t / fine_dt + 1e-9));
        for (long long j = 0; j <= n; ++j) fine.push_back(static_cast<double>(j) * fine_dt);
        fine = with_rest_instants(std::move(fine), items, t);
        out.plot_samples.reserve(fine.size());
        for (double ti : fine) out.plot_samples.push_back(sample_at(ti, out.plot_samples.empty() ? nullptr : &out.plot_samples.back()));
    }
    return out;
}

}  // namespace vam
