// The compliance against finite differences of the nonlinear static equilibrium.
//
// An independent model of the loaded mechanism, with exact (not linearised) geometry:
// the platform pose and each leg's nodes move; each flexible link is a co-rotational
// Euler-Bernoulli beam (axial stretch of its chord, end rotations relative to the chord,
// energy EA/(2l) u^2 + (2 EI/l)(a^2 + a b + b^2)); a rigid link keeps its length and its
// ends' rotations equal to its chord's; the actuator is a torsional spring on the joint it
// drives (alpha, the elbow, or the distal link's direction through the parallelogram);
// the other joints are free. The equilibrium under a wrench w minimises the elastic energy
// minus w . (displacement of P, rotation), found by Gauss-Newton on the energy's
// residuals with a finite-difference Jacobian. C's columns are then the slopes
// (d(+e w_j) - d(-e w_j)) / (2 e) at small loads.

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "elastostatics_cases.hpp"
#include "test_support.hpp"
#include "vam/elastostatics/compliance.hpp"

namespace test_compliance_equilibrium {

using namespace vam;
using test::Links;

namespace {

using Vec = Eigen::VectorXd;
using V2 = Eigen::Vector2d;

double cross(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }
V2 perp(const V2& v) { return {-v.y(), v.x()}; }
// e(theta0 + h) - e(theta0), e the unit vector at an angle, without cancellation.
V2 turn_difference(double theta0, double h) {
    const double s = 2.0 * std::sin(0.5 * h);
    return {-s * std::sin(theta0 + 0.5 * h), s * std::cos(theta0 + 0.5 * h)};
}
double angle_change(const V2& v0, const V2& dv) { return std::atan2(cross(v0, dv), v0.squaredNorm() + v0.dot(dv)); }
double length_change(const V2& v0, const V2& dv) {
    return (2.0 * v0.dot(dv) + dv.squaredNorm()) / ((v0 + dv).norm() + v0.norm());
}

enum class Drive { Alpha, Elbow, Direction };  // the joint the actuator holds

struct Beam {
    bool flexible = false;
    double axial = 0.0, bending = 0.0;  // EA / l, EI / l
};

struct Leg {
    V2 a, b0, c0, c_local;  // SI; c_local is C_i - P in the platform frame rotated by phi0, kept as polar
    double c_radius = 0.0, c_angle = 0.0;
    int sign = 1;
    double l1 = 0.0, l2 = 0.0, alpha0 = 0.0, theta0 = 0.0;
    Beam prox, dist;
    Drive drive = Drive::Alpha;
    double k = 0.0;
    int offset = 0;  // first unknown of the leg
    int unknowns() const { return prox.flexible && dist.flexible ? 6 : (prox.flexible || dist.flexible ? 3 : 0); }
};

V2 elbow(const V2& a, const V2& c, double l1, double l2, int sign) {
    const V2 v = c - a;
    const double r2 = v.squaredNorm();
    const double t = 0.5 * (l1 * l1 - l2 * l2 + r2) / r2;
    const double h = sign * std::sqrt(std::max(0.0, l1 * l1 / r2 - t * t));
    return a + t * v + h * perp(v);
}

class Equilibrium {
public:
    Equilibrium(const ElastostaticModel& model, const Pose& pose, ActuatingMode mode) {
        const Mechanism& mech = model.mechanism();
        const Geometry& g = mech.geometry();
        const ElastostaticsParameters& e = *g.elastostatics;
        const double u = model.length_unit();
        p0_ = u * V2(pose.x, pose.y);
        phi0_ = pose.phi;
        int offset = 3;
        for (int i = 0; i < 3; ++i) {
            Leg& leg = legs_[i];
            leg.a = u * g.base_points[i];
            const V2 cl = u * g.platform_points[i];
            leg.c_radius = cl.norm();
            leg.c_angle = std::atan2(cl.y(), cl.x());
            leg.c0 = p0_ + leg.c_radius * V2(std::cos(phi0_ + leg.c_angle), std::sin(phi0_ + leg.c_angle));
            leg.sign = g.working_mode.sign[i];
            leg.b0 = elbow(leg.a, leg.c0, u * g.proximal_lengths[i], u * g.distal_lengths[i], leg.sign);
            leg.l1 = (leg.b0 - leg.a).norm();
            leg.l2 = (leg.c0 - leg.b0).norm();
            leg.alpha0 = std::atan2(leg.b0.y() - leg.a.y(), leg.b0.x() - leg.a.x());
            leg.theta0 = std::atan2(leg.c0.y() - leg.b0.y(), leg.c0.x() - leg.b0.x());
            auto beam = [&](const LinkStiffness& s, double l) {
                Beam b;
                b.flexible = !s.rigid();
                if (b.flexible) {
                    REQUIRE((s.axial && s.bending));  // this model has no partly rigid beam
                    b.axial = (*s.axial)[i] / l;
                    b.bending = (*s.bending)[i] / l;
                }
                return b;
            };
            leg.prox = beam(e.proximal, leg.l1);
            leg.dist = beam(e.distal, leg.l2);
            leg.drive = !mode.drives_delta(i) ? Drive::Alpha
                        : g.drive == DriveModel::Relative ? Drive::Elbow : Drive::Direction;
            leg.k = (*e.actuator_stiffness)[i];
            leg.offset = offset;
            offset += leg.unknowns();
        }
        n_ = offset;
        // The residuals' weights: energy = 1/2 r^T S r.
        std::vector<Eigen::MatrixXd> blocks;
        for (const Leg& leg : legs_) {
            blocks.push_back(Eigen::MatrixXd::Constant(1, 1, leg.k));
            for (const Beam* b : {&leg.prox, &leg.dist}) {
                if (!b->flexible) continue;
                Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
                s(0, 0) = b->axial;
                s(1, 1) = s(2, 2) = 4.0 * b->bending;
                s(1, 2) = s(2, 1) = 2.0 * b->bending;
                blocks.push_back(s);
            }
        }
        int m = 0;
        for (const auto& b : blocks) m += static_cast<int>(b.rows());
        weight_ = Eigen::MatrixXd::Zero(m, m);
        m = 0;
        for (const auto& b : blocks) {
            weight_.block(m, m, b.rows(), b.cols()) = b;
            m += static_cast<int>(b.rows());
        }
    }

    /// The displacement (dx, dy, dphi) of P at equilibrium under the wrench w.
    Eigen::Vector3d solve(const Eigen::Vector3d& w) const {
        Vec z = Vec::Zero(n_);
        Vec load = Vec::Zero(n_);
        load.head<3>() = w;
        for (int it = 0; it < 12; ++it) {
            const Vec r = residuals(z);
            const Eigen::MatrixXd j = jacobian(z);
            const Vec g = j.transpose() * weight_ * r - load;
            const Eigen::MatrixXd h = j.transpose() * weight_ * j;
            const Vec step = h.ldlt().solve(g);
            z -= step;
            if (step.norm() <= 1e-15 * z.norm()) break;
        }
        return z.head<3>();
    }

private:
    Vec residuals(const Vec& z) const {
        Vec r(weight_.rows());
        int m = 0;
        const V2 dp(z[0], z[1]);
        const double dphi = z[2];
        for (const Leg& leg : legs_) {
            const V2 dc = dp + leg.c_radius * turn_difference(phi0_ + leg.c_angle, dphi);
            const double* q = z.data() + leg.offset;
            V2 db;
            double pa, pb, db_rot, dc_rot;  // rotations of the proximal ends (A, B) and distal ends (B, C)
            if (leg.prox.flexible && leg.dist.flexible) {
                db = V2(q[0], q[1]);
                pa = q[2], pb = q[3], db_rot = q[4], dc_rot = q[5];
            } else if (leg.prox.flexible) {
                db = dc - leg.l2 * turn_difference(leg.theta0, q[0]);
                db_rot = dc_rot = q[0];
                pa = q[1], pb = q[2];
            } else if (leg.dist.flexible) {
                db = leg.l1 * turn_difference(leg.alpha0, q[0]);
                pa = pb = q[0];
                db_rot = q[1], dc_rot = q[2];
            } else {
                db = elbow(leg.a, leg.c0 + dc, leg.l1, leg.l2, leg.sign) - leg.b0;
                pa = pb = angle_change(leg.b0 - leg.a, db);
                db_rot = dc_rot = angle_change(leg.c0 - leg.b0, dc - db);
            }
            switch (leg.drive) {
                case Drive::Alpha: r[m++] = pa; break;
                case Drive::Elbow: r[m++] = db_rot - pb; break;
                case Drive::Direction: r[m++] = db_rot; break;
            }
            if (leg.prox.flexible) {
                const V2 v0 = leg.b0 - leg.a;
                const double chord = angle_change(v0, db);
                r[m++] = length_change(v0, db);
                r[m++] = pa - chord;
                r[m++] = pb - chord;
            }
            if (leg.dist.flexible) {
                const V2 v0 = leg.c0 - leg.b0;
                const double chord = angle_change(v0, dc - db);
                r[m++] = length_change(v0, dc - db);
                r[m++] = db_rot - chord;
                r[m++] = dc_rot - chord;
            }
        }
        return r;
    }

    Eigen::MatrixXd jacobian(const Vec& z) const {
        const double h = 1e-7;
        Eigen::MatrixXd j(weight_.rows(), n_);
        for (int k = 0; k < n_; ++k) {
            Vec zp = z, zm = z;
            zp[k] += h;
            zm[k] -= h;
            j.col(k) = (residuals(zp) - residuals(zm)) / (2.0 * h);
        }
        return j;
    }

    std::array<Leg, 3> legs_;
    V2 p0_;
    double phi0_ = 0.0;
    int n_ = 3;
    Eigen::MatrixXd weight_;
};

}  // namespace

TEST_CASE("compliance: slopes of the nonlinear equilibrium under small loads", "[elastostatics]") {
    for (const DriveModel drive : {DriveModel::Relative, DriveModel::Parallelogram}) {
        for (const Links links : {Links::Rigid, Links::Flexible, Links::ProximalOnly, Links::DistalOnly}) {
            const Mechanism mech = test::elastic_mechanism(drive, links);
            const ElastostaticModel model(mech);
            const double rho = model.characteristic_length_m();
            ElastostaticData data;
            int compared = 0;
            for (const Pose& pose : test::random_reachable_poses(mech, 12, 29, 0.1)) {
                for (const ActuatingMode mode : all_actuating_modes()) {
                    if (!test::well_conditioned(mech, pose, mode, 0.08, 0.1)) continue;
                    const ModeCompliance c = compliance(model, data, pose, mode);
                    REQUIRE(c.bounded());
                    const Equilibrium eq(model, pose, mode);
                    // Loads that move P by about 1e-6 rho: small enough for the slope, large
                    // enough for the rounding.
                    const double force = 1e-6 * rho / test::scaled(c.matrix, rho).norm();
                    Eigen::Matrix3d slope;
                    for (int j = 0; j < 3; ++j) {
                        Eigen::Vector3d w = Eigen::Vector3d::Zero();
                        w[j] = j == 2 ? force * rho : force;
                        slope.col(j) = (eq.solve(w) - eq.solve(-w)) / (2.0 * w[j]);
                    }
                    INFO(to_string(drive) << ", " << test::links_name(links) << ", mode " << mode.number() << ", pose "
                                          << pose.x << ", " << pose.y << ", " << pose.phi);
                    CHECK(test::relative_difference(c.matrix, slope, rho) < 1e-6);
                    ++compared;
                }
            }
            CHECK(compared > 20);
        }
    }
}

TEST_CASE("compliance: the equilibrium model tells apart the drives and the modes", "[elastostatics]") {
    // The finite-difference comparison above would pass vacuously if the modes or drives
    // gave the same C; they do not.
    const Pose pose{5.2, 2.4, deg_to_rad(12.0)};
    const ElastostaticModel rel(test::elastic_mechanism(DriveModel::Relative, Links::Flexible));
    const ElastostaticModel par(test::elastic_mechanism(DriveModel::Parallelogram, Links::Flexible));
    ElastostaticData a, b;
    const auto& cr = compliances(rel, a, pose);
    const auto& cp = compliances(par, b, pose);
    const double rho = rel.characteristic_length_m();
    REQUIRE(cr[0].bounded());
    for (int n = 1; n < 8; ++n) {
        if (!cr[n].bounded() || !cp[n].bounded()) continue;
        CHECK(test::relative_difference(cr[n].matrix, cr[0].matrix, rho) > 1e-3);
        CHECK(test::relative_difference(cp[n].matrix, cr[n].matrix, rho) > 1e-3);
    }
    // Mode 1 drives no delta: the drive does not matter there.
    CHECK(test::relative_difference(cp[0].matrix, cr[0].matrix, rho) < 1e-14);
}

}  // namespace test_compliance_equilibrium
