#pragma once
// The deflection criterion of validity (docs/elastostatics.md): under a process wrench w,
// a pose is valid in mode m only where the translation |(dx, dy)| of P under w in m is
// at most a bound. Shaped as StaticTorqueLimit (vam/dynamics/static_torque_limit.hpp),
// so that a validity rule can apply either: both are a ModeCriterion
// (vam/kinematics/mode_criterion.hpp) that ModeEvaluator::with_criterion adds.

#include <array>
#include <string>

#include <Eigen/Core>

#include "vam/elastostatics/compliance.hpp"
#include "vam/kinematics/mode_criterion.hpp"

namespace vam {

class DeflectionLimit final : public ModeCriterion {
public:
    /// `max_translation_m` > 0 (metres); the wrench (N, N m at P) must be finite. Throws
    /// vam::Error naming the bad value.
    DeflectionLimit(const ElastostaticModel& model, const Eigen::Vector3d& wrench, double max_translation_m);

    /// |(dx, dy)| of each mode under the wrench, metres (index = mode number - 1);
    /// +infinity where C is unbounded (unreachable pose, parallel singularity).
    /// Allocates nothing; thread-safe.
    std::array<double, 8> translations(const Pose& pose) const;
    /// The bits of the modes whose translation is at most the bound (bit n - 1 for mode n).
    unsigned within_modes(const Pose& pose) const override;
    /// "P's deflection under the process wrench is 0.61 mm, over the bound 0.5 mm" (|(dx,
    /// dy)|; "unbounded (a parallel singularity of the mode)" where C is); empty when it passes.
    std::string why_fails(const Pose& pose, ActuatingMode mode) const override;
    bool passes(double translation_m) const noexcept { return translation_m <= max_translation_; }

    const ElastostaticModel& model() const noexcept { return model_; }
    const Eigen::Vector3d& wrench() const noexcept { return wrench_; }
    double max_translation_m() const noexcept { return max_translation_; }

private:
    ElastostaticModel model_;
    Eigen::Vector3d wrench_;
    double max_translation_;
};

}  // namespace vam
