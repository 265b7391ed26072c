// Every field of a plan request (PlanQuery, PlanRequest, PlanningSettings) and of the
// timing options (TrajectoryOptions) is read: each is set, over one baseline, to a value
// other than the baseline's, and what reads it (plan(), PreparedRoadmap::plan(),
// time_parameterize(), the planning evaluator) must give another result. A field nobody
// reads fails here. Budgets are iteration counts, so every run but the time budget's own
// is deterministic. Also: a prepared roadmap refuses, naming the field, a request it would
// answer for other settings, and ModeSet::of builds a set from mode numbers.
//
// Adding a field to one of these structs: add a line to its table below (the value to set
// it to, and where that matters the situation in which it is read) and the member to its
// mirror (the static_asserts fail until then).

#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "committed_scenes.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/collision/scene.hpp"
#include "vam/path/settings.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_request_fields {

using namespace vam;
using namespace vam::planner;

namespace {

// ---------------------------------------------------------------------------------------
// Mirrors: the members this file knows, with the same types in the same order. A struct
// that gains a member no longer has its mirror's size, and the static_assert below tells
// the next person to add the member here and a line to the table that changes it. (The
// same types in the same order lay out alike on every ABI, so this holds on any build; a
// new member small enough to fit in padding the struct already has, e.g. a bool after
// PlanQuery::simplify or an int after TrajectoryOptions::grid_per_motion, is not caught.)

struct PlanQueryFields {
    Pose start, goal;
    std::optional<ActuatingMode> start_mode, goal_mode;
    std::vector<Pose> along;
    std::uint32_t seed;
    bool simplify;
};
struct PlanRequestFields : PlanQueryFields {
    PlannerKind planner;
    Objective objective;
    std::map<std::string, std::string> planner_params;
    double time_limit_s;
    std::size_t iterations;
    double max_wall_time_s;
    std::shared_ptr<const std::atomic<bool>> cancel;
    double max_memory_mb;
    PlanningSettings settings;
    std::optional<TrajectoryOptions> timing;
};
struct PlanningSettingsFields {
    Mechanism mechanism;
    IndexOptions index;
    Thresholds thresholds;
    double inv_kappa_margin, psi_margin_deg, torque_margin, switch_cost, check_step;
    std::shared_ptr<const Scene> scene;
    ModeSet modes;
    std::optional<Eigen::Vector3d> payload_wrench;
    std::optional<Eigen::Vector3d> process_wrench;
    std::optional<double> max_deflection;
    double deflection_margin;
};
struct TrajectoryOptionsFields {
    double max_velocity_deg_s, max_acceleration_deg_s2, max_jerk_deg_s3;
    std::optional<std::array<double, 3>> max_joint_velocity_deg_s, max_joint_acceleration_deg_s2, max_joint_jerk_deg_s3;
    double switch_duration_s, dt;
    std::optional<double> blend;
    double limit_fraction;
    int grid_per_motion;
    double grid_step;
    bool plot_samples;
};
static_assert(sizeof(PlanQuery) == sizeof(PlanQueryFields),
              "PlanQuery has a member this test does not know: add it to PlanQueryFields and a line to "
              "plan_rows() (and roadmap_rows() if a roadmap query reads it)");
static_assert(sizeof(PlanRequest) == sizeof(PlanRequestFields),
              "PlanRequest has a member this test does not know: add it to PlanRequestFields and a line to "
              "plan_rows()");
static_assert(sizeof(PlanningSettings) == sizeof(PlanningSettingsFields),
              "PlanningSettings has a member this test does not know: add it to PlanningSettingsFields and a line "
              "to plan_rows() or evaluator_rows()");
static_assert(sizeof(TrajectoryOptions) == sizeof(TrajectoryOptionsFields),
              "TrajectoryOptions has a member this test does not know: add it to TrajectoryOptionsFields and a "
              "line to timing_rows()");

// ---------------------------------------------------------------------------------------
// What a result is made of, and which parts of two results differ.

std::string pose_text(const Pose& p) {
    std::ostringstream s;
    s.precision(17);
    s << "(" << p.x << ", " << p.y << ", " << p.phi << ")";
    return s.str();
}

std::string path_text(const ModePath& path) {
    std::string out;
    for (const Waypoint& w : path.waypoints) out += pose_text(w.pose) + " m" + std::to_string(w.mode.number()) + " ";
    return out;
}

/// The parts of two plans that differ, by name. What the result only echoes from the
/// request (seed, switch_cost, max_memory_mb) and the wall-clock times are left out:
/// a field must change what the planner did.
std::vector<std::string> plan_differences(const PlanResult& a, const PlanResult& b) {
    std::vector<std::string> out;
    const auto add = [&](bool differ, const char* what) {
        if (differ) out.push_back(what);
    };
    add(a.status != b.status, "status");
    add(a.planner != b.planner, "planner");
    add(path_text(a.path) != path_text(b.path), "waypoints");
    add(a.cost != b.cost, "cost");
    add(a.length != b.length, "length");
    add(a.switches != b.switches, "switches");
    add(a.min_inv_kappa != b.min_inv_kappa, "min_inv_kappa");
    add(a.max_psi_deg != b.max_psi_deg, "max_psi_deg");
    add(a.simplified != b.simplified, "simplified");
    add(planner_memory_mb(a) != planner_memory_mb(b), "planner_memory_mb");
    add(pruned_poses(a) != pruned_poses(b), "pruned_poses");
    add(a.reason != b.reason, "reason");
    return out;
}

std::string summary(const PlanResult& r) {
    std::ostringstream s;
    s << r.planner << " " << to_string(r.status) << " cost " << r.cost << " switches " << r.switches << " memory "
      << planner_memory_mb(r) << " MB pruned " << pruned_poses(r) << " time " << r.planning_time_s << " s "
      << r.reason << "\n  " << path_text(r.path);
    return s.str();
}

std::string joined(const std::vector<std::string>& parts) {
    std::string out;
    for (const std::string& p : parts) out += (out.empty() ? "" : " ") + p;
    return out.empty() ? "nothing" : out;
}

// ---------------------------------------------------------------------------------------
// The baseline: the demonstration query (no mode valid at both ends, so every path
// switches), a small iteration budget.

constexpr std::size_t kIterations = 200;

PlanRequest baseline_request() {
    PlanRequest r = demonstration_request();
    r.iterations = kIterations;
    return r;
}

const PlanResult& baseline_plan() {
    static const PlanResult r = plan(baseline_request());
    return r;
}

/// A pose a fraction t along motion k of `path` (valid in that motion's mode).
Pose along_motion(const ModePath& path, std::size_t k, double t) {
    return interpolate(path.waypoints[k].pose, path.waypoints[k + 1].pose, t);
}

/// The other of the two modes valid at a demonstration end (start {4, 7}, goal {3, 6}).
ActuatingMode other_mode(ActuatingMode used, int a, int b) {
    return ActuatingMode::from_number(used.number() == a ? b : a);
}

/// pegs.json's bodies and layers (links, distal links and platform on layers of their
/// own) with one disc at `centre` on every layer instead of its pegs.
std::shared_ptr<const Scene> disc_scene(const Pose& centre, double radius) {
    Scene s = *test::committed_scene("pegs.json");
    s.obstacles.clear();
    return test::with_disc(s, centre.x, centre.y, radius, std::nullopt);
}

/// A scene of one disc on `path`'s interior (the platform's point P crosses it) that
/// leaves the request's start and goal collision-free.
std::shared_ptr<const Scene> disc_on_path(const PlanRequest& request, const ModePath& path) {
    for (std::size_t k = 0; k + 1 < path.waypoints.size(); ++k) {
        if (path.waypoints[k].mode != path.waypoints[k + 1].mode) continue;
        for (int tenths = 1; tenths <= 9; ++tenths) {
            PlanningSettings s = request.settings;
            s.scene = disc_scene(along_motion(path, k, tenths / 10.0), 0.05);
            const ModeEvaluator exact = s.exact_evaluator();
            if (!exact.valid_modes(request.start).empty() && !exact.valid_modes(request.goal).empty()) return s.scene;
        }
    }
    FAIL("no disc on the path leaves both ends free");
    return nullptr;
}

struct PlanRow {
    const char* field;
    /// Sets the field to a value other than the baseline's; `base` is the baseline's result.
    std::function<void(PlanRequest&, const PlanResult& base)> change;
    /// The situation in which the field is read, applied to both runs; none: the baseline.
    std::function<void(PlanRequest&)> situation = nullptr;
    /// What must differ; none: some part of plan_differences().
    std::function<bool(const PlanResult& base, const PlanResult& changed)> differs = nullptr;
};

std::vector<PlanRow> plan_rows() {
    return {
        // PlanQuery
        {"start", [](PlanRequest& r, const PlanResult& b) { r.start = along_motion(b.path, 0, 0.3); }},
        {"goal",
         [](PlanRequest& r, const PlanResult& b) { r.goal = along_motion(b.path, b.path.waypoints.size() - 2, 0.7); }},
        {"start_mode",
         [](PlanRequest& r, const PlanResult& b) { r.start_mode = other_mode(b.path.waypoints.front().mode, 4, 7); }},
        {"goal_mode",
         [](PlanRequest& r, const PlanResult& b) { r.goal_mode = other_mode(b.path.waypoints.back().mode, 3, 6); }},
        {"along",
         [](PlanRequest& r, const PlanResult& b) {
             std::vector<Pose> poses;
             for (const Waypoint& w : b.path.waypoints)
                 if (poses.empty() || pose_text(poses.back()) != pose_text(w.pose)) poses.push_back(w.pose);
             r.set_along(poses);
         }},
        {"seed", [](PlanRequest& r, const PlanResult&) { r.seed = 2; }},
        {"simplify", [](PlanRequest& r, const PlanResult&) { r.simplify = false; }},
        // PlanRequest
        {"planner", [](PlanRequest& r, const PlanResult&) { r.planner = PlannerKind::RRTConnect; }},
        {"objective", [](PlanRequest& r, const PlanResult&) { r.objective = Objective::Clearance; }},
        {"planner_params", [](PlanRequest& r, const PlanResult&) { r.planner_params["max_edge_length"] = "0.5"; }},
        // The time budget is read only without an iteration budget; the result's
        // planning_time_s is the wall clock's, the one observable that depends on it.
        {"time_limit_s", [](PlanRequest& r, const PlanResult&) { r.time_limit_s = 0.1; },
         [](PlanRequest& r) { r.iterations = 0; },
         [](const PlanResult& b, const PlanResult& c) {
             const double budget = PlanRequest{}.time_limit_s;
             return b.planning_time_s >= 0.9 * budget && c.planning_time_s < 0.5 * b.planning_time_s;
         }},
        {"iterations", [](PlanRequest& r, const PlanResult&) { r.iterations = 3 * kIterations; }},
        // The duration objective times its candidates with the timing options: slower
        // joints make every candidate, and so the cost (its duration), longer.
        {"timing", [](PlanRequest& r, const PlanResult&) { r.timing->max_velocity_deg_s = 20.0; },
         [](PlanRequest& r) {
             r.objective = Objective::Duration;
             r.timing = TrajectoryOptions{};
         },
         [](const PlanResult& b, const PlanResult& c) { return c.cost > b.cost; }},
        // The wall-clock cap holds beside an iteration budget: a budget that takes longer
        // than the cap stops at the cap.
        {"max_wall_time_s", [](PlanRequest& r, const PlanResult&) { r.max_wall_time_s = 0.01; },
         [](PlanRequest& r) { r.iterations = 20000; },
         [](const PlanResult& b, const PlanResult& c) { return c.planning_time_s < 0.5 * b.planning_time_s; }},
        // A flag already set stops the planning before it finds anything.
        {"cancel", [](PlanRequest& r, const PlanResult&) { r.cancel = std::make_shared<const std::atomic<bool>>(true); }},
        // The memory budget binds only for a roadmap larger than its smallest value.
        {"max_memory_mb", [](PlanRequest& r, const PlanResult&) { r.max_memory_mb = kMinMemoryBudgetMb; },
         [](PlanRequest& r) { r.iterations = 20000; },
         [](const PlanResult& b, const PlanResult& c) { return pruned_poses(b) == 0 && pruned_poses(c) > 0; }},
        // PlanRequest::settings: each of its fields (torque_margin and payload_wrench, read
        // only with a torque limit, are in evaluator_rows()).
        {"settings.mechanism",
         [](PlanRequest& r, const PlanResult&) {
             Geometry g;
             g.proximal_lengths = {{3.1, 3.1, 3.1}};
             r.settings.mechanism = Mechanism(g);
         }},
        {"settings.index.index", [](PlanRequest& r, const PlanResult&) { r.settings.index.index = ConditionIndex::A; }},
        {"settings.index.normalizing_length",
         [](PlanRequest& r, const PlanResult&) {
             r.settings.index.normalizing_length = 1.2 * r.settings.mechanism.characteristic_length();
         }},
        // The thresholds and margins are set so that the baseline's path is no longer valid
        // under them (its worst re-check sample fails), while its ends still are.
        {"settings.thresholds.min_inv_kappa",
         [](PlanRequest& r, const PlanResult& b) { r.settings.thresholds.min_inv_kappa = b.min_inv_kappa; }},
        {"settings.thresholds.max_psi_deg",
         [](PlanRequest& r, const PlanResult& b) { r.settings.thresholds.max_psi_deg = b.max_psi_deg; }},
        {"settings.inv_kappa_margin",
         [](PlanRequest& r, const PlanResult& b) {
             r.settings.inv_kappa_margin = b.min_inv_kappa - r.settings.thresholds.min_inv_kappa + 0.01;
         }},
        {"settings.psi_margin_deg",
         [](PlanRequest& r, const PlanResult& b) {
             r.settings.psi_margin_deg = r.settings.thresholds.max_psi_deg - b.max_psi_deg + 0.5;
         }},
        {"settings.switch_cost", [](PlanRequest& r, const PlanResult&) { r.settings.switch_cost = 0.0; }},
        // Coarser motion checks accept other motions (the re-check still passes them).
        {"settings.check_step", [](PlanRequest& r, const PlanResult&) { r.settings.check_step = 0.5; }},
        {"settings.scene",
         [](PlanRequest& r, const PlanResult& b) { r.settings.scene = disc_on_path(r, b.path); }},
        {"settings.modes",
         [](PlanRequest& r, const PlanResult& b) {
             const int used = b.path.waypoints.front().mode.number();
             std::vector<int> others;
             for (int m = 1; m <= 8; ++m)
                 if (m != used) others.push_back(m);
             r.settings.modes = ModeSet::of(others);
         }},
    };
}

}  // namespace

TEST_CASE("every plan request field changes the plan", "[fields][plan]") {
    set_log_level(LogLevel::Error);
    const PlanResult& base = baseline_plan();
    INFO("baseline: " << summary(base));
    REQUIRE(base.status == PlanStatus::Solved);
    REQUIRE(base.switches >= 1);
    for (const PlanRow& row : plan_rows()) {
        INFO("field " << row.field);
        PlanRequest before = baseline_request();
        if (row.situation) row.situation(before);
        PlanRequest after = before;
        row.change(after, base);
        const PlanResult a = row.situation ? plan(before) : base;
        const PlanResult b = plan(after);
        INFO("default: " << summary(a));
        INFO("changed: " << summary(b));
        const std::vector<std::string> differ = plan_differences(a, b);
        INFO("differs in: " << joined(differ));
        if (row.differs) CHECK(row.differs(a, b));
        else CHECK_FALSE(differ.empty());
    }
}


namespace {

// ---------------------------------------------------------------------------------------
// A prepared roadmap's query reads the query fields and the switch cost (the other
// settings must be the roadmap's; the budgets are the roadmap's own).

const PreparedRoadmap& roadmap() {
    static const PreparedRoadmap r = [] {
        RoadmapBuildOptions o;
        o.samples = 1500;
        o.seed = 5;
        return PreparedRoadmap::build(PlanningSettings{}, o);
    }();
    return r;
}

PlanRequest roadmap_request() {
    PlanRequest r = roadmap().request();
    r.start = demonstration_request().start;
    r.goal = demonstration_request().goal;
    return r;
}

/// The first of a seeded sequence of queries (ends valid for planning) whose roadmap
/// path with a free switch is not the one with the default switch cost.
PlanQuery switch_cost_query() {
    static const PlanQuery found = [] {
        const ModeEvaluator evaluator = roadmap().settings().planning_evaluator();
        const Box2 box = roadmap().settings().mechanism.reachable_box();
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> ux(box.lo.x(), box.hi.x()), uy(box.lo.y(), box.hi.y()), uphi(-0.5, 0.5);
        const auto valid_pose = [&] {
            for (;;) {
                const Pose p{ux(rng), uy(rng), uphi(rng)};
                if (!evaluator.valid_modes(p).empty()) return p;
            }
        };
        for (int attempt = 0; attempt < 50; ++attempt) {
            PlanQuery q;
            q.start = valid_pose();
            q.goal = valid_pose();
            if (path_text(roadmap().plan(q, 0.0).path) != path_text(roadmap().plan(q).path)) return q;
        }
        FAIL("no query's roadmap path depends on the switch cost");
        return PlanQuery{};
    }();
    return found;
}

std::vector<PlanRow> roadmap_rows() {
    return {
        {"start", [](PlanRequest& r, const PlanResult& b) { r.start = along_motion(b.path, 0, 0.3); }},
        {"goal",
         [](PlanRequest& r, const PlanResult& b) { r.goal = along_motion(b.path, b.path.waypoints.size() - 2, 0.7); }},
        {"start_mode",
         [](PlanRequest& r, const PlanResult& b) { r.start_mode = other_mode(b.path.waypoints.front().mode, 4, 7); }},
        {"goal_mode",
         [](PlanRequest& r, const PlanResult& b) { r.goal_mode = other_mode(b.path.waypoints.back().mode, 3, 6); }},
        {"simplify", [](PlanRequest& r, const PlanResult&) { r.simplify = false; }},
        // The search reads the switch cost (not only the reported cost): a free switch
        // takes another path than a dear one, on a query found for it.
        {"settings.switch_cost", [](PlanRequest& r, const PlanResult&) { r.settings.switch_cost = 0.0; },
         [](PlanRequest& r) { static_cast<PlanQuery&>(r) = switch_cost_query(); },
         [](const PlanResult& b, const PlanResult& c) { return path_text(b.path) != path_text(c.path); }},
        // A roadmap query draws nothing at random (its simplifier makes no random
        // shortcuts): the seed is reported, and the path is the same for every seed.
        {"seed", [](PlanRequest& r, const PlanResult&) { r.seed = 2; },
         nullptr,
         [](const PlanResult& b, const PlanResult& c) {
             return b.seed == 1 && c.seed == 2 && plan_differences(b, c).empty();
         }},
    };
}

// ---------------------------------------------------------------------------------------
// Settings read only in a special situation, where the planning evaluator (what every
// planning check is built from) gives another verdict somewhere.

/// The table-top geometry (a torque limit of 3 N m), stood upright with a 0.5 kg payload
/// body when `gravity` (as benchmarks/dynamics_figures.cpp builds it).
Mechanism tabletop(bool gravity) {
    Geometry g = Geometry::load(std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop.json");
    if (gravity) {
        g.dynamics->gravity = Eigen::Vector2d(0.0, -9.81);
        g.dynamics->payload.mass = 0.5;
    }
    return Mechanism(g);
}

/// Poses over the reachable box at a few orientations.
std::vector<Pose> pose_grid(const Mechanism& m) {
    const Box2 box = m.reachable_box();
    std::vector<Pose> out;
    const int n = 40;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
            for (const double phi_deg : {-20.0, 0.0, 20.0})
                out.push_back({box.lo.x() + (box.hi.x() - box.lo.x()) * i / n,
                               box.lo.y() + (box.hi.y() - box.lo.y()) * j / n, deg_to_rad(phi_deg)});
    return out;
}

struct EvaluatorRow {
    const char* field;
    std::function<Mechanism()> mechanism;  ///< the situation in which the field is read
    std::function<void(PlanningSettings&)> change;
    std::function<void(PlanningSettings&)> situation = {};  ///< the rest of it, before and after the change
};

/// The stiff table-top arm (an elastostatics object, docs/elastostatics.md).
Mechanism tabletop_stiff() {
    return Mechanism(Geometry::load(std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop_stiff.json"));
}

std::vector<EvaluatorRow> evaluator_rows() {
    return {
        // Between 1 - margin and 1 of the limit, a static torque passes the exact check
        // and fails the planning check: a wider margin fails more poses.
        {"settings.torque_margin", [] { return tabletop(true); }, [](PlanningSettings& s) { s.torque_margin = 0.2; }},
        // With a torque limit, the payload wrench's static torques count in validity.
        {"settings.payload_wrench", [] { return tabletop(false); },
         [](PlanningSettings& s) { s.payload_wrench = Eigen::Vector3d(0.0, -30.0, 0.5); }},
        // A deflection bound under the process wrench narrows validity; so does a wider
        // margin below it, and another wrench moves it.
        {"settings.max_deflection", tabletop_stiff, [](PlanningSettings& s) { s.max_deflection = 0.006; },
         [](PlanningSettings& s) { s.process_wrench = Eigen::Vector3d(0.0, -20.0, 0.0); }},
        {"settings.deflection_margin", tabletop_stiff, [](PlanningSettings& s) { s.deflection_margin = 0.3; },
         [](PlanningSettings& s) {
             s.process_wrench = Eigen::Vector3d(0.0, -20.0, 0.0);
             s.max_deflection = 0.006;
         }},
        {"settings.process_wrench", tabletop_stiff,
         [](PlanningSettings& s) { s.process_wrench = Eigen::Vector3d(15.0, 0.0, 0.0); },
         [](PlanningSettings& s) {
             s.process_wrench = Eigen::Vector3d(0.0, -20.0, 0.0);
             s.max_deflection = 0.006;
         }},
    };
}

// ---------------------------------------------------------------------------------------
// The timing reads every option and the settings' payload wrench.

std::string trajectory_summary(const Trajectory& t) {
    std::ostringstream s;
    s.precision(17);
    s << "duration " << t.duration << " s, " << t.samples.size() << " samples, " << t.switches.size() << " switches, "
      << t.stops.size() << " stops, " << t.blends << " blends, peak torque " << t.peak_torque[0] << " "
      << t.peak_torque[1] << " " << t.peak_torque[2];
    return s.str();
}

std::vector<std::string> trajectory_differences(const Trajectory& a, const Trajectory& b) {
    std::vector<std::string> out;
    const auto add = [&](bool differ, const char* what) {
        if (differ) out.push_back(what);
    };
    add(a.duration != b.duration, "duration");
    add(a.samples.size() != b.samples.size(), "samples");
    add(a.plot_samples.size() != b.plot_samples.size(), "plot_samples");
    add(a.stops.size() != b.stops.size(), "stops");
    add(a.blends != b.blends, "blends");
    add(a.peak_torque != b.peak_torque, "peak_torque");
    add(a.has_torques() != b.has_torques(), "has_torques");
    bool switch_times = a.switches.size() != b.switches.size();
    for (std::size_t k = 0; !switch_times && k < a.switches.size(); ++k)
        switch_times = a.switches[k].t_end - a.switches[k].t_start != b.switches[k].t_end - b.switches[k].t_start;
    add(switch_times, "switch durations");
    return out;
}

struct TimingRow {
    const char* field;
    std::function<void(TrajectoryOptions&, PlanningSettings&)> change;
};

std::vector<TimingRow> timing_rows() {
    return {
        {"max_velocity_deg_s", [](TrajectoryOptions& o, PlanningSettings&) { o.max_velocity_deg_s = 20.0; }},
        {"max_acceleration_deg_s2", [](TrajectoryOptions& o, PlanningSettings&) { o.max_acceleration_deg_s2 = 30.0; }},
        {"max_jerk_deg_s3", [](TrajectoryOptions& o, PlanningSettings&) { o.max_jerk_deg_s3 = 2000.0; }},
        {"max_joint_velocity_deg_s",
         [](TrajectoryOptions& o, PlanningSettings&) { o.max_joint_velocity_deg_s = std::array<double, 3>{45.0, 45.0, 20.0}; }},
        {"max_joint_acceleration_deg_s2",
         [](TrajectoryOptions& o, PlanningSettings&) { o.max_joint_acceleration_deg_s2 = std::array<double, 3>{30.0, 90.0, 90.0}; }},
        {"max_joint_jerk_deg_s3",
         [](TrajectoryOptions& o, PlanningSettings&) { o.max_joint_jerk_deg_s3 = std::array<double, 3>{2000.0, 1500.0, 2000.0}; }},
        {"switch_duration_s", [](TrajectoryOptions& o, PlanningSettings&) { o.switch_duration_s = 1.0; }},
        {"dt", [](TrajectoryOptions& o, PlanningSettings&) { o.dt = 0.02; }},
        {"blend", [](TrajectoryOptions& o, PlanningSettings&) { o.blend = 0.0; }},
        {"limit_fraction", [](TrajectoryOptions& o, PlanningSettings&) { o.limit_fraction = 0.8; }},
        // The grid's size moves the timing's discretisation error, hence the duration.
        {"grid_per_motion", [](TrajectoryOptions& o, PlanningSettings&) { o.grid_per_motion = 1000; }},
        {"grid_step", [](TrajectoryOptions& o, PlanningSettings&) { o.grid_step = 0.001; }},
        {"plot_samples", [](TrajectoryOptions& o, PlanningSettings&) { o.plot_samples = true; }},
        // The settings' payload wrench is part of the trajectory's torques.
        {"settings.payload_wrench",
         [](TrajectoryOptions&, PlanningSettings& s) { s.payload_wrench = Eigen::Vector3d(1.0, -2.0, 0.1); }},
    };
}

/// The field a refused request names (its kind checked), or "(accepted)".
std::string refused_field(const std::function<void()>& run) {
    try {
        run();
    } catch (const Error& e) {
        CHECK(e.kind() == Error::Kind::InvalidInput);
        return e.field();
    }
    return "(accepted)";
}

}  // namespace

TEST_CASE("every query field changes a prepared roadmap's plan", "[fields][prepared]") {
    const PlanResult base = roadmap().plan(roadmap_request());
    INFO("baseline: " << summary(base));
    REQUIRE(base.status == PlanStatus::Solved);
    REQUIRE(base.switches >= 1);
    for (const PlanRow& row : roadmap_rows()) {
        INFO("field " << row.field);
        PlanRequest before = roadmap_request();
        if (row.situation) row.situation(before);
        PlanRequest after = before;
        row.change(after, base);
        const PlanResult a = row.situation ? roadmap().plan(before) : base;
        const PlanResult b = roadmap().plan(after);
        INFO("default: " << summary(a));
        INFO("changed: " << summary(b));
        const std::vector<std::string> differ = plan_differences(a, b);
        INFO("differs in: " << joined(differ));
        if (row.differs) CHECK(row.differs(a, b));
        else CHECK_FALSE(differ.empty());
    }
}

TEST_CASE("torque margin and payload wrench change the planning verdict under a torque limit and the deflection fields under a process wrench",
          "[fields][torque]") {
    for (const EvaluatorRow& row : evaluator_rows()) {
        INFO("field " << row.field);
        PlanningSettings before;
        before.mechanism = row.mechanism();
        if (row.situation) row.situation(before);
        PlanningSettings after = before;
        row.change(after);
        const ModeEvaluator a = before.planning_evaluator(), b = after.planning_evaluator();
        int valid = 0, narrowed = 0, widened = 0;
        for (const Pose& p : pose_grid(before.mechanism)) {
            const ModeSet va = a.valid_modes(p), vb = b.valid_modes(p);
            valid += va.empty() ? 0 : 1;
            narrowed += (va & vb) == va ? 0 : 1;
            widened += (va & vb) == vb ? 0 : 1;
        }
        INFO(valid << " poses valid in some mode by default; changed, " << narrowed << " lose a mode and " << widened
                   << " gain one");
        CHECK(valid > 100);
        CHECK(narrowed + widened > 0);
    }
}

TEST_CASE("every timing option changes the trajectory", "[fields][trajectory]") {
    // The planner's own path (not simplified): corners for the blends.
    PlanRequest raw = baseline_request();
    raw.simplify = false;
    const ModePath path = plan(raw).path;
    REQUIRE(path.switches() >= 1);
    const PlanningSettings settings = baseline_request().settings;
    const Trajectory base = time_parameterize(settings, path, TrajectoryOptions{});
    INFO("default: " << trajectory_summary(base));
    REQUIRE(base.blends >= 1);  // a corner for the blend to change
    for (const TimingRow& row : timing_rows()) {
        INFO("field " << row.field);
        TrajectoryOptions o;
        PlanningSettings s = settings;
        row.change(o, s);
        const Trajectory changed = time_parameterize(s, path, o);
        INFO("changed: " << trajectory_summary(changed));
        const std::vector<std::string> differ = trajectory_differences(base, changed);
        INFO("differs in: " << joined(differ));
        CHECK_FALSE(differ.empty());
    }
}

TEST_CASE("a prepared roadmap refuses a request for another planner or other settings naming the field",
          "[fields][prepared]") {
    const PreparedRoadmap& map = roadmap();
    const auto refusal = [&](const std::function<void(PlanRequest&)>& change) {
        PlanRequest r = roadmap_request();
        change(r);
        return refused_field([&] { map.plan(r); });
    };
    CHECK(refusal([](PlanRequest&) {}) == "(accepted)");
    CHECK(refusal([](PlanRequest& r) { r.planner = PlannerKind::PRM; }) == "planner");
    CHECK(refusal([](PlanRequest& r) { r.planner_params["focus_fraction"] = "0.2"; }) ==
          "planner_params.focus_fraction");
    CHECK(refusal([](PlanRequest& r) { r.objective = Objective::Clearance; }) == "objective");
    CHECK(refusal([](PlanRequest& r) { r.set_along({r.start, r.goal}); }) == "along");
    CHECK(refusal([](PlanRequest& r) { r.settings.modes = ModeSet::of({1, 2}); }) == "settings.modes");
    CHECK(refusal([](PlanRequest& r) { r.settings.payload_wrench = Eigen::Vector3d(1.0, 0.0, 0.0); }) ==
          "settings.payload_wrench");
    // Every other setting the roadmap was built for: the field is "settings", the reason
    // names the difference.
    const auto reason = [&](const std::function<void(PlanRequest&)>& change) {
        PlanRequest r = roadmap_request();
        change(r);
        try {
            map.plan(r);
        } catch (const Error& e) {
            CHECK(e.kind() == Error::Kind::InvalidInput);
            CHECK(e.field() == "settings");
            return e.reason();
        }
        return std::string("(accepted)");
    };
    using Catch::Matchers::StartsWith;
    CHECK_THAT(reason([](PlanRequest& r) { r.settings.thresholds.min_inv_kappa = 0.2; }), StartsWith("min_inv_kappa"));
    CHECK_THAT(reason([](PlanRequest& r) { r.settings.thresholds.max_psi_deg = 70.0; }), StartsWith("max_psi_deg"));
    CHECK_THAT(reason([](PlanRequest& r) { r.settings.inv_kappa_margin = 0.01; }), StartsWith("inv_kappa_margin"));
    CHECK_THAT(reason([](PlanRequest& r) { r.settings.psi_margin_deg = 1.0; }), StartsWith("psi_margin_deg"));
    CHECK_THAT(reason([](PlanRequest& r) { r.settings.torque_margin = 0.05; }), StartsWith("torque_margin"));
    CHECK_THAT(reason([](PlanRequest& r) { r.settings.check_step = 0.02; }), StartsWith("check_step"));
    CHECK_THAT(reason([](PlanRequest& r) { r.settings.index.index = ConditionIndex::A; }), StartsWith("index"));
    CHECK_THAT(reason([](PlanRequest& r) { r.settings.mechanism = tabletop(false); }), StartsWith("geometry"));
    CHECK_THAT(reason([](PlanRequest& r) { r.settings.scene = test::committed_scene("pegs.json"); }),
               StartsWith("scene"));
    // What the roadmap's file does not record cannot be part of what it is built for.
    const auto build_refusal = [](const std::function<void(PlanningSettings&)>& change) {
        PlanningSettings s;
        change(s);
        RoadmapBuildOptions o;
        o.samples = 10;
        return refused_field([&] { PreparedRoadmap::build(s, o); });
    };
    CHECK(build_refusal([](PlanningSettings& s) { s.modes = ModeSet::of({1, 2}); }) == "settings.modes");
    CHECK(build_refusal([](PlanningSettings& s) { s.payload_wrench = Eigen::Vector3d(1.0, 0.0, 0.0); }) ==
          "settings.payload_wrench");
    CHECK(build_refusal([](PlanningSettings& s) { s.torque_margin = 0.05; }) == "settings.torque_margin");
    CHECK(build_refusal([](PlanningSettings& s) {
              s.mechanism = tabletop_stiff();
              s.process_wrench = Eigen::Vector3d(0.0, -20.0, 0.0);
              s.max_deflection = 1.0;
          }) == "settings.max_deflection");
    CHECK(build_refusal([](PlanningSettings& s) {
              s.mechanism = tabletop_stiff();
              s.process_wrench = Eigen::Vector3d(0.0, -20.0, 0.0);
          }) == "settings.process_wrench");
    // A roadmap's motions were checked without a deflection bound: a query with one is
    // refused; a process wrench alone (reported, scheduled for) is not.
    PlanningSettings stiff;
    stiff.mechanism = tabletop_stiff();
    RoadmapBuildOptions small;
    small.samples = 300;
    const PreparedRoadmap stiff_map = PreparedRoadmap::build(stiff, small);
    const auto stiff_refusal = [&](const std::function<void(PlanRequest&)>& change) {
        PlanRequest r;
        r.settings = stiff;
        r.start = Pose{4.2, 0.25, deg_to_rad(10.0)};
        r.goal = Pose{7.65, 3.6, deg_to_rad(10.0)};
        r.settings.process_wrench = Eigen::Vector3d(0.0, -20.0, 0.0);
        change(r);
        return refused_field([&] { stiff_map.plan(r); });
    };
    CHECK(stiff_refusal([](PlanRequest&) {}) == "(accepted)");
    CHECK(stiff_refusal([](PlanRequest& r) { r.settings.max_deflection = 1.0; }) == "settings.max_deflection");
}

TEST_CASE("ModeSet::of builds the set of the numbered modes and refuses others naming the field", "[fields][modes]") {
    const ModeSet set = ModeSet::of({2, 3, 4});
    for (const ActuatingMode& m : all_actuating_modes()) {
        INFO("mode " << m.number());
        CHECK(set.contains(m) == (m.number() >= 2 && m.number() <= 4));
    }
    CHECK(set.numbers() == std::vector<int>{2, 3, 4});
    CHECK(ModeSet::of({4, 2, 3, 3}) == set);
    ModeSet inserted;
    for (const int n : {2, 3, 4}) inserted.insert(ActuatingMode::from_number(n));
    CHECK(inserted == set);
    for (const std::vector<int>& bad : {std::vector<int>{0}, std::vector<int>{9}, std::vector<int>{2, 9},
                                        std::vector<int>{}}) {
        INFO("numbers " << bad.size());
        CHECK(refused_field([&] { ModeSet::of(bad, "settings.modes"); }) == "settings.modes");
        CHECK(refused_field([&] { ModeSet::of(bad); }) == "modes");
    }
}

}  // namespace test_request_fields
