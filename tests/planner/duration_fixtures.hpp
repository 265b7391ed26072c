#pragma once
// What the duration objective's tests share: the example geometries by file name and the
// fast joint-rate limits of the dynamic query set (benchmarks/queries/dynamic_queries.csv
// is timed at 360 deg/s and 3600 deg/s^2).

#include <string>

#include "vam/kinematics/geometry.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::test {

/// An example geometry, examples/geometries/<name>.
inline Mechanism example_table(const std::string& name) {
    return Mechanism(Geometry::load(std::string(VAM_SOURCE_DIR) + "/examples/geometries/" + name));
}

/// 360 deg/s and 3600 deg/s^2 on every joint, the limits of the dynamic query set.
inline TrajectoryOptions fast_timing() {
    TrajectoryOptions t;
    t.max_velocity_deg_s = 360.0;
    t.max_acceleration_deg_s2 = 3600.0;
    return t;
}

}  // namespace vam::test
