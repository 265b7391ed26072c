#pragma once
// A planned path: poses with actuating modes (docs/conventions.md section 5).

#include <string>
#include <vector>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam {

/// One waypoint. Consecutive waypoints with the same mode are joined by a motion
/// (straight line in x, y; shortest arc in phi); consecutive waypoints with different
/// modes are a switch and have bit-identical poses.
struct Waypoint {
    Pose pose;
    ActuatingMode mode;
};

struct ModePath {
    std::vector<Waypoint> waypoints;

    /// Sum over motions of sqrt(dx^2 + dy^2 + (rho dphi)^2).
    double length(double rho) const;
    /// Number of switches (mode changes, at rest).
    int switches() const;
    /// Number of legs whose clutch changes, summed over switches.
    int clutch_changes() const;
    /// length + switch_cost * switches.
    double cost(double rho, double switch_cost) const;
    /// Throws vam::Error(InvalidInput) for a path without waypoints ("path.waypoints: is
    /// empty") or a waypoint with a non-finite coordinate ("path.waypoints[3].phi").
    void require_finite_waypoints() const;
};

}  // namespace vam
