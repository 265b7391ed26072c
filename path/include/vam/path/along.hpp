#pragma once
// A plan along a given pose path, without a planner (`vam plan --along FILE`): the modes
// scheduled along the poses (schedule.hpp), re-checked under the exact thresholds, and
// reported as every plan is (plan_result.hpp). No OMPL: the planner-off tree has it.

#include "vam/path/plan_query.hpp"
#include "vam/path/plan_result.hpp"
#include "vam/path/settings.hpp"

namespace vam {

/// Schedules the modes along query.along (PlanQuery::along) with the fewest switches,
/// then clutch changes, switching at the given poses or between them (motions split every
/// 0.05 in the metric), and re-checks the path with verify_path under the exact
/// thresholds; never simplified. The result's planner is "schedule"; its seed and switch
/// cost are the query's and the settings'. Throws vam::Error(InvalidInput) for a bad
/// query or settings, and for a pose that cannot carry the path, naming it ("pose 3",
/// "start", "goal": describe_endpoint_problem()'s words). A motion no mode serves is
/// NoPath with the reason. A path that fails the re-check is vam::Error(Internal): no
/// unchecked path is returned.
PlanResult plan_along(const PlanQuery& query, const PlanningSettings& settings);

}  // namespace vam
