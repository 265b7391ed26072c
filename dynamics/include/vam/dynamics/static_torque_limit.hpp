#pragma once
// The static torque criterion of validity (docs/conventions.md section 11; docs/dynamics.md):
// with a torque limit in the geometry's dynamics object, a pose is valid in mode m only
// when its static torques J^T (grad V + w) in m lie strictly within the limit.

#include <array>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/kinematics/mode_criterion.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam {

class StaticTorqueLimit final : public ModeCriterion {
public:
    /// The criterion of the mechanism's dynamics object with the wrench w (Fx, Fy, Mz at P,
    /// N and N m) the platform delivers; null when the geometry has no `max_torque`. A mode
    /// passes where its ratio is below `bound` (1: the limit itself; the planner's checks
    /// use 1 - a margin, as they do for the indices). Throws vam::Error for a non-finite
    /// wrench or a bound outside (0, 1].
    static std::shared_ptr<const StaticTorqueLimit> of(const Mechanism& mechanism, const Eigen::Vector3d& wrench,
                                                       double bound = 1.0);

    /// max_i |tau_i| / limit_i of each mode (index = mode number - 1); +infinity where the
    /// static torques do not exist (unreachable pose, serial or parallel singularity).
    /// Allocates nothing; thread-safe.
    std::array<double, 8> ratios(const Pose& pose) const;
    /// The bits of the modes whose ratio is below bound() (bit n - 1 for mode n).
    unsigned within_modes(const Pose& pose) const override;
    /// "the static load needs 104 % of the most loaded motor's torque limit", or that it
    /// cannot be held (a singularity of the mode); empty when the mode passes.
    std::string why_fails(const Pose& pose, ActuatingMode mode) const override;
    /// Whether a ratio passes: ratio < bound().
    bool passes(double ratio) const noexcept { return ratio < bound_; }
    double bound() const noexcept { return bound_; }
    /// Whether gravity or the wrench loads the mechanism at all: without a load every
    /// ratio is 0 where the torques exist, and the criterion adds nothing to the indices.
    bool loaded() const noexcept { return loaded_; }
    const Eigen::Vector3d& wrench() const noexcept { return wrench_; }

private:
    StaticTorqueLimit(const Mechanism& mechanism, const Eigen::Vector3d& wrench, double bound);

    DynamicsModel model_;
    Eigen::Vector3d wrench_;
    std::array<double, 3> inverse_limit_{};
    double bound_ = 1.0;
    bool loaded_ = false;
};

}  // namespace vam
