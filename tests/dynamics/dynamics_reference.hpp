#pragma once
// An independent reference for the dynamics tests: every body's centre of mass and
// angle from the inverse kinematics' joint positions alone (no Jacobian), so that
// velocities, kinetic and potential energy follow by finite differences.

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "vam/kinematics/dynamics_parameters.hpp"
#include "test_support.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace vam::test {

struct BodyPlacement {
    double mass = 0.0, inertia = 0.0;
    Eigen::Vector2d com;  ///< metres
    double angle = 0.0;   ///< radians
};

/// Pose from SI task coordinates (metres, radians) to geometry units.
inline Pose pose_from_si(const Eigen::Vector3d& x, double unit) { return {x[0] / unit, x[1] / unit, x[2]}; }

/// Every massive body of docs/dynamics.md at a posture, defaults resolved here again.
inline std::vector<BodyPlacement> body_placements(const Mechanism& m, const DynamicsParameters& d, const Posture& q) {
    const Geometry& g = m.geometry();
    const double unit = d.length_unit_m;
    std::vector<BodyPlacement> out;
    auto angle_of = [](const Vec2& v) { return std::atan2(v.y(), v.x()); };
    for (int i = 0; i < 3; ++i) {
        const Vec2 a = unit * q.a[i], b = unit * q.b[i], c = unit * q.c[i];
        const double l1 = unit * g.proximal_lengths[i], l2 = unit * g.distal_lengths[i];
        const double i1 = d.proximal.inertia ? (*d.proximal.inertia)[i] : d.proximal.mass[i] * l1 * l1 / 12.0;
        const double i2 = d.distal.inertia ? (*d.distal.inertia)[i] : d.distal.mass[i] * l2 * l2 / 12.0;
        out.push_back({d.proximal.mass[i], i1, a + d.proximal.com[i] * (b - a), angle_of(b - a)});
        out.push_back({d.distal.mass[i], i2, b + d.distal.com[i] * (c - b), angle_of(c - b)});
        if (d.parallelogram) {
            const double lc = d.parallelogram->crank_length ? unit * (*d.parallelogram->crank_length)[i] : 0.5 * l1;
            const Vec2 e = a - lc * (c - b) / l2;  // crank end E_i, along theta_i + 180 degrees
            const Vec2 dd = b - lc * (c - b) / l2;  // D_i on the extension of C_iB_i beyond B_i
            const double mc = d.parallelogram->crank_mass[i], mk = d.parallelogram->coupler_mass[i];
            out.push_back({mc, mc * lc * lc / 12.0, 0.5 * (a + e), angle_of(e - a)});
            out.push_back({mk, mk * l1 * l1 / 12.0, 0.5 * (e + dd), angle_of(dd - e)});
        }
    }
    const Vec2 p = unit * q.p;
    const double rho = unit * m.characteristic_length();
    const double ip = d.platform.inertia ? *d.platform.inertia : d.platform.mass * rho * rho / 4.0;
    out.push_back({d.platform.mass, ip, p, q.phi});
    const double c = std::cos(q.phi), s = std::sin(q.phi);
    const Vec2 o = unit * Vec2(c * d.payload.offset.x() - s * d.payload.offset.y(),
                               s * d.payload.offset.x() + c * d.payload.offset.y());
    out.push_back({d.payload.mass, d.payload.inertia, p + o, q.phi});
    return out;
}

inline double wrap_angle(double a) { return std::remainder(a, 2.0 * 3.14159265358979323846); }

/// T(x, xdot) by central differences of the body placements and actuated joints along xdot.
inline double kinetic_energy_fd(const Mechanism& m, const DynamicsParameters& d, ActuatingMode mode,
                                const Eigen::Vector3d& x, const Eigen::Vector3d& xdot, double h = 1e-6) {
    Posture qp, qm;
    if (!inverse_kinematics(m, pose_from_si(x + h * xdot, d.length_unit_m), qp) ||
        !inverse_kinematics(m, pose_from_si(x - h * xdot, d.length_unit_m), qm))
        return std::nan("");
    const auto bp = body_placements(m, d, qp), bm = body_placements(m, d, qm);
    double t = 0.0;
    for (std::size_t k = 0; k < bp.size(); ++k) {
        const Vec2 v = (bp[k].com - bm[k].com) / (2.0 * h);
        const double w = wrap_angle(bp[k].angle - bm[k].angle) / (2.0 * h);
        t += 0.5 * bp[k].mass * v.squaredNorm() + 0.5 * bp[k].inertia * w * w;
    }
    const auto ap = actuated_joints(m, qp, mode), am = actuated_joints(m, qm, mode);
    for (int i = 0; i < 3; ++i) {
        const double w = wrap_angle(ap[i] - am[i]) / (2.0 * h);
        t += 0.5 * d.rotor_inertia[i] * w * w;
    }
    return t;
}

/// V(x) = -sum m g . r_com.
inline double potential_energy(const Mechanism& m, const DynamicsParameters& d, const Eigen::Vector3d& x) {
    Posture q;
    if (!inverse_kinematics(m, pose_from_si(x, d.length_unit_m), q)) return std::nan("");
    double v = 0.0;
    for (const BodyPlacement& b : body_placements(m, d, q)) v -= b.mass * d.gravity.dot(b.com);
    return v;
}

// Poses well inside the workspace: every leg 0.3 short of full reach, and away from
// serial and parallel singularities in every mode.
inline std::vector<Pose> interior_poses(const Mechanism& m, int count, unsigned seed) {
    std::vector<Pose> out;
    for (const Pose& pose : random_reachable_poses(m, 20 * count, seed, 0.2)) {
        Posture q;
        inverse_kinematics(m, pose, q);
        bool ok = true;
        for (int i = 0; i < 3; ++i) ok &= (q.c[i] - q.a[i]).norm() < m.max_reach(i) - 0.3;
        for (ActuatingMode mode : all_actuating_modes())
            ok = ok && singularity_report(m, q, mode, m.characteristic_length()).parallel > 0.1;
        if (ok) out.push_back(pose);
        if (static_cast<int>(out.size()) == count) break;
    }
    return out;
}

/// Random positive parameters for `drive`, with explicit and default inertias mixed.
inline DynamicsParameters random_dynamics_parameters(std::mt19937& rng, DriveModel drive, double unit) {
    std::uniform_real_distribution<double> mass(0.05, 0.5), frac(-0.2, 1.2), small(1e-5, 1e-3), g(-10.0, 10.0);
    DynamicsParameters d;
    d.length_unit_m = unit;
    for (int i = 0; i < 3; ++i) {
        d.proximal.mass[i] = mass(rng);
        d.proximal.com[i] = frac(rng);
        d.distal.mass[i] = mass(rng);
        d.distal.com[i] = frac(rng);
        d.rotor_inertia[i] = small(rng);
    }
    d.distal.inertia = LegValues{{small(rng), small(rng), small(rng)}};
    d.platform.mass = 2.0 * mass(rng);
    d.payload.mass = mass(rng);
    d.payload.inertia = small(rng);
    d.payload.offset = Eigen::Vector2d(frac(rng), frac(rng));
    if (drive == DriveModel::Parallelogram) {
        ParallelogramInertia p;
        p.crank_length = LegValues{{0.5 + frac(rng), 1.0, 1.5}};
        p.crank_mass = {{mass(rng), mass(rng), mass(rng)}};
        p.coupler_mass = {{mass(rng), mass(rng), mass(rng)}};
        d.parallelogram = p;
    }
    d.gravity = Eigen::Vector2d(g(rng), g(rng));
    return d;
}

}  // namespace vam::test
