#include <nlohmann/json.hpp>

#include "vam/io/plan_document.hpp"

namespace vam::io {
namespace {

nlohmann::json location(double value, const vam::PathLocation& at) {
    return {{"value", value},
            {"x", at.pose.x},
            {"y", at.pose.y},
            {"phi_deg", rad_to_deg(at.pose.phi)},
            {"mode", at.mode.number()}};
}

/// Writes the report's figures meant for the document into `j`, a group as an object.
void add_entries(nlohmann::json& j, const std::vector<PlannerReport::Entry>& entries) {
    using Kind = PlannerReport::Entry::Kind;
    for (const PlannerReport::Entry& e : entries) {
        if (!e.in_document) continue;
        switch (e.kind) {
            case Kind::Number: j[e.key] = e.number; break;
            case Kind::Integer: j[e.key] = e.integer; break;
            case Kind::Text: j[e.key] = e.text; break;
            case Kind::Group: {
                nlohmann::json g = nlohmann::json::object();
                add_entries(g, e.group);
                j[e.key] = std::move(g);
                break;
            }
        }
    }
}

}  // namespace

std::string plan_json(const PlanResult& result) { return plan_document(result).dump(2) + "\n"; }

nlohmann::json plan_document(const PlanResult& result) {
    // nlohmann writes doubles with the shortest text that reads back to the same value.
    nlohmann::json j;
    j["status"] = vam::to_string(result.status);
    j["planner"] = result.planner;
    j["seed"] = result.seed;
    j["switch_cost"] = result.switch_cost;
    j["planning_time_s"] = result.planning_time_s;
    j["planner_memory_mb"] = 0.0;  // present either way; a planner's report sets it
    j["max_memory_mb"] = result.max_memory_mb;
    if (result.status == vam::PlanStatus::Solved) {
        j["cost"] = result.cost;
        j["length"] = result.length;
        j["switches"] = result.switches;
        j["clutch_changes"] = result.clutch_changes;
        j["time_to_first_s"] = result.time_to_first_s;
        j["simplified"] = result.simplified;
        j["min_inv_kappa"] = location(result.min_inv_kappa, result.min_inv_kappa_at);
        j["max_psi_deg"] = location(result.max_psi_deg, result.max_psi_at);
        nlohmann::json waypoints = nlohmann::json::array();
        for (const vam::Waypoint& w : result.path.waypoints) {
            waypoints.push_back(
                {{"x", w.pose.x}, {"y", w.pose.y}, {"phi_deg", rad_to_deg(w.pose.phi)}, {"mode", w.mode.number()}});
        }
        j["waypoints"] = std::move(waypoints);
    } else {
        // The fields listed in docs/conventions.md section 6 are present either way; a
        // failed plan has no values for them.
        j["cost"] = nullptr;
        j["length"] = nullptr;
        j["switches"] = nullptr;
        j["reason"] = result.reason;
    }
    // What the planner reports of its own run (vam/planner/plan_report.hpp says what
    // each key means): under the duration objective "objective" and "duration" (cost is
    // then the trajectory's duration in s, docs/planner.md "Plans chosen by duration"),
    // the lattice's spacing, the planner's memory estimate.
    add_entries(j, result.report.entries());
    return j;
}

}  // namespace vam::io
