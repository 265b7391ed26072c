// The design search (docs/conventions.md section 10): its RDW against the workspace maps', its result
// against an exhaustive grid over the default variables, determinism, bad input.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "vam/design/search.hpp"
#include "vam/base/error.hpp"

namespace test_design {

using namespace vam;
using namespace vam::design;

namespace {

RdwSettings coarse(Criterion c, int grid) {
    RdwSettings s;
    s.criterion = c;
    s.grid = grid;
    s.sweep = OrientationSweep{5.0, 25.0, 2.0};
    return s;
}

double radius_at(const DesignProblem& p, const DesignPoint& x, int grid) {
    RdwSettings s = coarse(p.criterion, grid);
    s.sweep = p.sweep;
    s.thresholds = p.thresholds;
    return regular_dextrous_workspace(Mechanism(p.geometry_at(x)), s).vam.radius;
}

}  // namespace

TEST_CASE("design RDW: the workspace map's good nodes, with and without early exits", "[design]") {
    const Mechanism m;
    WorkspaceOptions o;
    o.grid = 81;
    const DextrousMap map = compute_dextrous_map(m, OrientationSweep{5.0, 25.0, 2.0}, o);
    for (const auto& [criterion, table] : {std::pair{Criterion::Psi, WorkspaceCriterion::Psi},
                                           std::pair{Criterion::Kappa, WorkspaceCriterion::KappaJ}}) {
        for (bool extras : {false, true}) {
            RdwSettings s = coarse(criterion, 81);
            s.per_mode = s.shades = extras;
            s.threads = extras ? 2 : 1;
            const RdwResult r = regular_dextrous_workspace(m, s);
            REQUIRE(r.grid.size() == map.grid.size());
            CHECK(r.good == map.good_mask(table, ModeChoice::vam()));
            CHECK(r.vam.radius == regular_dextrous_workspace(map, table, ModeChoice::vam()).radius);
            if (extras) {
                CHECK(r.sweepable == map.sweepable);
                for (int n = 1; n <= 8; ++n) {
                    const ModeChoice mode = ModeChoice::single(ActuatingMode::from_number(n));
                    CHECK(r.modes[n - 1].radius == regular_dextrous_workspace(map, table, mode).radius);
                }
            }
        }
    }
}

TEST_CASE("design RDW: the elbow limit shrinks the default geometry's disc", "[design]") {
    const DesignProblem p;
    Geometry free = p.base;
    free.joint_limits = JointLimits{};
    const double limited = radius_at(p, DesignProblem::paper_point(), 81);
    const double unlimited = regular_dextrous_workspace(Mechanism(free), coarse(Criterion::Both, 81)).vam.radius;
    CHECK(limited > 0.5);
    CHECK(limited < unlimited - 0.3);
}

TEST_CASE("design search: no design of an exhaustive grid is better by more than a grid step", "[design]") {
    DesignProblem p;
    p.sweep = OrientationSweep{5.0, 25.0, 2.0};
    constexpr int kGrid = 61;
    SearchSettings s;
    s.seed = 7;
    s.budget = 60;
    s.global_grid = kGrid;
    s.local_grid = kGrid;
    s.maps = false;
    const SearchResult r = search(p, s);
    REQUIRE(!r.evaluations.empty());
    CHECK(static_cast<int>(r.evaluations.size()) <= s.budget);
    const double found = radius_at(p, r.best.point, kGrid);
    // Every design of a 9 x 9 grid over l1 in [1, 5], r_p in [1, 5], on the same
    // position grid.
    double exhaustive = 0.0;
    DesignPoint best_of_grid{};
    for (int i = 0; i < 9; ++i) {
        for (int j = 0; j < 9; ++j) {
            const DesignPoint x{1.0 + 0.5 * i, 6.0, 1.0 + 0.5 * j};
            const double radius = radius_at(p, x, kGrid);
            if (radius > exhaustive) exhaustive = radius, best_of_grid = x;
        }
    }
    const double step = regular_dextrous_workspace(Mechanism(p.geometry_at(r.best.point)), coarse(p.criterion, kGrid)).grid.step;
    INFO("search " << found << " at l1 = " << r.best.point[0] << ", r_p = " << r.best.point[2] << "; grid " << exhaustive
                   << " at l1 = " << best_of_grid[0] << ", r_p = " << best_of_grid[2] << "; step " << step);
    CHECK(exhaustive <= found + step);
    CHECK(found > 1.5);
    // The final radius: on a grid of step <= 0.01, and at least the default geometry's.
    CHECK(r.grid_step <= 0.01);
    CHECK(r.best.rdw.vam.radius >= r.paper.rdw.vam.radius);
    CHECK(r.best.rdw.vam.radius <= r.best.rdw.modes[0].radius + 1.0);  // Table 3 row filled
    for (const Disc& d : r.best.rdw.modes) CHECK(d.radius <= r.best.rdw.vam.radius + 1e-12);
}

TEST_CASE("design search: the same seed gives the same answer, whatever the threads", "[design]") {
    DesignProblem p;
    p.sweep = OrientationSweep{5.0, 25.0, 4.0};
    SearchSettings s;
    s.seed = 3;
    s.budget = 24;
    s.global_grid = 31;
    s.local_grid = 41;
    s.final_evaluations = false;
    const SearchResult a = search(p, s);
    s.threads = 1;
    const SearchResult b = search(p, s);
    REQUIRE(a.evaluations.size() == b.evaluations.size());
    for (std::size_t i = 0; i < a.evaluations.size(); ++i) {
        CHECK(a.evaluations[i].point == b.evaluations[i].point);
        CHECK(a.evaluations[i].radius == b.evaluations[i].radius);
    }
    CHECK(a.best.point == b.best.point);
    s.seed = 4;
    const SearchResult c = search(p, s);
    bool differs = false;
    for (std::size_t i = 0; i < std::min(a.evaluations.size(), c.evaluations.size()); ++i) {
        differs = differs || a.evaluations[i].point != c.evaluations[i].point;
    }
    CHECK(differs);  // the seed does reach the global optimiser
}

TEST_CASE("design search: each stage says why it ended and the best so far never goes down", "[design]") {
    DesignProblem p;
    p.sweep = OrientationSweep{5.0, 25.0, 10.0};
    SearchSettings s;
    s.seed = 2;
    s.budget = 30;
    s.global_grid = 21;
    s.local_grid = 21;
    s.final_evaluations = false;
    std::vector<StageReport> seen;
    std::vector<double> progress;
    s.stage_end = [&](const StageReport& stage) { seen.push_back(stage); };
    s.progress = [&](int n, const Evaluation& e) {
        CHECK(n == static_cast<int>(progress.size()) + 1);
        progress.push_back(e.best_overall);
    };
    const SearchResult r = search(p, s);
    REQUIRE(r.stages.size() == 4);
    REQUIRE(seen.size() == r.stages.size());
    double best = 0.0;
    for (std::size_t i = 0; i < r.evaluations.size(); ++i) {
        best = std::max(best, r.evaluations[i].radius);
        CHECK(r.evaluations[i].best_overall == best);
        CHECK(progress[i] == best);
    }
    int sum = 0, left = s.budget;
    for (std::size_t k = 0; k < r.stages.size(); ++k) {
        const StageReport& st = r.stages[k];
        INFO(st.name << ": " << to_string(st.stop));
        CHECK(st.name == seen[k].name);
        CHECK(st.evaluations <= st.allotted);
        CHECK(st.allotted <= left);
        if (st.stop == StageStop::Budget) CHECK(st.evaluations == st.allotted);
        if (st.stop == StageStop::Skipped) CHECK(st.evaluations == 0);
        // The stage's best is the largest radius it logged.
        double stage_best = 0.0;
        for (int i = sum; i < sum + st.evaluations; ++i) {
            CHECK(r.evaluations[i].stage == st.name);
            CHECK(r.evaluations[i].grid == st.grid);
            stage_best = std::max(stage_best, r.evaluations[i].radius);
        }
        CHECK(st.best_radius == stage_best);
        sum += st.evaluations;
        left -= st.evaluations;
    }
    CHECK(sum == static_cast<int>(r.evaluations.size()));
    CHECK(r.search_radius == r.stages.back().best_radius);
    CHECK(r.early_stop().empty() == (sum == s.budget));
}

TEST_CASE("design problem: a final step too fine for the largest design is refused before a search", "[design]") {
    // The default bounds: l1 + l2 = 6 and a platform radius up to 5, so every leg reaches
    // at most 11 from its base point; the box is the intersection of those squares.
    const DesignProblem defaults;
    const auto& a = defaults.base.base_points;
    double extent = 0.0;
    for (int axis = 0; axis < 2; ++axis) {
        double lo = -1e300, hi = 1e300;
        for (const Vec2& ai : a) {
            lo = std::max(lo, ai[axis] - 11.0);
            hi = std::min(hi, ai[axis] + 11.0);
        }
        extent = std::max(extent, hi - lo);
    }
    const auto with_step = [](double step) {
        char text[64];
        std::snprintf(text, sizeof text, "{\"final_step\": %.17g}", step);
        return DesignProblem::from_json(text);
    };
    CHECK_NOTHROW(with_step(extent / 3999.5));  // 4001 nodes a side
    try {
        with_step(extent / 4000.5);  // 4002
        FAIL("accepted a step needing 4002 nodes");
    } catch (const Error& e) {
        CHECK_THAT(e.field(), Catch::EndsWith("final_step"));
        CHECK_THAT(e.what(), Catch::Contains("largest design in the bounds (leg_length_sum 6, platform_radius 5)"));
    }
}

TEST_CASE("design problem: the file format and bad input", "[design]") {
    const DesignProblem p = DesignProblem::from_json(
        R"({"variables": {"proximal_length": [2, 4], "platform_radius": 2.5}, "criterion": "psi",
            "phi_range": [0, 10], "phi_step": 2, "thresholds": {"max_psi_deg": 70},
            "joint_limits": {"elbow": [-150, 150]}})");
    CHECK(p.free_variables() == std::vector<int>{kProximalLength});
    CHECK(p.criterion == Criterion::Psi);
    CHECK(p.sweep.hi_deg == 10.0);
    CHECK(p.thresholds.max_psi_deg == 70.0);
    REQUIRE(p.base.joint_limits.elbow[2]);
    CHECK(p.base.joint_limits.elbow[2]->hi_deg == 150.0);
    const Geometry g = p.geometry_at({3.0, 6.0, 2.5});
    CHECK(circumradius(g.platform_points) == Approx(2.5));
    CHECK(g.distal_lengths[1] == Approx(3.0));
    // The default keeps the elbow limit of docs/conventions.md section 10.
    REQUIRE(DesignProblem{}.base.joint_limits.elbow[0]);
    CHECK(DesignProblem{}.base.joint_limits.elbow[0]->lo_deg == -160.0);

    const auto rejects = [](const std::string& text, const std::string& field) {
        try {
            DesignProblem::from_json(text);
        } catch (const Error& e) {
            CHECK(e.kind() == Error::Kind::InvalidInput);
            CHECK(e.field().find(field) != std::string::npos);
            return;
        }
        FAIL("accepted " << text);
    };
    rejects("[1]", "design");
    rejects("{\"variables\": {\"length\": 3}}", "length");
    rejects("{\"variables\": {\"proximal_length\": [4, 2]}}", "proximal_length");
    rejects("{\"variables\": {\"proximal_length\": [1, 6.5]}}", "proximal_length");
    rejects("{\"variables\": {\"platform_radius\": [-1, 2]}}", "platform_radius");
    rejects("{\"criterion\": \"fast\"}", "criterion");
    rejects("{\"final_step\": 0.05}", "final_step");
    rejects("{\"phi_range\": [25, 5]}", "phi");
    rejects("{\"joint_limits\": {\"elbow\": [10, 5]}}", "elbow");
    rejects("{\"geometry\": {\"drive\": \"belt\"}}", "drive");
    rejects("{\"colour\": 1}", "colour");
    SearchSettings s;
    s.budget = 0;
    CHECK_THROWS_AS(search(DesignProblem{}, s), Error);
}

}  // namespace test_design
