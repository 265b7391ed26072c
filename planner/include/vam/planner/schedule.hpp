#pragma once
// Mode scheduling along a given pose path (`vam plan --along`): the actuating modes
// with the fewest switches, or the pose / motion that no mode can serve.

#include <optional>
#include <string>
#include <vector>

#include "vam/path/path.hpp"
#include "vam/path/settings.hpp"

namespace vam::planner {

struct ScheduleOptions {
    /// Motions longer than this are split into equal pieces so that a switch can also
    /// happen between two given poses; 0 switches only at the given poses.
    double max_segment = 0.0;
    std::optional<ActuatingMode> start_mode;  ///< empty: any mode valid at the first pose
    std::optional<ActuatingMode> goal_mode;   ///< empty: any mode valid at the last pose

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
};

/// Shortest path over the layered graph (pose i, mode m) with Boost's Dijkstra:
/// motions (i, m) -> (i+1, m) where the motion is valid in m (checked at
/// settings.check_step under the planning thresholds), switches (i, m) -> (i, m')
/// between modes valid at pose i. Costs are compared lexicographically: fewest
/// switches first, then fewest clutch changes (the pose path, hence the length, is
/// the same for every schedule); remaining ties go to the first schedule Dijkstra
/// settles, which is deterministic. Throws vam::Error for fewer than 2 poses, a
/// non-finite pose or invalid settings/options.
ScheduleResult schedule_modes(const PlanningSettings& settings, const std::vector<Pose>& poses,
                              const ScheduleOptions& options = {});

}  // namespace vam::planner
