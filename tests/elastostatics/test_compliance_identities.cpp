// Identities the compliance must satisfy whatever its implementation: with rigid links
// C = (K^T K_a K)^-1 with the library's K (Eq. (8)); stiffnesses doubled halve C;
// flexibility only adds compliance; the symmetric pose of the symmetric mechanism is
// isotropic in translation; a uniformly rescaled geometry gives the same C; d = C w.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "elastostatics_cases.hpp"
#include "test_support.hpp"
#include "vam/elastostatics/compliance.hpp"
#include "vam/elastostatics/deflection_limit.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/jacobian.hpp"

namespace test_compliance_identities {

using namespace vam;
using test::Links;

namespace {

constexpr DriveModel kDrives[2] = {DriveModel::Relative, DriveModel::Parallelogram};

std::vector<Pose> sample_poses(const Mechanism& m, int count, unsigned seed) {
    return test::random_reachable_poses(m, count, seed);
}

// The smallest eigenvalue of a symmetric matrix.
double min_eigenvalue(const Eigen::Matrix3d& a) {
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(a).eigenvalues().minCoeff();
}

}  // namespace

TEST_CASE("compliance: rigid links give (K^T K_a K)^-1 in every mode and both drives", "[elastostatics]") {
    for (const DriveModel drive : kDrives) {
        const Mechanism mech = test::elastic_mechanism(drive, Links::Rigid);
        const ElastostaticModel model(mech);
        const double u = model.length_unit(), rho = model.characteristic_length_m();
        const Eigen::Vector3d k(1500, 2000, 2600);
        ElastostaticData data;
        int compared = 0;
        for (const Pose& pose : sample_poses(mech, 200, 11)) {
            const auto& all = compliances(model, data, pose);
            Posture q;
            REQUIRE(inverse_kinematics(mech, pose, q));
            for (const ActuatingMode mode : all_actuating_modes()) {
                if (!test::well_conditioned(mech, pose, mode)) continue;
                const auto kg = actuated_rates_jacobian(mech, q, mode);
                REQUIRE(kg);
                // K maps the twist in geometry units to joint rates; in SI the linear columns scale by 1/u.
                const Eigen::Matrix3d ks = *kg * Eigen::Vector3d(1.0 / u, 1.0 / u, 1.0).asDiagonal();
                const Eigen::Matrix3d expected = (ks.transpose() * k.asDiagonal() * ks).inverse();
                const ModeCompliance& c = all[mode.number() - 1];
                REQUIRE(c.bounded());
                INFO("drive " << to_string(drive) << " mode " << mode.number() << " pose " << pose.x << ", "
                              << pose.y << ", " << pose.phi);
                CHECK(test::relative_difference(c.matrix, expected, rho) < 1e-9);
                ++compared;
            }
        }
        CHECK(compared > 400);
    }
}

TEST_CASE("compliance: doubling every stiffness halves C", "[elastostatics]") {
    for (const DriveModel drive : kDrives) {
        for (const Links links : test::all_link_cases()) {
            const Mechanism m1 = test::elastic_mechanism(drive, links), m2 = test::elastic_mechanism(drive, links, 2.0);
            const ElastostaticModel e1(m1), e2(m2);
            ElastostaticData d1, d2;
            for (const Pose& pose : sample_poses(m1, 30, 5)) {
                const auto& c1 = compliances(e1, d1, pose);
                const auto& c2 = compliances(e2, d2, pose);
                for (int n = 0; n < 8; ++n) {
                    if (!c1[n].bounded()) continue;
                    INFO(to_string(drive) << ", " << test::links_name(links) << ", mode " << n + 1);
                    CHECK(test::relative_difference(2.0 * c2[n].matrix, c1[n].matrix, e1.characteristic_length_m()) <
                          1e-12);
                }
            }
        }
    }
}

TEST_CASE("compliance: flexible links only add compliance", "[elastostatics]") {
    for (const DriveModel drive : kDrives) {
        const ElastostaticModel rigid(test::elastic_mechanism(drive, Links::Rigid));
        const double rho = rigid.characteristic_length_m();
        for (const Links links : test::all_link_cases()) {
            if (links == Links::Rigid) continue;
            const ElastostaticModel flexible(test::elastic_mechanism(drive, links));
            ElastostaticData dr, df;
            int strictly = 0, compared = 0;
            for (const Pose& pose : sample_poses(rigid.mechanism(), 60, 7)) {
                const auto& cr = compliances(rigid, dr, pose);
                const auto& cf = compliances(flexible, df, pose);
                for (const ActuatingMode mode : all_actuating_modes()) {
                    if (!test::well_conditioned(rigid.mechanism(), pose, mode)) continue;
                    const int n = mode.number() - 1;
                    REQUIRE(cf[n].bounded());
                    const Eigen::Matrix3d diff = test::scaled(cf[n].matrix - cr[n].matrix, rho);
                    const double scale = test::scaled(cf[n].matrix, rho).norm();
                    INFO(to_string(drive) << ", " << test::links_name(links) << ", mode " << n + 1);
                    CHECK(min_eigenvalue(diff) >= -1e-12 * scale);
                    // C itself is symmetric positive definite.
                    CHECK((cf[n].matrix - cf[n].matrix.transpose()).norm() <= 1e-14 * cf[n].matrix.norm());
                    CHECK(min_eigenvalue(test::scaled(cf[n].matrix, rho)) > 0.0);
                    strictly += diff.trace() > 1e-6 * scale;
                    ++compared;
                }
            }
            // The links do add something: C_flex - C_rigid is not zero.
            CHECK(compared > 100);
            CHECK(strictly == compared);
        }
    }
}

TEST_CASE("compliance: the symmetric pose of the symmetric mechanism is isotropic in translation", "[elastostatics]") {
    const Vec2 centre(5.0, 5.0 / std::sqrt(3.0));
    for (const DriveModel drive : kDrives) {
        for (const Links links : {Links::Rigid, Links::Flexible, Links::AxialOnly}) {
            const ElastostaticModel model(test::elastic_mechanism(drive, links, 1.0, /*same_legs=*/true));
            const ElastostaticModel uneven(test::elastic_mechanism(drive, links, 1.0, /*same_legs=*/false));
            ElastostaticData data;
            for (const double phi_deg : {0.0, 10.0, -25.0, 40.0}) {
                const Pose pose{centre.x(), centre.y(), deg_to_rad(phi_deg)};
                for (const int number : {1, 8}) {
                    const ActuatingMode mode = ActuatingMode::from_number(number);
                    const ModeCompliance c = compliance(model, data, pose, mode);
                    if (!c.bounded()) continue;
                    INFO(to_string(drive) << ", " << test::links_name(links) << ", phi " << phi_deg << ", mode " << number);
                    const Eigen::Matrix3d s = test::scaled(c.matrix, model.characteristic_length_m());
                    const double scale = s.cwiseAbs().maxCoeff();
                    CHECK(std::abs(s(0, 0) - s(1, 1)) <= 1e-12 * scale);
                    CHECK(std::abs(s(0, 1)) <= 1e-12 * scale);
                    CHECK(std::abs(s(0, 2)) <= 1e-12 * scale);
                    CHECK(std::abs(s(1, 2)) <= 1e-12 * scale);
                    // The same pose with legs of different stiffnesses is not isotropic: the
                    // identity above is not one that any C satisfies.
                    const Eigen::Matrix3d su =
                        test::scaled(compliance(uneven, data, pose, mode).matrix, model.characteristic_length_m());
                    CHECK(std::abs(su(0, 0) - su(1, 1)) > 1e-4 * su.cwiseAbs().maxCoeff());
                }
            }
        }
    }
}

TEST_CASE("compliance: a geometry scaled with its length unit gives the same C", "[elastostatics]") {
    for (const DriveModel drive : kDrives) {
        const Mechanism m = test::elastic_mechanism(drive, Links::Flexible);
        Geometry g = m.geometry();
        const double s = 7.0;
        for (int i = 0; i < 3; ++i) {
            g.base_points[i] *= s;
            g.platform_points[i] *= s;
            g.proximal_lengths[i] *= s;
            g.distal_lengths[i] *= s;
        }
        g.elastostatics->length_unit_m = 0.05 / s;
        const ElastostaticModel a{m}, b{Mechanism(g)};
        ElastostaticData da, db;
        for (const Pose& pose : sample_poses(m, 30, 3)) {
            const auto& ca = compliances(a, da, pose);
            const auto& cb = compliances(b, db, Pose{s * pose.x, s * pose.y, pose.phi});
            for (int n = 0; n < 8; ++n) {
                REQUIRE(ca[n].bounded() == cb[n].bounded());
                if (ca[n].bounded()) CHECK(test::relative_difference(cb[n].matrix, ca[n].matrix, a.characteristic_length_m()) < 1e-10);
            }
        }
    }
}

TEST_CASE("compliance: one mode and all modes agree and d = C w", "[elastostatics]") {
    for (const DriveModel drive : kDrives) {
        const ElastostaticModel model(test::elastic_mechanism(drive, Links::Flexible));
        ElastostaticData data, other;
        const Eigen::Vector3d w(12.0, -7.0, 0.8);
        for (const Pose& pose : sample_poses(model.mechanism(), 20, 9)) {
            const std::array<ModeCompliance, 8> all = compliances(model, data, pose);
            const std::array<ModeDeflection, 8> d = deflections(model, data, pose, w);
            const DeflectionLimit limit(model, w, 1e-3);
            const std::array<double, 8> translations = limit.translations(pose);
            const unsigned within = limit.within_modes(pose);
            for (const ActuatingMode mode : all_actuating_modes()) {
                const int n = mode.number() - 1;
                const ModeCompliance one = compliance(model, other, pose, mode);
                REQUIRE(one.status == all[n].status);
                CHECK(one.matrix == all[n].matrix);
                const ModeDeflection dm = deflection(model, other, pose, mode, w);
                CHECK(dm.displacement == d[n].displacement);
                CHECK(translations[n] == d[n].translation());
                CHECK(((within >> n) & 1u) == (d[n].translation() <= 1e-3 ? 1u : 0u));
                if (!all[n].bounded()) continue;
                const Eigen::Vector3d cw = all[n].matrix * w;
                CHECK((d[n].displacement - cw).norm() <= 1e-12 * cw.norm());
                CHECK(d[n].translation() == Approx(std::hypot(cw.x(), cw.y())).epsilon(1e-12));
            }
        }
    }
}

TEST_CASE("compliance: unbounded at parallel singularities and where the pose is unreachable", "[elastostatics]") {
    for (const DriveModel drive : kDrives) {
        const ElastostaticModel model(test::elastic_mechanism(drive, Links::Flexible));
        ElastostaticData data;
        // Unreachable: every entry infinite, the status says why.
        const auto& far = compliances(model, data, Pose{50.0, 50.0, 0.0});
        for (const ModeCompliance& c : far) {
            CHECK(c.status == ComplianceStatus::Unreachable);
            CHECK((c.matrix.array() == std::numeric_limits<double>::infinity()).all());
        }
        const ModeDeflection d = deflection(model, data, Pose{50.0, 50.0, 0.0}, ActuatingMode{}, Eigen::Vector3d(1, 0, 0));
        CHECK_FALSE(d.bounded());
        CHECK(d.translation() == std::numeric_limits<double>::infinity());
        // A parallel singularity, found by bisection on det A along a segment where its
        // sign changes: C is unbounded there, and grows without bound on approach.
        const Mechanism& mech = model.mechanism();
        int found = 0;
        for (const ActuatingMode mode : all_actuating_modes()) {
            auto det_a = [&](const Pose& p) {
                Posture q;
                if (!inverse_kinematics(mech, p, q)) return std::nan("");
                return direct_jacobian(mech, q, mode).determinant();
            };
            for (const Pose& p0 : sample_poses(mech, 40, 21 + mode.number())) {
                const Pose p1{p0.x + 0.4, p0.y + 0.3, p0.phi + 0.2};
                const double f0 = det_a(p0), f1 = det_a(p1);
                if (!(f0 * f1 < 0.0)) continue;
                Pose lo = p0, hi = p1;
                double flo = f0;
                for (int it = 0; it < 200; ++it) {
                    const Pose mid = interpolate(lo, hi, 0.5);
                    const double fm = det_a(mid);
                    if (std::isnan(fm)) break;
                    if ((fm < 0.0) == (flo < 0.0)) {
                        lo = mid;
                        flo = fm;
                    } else {
                        hi = mid;
                    }
                }
                Posture q;
                if (!inverse_kinematics(mech, lo, q) ||
                    singularity_report(mech, q, mode, mech.characteristic_length()).parallel > 1e-10)
                    continue;  // the bisection ran into an unreachable pose
                INFO("mode " << mode.number());
                const ModeCompliance at = compliance(model, data, lo, mode);
                CHECK(at.status == ComplianceStatus::ParallelSingularity);
                CHECK((at.matrix.array() == std::numeric_limits<double>::infinity()).all());
                CHECK_FALSE(deflection(model, data, lo, mode, Eigen::Vector3d(1, 1, 0.1)).bounded());
                // Approaching it, the largest compliance grows.
                double previous = 0.0;
                for (const double t : {0.1, 0.03, 0.01, 3e-3}) {
                    const ModeCompliance near = compliance(model, data, interpolate(lo, p0, t), mode);
                    REQUIRE(near.bounded());
                    const double largest = test::scaled(near.matrix, model.characteristic_length_m()).norm();
                    CHECK(largest > previous);
                    previous = largest;
                }
                ++found;
                break;
            }
        }
        CHECK(found >= 4);
    }
}

TEST_CASE("compliance: a stretched leg is a strut of two bars in series", "[elastostatics]") {
    // At a serial singularity the leg's line passes through the driven joint: the
    // actuator carries nothing and the leg's compliance along its line is that of its two
    // links in tension, l1 / EA1 + l2 / EA2 (W C W^T = diag(c) reads it off). C stays bounded.
    for (const DriveModel drive : kDrives) {
        const ElastostaticModel model(test::elastic_mechanism(drive, Links::Flexible));
        const ElastostaticModel rigid(test::elastic_mechanism(drive, Links::Rigid));
        const ElastostaticsParameters& e = *model.mechanism().geometry().elastostatics;
        const Geometry& g = model.mechanism().geometry();
        ElastostaticData data;
        int checked = 0;
        for (int leg = 0; leg < 3; ++leg) {
            const Pose pose = test::stretched_leg_pose(model.mechanism(), leg);
            REQUIRE(compute_leg_springs(model, data, pose));
            const double u = model.length_unit();
            const double strut = u * g.proximal_lengths[leg] / (*e.proximal.axial)[leg] +
                                 u * g.distal_lengths[leg] / (*e.distal.axial)[leg];
            for (const ActuatingMode mode : all_actuating_modes()) {
                // The poses are special: some modes are at or near a parallel singularity
                // there, where w^T C w carries the rounding of C's much larger entries.
                if (!test::well_conditioned(model.mechanism(), pose, mode, 1e-3, 0.0)) continue;
                const ModeCompliance c = compliance(model, data, pose, mode);
                REQUIRE(c.bounded());
                const Eigen::Vector3d w = data.springs[leg][mode.drives_delta(leg)].line;
                INFO(to_string(drive) << ", leg " << leg + 1 << ", mode " << mode.number());
                CHECK(w.dot(c.matrix * w) == Approx(strut).epsilon(1e-6));
                // With rigid links the strut does not give at all.
                const ModeCompliance cr = compliance(rigid, data, pose, mode);
                REQUIRE(cr.bounded());
                CHECK((cr.matrix * w).norm() <= 1e-9 * cr.matrix.norm());
                ++checked;
            }
        }
        CHECK(checked >= 12);
    }
}

TEST_CASE("compliance: bad wrench and deflection bound are named", "[elastostatics][errors]") {
    const ElastostaticModel model(test::elastic_mechanism(DriveModel::Relative, Links::Flexible));
    ElastostaticData data;
    const double nan = std::nan("");
    auto field = [](auto&& call) {
        try {
            call();
        } catch (const Error& e) {
            CHECK(e.kind() == Error::Kind::InvalidInput);
            return e.field();
        }
        return std::string("(accepted)");
    };
    const Pose pose{5.0, 2.5, 0.1};
    CHECK(field([&] { deflection(model, data, pose, ActuatingMode{}, Eigen::Vector3d(1, nan, 0)); }) ==
          "wrench[1] (f_y)");
    CHECK(field([&] { deflections(model, data, pose, Eigen::Vector3d(0, 0, nan)); }) == "wrench[2] (m_z)");
    CHECK(field([&] { DeflectionLimit(model, Eigen::Vector3d(1, 0, 0), 0.0); }) == "max_deflection");
    CHECK(field([&] { DeflectionLimit(model, Eigen::Vector3d(1, 0, 0), nan); }) == "max_deflection");
    CHECK(field([&] { DeflectionLimit(model, Eigen::Vector3d(nan, 0, 0), 1.0); }) == "wrench[0] (f_x)");
}

}  // namespace test_compliance_identities
