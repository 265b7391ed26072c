#pragma once
// P's deflection under the process wrench over time, as a panel of the torque plot
// (`vam plan --process-wrench ... --svg plan.svg` writes it into plan-torques.svg;
// docs/elastostatics.md, "The outputs").

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "vam/kinematics/geometry.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam {

/// What the deflection panel draws, in its display unit: mm when the geometry says how
/// long its length unit is (the elastostatics object's length_unit_m, else the dynamics
/// object's), else the geometry's length units.
struct DeflectionCurve {
    std::vector<std::pair<double, double>> points;  ///< (t in s, |(dx, dy)|); +infinity where C is unbounded
    double peak = 0.0;                               ///< the plan's peak (plan.json's "deflection"); +infinity when unbounded
    std::optional<double> bound;                     ///< --max-deflection
    std::string unit;                                ///< "mm" or "geometry units"
    double per_geometry_unit = 1.0;                  ///< display units per geometry length unit
};

/// The unit the deflection is shown in: "mm" and 1000 length_unit_m when the geometry
/// gives its length unit (the elastostatics object's length_unit_m, else the dynamics
/// object's), else "geometry units" and 1. Throws vam::Error without an elastostatics object.
struct DeflectionUnit {
    std::string name;
    double per_geometry_unit = 1.0;
};
DeflectionUnit deflection_unit(const Mechanism& mechanism);

/// The curve of `trajectory` (its plot_points(), each in its mode) under `wrench`, with the
/// plan's `peak` and `bound` given in geometry units. Throws vam::Error when the mechanism
/// has no elastostatics object.
DeflectionCurve deflection_curve(const Mechanism& mechanism, const Trajectory& trajectory, const Eigen::Vector3d& wrench,
                                 double peak, std::optional<double> bound);

/// Whether the torque plot applies to `trajectory` with a deflection panel: it has samples
/// (the torques panel needs a dynamics object as well; without one the picture is the
/// deflection panel alone).
bool has_deflection_plot(const Trajectory& trajectory);

/// The torque plot (vam/render/torque_plot.hpp) with a deflection panel below it on the
/// same time axis: the |(dx, dy)| curve, the switch holds shaded, the bound dashed and
/// named, the peak printed; round ticks and axis labels with units. Without dynamics
/// torques only the deflection panel. Throws vam::Error(InvalidInput) when
/// has_deflection_plot() is false.
std::string torque_plot_svg(const Trajectory& trajectory, const DeflectionCurve& deflection);

/// The same picture as an <svg> element for an HTML page (see torque_plot_element()).
std::string torque_plot_element(const Trajectory& trajectory, const DeflectionCurve& deflection);

}  // namespace vam
