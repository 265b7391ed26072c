#include "vam/kinematics/indices.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "vam/base/error.hpp"
#include "vam/kinematics/jacobian.hpp"
#include "vam/kinematics/kappa_terms.hpp"

namespace vam {

std::string to_string(ConditionIndex index) { return index == ConditionIndex::J ? "J" : "A"; }

ConditionIndex parse_condition_index(const std::string& text) {
    if (text == "J" || text == "j") return ConditionIndex::J;
    if (text == "A" || text == "a") return ConditionIndex::A;
    throw_invalid("index", "must be J (kinematic Jacobian) or A (direct Jacobian), got \"" + text + "\"");
}

void IndexOptions::validate() const {
    require_finite("normalizing length", normalizing_length);
    if (normalizing_length < 0.0) throw_invalid("normalizing length", "must be positive (or 0 for the default)");
}

double IndexOptions::length(const Mechanism& mechanism) const {
    if (normalizing_length > 0.0) return normalizing_length;
    return index == ConditionIndex::J ? mechanism.characteristic_length() : kDefaultDirectLength;
}

void Thresholds::validate() const {
    require_finite("min_inv_kappa", min_inv_kappa);
    require_finite("max_psi_deg", max_psi_deg);
    if (min_inv_kappa < 0.0 || min_inv_kappa >= 1.0) throw_invalid("min_inv_kappa", "must lie in [0, 1)");
    if (max_psi_deg <= 0.0 || max_psi_deg > 90.0) throw_invalid("max_psi_deg", "must lie in (0, 90] degrees");
}

Thresholds Thresholds::tightened(double inv_kappa_margin, double psi_margin_deg) const {
    require_finite("inv_kappa margin", inv_kappa_margin);
    require_finite("psi margin", psi_margin_deg);
    if (inv_kappa_margin < 0.0) throw_invalid("inv_kappa margin", "must not be negative");
    if (psi_margin_deg < 0.0) throw_invalid("psi margin", "must not be negative");
    Thresholds t{min_inv_kappa + inv_kappa_margin, max_psi_deg - psi_margin_deg};
    t.validate();
    return t;
}

double inverse_condition_number(const Eigen::Matrix3d& m) {
    // Eq. (9) with m = 3: kappa_F = (1/3) ||M||_F ||M^-1||_F.
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
    if (!m.allFinite() || !lu.isInvertible()) return 0.0;
    const double k = m.norm() * lu.inverse().norm() / 3.0;
    return std::isfinite(k) && k > 0.0 ? std::min(1.0, 1.0 / k) : 0.0;
}

double inverse_condition_number(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode,
                                const IndexOptions& options) {
    const double length = options.length(mechanism);
    std::array<Eigen::Vector3d, 3> rows;
    std::array<double, 3> s2{};
    for (int i = 0; i < 3; ++i) {
        rows[i] = direct_jacobian_row(mechanism, posture, i, mode.actuation(i)).transpose();
        rows[i].head<2>() *= length;  // A diag(L, L, 1): t_n = [xdot/L, ydot/L, phidot]
        const double s = options.index == ConditionIndex::J
                             ? inverse_jacobian_entry(mechanism, posture, i, mode.actuation(i))
                             : 1.0;
        s2[i] = s * s;
    }
    const double det = rows[0].dot(rows[1].cross(rows[2]));
    const double den = detail::kappa_denominator(
        {rows[0].squaredNorm(), rows[1].squaredNorm(), rows[2].squaredNorm()}, s2,
        {rows[1].cross(rows[2]).squaredNorm(), rows[2].cross(rows[0]).squaredNorm(),
         rows[0].cross(rows[1]).squaredNorm()});
    return detail::inverse_kappa(detail::kappa_numerator_sq(det, s2), den);
}

TransmissionAngles transmission_angles(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode) {
    std::array<ForceLine, 3> lines;
    std::array<double, 3> moment;  // d x (p - c): the third entry of A's row (Eq. 5)
    for (int i = 0; i < 3; ++i) {
        lines[i] = force_line(mechanism, posture, i, mode.actuation(i));
        const Vec2 pc = posture.p - lines[i].point;
        moment[i] = lines[i].direction.x() * pc.y() - lines[i].direction.y() * pc.x();
    }
    TransmissionAngles t;
    double worst = 2.0;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const Vec2& dj = lines[j].direction;
        const Vec2& dk = lines[k].direction;
        const Vec2 u = moment[k] * dj - moment[j] * dk;
        const Vec2 c = lines[i].point - posture.p;
        const auto w = detail::platform_point_motion(dj.x() * dk.y() - dj.y() * dk.x(), u.x(), u.y(),
                                                     u.squaredNorm(), c.x(), c.y(), c.squaredNorm());
        t.cos_psi[i] = detail::leg_cos_psi(lines[i].direction.x(), lines[i].direction.y(), w);
        if (t.cos_psi[i] < worst) {
            worst = t.cos_psi[i];
            t.worst_leg = i;
        }
    }
    t.max_psi_deg = rad_to_deg(std::acos(std::clamp(worst, 0.0, 1.0)));
    return t;
}

double transmission_angle(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode) {
    return transmission_angles(mechanism, posture, mode).max_psi_deg;
}

double ModeIndices::psi_deg() const { return rad_to_deg(std::acos(std::clamp(cos_psi, 0.0, 1.0))); }

}  // namespace vam
