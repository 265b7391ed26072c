// `vam plan --trajectory/--animate`: the timed joint trajectory of a planned path, checked
// by finite differences against the limits, against the IK, at rest at every switch; and
// the animation page rendered in headless Chromium.

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace test_cli_trajectory {

using namespace vam;
using vam::test::fs::path;

namespace {

struct Run {
    path dir;
    nlohmann::json plan;
    std::vector<std::vector<std::string>> csv;
};

// ctest runs each test case in its own process, possibly at the same time: each gets
// its own folder.
Run demo_run(const std::string& folder) {
    Run r;
    {
        r.dir = test::scratch_dir("test_cli_trajectory", folder);
        const int status = test::run_vam(
            "plan --iterations 400 --seed 5 --out plan.json --svg plan.svg --trajectory traj.csv --animate anim.html "
            "--rate 200 --max-joint-velocity 40 --max-joint-acceleration 80 --switch-duration 0.3 --payload 0,-10,0.2",
            r.dir);
        REQUIRE(status == 0);
        r.plan = nlohmann::json::parse(test::slurp(r.dir / "plan.json"));
        r.csv = test::read_csv(test::slurp(r.dir / "traj.csv"));
    }
    return r;
}

double num(const std::vector<std::string>& row, std::size_t i) { return std::stod(row.at(i)); }

}  // namespace

TEST_CASE("trajectory CSV: columns, limits, rest at switches and ends", "[planner]") {
    const Run r = demo_run("limits");
    REQUIRE(r.csv.size() > 10);
    const std::vector<std::string> header = {"t", "x", "y", "phi_deg", "mode", "q1", "q2", "q3", "alpha1", "alpha2",
                                             "alpha3", "delta1", "delta2", "delta3", "tau1", "tau2", "tau3",
                                             // the platform's rates, after the older columns
                                             "xd", "yd", "phid_deg_s", "xdd", "ydd", "phidd_deg_s2",
                                             // the joint each leg drives, after those
                                             "drive1", "drive2", "drive3"};
    CHECK(r.csv[0] == header);
    const auto& traj = r.plan.at("trajectory");
    const auto& events = traj.at("switch_events");
    CHECK(events.size() == r.plan.at("switches").get<std::size_t>());
    CHECK(num(r.csv.back(), 0) == Approx(traj.at("duration_s").get<double>()));

    const double vmax = 40.0, amax = 80.0;
    for (std::size_t j = 2; j < r.csv.size(); ++j) {
        const auto &p = r.csv[j - 1], &s = r.csv[j];
        REQUIRE(s.size() == header.size());
        const double dt = num(s, 0) - num(p, 0);
        REQUIRE(dt > 0.0);
        if (p[4] != s[4]) continue;  // the actuated joints change meaning at a switch
        for (std::size_t c = 5; c < 8; ++c) CHECK(std::abs(num(s, c) - num(p, c)) / dt <= vmax * 1.01);
    }
    // At rest the velocity is zero: within one sample of a rest instant an actuated joint
    // moves at most a dt^2/2, and an idle one by a second-order amount too.
    auto still_at = [&](double t) {
        for (std::size_t j = 2; j < r.csv.size(); ++j) {
            const auto &p = r.csv[j - 1], &s = r.csv[j];
            if (std::abs(num(s, 0) - t) > 1e-9 && std::abs(num(p, 0) - t) > 1e-9) continue;
            const double dt = num(s, 0) - num(p, 0);
            if (p[4] == s[4]) {
                for (std::size_t c = 5; c < 8; ++c) CHECK(std::abs(num(s, c) - num(p, c)) <= 0.5 * amax * dt * dt * 1.05 + 1e-9);
            }
            for (std::size_t c = 8; c < 14; ++c) CHECK(std::abs(num(s, c) - num(p, c)) <= 20.0 * amax * dt * dt);
        }
    };
    still_at(0.0);
    still_at(traj.at("duration_s").get<double>());
    for (const auto& e : events) {
        still_at(e.at("t_start_s").get<double>());
        still_at(e.at("t_end_s").get<double>());
        CHECK(e.at("t_end_s").get<double>() - e.at("t_start_s").get<double>() == Approx(0.3));
    }
    // The smoothed path's record: no stop but the switches, its validity extremes inside
    // the thresholds, the rate.
    CHECK(traj.at("stops").get<int>() == 0);
    CHECK(traj.at("stop_events").empty());
    CHECK(traj.at("min_inv_kappa").get<double>() > 0.15);
    CHECK(traj.at("max_psi_deg").get<double>() < 75.0);
    CHECK_FALSE(traj.contains("min_distance"));  // no scene
    CHECK(traj.at("limits").at("rate_hz").get<double>() == Approx(200.0));
    CHECK(traj.at("limits").at("max_jerk_deg_s3").is_null());
    // Modes along the trajectory follow the plan's waypoints.
    CHECK(std::stoi(r.csv[1][4]) == r.plan.at("waypoints").front().at("mode").get<int>());
    CHECK(std::stoi(r.csv.back()[4]) == r.plan.at("waypoints").back().at("mode").get<int>());
}

TEST_CASE("trajectory joints agree with the pose through the IK", "[planner]") {
    const Run r = demo_run("ik");
    const Mechanism m;
    for (std::size_t j = 1; j < r.csv.size(); j += 7) {
        const auto& s = r.csv[j];
        Posture q;
        REQUIRE(inverse_kinematics(m, Pose{num(s, 1), num(s, 2), deg_to_rad(num(s, 3))}, q));
        const JointAngles ja = joint_angles(m, q);
        const ActuatingMode mode = ActuatingMode::from_number(std::stoi(s[4]));
        for (int i = 0; i < 3; ++i) {
            CHECK(std::remainder(num(s, 8 + i) - rad_to_deg(ja.alpha[i]), 360.0) == Approx(0.0).margin(1e-9));
            CHECK(std::remainder(num(s, 11 + i) - rad_to_deg(ja.delta[i]), 360.0) == Approx(0.0).margin(1e-9));
            CHECK(num(s, 5 + i) == num(s, mode.drives_delta(i) ? 11 + i : 8 + i));
        }
    }
}

TEST_CASE("bad trajectory options are invalid input and write nothing") {
    int k = 0;
    for (const std::string bad : {"--max-joint-velocity 0", "--max-joint-acceleration -3", "--dt nan",
                                  "--switch-duration -1", "--payload 1,2", "--payload 1,x,3", "--rate 0",
                                  "--rate nan", "--rate 100 --dt 0.01", "--max-joint-jerk -1", "--blend -0.5",
                                  "--blend nan"}) {
        const path dir = test::scratch_dir("test_cli_trajectory", "bad" + std::to_string(++k));
        INFO(bad);
        CHECK(test::run_vam("plan --iterations 50 --trajectory t.csv --out p.json " + bad, dir) == 3);
        CHECK_FALSE(test::fs::exists(dir / "t.csv"));
        CHECK_FALSE(test::fs::exists(dir / "p.json"));
        CHECK_FALSE(test::slurp(dir / "stderr.txt").empty());
    }
}

TEST_CASE("the animation page plays in headless Chromium", "[planner]") {
    const Run r = demo_run("browser");
    const std::string html = test::slurp(r.dir / "anim.html");
    CHECK(html.find("http://www.w3.org/2000/svg") != std::string::npos);  // the SVG namespace, not a fetch
    CHECK(html.find("src=") == std::string::npos);                         // nothing loaded from outside
    const bool have = std::system("command -v chromium > /dev/null 2>&1") == 0;
    if (!have) {
        if (std::getenv("VAM_REQUIRE_BROWSER")) FAIL("chromium is not installed");
        WARN("chromium not installed: the page was not rendered");
        return;
    }
    const std::string flags =
        "--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking "
        "--disable-component-update --disable-sync --user-data-dir=\"" + (r.dir / "chromium-profile").string() +
        "\" --virtual-time-budget=3000 --window-size=900,760";
    const std::string url = "file://" + (r.dir / "anim.html").string();
    const std::string dom_cmd = "chromium " + flags + " --dump-dom \"" + url + "\" > \"" +
                                (r.dir / "dom.html").string() + "\" 2> /dev/null";
    REQUIRE(std::system(dom_cmd.c_str()) == 0);
    const std::string dom = test::slurp(r.dir / "dom.html");
    // The script ran: it wrote the status line and positioned the platform polygon.
    CHECK(dom.find("actuating mode") != std::string::npos);
    CHECK(dom.find("class=\"plat\" points=\"") != std::string::npos);
    const std::string shot_cmd = "chromium " + flags + " --screenshot=\"" + (r.dir / "anim.png").string() + "\" \"" +
                                 url + "\" > /dev/null 2>&1";
    REQUIRE(std::system(shot_cmd.c_str()) == 0);
    REQUIRE(test::fs::exists(r.dir / "anim.png"));
    CHECK(test::fs::file_size(r.dir / "anim.png") > 5000);
}

namespace {

// The poses of a zig-zag `--along` file: corners turning by ~90 degrees in the middle of
// the workspace.
std::vector<std::array<double, 3>> zigzag_poses() {
    std::vector<std::array<double, 3>> p;
    for (int k = 0; k <= 5; ++k) p.push_back({4.0 + 0.4 * k, k % 2 ? 3.1 : 2.7, 10.0 + k});
    return p;
}

Run along_run(const std::string& folder, const std::string& options) {
    Run r;
    r.dir = test::scratch_dir("test_cli_trajectory", folder);
    {
        std::ofstream f(r.dir / "zigzag.csv");
        f << "x,y,phi_deg\n";
        for (const auto& p : zigzag_poses()) f << p[0] << ',' << p[1] << ',' << p[2] << '\n';
    }
    REQUIRE(test::run_vam("plan --along zigzag.csv --out plan.json --trajectory traj.csv " + options, r.dir) == 0);
    r.plan = nlohmann::json::parse(test::slurp(r.dir / "plan.json"));
    r.csv = test::read_csv(test::slurp(r.dir / "traj.csv"));
    return r;
}

}  // namespace

TEST_CASE("along a zig-zag: blended within --blend of every pose, no stop, faster than stopping at each", "[planner]") {
    const Run blended = along_run("along_blend", "--blend 0.1");
    const Run stopping = along_run("along_stop", "--blend 0");
    const auto& tb = blended.plan.at("trajectory");
    const auto& ts = stopping.plan.at("trajectory");
    CHECK(tb.at("stops").get<int>() == 0);
    CHECK(tb.at("limits").at("blend").get<double>() == 0.1);
    CHECK(ts.at("stops").get<int>() == 4);
    for (const auto& e : ts.at("stop_events")) CHECK(e.at("reason") == "requested");
    CHECK(tb.at("duration_s").get<double>() < 0.85 * ts.at("duration_s").get<double>());
    CHECK(tb.at("limits").at("rate_hz").get<double>() == 100.0);  // the default rate
    // Every given pose is passed within 0.1 in the metric (rho = 5 / sqrt 3), up to the
    // distance covered between two rows.
    const double rho = 5.0 / std::sqrt(3.0);
    double step = 0.0;
    for (std::size_t j = 2; j < blended.csv.size(); ++j) {
        const double dx = num(blended.csv[j], 1) - num(blended.csv[j - 1], 1);
        const double dy = num(blended.csv[j], 2) - num(blended.csv[j - 1], 2);
        const double dp = deg_to_rad(num(blended.csv[j], 3) - num(blended.csv[j - 1], 3)) * rho;
        step = std::max(step, std::sqrt(dx * dx + dy * dy + dp * dp));
    }
    for (const auto& p : zigzag_poses()) {
        double nearest = 1e9;
        for (std::size_t j = 1; j < blended.csv.size(); ++j) {
            const double dx = num(blended.csv[j], 1) - p[0], dy = num(blended.csv[j], 2) - p[1];
            const double dp = deg_to_rad(num(blended.csv[j], 3) - p[2]) * rho;
            nearest = std::min(nearest, std::sqrt(dx * dx + dy * dy + dp * dp));
        }
        CHECK(nearest <= 0.1 + step / 2);
    }
    CHECK(test::peak_csv_difference(blended.csv, 1) <= 45.0 * 1.01);
    CHECK(test::peak_csv_difference(blended.csv, 2) <= 90.0 * 1.01);
    CHECK(test::peak_csv_difference(stopping.csv, 2) <= 90.0 * 1.01);
}

TEST_CASE("a jerk limit bounds the sampled jerk and is recorded", "[planner]") {
    const Run r = along_run("jerk", "--max-joint-jerk 500 --rate 250");
    CHECK(r.plan.at("trajectory").at("limits").at("max_jerk_deg_s3").get<double>() == 500.0);
    CHECK(test::peak_csv_difference(r.csv, 1) <= 45.0 * 1.01);
    CHECK(test::peak_csv_difference(r.csv, 2) <= 90.0 * 1.01);
    CHECK(test::peak_csv_difference(r.csv, 3) <= 500.0 * 1.01);
    CHECK(num(r.csv[2], 0) - num(r.csv[1], 0) == Approx(0.004));
}

}  // namespace test_cli_trajectory
