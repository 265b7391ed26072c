// The planner's typed figures (vam/planner/plan_report.hpp): what plan() records in
// PlanResult::report reads back as it was set, and plan.json carries it under its keys.

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "vam/io/plan_document.hpp"
#include "vam/planner/planner.hpp"

namespace test_plan_report {

using namespace vam;
using namespace vam::planner;

TEST_CASE("the planner's typed figures read back as they were set", "[planner][report]") {
    PlanResult r;
    CHECK(planner_memory_mb(r) == 0.0);
    CHECK(pruned_poses(r) == 0);
    CHECK_FALSE(lattice_spacing(r));
    CHECK_FALSE(duration_choice(r));

    set_planner_memory_mb(r, 3.25);
    set_pruned_poses(r, 17);
    set_lattice_spacing(r, LatticeSpacing{0.05, 2.5});
    DurationChoice c;
    c.candidate = "length, switch cost 3, schedule time";
    c.candidates = 9;
    c.timed = 4;
    c.skipped = 5;
    c.first_timed_s = 0.125;
    c.first_timed_cpu_s = 0.0625;
    set_duration_choice(r, c);

    CHECK(planner_memory_mb(r) == 3.25);
    CHECK(pruned_poses(r) == 17);
    REQUIRE(lattice_spacing(r));
    CHECK(lattice_spacing(r)->xy_resolution == 0.05);
    CHECK(lattice_spacing(r)->phi_resolution_deg == 2.5);
    const std::optional<DurationChoice> back = duration_choice(r);
    REQUIRE(back);
    CHECK(back->candidate == c.candidate);
    CHECK(back->candidates == 9);
    CHECK(back->timed == 4);
    CHECK(back->skipped == 5);
    CHECK(back->first_timed_s == 0.125);
    CHECK(back->first_timed_cpu_s == 0.0625);

    // plan.json: the documented keys, the run's timings and pruning left out.
    const nlohmann::json j = io::plan_document(r);
    CHECK(j.at("planner_memory_mb") == 3.25);
    CHECK(j.at("objective") == "duration");
    CHECK(j.at("duration").at("candidate") == c.candidate);
    CHECK(j.at("duration").at("candidates") == 9);
    CHECK(j.at("duration").at("timed") == 4);
    CHECK(j.at("duration").at("skipped") == 5);
    CHECK(j.at("duration").size() == 4);
    CHECK(j.at("lattice").at("xy_resolution") == 0.05);
    CHECK(j.at("lattice").at("phi_resolution_deg") == 2.5);
    CHECK_FALSE(j.contains("pruned_poses"));
}

TEST_CASE("plan() reports the lattice's spacing and vamrm's memory through the report", "[planner][report]") {
    PlanRequest req = demonstration_request();
    req.planner = PlannerKind::Lattice;
    req.planner_params = {{"xy_resolution", "0.4"}, {"phi_resolution_deg", "8"}};
    req.iterations = 1'000'000;  // expansions: a work budget, no clock
    // Recorded whether or not this coarse lattice solves the query.
    const PlanResult lat = plan(req);
    REQUIRE(lattice_spacing(lat));
    CHECK(lattice_spacing(lat)->xy_resolution == 0.4);
    CHECK(lattice_spacing(lat)->phi_resolution_deg == 8.0);
    CHECK(io::plan_document(lat).at("lattice").at("xy_resolution") == 0.4);
    CHECK_FALSE(duration_choice(lat));

    req = demonstration_request();
    req.iterations = 300;
    const PlanResult rm = plan(req);
    REQUIRE(rm.status == PlanStatus::Solved);
    CHECK_FALSE(lattice_spacing(rm));
    CHECK_FALSE(io::plan_document(rm).contains("lattice"));
    CHECK(planner_memory_mb(rm) > 0.0);
    CHECK(io::plan_document(rm).at("planner_memory_mb") == planner_memory_mb(rm));
}

}  // namespace test_plan_report
