#pragma once
// P's deflection along a plan under the process wrench (docs/elastostatics.md, "Planning
// with stiffness"): the "deflection" object of plan.json and the trajectory CSV's last
// columns dx,dy,dphi_deg (the names and units of `vam indices --process-wrench`).

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "vam/path/path.hpp"
#include "vam/path/settings.hpp"
#include "vam/path/verify.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::io {

/// The largest |(dx, dy)| of P under settings.process_wrench along a mode path: each
/// waypoint in its mode, each same-mode motion at the exact re-check's step
/// (verification_step), both ends included. Geometry length units; +infinity where C is
/// unbounded. Throws vam::Error without a process wrench.
struct PathDeflection {
    double peak = 0.0;
    PathLocation peak_at;
    int samples = 0;
    double step = 0.0;  ///< the sampling step in the path metric
};
PathDeflection path_deflection(const PlanningSettings& settings, const ModePath& path);

/// {"process_wrench": [fx, fy, mz] (N, N m), "max_deflection": the bound or null,
/// "peak": {"value", "x", "y", "phi_deg", "mode"} (geometry units; value null where
/// unbounded), "peak_mm", "samples", "step"}.
nlohmann::json path_deflection_document(const PlanningSettings& settings, const ModePath& path);

/// `csv` (io::trajectory_csv of `trajectory`) with three columns appended to each row:
/// dx,dy,dphi_deg, P's deflection d = C w in the row's mode under `wrench` (geometry
/// units, degrees; the three fields empty where C is unbounded). Throws vam::Error when
/// the rows are not the trajectory's samples.
std::string with_deflection_columns(const std::string& csv, const Mechanism& mechanism,
                                    const vam::Trajectory& trajectory, const Eigen::Vector3d& wrench);

}  // namespace vam::io
