// `vam plan` (docs/conventions.md section 6): plan.json shape, the demonstration and its SVG,
// reproducible runs, exit statuses, and that a rejected invocation writes nothing.

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

#include "vam/validity/mode_evaluator.hpp"

namespace test_cli_plan {

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) { return vam::test::scratch_dir("test_cli_plan", name); }

// Runs `vam plan <args>` inside `dir` (so default outputs land there), stdout and
// stderr into files; returns the exit status.
int run_plan(const std::string& args, const fs::path& dir) { return vam::test::run_vam("plan " + args, dir); }

using vam::test::slurp;

bool dir_has_only_logs(const fs::path& dir) {
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name != "stdout.txt" && name != "stderr.txt") return false;
    }
    return true;
}

void check_plan_json(const nlohmann::json& doc) {
    REQUIRE(doc.at("status") == "solved");
    for (const char* key : {"cost", "length", "switches", "clutch_changes", "time_to_first_s", "planning_time_s",
                            "planner", "seed", "switch_cost", "min_inv_kappa", "max_psi_deg", "waypoints"}) {
        INFO(key);
        CHECK(doc.contains(key));
    }
    for (const char* key : {"value", "x", "y", "phi_deg", "mode"}) {
        CHECK(doc.at("min_inv_kappa").contains(key));
        CHECK(doc.at("max_psi_deg").contains(key));
    }
    const auto& w = doc.at("waypoints");
    REQUIRE(w.size() >= 2);
    int switches = 0;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        if (w[i].at("mode") == w[i + 1].at("mode")) continue;
        ++switches;  // a switch keeps the pose exactly
        CHECK(w[i].at("x").get<double>() == w[i + 1].at("x").get<double>());
        CHECK(w[i].at("y").get<double>() == w[i + 1].at("y").get<double>());
        CHECK(w[i].at("phi_deg").get<double>() == w[i + 1].at("phi_deg").get<double>());
    }
    CHECK(doc.at("switches").get<int>() == switches);

    // The written path itself, re-checked from the file: every motion sampled at the
    // re-check step (docs/conventions.md section 5) in its mode under the default exact
    // thresholds.
    const vam::Mechanism mechanism;
    const vam::ModeEvaluator exact(mechanism);
    auto pose = [](const nlohmann::json& p) {
        return vam::Pose{p.at("x").get<double>(), p.at("y").get<double>(),
                         vam::deg_to_rad(p.at("phi_deg").get<double>())};
    };
    const double rho = mechanism.characteristic_length(), step = 0.005 * rho / 2.887;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        if (w[i].at("mode") != w[i + 1].at("mode")) continue;
        const vam::ActuatingMode mode = vam::ActuatingMode::from_number(w[i].at("mode").get<int>());
        const vam::Pose a = pose(w[i]), b = pose(w[i + 1]);
        const int n = std::max(1, static_cast<int>(std::ceil(vam::pose_distance(a, b, rho) / step)));
        bool valid = true;
        for (int k = 0; k <= n && valid; ++k) valid = exact.is_valid(vam::interpolate(a, b, double(k) / n), mode);
        INFO("motion " << i);
        CHECK(valid);
    }
    const double cost = doc.at("length").get<double>() + doc.at("switch_cost").get<double>() * switches;
    CHECK(doc.at("cost").get<double>() == Approx(cost));
}

}  // namespace

TEST_CASE("vam plan without a query plans the demonstration with a switch and draws it", "[cli][plan][planner]") {
    const fs::path dir = scratch("demo");
    REQUIRE(run_plan("--iterations 3000", dir) == 0);
    const auto doc = nlohmann::json::parse(slurp(dir / "plan.json"));
    check_plan_json(doc);
    CHECK(doc.at("switches").get<int>() >= 1);
    CHECK(doc.at("planner") == "vamrm");
    const std::string svg = slurp(dir / "plan.svg");
    CHECK(svg.find("<svg") != std::string::npos);
    CHECK(svg.find("switch") != std::string::npos);
    CHECK(svg.find("mode ") != std::string::npos);
}

TEST_CASE("vam plan writes the start first and the goal last", "[cli][plan][planner]") {
    const fs::path dir = scratch("query");
    REQUIRE(run_plan("--start 4.6,2.6,12 --goal 5.5,2.7,22 --iterations 1500 --out q.json --svg q.svg", dir) == 0);
    const auto doc = nlohmann::json::parse(slurp(dir / "q.json"));
    check_plan_json(doc);
    const auto& w = doc.at("waypoints");
    CHECK(w.front().at("x").get<double>() == Approx(4.6));
    CHECK(w.front().at("phi_deg").get<double>() == Approx(12.0));
    CHECK(w.back().at("y").get<double>() == Approx(2.7));
    CHECK(w.back().at("phi_deg").get<double>() == Approx(22.0));
    CHECK(fs::exists(dir / "q.svg"));
    CHECK_FALSE(fs::exists(dir / "plan.svg"));  // only the demonstration draws by default
}

TEST_CASE("vam plan with a seed and an iteration budget is reproducible", "[cli][plan][determinism][planner]") {
    const fs::path dir = scratch("seed");
    const std::string query = "--start 4.2,0.25,10 --goal 7.65,3.6,10 --iterations 2000 --seed 7 ";
    REQUIRE(run_plan(query + "--out a.json", dir) == 0);
    REQUIRE(run_plan(query + "--out b.json", dir) == 0);
    const auto a = nlohmann::json::parse(slurp(dir / "a.json"));
    const auto b = nlohmann::json::parse(slurp(dir / "b.json"));
    CHECK(a.at("waypoints") == b.at("waypoints"));
    CHECK(a.at("cost") == b.at("cost"));
}

TEST_CASE("vam plan fixes modes and runs the other planners", "[cli][plan][planner]") {
    const fs::path dir = scratch("modes");
    REQUIRE(run_plan("--start 4.6,2.6,12 --goal 5.5,2.7,22 --start-mode 1 --goal-mode 8 --iterations 1500", dir) == 0);
    const auto doc = nlohmann::json::parse(slurp(dir / "plan.json"));
    check_plan_json(doc);
    CHECK(doc.at("waypoints").front().at("mode") == 1);
    CHECK(doc.at("waypoints").back().at("mode") == 8);
    // Work budgets (the lattice's in expansions), no clock: the runs must solve.
    for (const char* planner : {"lattice", "RRTConnect"}) {
        INFO(planner);
        REQUIRE(run_plan(std::string("--start 4.6,2.6,12 --goal 5.5,2.7,22 --iterations 20000 --planner ") + planner,
                         dir) == 0);
        const auto plan = nlohmann::json::parse(slurp(dir / "plan.json"));
        CHECK(plan.at("planner") == planner);
        // Only the lattice has a spacing to report: one of its coarse-to-fine levels.
        CHECK(plan.contains("lattice") == (std::string(planner) == "lattice"));
        if (plan.contains("lattice")) {
            const double h = plan.at("lattice").at("xy_resolution").get<double>();
            CHECK((h == Approx(0.2) || h == Approx(0.1) || h == Approx(0.05)));
            CHECK(plan.at("lattice").at("phi_resolution_deg").get<double>() == Approx(h * 20.0));
        }
    }
    REQUIRE(run_plan("--start 4.6,2.6,12 --goal 5.5,2.7,22 --iterations 1000000 --planner lattice --planner-param "
                     "xy_resolution=0.25 --planner-param phi_resolution_deg=5",
                     dir) == 0);
    CHECK(nlohmann::json::parse(slurp(dir / "plan.json")).at("lattice") ==
          nlohmann::json{{"xy_resolution", 0.25}, {"phi_resolution_deg", 5}});
    REQUIRE(run_plan("--start 4.6,2.6,12 --goal 5.5,2.7,22 --iterations 300", dir) == 0);
    CHECK_FALSE(nlohmann::json::parse(slurp(dir / "plan.json")).contains("lattice"));
}

TEST_CASE("vam plan --help lists the planners", "[cli][plan][planner]") {
    const fs::path dir = scratch("help");
    REQUIRE(run_plan("--help", dir) == 0);
    const std::string help = slurp(dir / "stdout.txt");
    for (const char* name : {"vamrm", "lattice", "RRTConnect", "RRTstar", "PRM", "LazyPRMstar", "BITstar"}) {
        INFO(name);
        CHECK(help.find(name) != std::string::npos);
    }
}

TEST_CASE("vam plan rejects bad input with status 3, names it, and writes nothing", "[cli][plan][input][planner]") {
    struct Case {
        const char* args;
        const char* named;  // what stderr must mention
    };
    const Case cases[] = {
        {"--start 4.6,2.6 --goal 5.5,2.7,22", "--start"},
        {"--start 4.6,2.6,12,1 --goal 5.5,2.7,22", "--start"},
        {"--start nan,2.6,12 --goal 5.5,2.7,22", "--start"},
        {"--start 4.6,2.6,twelve --goal 5.5,2.7,22", "PHI"},
        {"--start 4.6,2.6,12 --goal 0.2,9,0", "not reachable"},
        {"--start 4.6,2.6,12 --goal 3.25,5.25,15", "valid in no actuating mode"},
        {"--start 4.6,2.6,12 --goal 5.5,2.7,22 --planner RRTfoo", "--planner"},
        {"--start 4.6,2.6,12 --goal 5.5,2.7,22 --start-mode 9", "--start-mode"},
        {"--start 4.6,2.6,12 --goal 5.5,2.7,22 --time -1", "--time"},
        {"--start 4.6,2.6,12 --goal 5.5,2.7,22 --seed 0", "--seed"},
        {"--start 4.6,2.6,12 --goal 5.5,2.7,22 --switch-cost -2", "--switch-cost"},
        {"--start 4.6,2.6,12 --goal 5.5,2.7,22 --objective fast", "--objective"},
        {"--start 4.6,2.6,12", "--goal"},
        {"--start 4.6,2.6,12 --goal 5.5,2.7,22 --frobnicate", "frobnicate"},
    };
    for (const Case& c : cases) {
        INFO(c.args);
        const fs::path dir = scratch("bad");
        CHECK(run_plan(std::string(c.args) + " --svg out.svg", dir) == 3);
        CHECK(slurp(dir / "stderr.txt").find(c.named) != std::string::npos);
        CHECK(dir_has_only_logs(dir));
    }
}

TEST_CASE("vam plan reports no path with status 2 and no waypoints", "[cli][plan][planner]") {
    const fs::path dir = scratch("nopath");
    // With psi < 25 deg these two orientations lie in separate valid regions.
    REQUIRE(run_plan("--start 5,2.9,0 --goal 5,2.9,-60 --max-psi 25 --iterations 5000", dir) == 2);
    const auto doc = nlohmann::json::parse(slurp(dir / "plan.json"));
    CHECK(doc.at("status") == "no_path");
    CHECK_FALSE(doc.contains("waypoints"));
}

TEST_CASE("vam plan fails with status 1 and no file when it cannot write", "[cli][plan][planner]") {
    const fs::path dir = scratch("io");
    CHECK(run_plan("--iterations 500 --out missing/dir/plan.json", dir) == 1);
    CHECK(dir_has_only_logs(dir));
}

TEST_CASE("vam plan: --planner-help lists every planner and its parameters", "[cli][plan][params][planner]") {
    const fs::path dir = scratch("planner_help");
    REQUIRE(run_plan("--planner-help", dir) == 0);
    const std::string out = slurp(dir / "stdout.txt");
    for (const char* name : {"vamrm (default)", "lattice", "RRTConnect", "BITstar"}) CHECK(out.find(name) != std::string::npos);
    CHECK(out.find("--planner-param connection_factor=") != std::string::npos);
    CHECK(out.find("--planner-param xy_resolution=") != std::string::npos);
    CHECK(dir_has_only_logs(dir));
}

TEST_CASE("vam plan: --planner-param and --modes reach the planner, bad ones name the flag",
          "[cli][plan][params][planner]") {
    const fs::path dir = scratch("planner_params");
    const std::string query = "--start 5,2.9,0 --goal 5.6,2.9,0 --iterations 300";
    CHECK(run_plan(query + " --planner-param no_such=1", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("--planner-param no_such") != std::string::npos);
    CHECK(run_plan(query + " --planner-param connection_factor=fast", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("--planner-param connection_factor") != std::string::npos);
    CHECK(run_plan(query + " --planner-param connection_factor", dir) == 3);
    CHECK(run_plan(query + " --modes 9", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("--modes") != std::string::npos);
    CHECK(dir_has_only_logs(dir));
    // The demonstration needs a switch: one mode cannot serve both ends, and says why.
    CHECK(run_plan("--iterations 300 --modes 4", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("none of which the plan may use") != std::string::npos);

    REQUIRE(run_plan(query + " --modes 1 --planner-param connection_factor=2", dir) == 0);
    const nlohmann::json doc = nlohmann::json::parse(slurp(dir / "plan.json"));
    CHECK(doc.at("switches") == 0);
    for (const auto& w : doc.at("waypoints")) CHECK(w.at("mode") == 1);
}

}  // namespace test_cli_plan
