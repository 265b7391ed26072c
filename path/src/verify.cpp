#include "vam/path/verify.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "vam/base/error.hpp"
#include "vam/base/number_text.hpp"
#include "vam/kinematics/pose_text.hpp"
#include <Eigen/LU>

#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/jacobian.hpp"
#include "vam/path/settings.hpp"

namespace vam {
namespace {

std::string describe_pose(const Pose& p) { return pose_text(p); }

bool bit_identical(const Pose& a, const Pose& b) {
    return std::memcmp(&a.x, &b.x, sizeof(double)) == 0 && std::memcmp(&a.y, &b.y, sizeof(double)) == 0 &&
           std::memcmp(&a.phi, &b.phi, sizeof(double)) == 0;
}

// Why a pose is invalid in a mode, naming the index and its value (docs/conventions.md section 3).
std::string why_invalid(const ModeEvaluator& ev, const Pose& p, ActuatingMode mode, const ModeIndices& m) {
    const Reachability r = reachability(ev.mechanism(), p);
    if (!r.reachable) return "not reachable: " + r.describe();
    if (const Feasibility* f = ev.feasibility()) {
        const FeasibilityReport fr = f->check(p);
        if (!fr.feasible()) return "infeasible: " + fr.cause;
    }
    const Thresholds& t = ev.thresholds();
    const bool indices_hold = m.inv_kappa > t.min_inv_kappa && m.psi_deg() < t.max_psi_deg;
    if (indices_hold) {  // a per-mode criterion: the static torques, the deflection bound
        for (const auto& criterion : ev.criteria()) {
            std::string why = criterion->why_fails(p, mode);
            if (!why.empty()) return why;
        }
    }
    if (!(m.inv_kappa > t.min_inv_kappa))
        return "kappa_F^-1 = " + number_text(m.inv_kappa) + " <= " + number_text(t.min_inv_kappa);
    return "psi = " + number_text(m.psi_deg()) + " deg >= " + number_text(t.max_psi_deg) + " deg";
}

// Signs of det A and the B_ii (-1 when unreachable). Constant along any valid motion,
// since each vanishes only where kappa_F^-1 = 0: a change between two samples is a
// singularity crossed between them, which a thin invalid band can hide from sampling.
// Written here again, not shared with the planner's motion checks, on purpose.
int singular_signs(const Mechanism& mech, const Pose& p, ActuatingMode mode) {
    Posture q;
    if (!inverse_kinematics(mech, p, q)) return -1;
    int s = direct_jacobian(mech, q, mode).determinant() > 0.0 ? 1 : 0;
    const Eigen::Vector3d b = inverse_jacobian_diagonal(mech, q, mode);
    for (int leg = 0; leg < 3; ++leg) s |= (b[leg] > 0.0 ? 2 : 0) << leg;
    return s;
}

class Checker {
public:
    Checker(const ModeEvaluator& ev, PathCheck& out) : ev_(ev), out_(out) {}

    // Evaluates one pose in one mode, updating extremes; records the first failure.
    // `where` builds the failure's context only when it is needed (the hot loop).
    template <class Where>
    void sample(const Pose& p, ActuatingMode mode, int waypoint, int sample, const Where& where) {
        const ModeIndices m = ev_.evaluate(p, mode);
        ++out_.samples;
        const PathLocation at{waypoint, sample, p, mode};
        if (m.inv_kappa < out_.min_inv_kappa) {
            out_.min_inv_kappa = m.inv_kappa;
            out_.min_inv_kappa_at = at;
        }
        if (m.psi_deg() > out_.max_psi_deg) {
            out_.max_psi_deg = m.psi_deg();
            out_.max_psi_at = at;
        }
        if (!m.valid && out_.reason.empty()) fail(at, where() + " at " + describe_pose(p) + ": " + why_invalid(ev_, p, mode, m));
    }
    void fail(const PathLocation& at, const std::string& reason) {
        if (!out_.reason.empty()) return;
        out_.failure = at;
        out_.reason = reason;
    }

private:
    const ModeEvaluator& ev_;
    PathCheck& out_;
};

}  // namespace

PathCheck verify_path(const ModeEvaluator& exact_evaluator, const ModePath& path, double step,
                      const std::optional<Pose>& start, const std::optional<Pose>& goal) {
    const double rho = exact_evaluator.mechanism().characteristic_length();
    const double spec_step = verification_step(rho);
    require_finite("step", step);
    if (step == 0.0) step = spec_step;
    if (!(step > 0.0) || step > spec_step)
        throw_invalid("step", "must be in (0, " + std::to_string(spec_step) +
                                  "] (the re-check step, docs/conventions.md section 5)");
    path.require_finite_waypoints();

    PathCheck out;
    Checker check(exact_evaluator, out);
    const auto& w = path.waypoints;
    if (start && pose_distance(*start, w.front().pose, rho) > 1e-9)
        check.fail(PathLocation{0, -1, w.front().pose, w.front().mode},
                   "the first waypoint " + describe_pose(w.front().pose) + " is not the start " +
                       describe_pose(*start));
    if (goal && pose_distance(*goal, w.back().pose, rho) > 1e-9)
        check.fail(PathLocation{int(w.size()) - 1, -1, w.back().pose, w.back().mode},
                   "the last waypoint " + describe_pose(w.back().pose) + " is not the goal " +
                       describe_pose(*goal));
    if (w.size() == 1)
        check.sample(w[0].pose, w[0].mode, 0, -1, [&] { return "waypoint 0 in mode " + std::to_string(w[0].mode.number()); });

    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        const Waypoint& a = w[i];
        const Waypoint& b = w[i + 1];
        const int wi = static_cast<int>(i);
        const std::string ends = std::to_string(i) + " -> " + std::to_string(i + 1);
        if (a.mode != b.mode) {
            const std::string where = "switch " + ends + " (mode " + std::to_string(a.mode.number()) + " to " +
                                      std::to_string(b.mode.number()) + ")";
            if (!bit_identical(a.pose, b.pose))
                check.fail(PathLocation{wi, -1, b.pose, b.mode},
                           where + ": the pose changes from " + describe_pose(a.pose) + " to " +
                               describe_pose(b.pose) + " (a switch is at rest)");
            check.sample(a.pose, a.mode, wi, -1, [&] { return where + ", before"; });
            check.sample(b.pose, b.mode, wi, -1, [&] { return where + ", after"; });
            continue;
        }
        // Uniform samples t = j/n, both ends included, spacing <= step (docs/conventions.md section 5).
        const double d = pose_distance(a.pose, b.pose, rho);
        // No valid motion is that long (both ends lie in the workspace); the bound keeps
        // the count an int.
        const double segments = d > 0.0 ? std::ceil(d / step) : 1.0;
        if (!(segments <= 1e8)) {
            check.sample(a.pose, a.mode, wi, 0, [&] { return "motion " + ends + ", its start"; });
            check.fail(PathLocation{wi, -1, b.pose, b.mode},
                       "motion " + ends + " is too long to be valid (" + describe_pose(a.pose) + " to " +
                           describe_pose(b.pose) + ")");
            continue;
        }
        const int n = static_cast<int>(segments);
        const Mechanism& mech = exact_evaluator.mechanism();
        // docs/conventions.md section 7: sampling alone can step over a thin obstacle; the conservative
        // certificate cannot (the same feasibility model as planning, by design: it is
        // geometry, not a planning heuristic).
        if (const Feasibility* f = exact_evaluator.feasibility()) {
            const MotionFeasibility mf = f->check_motion(a.pose, b.pose);
            if (!mf.feasible) {
                const Pose at = interpolate(a.pose, b.pose, mf.certified);
                const FeasibilityReport fr = f->check(at);
                check.fail(PathLocation{wi, -1, at, a.mode},
                           "motion " + ends + " is not certified feasible beyond t = " + std::to_string(mf.certified) +
                               " (at " + describe_pose(at) + ": " +
                               (fr.feasible() ? "a body or joint could reach its limit before the next check"
                                              : fr.cause) +
                               ")");
            }
        }
        const int signs0 = singular_signs(mech, a.pose, a.mode);
        for (int j = 0; j <= n; ++j) {
            const Pose p = j == 0 ? a.pose : j == n ? b.pose : interpolate(a.pose, b.pose, double(j) / n);
            auto where = [&] {
                return "motion " + ends + " in mode " + std::to_string(a.mode.number()) + ", sample " +
                       std::to_string(j) + " of " + std::to_string(n);
            };
            check.sample(p, a.mode, wi, j, where);
            if (signs0 >= 0 && singular_signs(mech, p, a.mode) != signs0)
                check.fail(PathLocation{wi, j, p, a.mode},
                           where() + " at " + describe_pose(p) +
                               ": a singularity is crossed since the previous sample (the sign of det A or of "
                               "some B_ii changes)");
            // The rest of a motion that already failed changes nothing but the run time
            // (a motion towards a far-away pose would be sampled for minutes).
            if (!out.reason.empty() && j < n) {
                check.sample(b.pose, a.mode, wi, n, where);
                break;
            }
        }
    }
    out.ok = out.reason.empty();
    return out;
}

}  // namespace vam
