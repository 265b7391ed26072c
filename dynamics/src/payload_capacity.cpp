// The payload capacity of docs/dynamics.md, "Payload capacity".

#include "vam/dynamics/payload_capacity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vam/base/error.hpp"

namespace vam {

double largest_payload(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::array<double, 3>& limit) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
        if (!(std::abs(a[i]) <= limit[i])) return 0.0;  // the mechanism alone exceeds the limit
        // |a + M b| <= L for M in [0, M_i]: the bound towards which M b pushes.
        if (b[i] > 0.0) best = std::min(best, (limit[i] - a[i]) / b[i]);
        else if (b[i] < 0.0) best = std::min(best, (limit[i] + a[i]) / -b[i]);
    }
    return std::max(best, 0.0);
}

std::shared_ptr<const PayloadCapacity> PayloadCapacity::of(const Mechanism& mechanism, const Eigen::Vector3d& wrench) {
    for (int i = 0; i < 3; ++i) require_finite("payload[" + std::to_string(i) + "]", wrench[i]);
    const auto& d = mechanism.geometry().dynamics;
    if (!d || !d->max_torque || d->gravity.isZero(0.0)) return nullptr;
    return std::shared_ptr<const PayloadCapacity>(new PayloadCapacity(mechanism, wrench));
}

PayloadCapacity::PayloadCapacity(const Mechanism& mechanism, const Eigen::Vector3d& wrench)
    : model_(mechanism), wrench_(wrench) {
    for (int i = 0; i < 3; ++i) limit_[i] = (*model_.parameters().max_torque)[i];
}

std::array<std::optional<double>, 8> PayloadCapacity::kg(const Pose& pose) const {
    // tau_0 with the wrench, and tau with one more kilogram at P: its weight is the
    // wrench -g (N) the platform delivers (docs/dynamics.md).
    DynamicsData data;
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    const std::array<ModeTorques, 8> base = inverse_dynamics(model_, data, pose, zero, zero, wrench_);
    const Eigen::Vector3d per_kg(-model_.gravity().x(), -model_.gravity().y(), 0.0);
    const std::array<ModeTorques, 8>& loaded = inverse_dynamics(model_, data, pose, zero, zero, wrench_ + per_kg);
    std::array<std::optional<double>, 8> out;
    for (int m = 0; m < 8; ++m) {
        if (!base[m].valid() || !loaded[m].valid()) continue;
        out[m] = largest_payload(base[m].torque, loaded[m].torque - base[m].torque, limit_);
    }
    return out;
}

Mechanism without_torque_limit(const Mechanism& mechanism) {
    Geometry g = mechanism.geometry();
    if (g.dynamics) g.dynamics->max_torque.reset();
    return Mechanism(g);
}

}  // namespace vam
