#include "vam/elastostatics/compliance.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>  // cross products

#include "vam/base/error.hpp"
#include "wrench_check.hpp"

// Derivation (docs/elastostatics.md). In every mode each leg has two free hinges
// (alpha driven: B_i and C_i; delta driven: A_i and C_i), so the only wrench it can carry
// to the platform is a force along one line through C_i, the line of Eq. (5): along
// B_iC_i (alpha driven), A_iC_i (delta, relative drive) or A_iB_i (delta, parallelogram).
// A unit force along that line loads the actuator with the torque tau (its moment about
// the driven joint) and each link with an axial force N = u . t (t the link's
// direction) and a bending moment varying linearly between the link's ends, M(X) equal
// to the moment of the force about the section X. By virtual work the displacement of
// C_i along the line is
//   c = tau^2 / k + sum_links (N^2 l / EA + l (M0^2 + M0 M1 + M1^2) / (3 EI)),
// and in each case one end moment is 0 and the other is tau. The legs act in
// parallel: with W the rows (u_i, (C_i - P) x u_i), the platform's stiffness is
// W^T diag(1/c) W and C = W^-1 diag(c) W^-T, bounded exactly where W is invertible.

namespace vam {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

LegSpring spring(const Eigen::Vector2d& c, const Eigen::Vector2d& p, const Eigen::Vector2d& u, double compliance) {
    return {Eigen::Vector3d(u.x(), u.y(), cross2(c - p, u)), compliance};
}

void set_unbounded(ModeCompliance& m, ComplianceStatus status) {
    m.matrix.setConstant(kInf);
    m.status = status;
}

void set_unbounded(ModeDeflection& d, ComplianceStatus status) {
    d.displacement.setConstant(kInf);
    d.status = status;
}

// The columns of W^-1 = [x0 x1 x2] / det W from the mode's three lines, or false within
// kParallelTolerance of a parallel singularity.
struct ModeLines {
    std::array<Eigen::Vector3d, 3> column;  // W^-1's columns
    std::array<double, 3> compliance;
};

bool mode_lines(const ElastostaticModel& model, const ElastostaticData& data, ActuatingMode mode, ModeLines& out) {
    const LegSpring& s0 = data.springs[0][mode.drives_delta(0)];
    const LegSpring& s1 = data.springs[1][mode.drives_delta(1)];
    const LegSpring& s2 = data.springs[2][mode.drives_delta(2)];
    const Eigen::Vector3d x0 = s1.line.cross(s2.line), x1 = s2.line.cross(s0.line), x2 = s0.line.cross(s1.line);
    const double det = s0.line.dot(x0);
    // Scale-free: rows n_i = (u_i, m_i / rho), det N = det W / rho, |n_i| = sqrt(1 + (m_i / rho)^2).
    const double rho = model.characteristic_length_m();
    const double norms = std::sqrt((rho * rho + s0.line.z() * s0.line.z()) * (rho * rho + s1.line.z() * s1.line.z()) *
                                   (rho * rho + s2.line.z() * s2.line.z()));
    if (!(std::abs(det) * rho * rho > kParallelTolerance * norms)) return false;
    const double inv = 1.0 / det;
    out.column = {x0 * inv, x1 * inv, x2 * inv};
    out.compliance = {s0.compliance, s1.compliance, s2.compliance};
    return true;
}

void fill_compliance(const ElastostaticModel& model, const ElastostaticData& data, ActuatingMode mode,
                     ModeCompliance& out) {
    ModeLines lines;
    if (!mode_lines(model, data, mode, lines)) return set_unbounded(out, ComplianceStatus::ParallelSingularity);
    out.matrix.setZero();
    for (int i = 0; i < 3; ++i) out.matrix.noalias() += lines.compliance[i] * lines.column[i] * lines.column[i].transpose();
    out.status = ComplianceStatus::Ok;
}

void fill_deflection(const ElastostaticModel& model, const ElastostaticData& data, ActuatingMode mode,
                     const Eigen::Vector3d& wrench, ModeDeflection& out) {
    ModeLines lines;
    if (!mode_lines(model, data, mode, lines)) return set_unbounded(out, ComplianceStatus::ParallelSingularity);
    out.displacement.setZero();
    for (int i = 0; i < 3; ++i) out.displacement += (lines.compliance[i] * lines.column[i].dot(wrench)) * lines.column[i];
    out.status = ComplianceStatus::Ok;
}

}  // namespace

void detail::check_wrench(const Eigen::Vector3d& wrench) {
    static const char* const names[3] = {"wrench[0] (f_x)", "wrench[1] (f_y)", "wrench[2] (m_z)"};
    for (int k = 0; k < 3; ++k) require_finite(names[k], wrench[k]);
}

std::string to_string(ComplianceStatus status) {
    switch (status) {
        case ComplianceStatus::Ok: return "ok";
        case ComplianceStatus::Unreachable: return "unreachable";
        case ComplianceStatus::ParallelSingularity: return "parallel_singularity";
    }
    return "unknown";
}

double ModeDeflection::translation() const noexcept {
    return bounded() ? std::hypot(displacement.x(), displacement.y()) : kInf;
}

bool compute_leg_springs(const ElastostaticModel& model, ElastostaticData& data, const Pose& pose) {
    const Mechanism& mech = model.mechanism();
    data.reachable = inverse_kinematics(mech, pose, data.posture);
    if (!data.reachable) return false;
    const double unit = model.length_unit();
    const bool parallelogram = mech.geometry().drive == DriveModel::Parallelogram;
    const Posture& q = data.posture;
    const Eigen::Vector2d p = unit * q.p;
    for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2d a = unit * q.a[i], b = unit * q.b[i], c = unit * q.c[i];
        const Eigen::Vector2d r1 = b - a, r2 = c - b;
        const Eigen::Vector2d t1 = r1 / r1.norm(), t2 = r2 / r2.norm();
        const double k = model.actuator_compliance(i);
        const LinkCompliance& prox = model.proximal(i);
        const LinkCompliance& dist = model.distal(i);
        // Alpha driven: the line B_iC_i; the distal link is a two-force member, the proximal
        // one a cantilever from the actuator with the moment tau at A_i and 0 at B_i.
        {
            const double tau = cross2(r1, t2), n1 = t2.dot(t1);
            data.springs[i][0] = spring(c, p, t2, (k + prox.bending) * tau * tau + prox.axial * n1 * n1 + dist.axial);
        }
        if (!parallelogram) {
            // Delta driven, relative drive: the line A_iC_i; the elbow's spring carries tau,
            // each link's moment runs from tau at B_i to 0 at its hinge.
            const Eigen::Vector2d u = (c - a) / (c - a).norm();
            const double tau = cross2(r2, u), n1 = u.dot(t1), n2 = u.dot(t2);
            data.springs[i][1] = spring(c, p, u,
                                        (k + prox.bending + dist.bending) * tau * tau + prox.axial * n1 * n1 +
                                            dist.axial * n2 * n2);
        } else {
            // Delta driven through the parallelogram: the line through C_i along A_iB_i; the
            // parallelogram takes the distal link's moment tau at B_i to the actuator, the
            // proximal link carries the force alone, axially.
            const double tau = cross2(r2, t1), n2 = t1.dot(t2);
            data.springs[i][1] = spring(c, p, t1, (k + dist.bending) * tau * tau + prox.axial + dist.axial * n2 * n2);
        }
    }
    return true;
}

ModeCompliance compliance(const ElastostaticModel& model, ElastostaticData& data, const Pose& pose,
                          ActuatingMode mode) {
    ModeCompliance out;
    if (!compute_leg_springs(model, data, pose)) set_unbounded(out, ComplianceStatus::Unreachable);
    else fill_compliance(model, data, mode, out);
    return out;
}

const std::array<ModeCompliance, 8>& compliances(const ElastostaticModel& model, ElastostaticData& data,
                                                 const Pose& pose) {
    const bool reachable = compute_leg_springs(model, data, pose);
    for (const ActuatingMode mode : all_actuating_modes()) {
        ModeCompliance& out = data.compliance[mode.number() - 1];
        if (!reachable) set_unbounded(out, ComplianceStatus::Unreachable);
        else fill_compliance(model, data, mode, out);
    }
    return data.compliance;
}

ModeDeflection deflection(const ElastostaticModel& model, ElastostaticData& data, const Pose& pose,
                          ActuatingMode mode, const Eigen::Vector3d& wrench) {
    detail::check_wrench(wrench);
    ModeDeflection out;
    if (!compute_leg_springs(model, data, pose)) set_unbounded(out, ComplianceStatus::Unreachable);
    else fill_deflection(model, data, mode, wrench, out);
    return out;
}

const std::array<ModeDeflection, 8>& deflections(const ElastostaticModel& model, ElastostaticData& data,
                                                 const Pose& pose, const Eigen::Vector3d& wrench) {
    detail::check_wrench(wrench);
    const bool reachable = compute_leg_springs(model, data, pose);
    for (const ActuatingMode mode : all_actuating_modes()) {
        ModeDeflection& out = data.deflection[mode.number() - 1];
        if (!reachable) set_unbounded(out, ComplianceStatus::Unreachable);
        else fill_deflection(model, data, mode, wrench, out);
    }
    return data.deflection;
}

}  // namespace vam
