// The compliance against the virtual-joint method in its general matrix form
// (Pashkevich, Klimchik and Chablat, 2011): each leg a serial chain of joints from the
// base to P, the elastic ones (the actuator, each flexible link's tip as three virtual
// joints with the cantilever's compliance) and the passive ones (free hinges); the leg's
// stiffness is the upper-left block of [[J_e C_e J_e^T, J_q], [J_q^T, 0]]^-1, the legs'
// stiffnesses add, C is the inverse of the sum. Nothing here uses the library's
// reduction to one force line per leg.

#include <catch2/catch.hpp>

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "elastostatics_cases.hpp"
#include "test_support.hpp"
#include "vam/elastostatics/compliance.hpp"

namespace test_compliance_virtual_joints {

using namespace vam;
using test::Links;

namespace {

using Twist = Eigen::Vector3d;  // (v_x, v_y, omega) of P

Eigen::Vector2d perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }
Twist rotation_about(const Eigen::Vector2d& x, const Eigen::Vector2d& p) {
    const Eigen::Vector2d v = perp(p - x);
    return {v.x(), v.y(), 1.0};
}
Twist translation(const Eigen::Vector2d& d) { return {d.x(), d.y(), 0.0}; }

// The tip compliance of a cantilever of length l along its own (t, n) axes: the
// displacements (along t, along n, rotation) under tip loads (N, V, M).
Eigen::Matrix3d cantilever(double l, const std::optional<LegValues>& ea, const std::optional<LegValues>& ei, int leg) {
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    if (ea) c(0, 0) = l / (*ea)[leg];
    if (ei) {
        const double b = 1.0 / (*ei)[leg];
        c(1, 1) = l * l * l / 3.0 * b;
        c(1, 2) = c(2, 1) = l * l / 2.0 * b;
        c(2, 2) = l * b;
    }
    return c;
}

struct Chain {
    std::vector<Twist> elastic;       // columns of J_e
    std::vector<Eigen::Matrix3d> block_compliance;  // C_e, block by block (the actuator as a 1x1 in [0][0])
    std::vector<int> block_size;
    std::vector<Twist> passive;       // columns of J_q
};

Chain leg_chain(const Mechanism& mech, const ElastostaticsParameters& e, double u, const Posture& q, int i,
                bool delta) {
    const Eigen::Vector2d a = u * q.a[i], b = u * q.b[i], c = u * q.c[i], p = u * q.p;
    const Eigen::Vector2d t1 = (b - a).normalized(), t2 = (c - b).normalized();
    const double l1 = (b - a).norm(), l2 = (c - b).norm();
    // A delta-driven leg under the parallelogram drive holds the distal link's direction;
    // an alpha-driven one leaves the parallelogram idle, a free hinge at the elbow.
    const bool held = delta && mech.geometry().drive == DriveModel::Parallelogram;
    Chain ch;
    auto add_elastic = [&](std::vector<Twist> cols, const Eigen::Matrix3d& comp) {
        for (const Twist& t : cols) ch.elastic.push_back(t);
        ch.block_compliance.push_back(comp);
        ch.block_size.push_back(static_cast<int>(cols.size()));
    };
    Eigen::Matrix3d actuator = Eigen::Matrix3d::Zero();
    actuator(0, 0) = 1.0 / (*e.actuator_stiffness)[i];
    // The joint at A_i: a rotation about A_i, or, with the parallelogram holding the
    // distal link's direction, a translation of everything beyond B_i along E (B - A).
    const Twist at_a = held ? translation(perp(b - a)) : rotation_about(a, p);
    // The proximal link's tip (B_i): along t1, along n1, rotation about B_i (which does
    // not reach the distal link when the parallelogram holds its direction).
    const Twist tip_rotation_b = held ? Twist::Zero() : rotation_about(b, p);
    const std::vector<Twist> proximal_tip{translation(t1), translation(perp(t1)), tip_rotation_b};
    const std::vector<Twist> distal_tip{translation(t2), translation(perp(t2)), rotation_about(c, p)};
    if (!delta) add_elastic({at_a}, actuator);
    else ch.passive.push_back(at_a);
    if (!e.proximal.rigid()) add_elastic(proximal_tip, cantilever(l1, e.proximal.axial, e.proximal.bending, i));
    // The elbow: relative rotation (relative drive) or the distal link's direction
    // (parallelogram); both rotate what lies beyond B_i about B_i.
    if (delta) add_elastic({rotation_about(b, p)}, actuator);
    else ch.passive.push_back(rotation_about(b, p));
    if (!e.distal.rigid()) add_elastic(distal_tip, cantilever(l2, e.distal.axial, e.distal.bending, i));
    ch.passive.push_back(rotation_about(c, p));
    return ch;
}

Eigen::Matrix3d leg_stiffness(const Chain& ch) {
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    std::size_t col = 0;
    for (std::size_t k = 0; k < ch.block_size.size(); ++k) {
        const int n = ch.block_size[k];
        Eigen::MatrixXd j(3, n);
        for (int m = 0; m < n; ++m) j.col(m) = ch.elastic[col + m];
        s += j * ch.block_compliance[k].topLeftCorner(n, n) * j.transpose();
        col += n;
    }
    const int np = static_cast<int>(ch.passive.size());
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3 + np, 3 + np);
    m.topLeftCorner(3, 3) = s;
    for (int k = 0; k < np; ++k) {
        m.block(0, 3 + k, 3, 1) = ch.passive[k];
        m.block(3 + k, 0, 1, 3) = ch.passive[k].transpose();
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
    REQUIRE(lu.isInvertible());
    return lu.inverse().topLeftCorner(3, 3);
}

}  // namespace

TEST_CASE("compliance: the virtual-joint method in matrix form gives the same C", "[elastostatics]") {
    for (const DriveModel drive : {DriveModel::Relative, DriveModel::Parallelogram}) {
        for (const Links links : test::all_link_cases()) {
            const Mechanism mech = test::elastic_mechanism(drive, links);
            const ElastostaticModel model(mech);
            const ElastostaticsParameters& e = *mech.geometry().elastostatics;
            ElastostaticData data;
            int compared = 0;
            for (const Pose& pose : test::random_reachable_poses(mech, 40, 17)) {
                const auto& all = compliances(model, data, pose);
                for (const ActuatingMode mode : all_actuating_modes()) {
                    if (!test::well_conditioned(mech, pose, mode)) continue;
                    Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
                    for (int i = 0; i < 3; ++i)
                        k += leg_stiffness(leg_chain(mech, e, model.length_unit(), data.posture, i, mode.drives_delta(i)));
                    const Eigen::Matrix3d expected = k.inverse();
                    const ModeCompliance& c = all[mode.number() - 1];
                    REQUIRE(c.bounded());
                    INFO(to_string(drive) << ", " << test::links_name(links) << ", mode " << mode.number());
                    CHECK(test::relative_difference(c.matrix, expected, model.characteristic_length_m()) < 1e-8);
                    ++compared;
                }
            }
            CHECK(compared > 100);
        }
    }
}

}  // namespace test_compliance_virtual_joints
