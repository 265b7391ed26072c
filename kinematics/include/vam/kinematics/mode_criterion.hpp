#pragma once
// A per-mode criterion of validity beyond the indices and feasibility (docs/conventions.md
// section 3): a pose is valid in mode m only where every criterion of the evaluator passes
// in m. The static torque limit (static_torque_limit.hpp) is one; modules above
// kinematics add their own (vam/elastostatics/deflection_limit.hpp: the deflection under a
// process wrench). ModeEvaluator holds them in a list, so that every check built from one
// evaluator (the planners, the lattice, prepared roadmaps, the curve validator, the final
// re-check, mode scheduling) applies all of them.

#include <string>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam {

class ModeCriterion {
public:
    virtual ~ModeCriterion() = default;

    /// The bits of the modes that pass at the pose (bit n - 1 for mode n); none where the
    /// criterion's value does not exist (an unreachable pose, a singularity). Thread-safe.
    virtual unsigned within_modes(const Pose& pose) const = 0;
    /// Why `mode` fails at the pose, naming the criterion and its value ("the static load
    /// needs 104 % of ..."); empty when it passes. For messages only (not the hot path).
    virtual std::string why_fails(const Pose& pose, ActuatingMode mode) const = 0;

protected:
    ModeCriterion() = default;
    ModeCriterion(const ModeCriterion&) = default;
    ModeCriterion& operator=(const ModeCriterion&) = default;
};

}  // namespace vam
