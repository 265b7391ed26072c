#include "vam/trajectory/time_curve.hpp"

#include "curve_timing.hpp"

namespace vam {

TimeScaling time_curve(const PlanningSettings& settings, const SmoothCurve& curve, const TrajectoryOptions& options) {
    options.validate();
    const detail::CurveTiming timing(settings.mechanism, options, settings.wrench());
    return timing.between_grid_points(curve, timing.time(curve));
}

}  // namespace vam
