#pragma once
// The optimisation objectives plan() offers, by name (docs/conventions.md section 5).

#include <string>
#include <vector>

namespace vam::planner {

/// Length: length + switch_cost x switches (the path metric). Clearance: each motion
/// weighted by how close it runs to the thresholds (objective.hpp). Duration: the
/// duration of the timed trajectory (PlanRequest::timing; docs/planner.md, "Plans
/// chosen by duration").
enum class Objective { Length, Clearance, Duration };

/// "length", "clearance" or "duration"; throws vam::Error(InvalidInput) naming "objective" otherwise.
Objective parse_objective(const std::string& name);
const std::string& to_string(Objective objective);
const std::vector<std::string>& objective_names();

}  // namespace vam::planner
