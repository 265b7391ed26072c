// Static torques against the actuators' limit (docs/conventions.md section 11).

#include "vam/dynamics/static_torque_limit.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "vam/base/error.hpp"

#include "dynamics_state.hpp"

namespace vam {

std::shared_ptr<const StaticTorqueLimit> StaticTorqueLimit::of(const Mechanism& mechanism,
                                                               const Eigen::Vector3d& wrench, double bound) {
    for (int i = 0; i < 3; ++i) require_finite("payload[" + std::to_string(i) + "]", wrench[i]);
    if (!(bound > 0.0 && bound <= 1.0)) throw_invalid("torque_bound", "must lie in (0, 1]");
    const auto& dynamics = mechanism.geometry().dynamics;
    if (!dynamics || !dynamics->max_torque) return nullptr;
    return std::shared_ptr<const StaticTorqueLimit>(new StaticTorqueLimit(mechanism, wrench, bound));
}

StaticTorqueLimit::StaticTorqueLimit(const Mechanism& mechanism, const Eigen::Vector3d& wrench, double bound)
    : model_(mechanism), wrench_(wrench), bound_(bound) {
    const LegValues& limit = *model_.parameters().max_torque;
    for (int i = 0; i < 3; ++i) inverse_limit_[i] = 1.0 / limit[i];  // validated positive
    // grad V vanishes for every pose without gravity: the load is then the wrench alone.
    loaded_ = !model_.gravity().isZero(0.0) || !wrench_.isZero(0.0);
}

std::array<double, 8> StaticTorqueLimit::ratios(const Pose& pose) const {
    // tau = J^T (grad V + w): the torques at rest (docs/dynamics.md), all modes from one
    // state without its inertial terms.
    DynamicsData data;
    const DynamicsStatus state = detail::fill_dynamics_state(model_, data, pose, Eigen::Vector3d::Zero(), false);
    std::array<ModeTorques, 8> torques;
    for (ActuatingMode mode : all_actuating_modes())
        if (state == DynamicsStatus::Ok) torques[mode.number() - 1] = mode_static_torques(model_, data, mode, wrench_);
    std::array<double, 8> out{};
    for (int m = 0; m < 8; ++m) {
        if (state != DynamicsStatus::Ok || !torques[m].valid()) {
            out[m] = std::numeric_limits<double>::infinity();
            continue;
        }
        double worst = 0.0;
        for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(torques[m].torque[i]) * inverse_limit_[i]);
        out[m] = worst;
    }
    return out;
}

unsigned StaticTorqueLimit::within_modes(const Pose& pose) const {
    const std::array<double, 8> r = ratios(pose);
    unsigned bits = 0;
    for (int m = 0; m < 8; ++m) bits |= (passes(r[m]) ? 1u : 0u) << m;
    return bits;
}

std::string StaticTorqueLimit::why_fails(const Pose& pose, ActuatingMode mode) const {
    const double ratio = ratios(pose)[static_cast<std::size_t>(mode.number() - 1)];
    if (passes(ratio)) return {};
    if (!std::isfinite(ratio)) return "the static load cannot be held (a singularity of the mode)";
    char text[96];
    std::snprintf(text, sizeof text, "%.6g", 100.0 * ratio);
    return "the static load needs " + std::string(text) + " % of the most loaded motor's torque limit";
}

}  // namespace vam
