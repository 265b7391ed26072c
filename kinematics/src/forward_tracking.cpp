#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "vam/base/error.hpp"
#include "vam/kinematics/forward_kinematics.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "forward_circles.hpp"

namespace vam {
namespace {

std::string tracking_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// The two solutions nearest `from` (path metric): indices and distances, -1 / infinity
// when missing.
struct Nearest {
    int first = -1, second = -1;
    double d1 = std::numeric_limits<double>::infinity(), d2 = std::numeric_limits<double>::infinity();
};

Nearest nearest_solutions(const ForwardSolutions& solutions, const Pose& from, double rho) {
    Nearest n;
    for (std::size_t k = 0; k < solutions.size(); ++k) {
        const double d = pose_distance(from, solutions[k].pose, rho);
        if (d < n.d1) {
            n.second = n.first;
            n.d2 = n.d1;
            n.first = static_cast<int>(k);
            n.d1 = d;
        } else if (d < n.d2) {
            n.second = static_cast<int>(k);
            n.d2 = d;
        }
    }
    return n;
}

// phi of `to` moved by whole turns next to `from`: the tracked pose stays continuous.
Pose continued(const Pose& from, Pose to) {
    to.phi = from.phi + shortest_angle(from.phi, to.phi);
    return to;
}

}  // namespace

void TrackingOptions::validate() const {
    require_finite("max_step", max_step);
    if (max_step < 0.0) throw_invalid("max_step", "must not be negative (0 selects rho / 4)");
    require_finite("ambiguity_ratio", ambiguity_ratio);
    if (!(ambiguity_ratio >= 1.0)) throw_invalid("ambiguity_ratio", "must be at least 1");
    require_finite("start_tolerance", start_tolerance);
    if (start_tolerance < 0.0) throw_invalid("start_tolerance", "must not be negative (0 selects 1e-6 rho)");
    forward.validate();
}

std::string to_string(TrackStatus status) {
    switch (status) {
        case TrackStatus::Ok: return "ok";
        case TrackStatus::Ambiguous: return "ambiguous";
        case TrackStatus::NoNearbySolution: return "no nearby solution";
    }
    return "unknown";
}

ForwardTracker::ForwardTracker(const Mechanism& mechanism, const Pose& start, const Reading& first,
                               const TrackingOptions& options)
    : mechanism_(mechanism), options_(options) {
    options_.validate();
    first.validate();
    require_finite("start.x", start.x);
    require_finite("start.y", start.y);
    require_finite("start.phi", start.phi);
    rho_ = mechanism_.characteristic_length();
    max_step_ = options_.max_step > 0.0 ? options_.max_step : 0.25 * rho_;
    for (int i = 0; i < 3; ++i) platform_norm_[i] = mechanism_.geometry().platform_points[i].norm();

    const double tolerance = options_.start_tolerance > 0.0 ? options_.start_tolerance : 1e-6 * rho_;
    const ForwardResult r = forward_kinematics(mechanism_, first, options_.forward);
    const Nearest n = nearest_solutions(r.solutions, start, rho_);
    const std::string pose_text = "the pose (" + tracking_number(start.x) + ", " + tracking_number(start.y) + ", " +
                                  tracking_number(rad_to_deg(start.phi)) + " deg)";
    if (n.first < 0) throw_invalid("start", pose_text + " cannot give the first reading: it has no solution");
    if (n.d1 > tolerance)
        throw_invalid("start", pose_text + " does not give the first reading: its nearest solution is " +
                                   tracking_number(n.d1) + " away (at most " + tracking_number(tolerance) + ")");
    if (n.d2 <= options_.ambiguity_ratio * n.d1 || n.d2 <= tolerance)
        throw_invalid("start", pose_text + " is at a forward singularity of the first reading: two solutions lie within " +
                                   tracking_number(n.d2));
    current_ = {continued(start, r.solutions[n.first].pose), r.solutions[n.first].working_mode, n.d1};
}

bool ForwardTracker::newton_step(const Reading& reading) {
    const Geometry& g = mechanism_.geometry();
    const detail::ReadingCircles circles = detail::reading_circles(g, reading);
    Pose pose = current_.pose;
    Eigen::Matrix3d inverse;
    double last_step = 0.0;
    if (detail::newton_on_circles(g, circles, rho_, pose, 8, 1e-7, inverse, last_step) != detail::NewtonOutcome::Settled)
        return false;
    const double dx = pose.x - current_.pose.x, dy = pose.y - current_.pose.y;
    const double dphi = rho_ * (pose.phi - current_.pose.phi);  // Newton moved phi continuously
    const double d1 = std::sqrt(dx * dx + dy * dy + dphi * dphi);
    if (!(d1 <= max_step_)) return false;
    // Uniqueness (docs/forward-kinematics.md): in the coordinates (x, y, rho phi) the
    // equations' Jacobian J is L-Lipschitz on the ball of radius R about the root, so
    // no other root lies within R when |J^-1| L R < 2. With R = (1 + ratio) d1 every
    // other solution is farther than ratio * d1 from the previous pose. |J^-1| is
    // bounded by the Frobenius norm of the inverse Newton last used, taken last_step
    // before the root: |J(root)^-1| <= b / (1 - b L last_step).
    const double radius = (1.0 + options_.ambiguity_ratio) * d1 + last_step;
    const double inverse_sq = inverse.topRows<2>().squaredNorm() + rho_ * rho_ * inverse.row(2).squaredNorm();
    double lipschitz_sq = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double c = platform_norm_[i] / rho_;
        const double reach = std::sqrt(circles.radius_sq[i]) + radius * std::sqrt(1.0 + c * c);
        const double h_ss = (platform_norm_[i] * platform_norm_[i] + platform_norm_[i] * reach) / (rho_ * rho_);
        lipschitz_sq += 2.0 + 2.0 * c * c + h_ss * h_ss;
    }
    const double bl = std::sqrt(inverse_sq * lipschitz_sq);
    const double shift = bl * last_step;
    if (!(shift < 0.5 && bl / (1.0 - shift) * radius < 2.0)) return false;
    // Newton's error after the last step is about b L last_step^2 / 2: one more step
    // where that is not negligible (a nearly singular Jacobian).
    if (shift > 1e-7 &&
        detail::newton_on_circles(g, circles, rho_, pose, 1, 1.0, inverse, last_step) == detail::NewtonOutcome::Failed)
        return false;
    const WorkingMode w = detail::working_mode_on_circles(g, reading, circles, pose);
    Posture posture;
    double residual = 0.0;
    if (!detail::reproduces(mechanism_, reading, pose, w, options_.forward.tolerance, posture, residual)) return false;
    current_ = {pose, w, d1};
    return true;
}

TrackStatus ForwardTracker::full_step(const Reading& reading) {
    const ForwardResult r = forward_kinematics(mechanism_, reading, options_.forward);
    if (r.degenerate) {
        message_ = "ambiguous: the reading admits a continuum of poses (an architecture singularity)";
        return TrackStatus::Ambiguous;
    }
    const Nearest n = nearest_solutions(r.solutions, current_.pose, rho_);
    if (n.first < 0) {
        message_ = "no nearby solution: the reading has no solution";
        return TrackStatus::NoNearbySolution;
    }
    if (n.d1 > max_step_) {
        message_ = "no nearby solution: the nearest is " + tracking_number(n.d1) + " from the previous pose (at most " +
                   tracking_number(max_step_) + ")";
        return TrackStatus::NoNearbySolution;
    }
    if (n.d2 <= options_.ambiguity_ratio * n.d1) {
        message_ = "ambiguous: two solutions lie " + tracking_number(n.d1) + " and " + tracking_number(n.d2) +
                   " from the previous pose (a forward singularity crossed)";
        return TrackStatus::Ambiguous;
    }
    const ForwardSolution& s = r.solutions[n.first];
    current_ = {continued(current_.pose, s.pose), s.working_mode, n.d1};
    return TrackStatus::Ok;
}

TrackStatus ForwardTracker::update(const Reading& reading) {
    reading.validate();
    message_.clear();
    if (newton_step(reading)) {
        ++fast_steps_;
        return TrackStatus::Ok;
    }
    ++full_solves_;
    return full_step(reading);
}

TrackingResult track_forward(const Mechanism& mechanism, const Pose& start, const std::vector<Reading>& readings,
                             const TrackingOptions& options) {
    if (readings.empty()) throw_invalid("readings", "there is no reading to start from");
    for (std::size_t k = 0; k < readings.size(); ++k) {
        try {
            readings[k].validate();
        } catch (const Error& e) {
            throw_invalid("readings[" + std::to_string(k) + "]." + e.field(), e.reason());
        }
    }
    TrackingResult result;
    ForwardTracker tracker(mechanism, start, readings[0], options);
    result.poses.reserve(readings.size());
    result.poses.push_back(tracker.current());
    for (std::size_t k = 1; k < readings.size(); ++k) {
        const TrackStatus status = tracker.update(readings[k]);
        if (status != TrackStatus::Ok) {
            result.status = status;
            result.failed_row = k;
            result.message = "row " + std::to_string(k + 1) + ": " + tracker.message();
            break;
        }
        result.poses.push_back(tracker.current());
    }
    return result;
}

}  // namespace vam
