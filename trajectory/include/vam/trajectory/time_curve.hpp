#pragma once
// The timing of one smoothed curve between rests, as time_parameterize times each piece of
// a trajectory (docs/planner.md, "Timing" and "Jerk"): for comparisons with other timings
// of the same curve (benchmarks/jerk_reference.hpp).

#include "vam/path/settings.hpp"
#include "vam/trajectory/smooth_path.hpp"
#include "vam/trajectory/time_optimal.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam {

/// The rest-to-rest time scaling of `curve` (a curve of smooth_run(), in its mode) under
/// `settings` (mechanism, payload wrench, torque limit) and `options` (the joint limits,
/// the jerk limit, the grid): the same function of the curve that time_parameterize uses
/// for every piece, so the same curve gets the same duration. Throws vam::Error naming
/// the field for bad options, vam::Error(InvalidInput) for a curve that is unreachable or
/// singular, vam::Error(Internal) when no profile meets the limits.
TimeScaling time_curve(const PlanningSettings& settings, const SmoothCurve& curve, const TrajectoryOptions& options);

}  // namespace vam
