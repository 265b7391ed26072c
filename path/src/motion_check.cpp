#include "vam/path/motion_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <Eigen/LU>

#include "vam/kinematics/jacobian.hpp"

namespace vam::motion {
namespace {

std::uint64_t bits(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

}  // namespace

bool same_pose(const Pose& a, const Pose& b) {
    return bits(a.x) == bits(b.x) && bits(a.y) == bits(b.y) && bits(a.phi) == bits(b.phi) &&
           !std::isnan(a.x) && !std::isnan(a.y) && !std::isnan(a.phi);
}

int segment_count(double distance, double step) {
    if (!(distance > 0.0)) return 1;
    const double n = std::ceil(distance / step);
    return static_cast<int>(std::clamp(n, 1.0, 1e8));
}

Pose motion_sample(const Pose& a, const Pose& b, int i, int n) {
    if (i <= 0) return a;
    if (i >= n) return b;
    return interpolate(a, b, static_cast<double>(i) / n);
}

bool singularity_signs(const Mechanism& mechanism, const Pose& pose, ModeSet modes,
                       std::array<std::uint8_t, 8>& signs) {
    Posture posture;
    if (!inverse_kinematics(mechanism, pose, posture)) return false;
    for (ActuatingMode m : all_actuating_modes()) {
        if (!modes.contains(m)) continue;
        std::uint8_t s = direct_jacobian(mechanism, posture, m).determinant() > 0.0 ? 1 : 0;
        const Eigen::Vector3d b = inverse_jacobian_diagonal(mechanism, posture, m);
        for (int leg = 0; leg < 3; ++leg)
            if (b[leg] > 0.0) s |= static_cast<std::uint8_t>(2u << leg);
        signs[m.number() - 1] = s;
    }
    return true;
}

ModeSet motion_valid_modes(const ModeEvaluator& evaluator, const Pose& a, const Pose& b, ModeSet candidates,
                           double rho, double step) {
    ModeSet valid = candidates;
    const bool single = candidates.size() == 1;
    ActuatingMode only;
    for (ActuatingMode m : all_actuating_modes())
        if (candidates.contains(m)) only = m;
    const int n = segment_count(pose_distance(a, b, rho), step);
    const Mechanism& mech = evaluator.mechanism();
    std::array<std::uint8_t, 8> start_signs{}, signs{};
    // Feasibility along the whole motion is certified by motion_feasible below: the
    // samples test the indices alone.
    auto check = [&](int i) {
        const Pose p = motion_sample(a, b, i, n);
        if (single) {
            if (!evaluator.index_valid(p, only)) valid = ModeSet();
        } else {
            valid = valid & evaluator.index_valid_modes(p);
        }
        if (valid.empty() || !singularity_signs(mech, p, valid, signs)) return false;
        for (ActuatingMode m : all_actuating_modes())
            if (valid.contains(m) && signs[m.number() - 1] != start_signs[m.number() - 1]) {
                std::uint8_t bits = valid.bits();
                bits = static_cast<std::uint8_t>(bits & ~(1u << (m.number() - 1)));
                valid = ModeSet(bits);
            }
        return !valid.empty();
    };
    if (valid.empty() || !singularity_signs(mech, a, valid, start_signs)) return ModeSet();
    if (!check(0) || !check(n)) return ModeSet();
    if (!motion_feasible(evaluator, a, b)) return ModeSet();
    int top = 1;
    while (top * 2 <= n) top *= 2;
    // Each interior sample once, halving the stride: a failure anywhere is found early.
    for (int stride = top; stride >= 1; stride /= 2)
        for (int i = stride; i < n; i += 2 * stride)
            if (!check(i)) return ModeSet();
    return valid;
}

bool motion_valid(const ModeEvaluator& evaluator, const Pose& a, const Pose& b, ActuatingMode mode, double rho,
                  double step) {
    ModeSet only;
    only.insert(mode);
    return !motion_valid_modes(evaluator, a, b, only, rho, step).empty();
}

bool motion_feasible(const ModeEvaluator& evaluator, const Pose& a, const Pose& b) {
    const Feasibility* f = evaluator.feasibility();
    return !f || f->check_motion(a, b).feasible;
}

double last_valid_fraction(const ModeEvaluator& evaluator, const Pose& a, const Pose& b, ActuatingMode mode,
                           double rho, double step) {
    ModeSet only;
    only.insert(mode);
    std::array<std::uint8_t, 8> start_signs{}, signs{};
    if (!evaluator.is_valid(a, mode) || !singularity_signs(evaluator.mechanism(), a, only, start_signs)) return -1.0;
    const int k = mode.number() - 1;
    const int n = segment_count(pose_distance(a, b, rho), step);
    // Feasibility is certified up to some t: the samples beyond it do not count.
    double certified = 1.0;
    if (const Feasibility* f = evaluator.feasibility()) {
        const MotionFeasibility mf = f->check_motion(a, b);
        if (!mf.feasible) certified = mf.certified;
    }
    for (int i = 1; i <= n; ++i) {
        const Pose p = motion_sample(a, b, i, n);
        if (static_cast<double>(i) / n > certified) return static_cast<double>(i - 1) / n;
        if (!evaluator.index_valid(p, mode) || !singularity_signs(evaluator.mechanism(), p, only, signs) ||
            signs[k] != start_signs[k])
            return static_cast<double>(i - 1) / n;
    }
    return 1.0;
}

}  // namespace vam::motion
