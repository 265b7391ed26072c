// Plan with a mechanism that has dynamics, then time the path within its actuators'
// torque limit (docs/dynamics.md): a table-top arm standing upright, carrying a payload
// body and pressing on its surroundings with a payload wrench. The same request feeds
// the validity checks (static torques within the limit) and the timing.

#include <algorithm>
#include <cstdio>
#include <exception>

#include "vam/base/error.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/trajectory.hpp"

int main() {
    using namespace vam;
    planner::set_log_level(planner::LogLevel::Warn);
    try {
        // examples/geometries/tabletop.json turned upright: gravity along -y.
        const Geometry geometry = Geometry::from_json(R"({
            "drive": "parallelogram",
            "dynamics": {
                "length_unit_m": 0.05,
                "proximal": {"mass": 0.25, "com": 0.64},
                "distal": {"mass": 0.2, "com": 0.5},
                "platform": {"mass": 0.5},
                "payload": {"mass": 0.5, "inertia": 1e-4, "offset": [0.5, 0.0]},
                "rotor_inertia": 4.5e-4,
                "parallelogram": {"crank_length": 1.0, "crank_mass": 0.06, "coupler_mass": 0.1},
                "gravity": [0.0, -9.81],
                "max_torque": 3.0
            }})");

        planner::PlanRequest request = planner::demonstration_request();
        request.settings.mechanism = Mechanism(geometry);
        // The payload wrench (N, N, N m at P): one field, read by validity and timing alike.
        request.settings.payload_wrench = Eigen::Vector3d(0.0, -2.0, 0.0);
        request.iterations = 3000;  // a work budget: the same path on every run
        const PlanResult plan = planner::plan(request);
        if (plan.status != PlanStatus::Solved) {
            std::printf("no path within the budget: %s\n", plan.reason.c_str());
            return 2;
        }

        TrajectoryOptions timing;
        timing.max_velocity_deg_s = 360.0;
        timing.max_acceleration_deg_s2 = 3600.0;
        const Trajectory trajectory = time_parameterize(request.settings, plan.path, timing);
        const auto& limit = *trajectory.max_torque;
        std::printf("path: length %.4f, %d switch(es); motion: %.3f s, %zu samples\n", plan.length, plan.switches,
                    trajectory.duration, trajectory.samples.size());
        bool within = true;
        for (int i = 0; i < 3; ++i) {
            std::printf("  actuator %d: peak |tau| %.4f N m of %.4f N m (%.1f %%)\n", i + 1, trajectory.peak_torque[i],
                        limit[i], 100.0 * trajectory.peak_torque[i] / limit[i]);
            within = within && trajectory.peak_torque[i] <= limit[i];
        }
        return within && trajectory.dynamic_torques ? 0 : 1;
    } catch (const Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return e.kind() == Error::Kind::InvalidInput ? 3 : 1;
    }
}
