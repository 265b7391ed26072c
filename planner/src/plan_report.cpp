#include "vam/planner/plan_report.hpp"

namespace vam::planner {
namespace {

constexpr const char* kMemory = "planner_memory_mb";
constexpr const char* kPruned = "pruned_poses";
constexpr const char* kLattice = "lattice";
constexpr const char* kObjective = "objective";
constexpr const char* kDuration = "duration";

}  // namespace

double planner_memory_mb(const PlanResult& result) { return result.report.number(kMemory, 0.0); }

void set_planner_memory_mb(PlanResult& result, double mb) { result.report.set_number(kMemory, mb); }

std::size_t pruned_poses(const PlanResult& result) {
    return static_cast<std::size_t>(result.report.integer(kPruned, 0));
}

void set_pruned_poses(PlanResult& result, std::size_t count) {
    result.report.set_integer(kPruned, static_cast<std::int64_t>(count), /*in_document=*/false);
}

std::optional<LatticeSpacing> lattice_spacing(const PlanResult& result) {
    if (!result.report.has(kLattice)) return std::nullopt;
    const PlannerReport g = result.report.group(kLattice);
    return LatticeSpacing{g.number("xy_resolution"), g.number("phi_resolution_deg")};
}

void set_lattice_spacing(PlanResult& result, const LatticeSpacing& spacing) {
    PlannerReport g;
    g.set_number("xy_resolution", spacing.xy_resolution);
    g.set_number("phi_resolution_deg", spacing.phi_resolution_deg);
    result.report.set_group(kLattice, g);
}

std::optional<DurationChoice> duration_choice(const PlanResult& result) {
    if (!result.report.has(kDuration)) return std::nullopt;
    const PlannerReport g = result.report.group(kDuration);
    DurationChoice c;
    c.candidate = g.text("candidate");
    c.candidates = static_cast<int>(g.integer("candidates"));
    c.timed = static_cast<int>(g.integer("timed"));
    c.skipped = static_cast<int>(g.integer("skipped"));
    c.first_timed_s = g.number("first_timed_s", -1.0);
    c.first_timed_cpu_s = g.number("first_timed_cpu_s", -1.0);
    c.first_duration_s = g.number("first_duration_s", -1.0);
    c.first_candidate = g.text("first_candidate");
    return c;
}

void set_duration_choice(PlanResult& result, const DurationChoice& choice) {
    result.report.set_text(kObjective, "duration");
    PlannerReport g;
    g.set_text("candidate", choice.candidate);
    g.set_integer("candidates", choice.candidates);
    g.set_integer("timed", choice.timed);
    g.set_integer("skipped", choice.skipped);
    g.set_number("first_timed_s", choice.first_timed_s, /*in_document=*/false);
    g.set_number("first_timed_cpu_s", choice.first_timed_cpu_s, /*in_document=*/false);
    g.set_number("first_duration_s", choice.first_duration_s, /*in_document=*/false);
    g.set_text("first_candidate", choice.first_candidate, /*in_document=*/false);
    result.report.set_group(kDuration, g);
}

}  // namespace vam::planner
