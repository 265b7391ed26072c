#pragma once
// The rate limits of the actuators: the optional "actuator_limits" object of the geometry
// file (docs/dynamics.md, "Actuator limits"; docs/conventions.md section 1). Each value is
// per leg (index 0-2 = legs 1-3; the file accepts one number for all three) and limits the
// actuated joint the leg drives in the current mode. They are the defaults of the timing
// (TrajectoryOptions); the front ends' options replace them. The torque limit is the
// dynamics object's max_torque (it needs the masses).

#include <optional>

#include "vam/kinematics/dynamics_parameters.hpp"

namespace vam {

struct ActuatorLimits {
    std::optional<LegValues> max_velocity_deg_s;      ///< |qdot_i|, degrees per second
    std::optional<LegValues> max_acceleration_deg_s2; ///< |qddot_i|, degrees per second squared
    /// |qdddot_i|, degrees per second cubed; 0 = no jerk limit, for all three legs or none.
    std::optional<LegValues> max_jerk_deg_s3;

    bool empty() const { return !max_velocity_deg_s && !max_acceleration_deg_s2 && !max_jerk_deg_s3; }

    /// Throws vam::Error (invalid input) naming the key, e.g.
    /// "actuator_limits.max_velocity_deg_s[2]": a value that is not finite, a velocity or
    /// acceleration that is not positive, a negative jerk, or a jerk of 0 on one leg beside
    /// positive ones.
    void validate() const;
};

}  // namespace vam
