// `vam forward`: motor readings to poses (docs/forward-kinematics.md, "vam forward").
// A planned trajectory with a switch, read back through its mode and q columns, comes
// back as its own poses with --track; every solution the program writes gives its row's
// readings back by the library's inverse kinematics; bad rows are status 3 naming the
// row and the column, with nothing on stdout.

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace test_cli_forward {

using namespace vam;
using vam::test::fs::path;

namespace {

using Table = std::vector<std::vector<std::string>>;

struct Csv {
    std::vector<std::string> header;
    Table rows;
    std::size_t column(const std::string& name) const {
        for (std::size_t k = 0; k < header.size(); ++k)
            if (header[k] == name) return k;
        FAIL("no column " << name);
        return 0;
    }
    double num(std::size_t row, const std::string& name) const { return std::stod(rows.at(row).at(column(name))); }
};

Csv read(const std::string& text) {
    Table t = test::read_csv(text);
    Csv c;
    if (t.empty()) return c;
    c.header = t.front();
    c.rows.assign(t.begin() + 1, t.end());
    return c;
}

/// A planned trajectory in `dir` (the demonstration query, which needs a switch, unless
/// `query` gives another), with `geometry` written to geometry.json when not empty.
Csv planned_trajectory(const path& dir, const std::string& geometry, const std::string& query = "") {
    std::string args = "plan --iterations 400 --seed 5 --out plan.json --trajectory traj.csv --rate 50" + query;
    if (!geometry.empty()) {
        test::spit(dir / "geometry.json", geometry);
        args += " --geometry geometry.json";
    }
    REQUIRE(test::run_vam(args, dir) == 0);
    const nlohmann::json plan = nlohmann::json::parse(test::slurp(dir / "plan.json"));
    REQUIRE(plan.at("switches").get<int>() >= 1);
    return read(test::slurp(dir / "traj.csv"));
}

std::string digits17(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

double wrapped(double a) { return std::remainder(a, 2.0 * M_PI); }

/// The largest |IK of the solution in its working mode - the row's reading|, radians
/// (modulo 2 pi), over every solution row the program wrote; fails on a solution the
/// IK cannot reach.
double worst_ik_residual(const Mechanism& m, const Csv& readings, const Csv& solutions) {
    double worst = 0.0;
    for (std::size_t k = 0; k < solutions.rows.size(); ++k) {
        const std::size_t row = static_cast<std::size_t>(std::stoul(solutions.rows[k].at(0))) - 1;
        REQUIRE(row < readings.rows.size());
        const Pose pose{solutions.num(k, "x"), solutions.num(k, "y"), deg_to_rad(solutions.num(k, "phi_deg"))};
        const WorkingMode wm = WorkingMode::parse(solutions.rows[k].at(solutions.column("working_mode")));
        Posture posture;
        REQUIRE(inverse_kinematics(m, pose, wm, posture));
        const ActuatingMode mode = ActuatingMode::from_number(static_cast<int>(readings.num(row, "mode")));
        const std::array<double, 3> q = actuated_joints(m, posture, mode);
        for (int i = 0; i < 3; ++i) {
            const double given = deg_to_rad(readings.num(row, "q" + std::to_string(i + 1)));
            worst = std::max(worst, std::abs(wrapped(q[i] - given)));
        }
    }
    return worst;
}

std::string start_of(const Csv& trajectory) {
    return trajectory.rows.at(0).at(trajectory.column("x")) + "," + trajectory.rows.at(0).at(trajectory.column("y")) +
           "," + trajectory.rows.at(0).at(trajectory.column("phi_deg"));
}

}  // namespace

TEST_CASE("vam forward --track gives a planned trajectory back as its own poses through its switches", "[planner]") {
    struct Case {
        std::string name, geometry, query;
    };
    // Under the parallelogram drive the demonstration needs no switch: a start in mode 4 does.
    const std::vector<Case> cases{
        {"relative", "", ""},
        {"parallelogram", R"({"drive": "parallelogram"})", " --start 4.2,0.25,10 --goal 7.65,3.6,10 --start-mode 4"}};
    for (const auto& [name, geometry, query] : cases) {
        INFO(name);
        const path dir = test::scratch_dir("test_cli_forward", "track_" + name);
        const Csv trajectory = planned_trajectory(dir, geometry, query);
        REQUIRE(trajectory.rows.size() > 20);
        std::set<std::string> modes;
        for (const auto& r : trajectory.rows) modes.insert(r.at(trajectory.column("mode")));
        REQUIRE(modes.size() >= 2);  // the switch is in the readings

        const std::string g = geometry.empty() ? "" : " --geometry geometry.json";
        REQUIRE(test::run_vam("forward --track --start " + start_of(trajectory) + " --input traj.csv" + g, dir) == 0);
        const Csv tracked = read(test::slurp(dir / "stdout.txt"));
        REQUIRE(tracked.header == std::vector<std::string>{"row", "x", "y", "phi_deg", "working_mode", "inv_kappa",
                                                           "psi_deg", "near_singular"});
        REQUIRE(tracked.rows.size() == trajectory.rows.size());
        double worst = 0.0;
        for (std::size_t k = 0; k < tracked.rows.size(); ++k) {
            CHECK(tracked.rows[k].at(0) == std::to_string(k + 1));
            worst = std::max({worst, std::abs(tracked.num(k, "x") - trajectory.num(k, "x")),
                              std::abs(tracked.num(k, "y") - trajectory.num(k, "y")),
                              std::abs(tracked.num(k, "phi_deg") - trajectory.num(k, "phi_deg"))});
            CHECK(tracked.rows[k].at(tracked.column("working_mode")) == "+++");
        }
        CHECK(worst < 1e-6);
        // The same poses by the inverse kinematics: each gives its row's readings.
        const Mechanism m = geometry.empty() ? Mechanism{} : Mechanism{Geometry::from_json(geometry, "geometry")};
        CHECK(worst_ik_residual(m, trajectory, tracked) < 1e-9);
    }
}

TEST_CASE("vam forward: every solution gives its readings back and the planned pose is among them", "[planner]") {
    const path dir = test::scratch_dir("test_cli_forward", "solutions");
    const Csv trajectory = planned_trajectory(dir, R"({"distal_lengths": [3.3, 2.9, 3.1]})");
    const Mechanism m{Geometry::from_json(R"({"distal_lengths": [3.3, 2.9, 3.1]})", "geometry")};
    REQUIRE(test::run_vam("forward --geometry geometry.json < traj.csv", dir) == 0);
    const Csv all = read(test::slurp(dir / "stdout.txt"));
    REQUIRE(all.rows.size() >= trajectory.rows.size());
    CHECK(worst_ik_residual(m, trajectory, all) < 1e-9);
    // Each row's planned pose is one of its solutions.
    std::vector<double> nearest(trajectory.rows.size(), 1e300);
    for (std::size_t k = 0; k < all.rows.size(); ++k) {
        const std::size_t row = std::stoul(all.rows[k].at(0)) - 1;
        const double d = std::max({std::abs(all.num(k, "x") - trajectory.num(row, "x")),
                                   std::abs(all.num(k, "y") - trajectory.num(row, "y")),
                                   std::abs(wrapped(deg_to_rad(all.num(k, "phi_deg") - trajectory.num(row, "phi_deg"))))});
        nearest[row] = std::min(nearest[row], d);
    }
    for (std::size_t r = 0; r < nearest.size(); ++r) {
        INFO("row " << r + 1);
        CHECK(nearest[r] < 1e-7);
    }

    // --working-mode keeps exactly the solutions in that working mode.
    REQUIRE(test::run_vam("forward --geometry geometry.json --working-mode +++ --input traj.csv", dir) == 0);
    const Csv kept = read(test::slurp(dir / "stdout.txt"));
    Table expected;
    for (const auto& r : all.rows)
        if (r.at(all.column("working_mode")) == "+++") expected.push_back(r);
    CHECK(kept.rows == expected);
    CHECK(kept.rows.size() < all.rows.size());
}

TEST_CASE("vam forward: bad rows are status 3 naming the row and the column with nothing on stdout") {
    const path dir = test::scratch_dir("test_cli_forward", "bad");
    const std::string good = "1,10,20,30\n";
    struct Case {
        std::string text, row, column;
    };
    const std::vector<Case> cases{
        {"mode,q1,q2,q3\n" + good + "1,nan,20,30\n", "row 2", "column q1"},
        {"mode,q1,q2,q3\n" + good + good + "1,10,,30\n", "row 3", "column q2"},
        {"mode,q1,q2,q3\n9,10,20,30\n", "row 1", "column mode"},
        {"mode,q1,q2,q3\n0,10,20,30\n", "row 1", "column mode"},
        {"mode,q1,q2,q3\n" + good + "1,10,20,abc\n", "row 2", "column q3"},
        {"mode,q1,q2,q3\none,10,20,30\n", "row 1", "column mode"},
        {"mode,q1,q2,q3\n1,1e400,20,30\n", "row 1", "column q1"},
        {"t,q3,mode,q1\n0,1,2,3\n", "header", "column q2"},
        {"mode,q1,q2,q3\n" + good + "1,10,20\n", "row 2", "column q3"},
        {"q3,t,mode,q1,q2\n" + std::string("30,0,1,10,20\n") + "30,0\n", "row 2", "column mode"},
    };
    for (const Case& c : cases) {
        INFO(c.text);
        test::spit(dir / "in.csv", c.text);
        for (const std::string& extra : {std::string(), std::string(" --track --start 5,2.5,10")}) {
            CHECK(test::run_vam("forward --input in.csv" + extra, dir) == 3);
            const std::string err = test::slurp(dir / "stderr.txt");
            CHECK(err.find(c.row) != std::string::npos);
            CHECK(err.find(c.column) != std::string::npos);
            CHECK(test::slurp(dir / "stdout.txt").empty());
        }
    }
    // Options: a working mode that is none, --track without --start and the other way round.
    test::spit(dir / "in.csv", "mode,q1,q2,q3\n" + good);
    CHECK(test::run_vam("forward --input in.csv --working-mode +x+", dir) == 3);
    CHECK(test::slurp(dir / "stderr.txt").find("--working-mode") != std::string::npos);
    CHECK(test::run_vam("forward --input in.csv --track", dir) == 3);
    CHECK(test::slurp(dir / "stderr.txt").find("--start") != std::string::npos);
    CHECK(test::run_vam("forward --input in.csv --start 5,2.5,10", dir) == 3);
    CHECK(test::slurp(dir / "stderr.txt").find("--track") != std::string::npos);
    CHECK(test::run_vam("forward --input in.csv --track --start 5,2.5", dir) == 3);
    CHECK(test::slurp(dir / "stdout.txt").empty());
}

TEST_CASE("vam forward --track: a start off the first row is status 3 and a jump is status 2 naming its row") {
    const path dir = test::scratch_dir("test_cli_forward", "jump");
    const Mechanism m;
    // Readings of two poses far apart (in mode 1), from the library's inverse kinematics.
    const Pose a{5.0, 2.9, deg_to_rad(10.0)}, b{4.2, 1.8, deg_to_rad(-25.0)};
    std::string text = "mode,q1,q2,q3\n";
    for (const Pose& p : {a, a, b}) {
        Posture posture;
        REQUIRE(inverse_kinematics(m, p, posture));
        const std::array<double, 3> q = actuated_joints(m, posture, ActuatingMode::from_number(1));
        text += "1," + digits17(rad_to_deg(q[0])) + "," + digits17(rad_to_deg(q[1])) + "," +
                digits17(rad_to_deg(q[2])) + "\n";
    }
    test::spit(dir / "in.csv", text);
    CHECK(test::run_vam("forward --input in.csv --track --start 5,2.9,10", dir) == 2);
    const std::string err = test::slurp(dir / "stderr.txt");
    CHECK(err.find("row 3") != std::string::npos);
    // The rows before the refused one are written.
    CHECK(read(test::slurp(dir / "stdout.txt")).rows.size() == 2);

    CHECK(test::run_vam("forward --input in.csv --track --start 5.1,2.9,10", dir) == 3);
    CHECK(test::slurp(dir / "stderr.txt").find("--start") != std::string::npos);
    CHECK(test::slurp(dir / "stdout.txt").empty());
}

TEST_CASE("the trajectory CSV says which joint each leg drives and the switch events which clutches change",
          "[planner]") {
    // The paper's Table 1, written out: the joint legs 1, 2, 3 drive in modes 1..8, as
    // the CSV numbers them (1: the first joint, alpha_i; 2: the second).
    const std::map<int, std::array<std::string, 3>> table1{
        {1, {"1", "1", "1"}}, {2, {"1", "1", "2"}}, {3, {"1", "2", "1"}}, {4, {"2", "1", "1"}},
        {5, {"1", "2", "2"}}, {6, {"2", "2", "1"}}, {7, {"2", "1", "2"}}, {8, {"2", "2", "2"}}};
    const path dir = test::scratch_dir("test_cli_forward", "clutches");
    const Csv trajectory = planned_trajectory(dir, "");
    // The new columns come last, after every older one.
    REQUIRE(trajectory.header.size() > 3);
    CHECK(std::vector<std::string>(trajectory.header.end() - 3, trajectory.header.end()) ==
          std::vector<std::string>{"drive1", "drive2", "drive3"});
    CHECK(trajectory.header.at(trajectory.header.size() - 4) == "phidd_deg_s2");
    for (std::size_t k = 0; k < trajectory.rows.size(); ++k) {
        const int mode = static_cast<int>(trajectory.num(k, "mode"));
        for (int leg = 0; leg < 3; ++leg)
            CHECK(trajectory.rows[k].at(trajectory.column("drive" + std::to_string(leg + 1))) == table1.at(mode)[leg]);
    }
    const nlohmann::json plan = nlohmann::json::parse(test::slurp(dir / "plan.json"));
    const nlohmann::json& events = plan.at("trajectory").at("switch_events");
    REQUIRE(events.size() >= 1);
    for (const nlohmann::json& e : events) {
        const auto& from = table1.at(e.at("from_mode").get<int>());
        const auto& to = table1.at(e.at("to_mode").get<int>());
        std::vector<std::string> release, engage;
        for (int leg = 0; leg < 3; ++leg) {
            if (from[leg] == to[leg]) continue;
            const auto joint = [](const std::string& number) { return number == "1" ? "alpha" : "delta"; };
            release.push_back(joint(from[leg]) + std::to_string(leg + 1));
            engage.push_back(joint(to[leg]) + std::to_string(leg + 1));
        }
        CHECK(e.at("release").get<std::vector<std::string>>() == release);
        CHECK(e.at("engage").get<std::vector<std::string>>() == engage);
        CHECK(release.size() == e.at("clutch_changes").get<std::size_t>());
    }
}

}  // namespace test_cli_forward
