// PreparedRoadmap: every plan from it passes the exact re-check, save -> load gives the
// same plans, queries run from several threads at once, and every damaged file is
// refused with a message naming the cause.

#include <catch2/catch.hpp>

#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "committed_queries.hpp"
#include "committed_scenes.hpp"
#include "switch_query.hpp"
#include "vam/io/files.hpp"
#include "vam/base/error.hpp"
#include "vam/collision/scene.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace test_prepared_roadmap {

using namespace vam;
using namespace vam::planner;
using Catch::Matchers::Contains;

namespace {

/// One roadmap for the whole file: building is the slow part. The cases that use it are
/// tagged [shared_fixture], so that ctest runs them in one process (tests/CMakeLists.txt).
const PreparedRoadmap& roadmap() {
    static const PreparedRoadmap r = [] {
        RoadmapBuildOptions o;
        o.samples = 6000;
        o.seed = 3;
        return PreparedRoadmap::build(PlanningSettings{}, o);
    }();
    return r;
}

std::vector<PlanQuery> queries(int count) {
    std::vector<PlanQuery> out;
    const PlanningSettings settings;
    for (int i = 0; i < count; ++i) {
        const auto [s, g] = test::find_switch_query(settings, 100 + static_cast<unsigned>(i), 2.0);
        PlanQuery q;
        q.start = s;
        q.goal = g;
        out.push_back(q);
    }
    PlanQuery demo;
    demo.start = demonstration_request().start;
    demo.goal = demonstration_request().goal;
    out.push_back(demo);
    return out;
}

std::string refusal(const std::string& bytes) {
    try {
        PreparedRoadmap::from_bytes(bytes, "roadmap.bin");
    } catch (const Error& e) {
        CHECK(e.kind() == Error::Kind::InvalidInput);
        return e.what();
    }
    FAIL("a damaged roadmap was accepted");
    return {};
}

}  // namespace

TEST_CASE("a roadmap holds switch and motion edges over the workspace", "[prepared][shared_fixture]") {
    const RoadmapStats& s = roadmap().stats();
    CHECK(s.samples == 6000);
    CHECK(s.poses > 500);
    CHECK(s.nodes > s.poses);
    CHECK(s.motion_edges > s.poses);
    CHECK(s.switch_edges > 0);
    CHECK_FALSE(s.memory_limited);
}

TEST_CASE("every plan from a prepared roadmap passes the exact re-check", "[prepared][shared_fixture]") {
    const PlanningSettings settings;
    const ModeEvaluator exact = settings.exact_evaluator();
    int solved = 0;
    for (const PlanQuery& q : queries(12)) {
        const PlanResult r = roadmap().plan(q);
        CHECK(r.planner == "roadmap");
        if (r.status != PlanStatus::Solved) continue;
        ++solved;
        const PathCheck check = verify_path(exact, r.path, 0.0, q.start, q.goal);
        INFO(check.reason);
        CHECK(check.ok);
        CHECK(r.switches >= 1);  // the queries need a switch
        CHECK(r.cost == Approx(r.length + r.switches * PlanningSettings{}.switch_cost));
    }
    CHECK(solved >= 11);
}

TEST_CASE("a roadmap compares the index length in use: the default and rho are one length", "[prepared][shared_fixture]") {
    PlanningSettings s;  // the roadmap's: normalizing_length 0, rho for J
    CHECK(roadmap().difference(s).empty());
    s.index.normalizing_length = s.mechanism.characteristic_length();
    CHECK(roadmap().difference(s).empty());  // used to be "built for 0, not 2.88..."
    s.index.normalizing_length = 3.0;
    CHECK_THAT(roadmap().difference(s), Contains("index length: the roadmap was built for 2.88675"));
    s.index = IndexOptions{};
    s.index.index = ConditionIndex::A;  // another index is named as such, not by its length
    CHECK_THAT(roadmap().difference(s), Contains("index: the roadmap was built for J, not A"));
}

TEST_CASE("a roadmap plan keeps fixed start and goal modes", "[prepared][shared_fixture]") {
    PlanQuery q;
    q.start = demonstration_request().start;
    q.goal = demonstration_request().goal;
    q.start_mode = ActuatingMode::from_number(7);
    q.goal_mode = ActuatingMode::from_number(3);
    const PlanResult r = roadmap().plan(q);
    REQUIRE(r.status == PlanStatus::Solved);
    CHECK(r.path.waypoints.front().mode.number() == 7);
    CHECK(r.path.waypoints.back().mode.number() == 3);
}

TEST_CASE("a bad start is refused as plan() refuses it", "[prepared][shared_fixture]") {
    PlanQuery q;
    q.start = Pose{100.0, 0.0, 0.0};
    q.goal = demonstration_request().goal;
    CHECK_THROWS_AS(roadmap().plan(q), Error);
    q.start = demonstration_request().start;
    CHECK_THROWS_WITH(roadmap().plan(q, -1.0), Contains("switch_cost"));
}

TEST_CASE("to_bytes written -> load gives the same roadmap and the same plans", "[prepared][file][shared_fixture]") {
    const std::string path = "test_prepared_roadmap.bin";
    vam::io::write_file_atomically(path, roadmap().to_bytes());
    const PreparedRoadmap loaded = PreparedRoadmap::load(path);
    std::remove(path.c_str());
    CHECK(loaded.to_bytes() == roadmap().to_bytes());
    CHECK(loaded.difference(PlanningSettings{}).empty());
    for (const PlanQuery& q : queries(4)) {
        const PlanResult a = roadmap().plan(q), b = loaded.plan(q);
        REQUIRE(a.path.waypoints.size() == b.path.waypoints.size());
        CHECK(a.cost == b.cost);
        for (std::size_t i = 0; i < a.path.waypoints.size(); ++i) {
            CHECK(a.path.waypoints[i].pose.x == b.path.waypoints[i].pose.x);
            CHECK(a.path.waypoints[i].mode == b.path.waypoints[i].mode);
        }
    }
}

TEST_CASE("queries on one roadmap run from several threads at once", "[prepared][threads][shared_fixture]") {
    const std::vector<PlanQuery> qs = queries(4);
    std::vector<double> alone;
    for (const PlanQuery& q : qs) alone.push_back(roadmap().plan(q).cost);
    std::vector<std::vector<double>> costs(4);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
        threads.emplace_back([&, t] {
            for (const PlanQuery& q : qs) costs[t].push_back(roadmap().plan(q).cost);
        });
    }
    for (std::thread& t : threads) t.join();
    for (const auto& c : costs) CHECK(c == alone);
}

TEST_CASE("damaged roadmap files are refused, naming the cause", "[prepared][file][shared_fixture]") {
    const std::string good = roadmap().to_bytes();
    SECTION("truncated") {
        CHECK_THAT(refusal(good.substr(0, good.size() - 100)), Contains("roadmap.bin: truncated"));
        CHECK_THAT(refusal(good.substr(0, 40)), Contains("truncated"));
        CHECK_THAT(refusal(""), Contains("truncated"));
    }
    SECTION("a flipped byte") {
        std::string bad = good;
        bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 0x10);
        CHECK_THAT(refusal(bad), Contains("checksum mismatch"));
    }
    SECTION("another version") {
        std::string bad = good;
        bad[8] = 1;  // the FNV-1a format
        CHECK_THAT(refusal(bad), Contains("format version 1, this program reads 2"));
    }
    SECTION("not a roadmap") { CHECK_THAT(refusal(std::string(200, 'x')), Contains("not a roadmap file")); }
    SECTION("a count larger than the file") {
        std::string bad = good;
        bad[12 + 16 + 7] = static_cast<char>(0x7F);  // the pose count's top byte
        CHECK_THAT(refusal(bad), Contains("truncated: the header announces"));
    }
    SECTION("trailing bytes") { CHECK_THAT(refusal(good + "zz"), Contains("after the checksum")); }
}

TEST_CASE("other settings than the roadmap's are named", "[prepared][shared_fixture]") {
    PlanningSettings s;
    s.thresholds.min_inv_kappa = 0.2;
    CHECK_THAT(roadmap().difference(s), Contains("min_inv_kappa: the roadmap was built for 0.15"));
    Geometry g;
    g.proximal_lengths[0] = 3.2;
    PlanningSettings other;
    other.mechanism = Mechanism(g);
    CHECK_THAT(roadmap().difference(other), Contains("geometry") && Contains("proximal_lengths"));
}

TEST_CASE("every committed query is solved from a roadmap, and every path re-checks", "[prepared][committed][sweep]") {
    RoadmapBuildOptions o;
    o.samples = 20000;
    const PreparedRoadmap rm = PreparedRoadmap::build(PlanningSettings{}, o);
    const ModeEvaluator exact = PlanningSettings{}.exact_evaluator();
    for (const test::CommittedQuery& c : test::committed_queries()) {
        PlanQuery q;
        q.start = c.start;
        q.goal = c.goal;
        const PlanResult r = rm.plan(q);
        INFO(c.id << ": " << r.reason);
        REQUIRE(r.status == PlanStatus::Solved);
        const PathCheck check = verify_path(exact, r.path, 0.0, q.start, q.goal);
        INFO(check.reason);
        CHECK(check.ok);
    }
}

TEST_CASE("a roadmap built for a scene plans feasible paths and names another scene", "[prepared][scene][shared_fixture]") {
    PlanningSettings s;
    s.scene = std::make_shared<const Scene>(Scene::load(std::string(VAM_SOURCE_DIR) + "/examples/scenes/pegs.json"));
    RoadmapBuildOptions o;
    o.samples = 8000;
    const PreparedRoadmap rm = PreparedRoadmap::build(s, o);
    PlanQuery q;
    q.start = demonstration_request().start;
    q.goal = demonstration_request().goal;
    const PlanResult r = rm.plan(q);
    REQUIRE(r.status == PlanStatus::Solved);
    CHECK(verify_path(s.exact_evaluator(), r.path, 0.0, q.start, q.goal).ok);
    CHECK(rm.difference(s).empty());
    CHECK(PreparedRoadmap::from_bytes(rm.to_bytes()).difference(s).empty());
    CHECK_THAT(rm.difference(PlanningSettings{}), Contains("scene: the roadmap was built for a scene"));
    PlanningSettings other = s;
    other.scene =
        std::make_shared<const Scene>(Scene::load(std::string(VAM_SOURCE_DIR) + "/examples/scenes/wall_gap.json"));
    CHECK_THAT(rm.difference(other), Contains("built for another scene"));
    CHECK_THAT(roadmap().difference(s), Contains("built without a scene"));
}

TEST_CASE("a sample count and a seed give the same file, and a time budget reports progress", "[prepared]") {
    RoadmapBuildOptions o;
    o.samples = 1500;
    o.seed = 9;
    const std::string a = PreparedRoadmap::build(PlanningSettings{}, o).to_bytes();
    CHECK(PreparedRoadmap::build(PlanningSettings{}, o).to_bytes() == a);
    o.seed = 10;
    CHECK(PreparedRoadmap::build(PlanningSettings{}, o).to_bytes() != a);

    RoadmapBuildOptions timed;
    timed.time_limit_s = 0.3;
    timed.progress_interval_s = 0.1;
    int reports = 0;
    timed.progress = [&reports](const RoadmapStats&) { ++reports; };
    const PreparedRoadmap r = PreparedRoadmap::build(PlanningSettings{}, timed);
    CHECK(r.stats().build_time_s >= 0.3);
    CHECK(reports >= 2);
    CHECK(r.stats().poses > 0);
    RoadmapBuildOptions bad;
    bad.neighbours = 0;
    CHECK_THROWS_WITH(PreparedRoadmap::build(PlanningSettings{}, bad), Contains("neighbours"));
    bad = {};
    bad.max_memory_mb = 1.0;
    CHECK_THROWS_WITH(PreparedRoadmap::build(PlanningSettings{}, bad), Contains("max_memory_mb"));
}

using test::committed_scene;

TEST_CASE("a roadmap repaired for another scene plans only paths valid in it", "[prepared][repair][sweep]") {
    PlanningSettings pegs;
    pegs.scene = committed_scene("pegs.json");
    RoadmapBuildOptions o;
    o.samples = 8000;
    const PreparedRoadmap built = PreparedRoadmap::build(pegs, o);
    PlanningSettings wall;
    wall.scene = committed_scene("wall_gap.json");
    RoadmapRepair report;
    const PreparedRoadmap repaired = built.repaired(wall, &report);
    CHECK(report.obstacles_added == wall.scene->obstacles.size());
    CHECK(report.obstacles_removed == pegs.scene->obstacles.size());
    CHECK_FALSE(report.full);
    CHECK(report.poses_checked > 0);
    CHECK(report.poses_checked == built.stats().poses);  // each tested against the added obstacles
    CHECK(report.edges_checked < built.stats().motion_edges);
    CHECK(repaired.difference(wall).empty());
    CHECK(repaired.stats().repairs == 1);
    CHECK(repaired.stats().poses == built.stats().poses - report.poses_dropped);
    CHECK(repaired.stats().motion_edges == built.stats().motion_edges - report.motion_edges_dropped);

    // Independent of the repair: every path it plans passes the exact re-check in the new
    // scene, raw (its own motions, unsimplified) and simplified, as a rebuilt roadmap's do.
    const ModeEvaluator exact = wall.exact_evaluator();
    const PreparedRoadmap rebuilt = PreparedRoadmap::build(wall, o);
    const ModeEvaluator planning = wall.planning_evaluator();
    int solved = 0, rebuilt_solved = 0, tried = 0;
    for (unsigned k = 0; k < 40 && tried < 10; ++k) {
        const auto [s, g] = test::find_switch_query(wall, 300 + k, 2.0);
        if (planning.valid_modes(s).empty() || planning.valid_modes(g).empty()) continue;  // ends in the wall
        ++tried;
        for (const bool simplify : {false, true}) {
            PlanQuery q;
            q.start = s;
            q.goal = g;
            q.simplify = simplify;
            const PlanResult r = repaired.plan(q);
            if (r.status == PlanStatus::Solved) {
                const PathCheck check = verify_path(exact, r.path, 0.0, q.start, q.goal);
                INFO(check.reason);
                CHECK(check.ok);
                solved += simplify ? 1 : 0;
            }
            if (simplify && rebuilt.plan(q).status == PlanStatus::Solved) ++rebuilt_solved;
        }
    }
    CHECK(solved >= rebuilt_solved - 2);
    CHECK(solved >= tried / 2);

    // Saved and loaded, it keeps the new scene and the repair count.
    const PreparedRoadmap loaded = PreparedRoadmap::from_bytes(repaired.to_bytes());
    CHECK(loaded.difference(wall).empty());
    CHECK(loaded.stats().repairs == 1);
    CHECK(loaded.to_bytes() == repaired.to_bytes());
}

TEST_CASE("an obstacle added on a roadmap's path makes the repaired roadmap detour", "[prepared][repair]") {
    PlanQuery q;
    q.start = demonstration_request().start;
    q.goal = demonstration_request().goal;
    // The roadmap's own paths: the disc goes on its best path, whatever the simplifier
    // makes of it.
    q.simplify = false;
    PlanningSettings before;
    before.scene = committed_scene("pegs.json");
    RoadmapBuildOptions o;
    o.samples = 8000;
    const PreparedRoadmap built = PreparedRoadmap::build(before, o);
    const PlanResult old_plan = built.plan(q);
    REQUIRE(old_plan.status == PlanStatus::Solved);
    // A small disc on the platform's way, half way along the path (on the platform's
    // layer: the links pass over it).
    const double rho = before.mechanism.characteristic_length();
    const std::vector<Waypoint>& w = old_plan.path.waypoints;
    const double half = 0.5 * old_plan.length;
    double along = 0.0;
    Pose mid = w.front().pose;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        const double l = pose_distance(w[i].pose, w[i + 1].pose, rho);
        if (along + l >= half && l > 0.0) {
            mid = interpolate(w[i].pose, w[i + 1].pose, (half - along) / l);
            break;
        }
        along += l;
    }
    PlanningSettings after = before;
    after.scene = test::with_disc(*before.scene, mid.x, mid.y, 0.05, std::vector<int>{before.scene->layers.platform});
    const ModeEvaluator exact = after.exact_evaluator();
    REQUIRE_FALSE(verify_path(exact, old_plan.path, 0.0, q.start, q.goal).ok);  // the old path hits it
    REQUIRE_FALSE(exact.valid_modes(q.start).empty());
    REQUIRE_FALSE(exact.valid_modes(q.goal).empty());

    RoadmapRepair report;
    const PreparedRoadmap repaired = built.repaired(after, &report);
    CHECK(report.obstacles_added == 1);
    CHECK(report.obstacles_removed == 0);
    CHECK(report.motion_edges_dropped > 0);
    const PlanResult detour = repaired.plan(q);
    REQUIRE(PreparedRoadmap::build(after, o).plan(q).status == PlanStatus::Solved);  // a detour exists
    REQUIRE(detour.status == PlanStatus::Solved);
    const PathCheck check = verify_path(exact, detour.path, 0.0, q.start, q.goal);
    INFO(check.reason);
    CHECK(check.ok);
    CHECK(detour.cost > old_plan.cost);  // the old path was the roadmap's best; it is gone

    PlanningSettings other = after;
    other.thresholds.min_inv_kappa = 0.2;
    CHECK_THROWS_WITH(built.repaired(other), Contains("min_inv_kappa"));
}

}  // namespace test_prepared_roadmap
