#pragma once
// What the motors can hold: the largest payload mass at P whose weight the actuators
// hold statically within their torque limit, per mode (docs/dynamics.md, "Payload capacity"); its
// map over the position plane is vam/validity/payload_map.hpp.

#include <array>
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "vam/dynamics/dynamics.hpp"
#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam {

/// The static torques are affine in a mass M added at P: tau(M) = tau_0 + M J^T (-g),
/// tau_0 = J^T (grad V + w) with the geometry's own masses and the wrench w. The
/// capacity of a mode at a pose is the largest M >= 0 with |tau_i(M)| <= max_torque_i on
/// every actuator: 0 when tau_0 already exceeds the limit, +infinity when the weight
/// loads no actuator of the mode.
class PayloadCapacity {
public:
    /// Null unless the geometry's dynamics object has a torque limit and a non-zero
    /// gravity (without gravity a mass weighs nothing). Throws vam::Error for a
    /// non-finite wrench.
    static std::shared_ptr<const PayloadCapacity> of(const Mechanism& mechanism,
                                                     const Eigen::Vector3d& wrench = Eigen::Vector3d::Zero());

    /// kg per mode (index = mode number - 1); empty where the static torques do not
    /// exist (unreachable pose, serial or parallel singularity). Thread-safe.
    std::array<std::optional<double>, 8> kg(const Pose& pose) const;

    const DynamicsModel& model() const noexcept { return model_; }
    const Eigen::Vector3d& wrench() const noexcept { return wrench_; }

private:
    PayloadCapacity(const Mechanism& mechanism, const Eigen::Vector3d& wrench);
    DynamicsModel model_;
    Eigen::Vector3d wrench_;
    std::array<double, 3> limit_{};
};

/// The largest M >= 0 with |a_i + M b_i| <= limit_i for i = 0..2 (0 when none, +infinity
/// when unbounded): the capacity from tau_0 = a and the torque per kg b.
double largest_payload(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::array<double, 3>& limit);

/// The mechanism without its torque limit (so that an evaluator built on it applies the
/// indices, joint limits and scene alone).
Mechanism without_torque_limit(const Mechanism& mechanism);

}  // namespace vam
