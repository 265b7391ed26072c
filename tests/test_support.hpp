#pragma once
// Helpers shared by the tests: seeded random poses and small numeric utilities.

#include <cmath>
#include <random>
#include <vector>

#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/jacobian.hpp"

namespace vam::test {

/// Reachable poses drawn uniformly from the mechanism's reachable box and all phi,
/// keeping those at least `min_serial` from a serial singularity in every leg.
inline std::vector<Pose> random_reachable_poses(const Mechanism& m, int count, unsigned seed,
                                                double min_serial = 0.05) {
    std::mt19937 rng(seed);
    const Box2 box = m.reachable_box();
    std::uniform_real_distribution<double> ux(box.lo.x(), box.hi.x()), uy(box.lo.y(), box.hi.y()),
        uphi(-3.14159265358979, 3.14159265358979);
    std::vector<Pose> poses;
    Posture q;
    while (static_cast<int>(poses.size()) < count) {
        const Pose p{ux(rng), uy(rng), uphi(rng)};
        if (!inverse_kinematics(m, p, q)) continue;
        if (singularity_report(m, q, ActuatingMode{}, 1.0).serial < min_serial) continue;
        poses.push_back(p);
    }
    return poses;
}

/// A pose (phi = 0) with leg `leg` stretched to just below its full reach, so that
/// A_i, B_i, C_i are aligned to within rounding: a serial singularity.
inline Pose stretched_leg_pose(const Mechanism& m, int leg) {
    const Vec2 a = m.geometry().base_points[leg];
    const Vec2 c = m.geometry().platform_points[leg];
    const double r = m.max_reach(leg) * (1.0 - 1e-14);
    Posture q;
    for (int k = 0; k < 720; ++k) {
        const double t = k * 3.14159265358979 / 360.0;
        const Vec2 p = a + r * Vec2(std::cos(t), std::sin(t)) - c;
        const Pose pose{p.x(), p.y(), 0.0};
        if (inverse_kinematics(m, pose, q)) return pose;
    }
    return Pose{};
}

}  // namespace vam::test
