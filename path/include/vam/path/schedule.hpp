#pragma once
// Mode scheduling along a given pose path (`vam plan --along`): the actuating modes
// with the fewest switches, or the pose / motion that no mode can serve.

#include <optional>
#include <string>
#include <vector>

#include "vam/path/path.hpp"
#include "vam/path/plan_result.hpp"
#include "vam/path/settings.hpp"

namespace vam {

/// What a schedule minimises. Switches: the fewest switches, then the fewest clutch
/// changes. Stiffness (`--schedule stiffness`, docs/elastostatics.md): the smallest peak
/// deflection |(dx, dy)| of P under the settings' process wrench over the motions'
/// samples, then the fewest switches and clutch changes among the schedules with that
/// peak. Needs settings.process_wrench.
enum class ScheduleCriterion { Switches, Stiffness };

struct ScheduleOptions {
    /// Motions longer than this are split into equal pieces so that a switch can also
    /// happen between two given poses; 0 switches only at the given poses.
    double max_segment = 0.0;
    std::optional<ActuatingMode> start_mode;  ///< empty: any mode valid at the first pose
    std::optional<ActuatingMode> goal_mode;   ///< empty: any mode valid at the last pose
    ScheduleCriterion criterion = ScheduleCriterion::Switches;

    void validate() const;  ///< throws vam::Error naming the field
};

/// Why no schedule exists.
struct ScheduleFailure {
    int pose_index = -1;  ///< the given pose that no mode serves, or -1
    int segment = -1;     ///< the motion from pose `segment` to `segment + 1` no mode serves, or -1
    Pose pose;            ///< the offending pose (the motion's first invalid sample for a segment)
    std::string reason;
};

struct ScheduleResult {
    bool ok = false;
    ModePath path;  ///< the given poses, each in its mode, switches as duplicated poses
    ScheduleFailure failure;
    /// With ScheduleCriterion::Stiffness: the schedule's peak |(dx, dy)| over the samples
    /// (every pose, and each motion at settings.check_step), geometry length units.
    double peak_deflection = 0.0;
};

/// Shortest path over the layered graph (pose i, mode m) with Boost's Dijkstra:
/// motions (i, m) -> (i+1, m) where the motion is valid in m (checked at
/// settings.check_step under the planning thresholds), switches (i, m) -> (i, m')
/// between modes valid at pose i. Costs are compared lexicographically: fewest
/// switches first, then fewest clutch changes (the pose path, hence the length, is
/// the same for every schedule); remaining ties go to the first schedule Dijkstra
/// settles, which is deterministic. With ScheduleCriterion::Stiffness, first the
/// smallest peak deflection P* over all schedules (a bottleneck pass over the same
/// layers: a pose's deflection in a mode weighs its vertex, a motion's largest sample its
/// edge), then the same Dijkstra over the vertices and edges that weigh at most P*:
/// the exact lexicographic optimum (peak, switches, clutch changes). Throws vam::Error for fewer than 2 poses, a
/// non-finite pose or invalid settings/options.
ScheduleResult schedule_modes(const PlanningSettings& settings, const std::vector<Pose>& poses,
                              const ScheduleOptions& options = {});

/// A planned path's modes chosen again by stiffness (`--schedule stiffness`): its poses
/// (the switches' duplicates merged) scheduled with ScheduleCriterion::Stiffness and
/// max_segment 0.05 (switches may also happen between the waypoints), the
/// result re-checked by verify_path with the exact evaluator, and `result`'s path, switches,
/// clutch changes, cost and index extremes updated. Returns the new schedule's peak and
/// the given schedule's (`given_peak`), both at the same samples. Throws vam::Error
/// without settings.process_wrench; when no schedule is found (the motions were checked
/// differently by the planner) the given path stays and `ok` is false.
struct StiffnessSchedule {
    bool ok = false;
    double peak_deflection = 0.0;
    double given_peak_deflection = 0.0;
    std::string reason;  ///< why the given path stayed, when !ok
};
StiffnessSchedule reschedule_by_stiffness(const PlanningSettings& settings, std::optional<ActuatingMode> start_mode,
                                          std::optional<ActuatingMode> goal_mode, PlanResult& result);

/// The peak |(dx, dy)| of P under settings.process_wrench over a mode path's samples as
/// the stiffness schedule weighs them (each waypoint in its mode; each same-mode motion at
/// settings.check_step, both ends): geometry length units, +infinity where C is unbounded.
double schedule_peak_deflection(const PlanningSettings& settings, const ModePath& path);

}  // namespace vam
