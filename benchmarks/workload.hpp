#pragma once
// The fixed workloads of the benchmarks: a grid at the paper's Table 2 orientation, and
// seeded poses and motions. The seeded draws use std::mt19937_64, whose output the C++
// standard fixes, scaled by hand (std::uniform_real_distribution is not portable), so
// every machine benchmarks the same poses.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "vam/validity/mode_evaluator.hpp"

namespace vam::bench {

/// Uniform in [lo, hi) from the top 53 bits of one draw.
inline double uniform(std::mt19937_64& rng, double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

/// n x n nodes over Mechanism::reachable_box(phi), both ends included; about a third of
/// them are unreachable, as in the workspace maps.
inline std::vector<Pose> grid_poses(const Mechanism& mechanism, double phi, int n) {
    const Box2 box = mechanism.reachable_box(phi);
    std::vector<Pose> poses;
    poses.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            poses.push_back({box.lo.x() + (box.hi.x() - box.lo.x()) * i / (n - 1),
                             box.lo.y() + (box.hi.y() - box.lo.y()) * j / (n - 1), phi});
        }
    }
    return poses;
}

/// Reachable poses, uniform over the reachable box and phi in [-pi, pi).
inline std::vector<Pose> seeded_reachable_poses(const Mechanism& mechanism, std::size_t count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    const Box2 box = mechanism.reachable_box();
    std::vector<Pose> poses;
    Posture q;
    while (poses.size() < count) {
        const Pose p{uniform(rng, box.lo.x(), box.hi.x()), uniform(rng, box.lo.y(), box.hi.y()),
                     uniform(rng, -kPi, kPi)};
        if (inverse_kinematics(mechanism, p, q)) poses.push_back(p);
    }
    return poses;
}

/// A same-mode motion (docs/conventions.md section 5).
struct Motion {
    Pose from, to;
    ActuatingMode mode;
};

/// Samples of a motion at `step` in the path metric, both ends included.
inline int motion_samples(const Motion& m, double rho, double step) {
    return 1 + std::max(1, static_cast<int>(std::ceil(pose_distance(m.from, m.to, rho) / step)));
}

/// Motions of metric length `length` valid at every sample (so a check walks all of
/// them): a seeded start valid in a seeded mode, a seeded direction in (x, y, rho phi).
inline std::vector<Motion> seeded_valid_motions(const ModeEvaluator& evaluator, std::size_t count, double length,
                                                double step, std::uint64_t seed) {
    const double rho = evaluator.mechanism().characteristic_length();
    std::mt19937_64 rng(seed);
    std::vector<Motion> motions;
    for (const Pose& from : seeded_reachable_poses(evaluator.mechanism(), 50 * count, seed)) {
        if (motions.size() == count) break;
        const ActuatingMode mode = ActuatingMode::from_number(1 + static_cast<int>(rng() % 8));
        const double dx = uniform(rng, -1, 1), dy = uniform(rng, -1, 1), dp = uniform(rng, -1, 1);
        const double scale = length / std::sqrt(dx * dx + dy * dy + dp * dp);
        const Motion m{from, Pose{from.x + scale * dx, from.y + scale * dy, from.phi + scale * dp / rho}, mode};
        const int n = motion_samples(m, rho, step);
        bool ok = true;
        for (int i = 0; i < n && ok; ++i) ok = evaluator.is_valid(interpolate(m.from, m.to, double(i) / (n - 1)), mode);
        if (ok) motions.push_back(m);
    }
    return motions;
}

}  // namespace vam::bench
