// The conservative motion check of docs/conventions.md section 7 ("no tunnelling"). Along the motion
// pose(t) = interpolate(a, b, t), t in [0, 1], with dp = |p_b - p_a| and dphi the
// shortest arc, every body point moves at a bounded rate (per unit of t):
//   platform points and C_i:  |d/dt| <= dp + max_i |c_i| dphi                  (rigid body)
//   B_i:                      |dB_i/dt| <= |dC_i/dt| / |sin delta_i|
// (from |B_i - C_i| = l2 with B_i on the circle about A_i: alpha_i' = (C_i - B_i).C_i' /
// ((B_i - A_i) x (C_i - B_i)) and |(B_i - A_i) x (C_i - B_i)| = l1 l2 |sin delta_i|),
// and points of a link, convex combinations of its two joints, no faster than the
// faster joint. Over a step [t, t + h], |A_iC_i| stays within h |dC_i/dt| of its value
// at t, which bounds |sin delta_i| from below by the law of cosines; the joints turn at
// |alpha'| <= |B'|/l1, |theta'| <= (|C'| + |B'|)/l2, |delta'| <= |theta'| + |alpha'|,
// |gamma'| <= dphi + |theta'|. A step is taken only when the bounded displacement is
// below the slack at t: distance - clearance to obstacles, half of it between two
// bodies (both move), the margin to the nearest joint limit. Then nothing can touch
// and no joint can leave its interval between two checks, however thin the obstacle.

#include <algorithm>
#include <cmath>

#include "collision_model.hpp"

namespace vam {
namespace {

struct Slack {
    double obstacle, self, joint;  // +inf when that constraint is absent
};

constexpr double kInf = std::numeric_limits<double>::infinity();

// min |sin delta_i| over the poses whose |A_iC_i| lies within `dr` of r0; 0 when that
// range leaves the open reach interval (the leg could fold or stretch).
double min_sin_elbow(double l1, double l2, double r0, double dr) {
    const double lo = r0 - dr, hi = r0 + dr;
    if (!(lo > std::abs(l1 - l2)) || !(hi < l1 + l2)) return 0.0;
    auto sin_at = [&](double r) {
        const double c = (r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        return std::sqrt(std::max(0.0, 1.0 - c * c));
    };
    return std::min(sin_at(lo), sin_at(hi));  // |cos| is largest at an end of the range
}

}  // namespace

MotionFeasibility Feasibility::check_motion(const Pose& a, const Pose& b) const {
    const Model& m = *model_;
    const Geometry& g = m.mechanism.geometry();
    MotionFeasibility out;
    const double dp = std::hypot(b.x - a.x, b.y - a.y);
    const double dphi = std::abs(shortest_angle(a.phi, b.phi));
    const double v_platform = dp + m.max_platform_radius * dphi;
    std::array<double, 3> v_c{};
    for (int i = 0; i < 3; ++i) v_c[i] = dp + g.platform_points[i].norm() * dphi;
    const double clearance = m.scene ? m.scene->clearance : 0.0;
    // Obstacles beyond this are left out of an R-tree query: the walk then advances
    // at most this far (in body displacement) per check.
    const double horizon = clearance + m.mechanism.characteristic_length();
    // A step below this (in t) is a motion grazing a constraint: rejected rather than
    // walked forever.
    const double min_step = 1e-9;

    double t = 0.0;
    Posture q;
    Proximity obstacle, self;
    for (int guard = 0; guard < 1000000; ++guard) {
        const Pose p = interpolate(a, b, t);
        ++out.checks;
        if (!inverse_kinematics(m.mechanism, p, q)) {
            out.blocked = true;
            return out;
        }
        Slack s{kInf, kInf, kInf};
        if (m.limited) s.joint = joint_limit_margin(g.joint_limits, joint_angles(m.mechanism, q));
        if (m.scene) {
            detail::nearest_pairs(m, q, horizon, obstacle, self);
            s.obstacle = obstacle.distance - clearance;
            s.self = 0.5 * (self.distance - clearance);
        }
        if (!(s.joint >= 0.0) || !(s.obstacle > 0.0) || !(s.self > 0.0)) {
            out.blocked = true;
            return out;
        }
        out.certified = t;
        if (t >= 1.0) {
            out.feasible = true;
            return out;
        }
        const double body_slack = std::min(s.obstacle, s.self);
        std::array<double, 3> r0{};
        for (int i = 0; i < 3; ++i) r0[i] = (q.c[i] - q.a[i]).norm();
        // The largest step whose bounds fit in the slack: try the rest of the motion,
        // then shrink to what the rates over the tried step allow.
        double h = 1.0 - t;
        for (;;) {
            double v_body = v_platform, w_joint = 0.0;
            bool bounded = true;
            for (int i = 0; i < 3; ++i) {
                const double l1 = g.proximal_lengths[i], l2 = g.distal_lengths[i];
                const double sin_min = min_sin_elbow(l1, l2, r0[i], h * v_c[i]);
                if (!(sin_min > 0.0)) {
                    bounded = v_c[i] == 0.0;  // a leg whose C_i stays put keeps its B_i
                    if (!bounded) break;
                    continue;
                }
                const double v_b = v_c[i] / sin_min;
                const double w_alpha = v_b / l1, w_theta = (v_c[i] + v_b) / l2;
                v_body = std::max(v_body, v_b);
                w_joint = std::max({w_joint, w_alpha, w_theta, w_theta + w_alpha, dphi + w_theta});
            }
            if (bounded) {
                const double need_body = h * v_body, need_joint = h * w_joint;
                if (need_body < body_slack && need_joint < s.joint) break;
                // The rates only fall as h shrinks, so this ratio step is safe to try next.
                double ratio = 0.5;
                if (need_body > 0.0) ratio = std::min(ratio, 0.9 * body_slack / need_body);
                if (need_joint > 0.0) ratio = std::min(ratio, 0.9 * s.joint / need_joint);
                h *= std::max(ratio, 1e-3);
            } else {
                h *= 0.5;
            }
            if (h < min_step) {
                // Stalled at a constraint. Blocked when the motion enters it just past
                // here (poses 1e-7 .. 1e-3 further in t), which tells a motion into an
                // obstacle from one grazing it.
                for (double ahead = 1e-7; ahead < 2e-3 && !out.blocked; ahead *= 10.0) {
                    if (t + ahead > 1.0) break;
                    ++out.checks;
                    out.blocked = !inverse_kinematics(m.mechanism, interpolate(a, b, t + ahead), q) || !feasible(q);
                }
                return out;
            }
        }
        t = std::min(1.0, t + h);
    }
    return out;
}

}  // namespace vam
