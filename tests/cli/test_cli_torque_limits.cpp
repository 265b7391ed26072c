// vam plan --trajectory on the table-top geometry stood upright with a 0.5 kg payload
// (docs/dynamics.md, "Figures on the committed queries"): a planned path whose torque-limited
// timing used to exceed the limit between its grid points gets a trajectory whose every
// sample is within the limit, by torques recomputed here from the CSV's state and from
// finite differences of its poses; a path whose static torque exceeds the limit between
// the planner's checks is refused with the pose named, and the named pose really needs
// more than the limit at rest.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "vam/dynamics/dynamics.hpp"

namespace test_cli_torque_limits {

using namespace vam;
using namespace vam::test;

namespace {

// examples/geometries/tabletop.json with gravity along -y and a 0.5 kg payload, as
// benchmarks/dynamics_figures.cpp builds it.
Geometry upright_geometry() {
    nlohmann::json j = nlohmann::json::parse(slurp(fs::path(VAM_SOURCE_DIR) / "examples/geometries/tabletop.json"));
    j["dynamics"]["gravity"] = {0.0, -9.81};
    j["dynamics"]["payload"]["mass"] = 0.5;
    return Geometry::from_json(j.dump());
}

fs::path setup(const char* name) {
    const fs::path dir = scratch_dir("cli_torque_limits", name);
    nlohmann::json j = nlohmann::json::parse(slurp(fs::path(VAM_SOURCE_DIR) / "examples/geometries/tabletop.json"));
    j["dynamics"]["gravity"] = {0.0, -9.81};
    j["dynamics"]["payload"]["mass"] = 0.5;
    std::ofstream(dir / "upright.json") << j.dump(2);
    return dir;
}

}  // namespace

TEST_CASE("vam plan --trajectory under gravity: every sample within the torque limit",
          "[cli][dynamics][torque][planner]") {
    const fs::path dir = setup("within");
    REQUIRE(run_vam("plan --geometry upright.json --start 8.143,2.009,0.2 --goal 5.045,5.897,9.5 --iterations 300 "
                    "--trajectory t.csv --out p.json",
                    dir) == 0);
    const auto rows = read_csv(slurp(dir / "t.csv"));
    REQUIRE(rows.size() > 500);
    auto col = [&](const std::string& name) {
        const auto it = std::find(rows[0].begin(), rows[0].end(), name);
        REQUIRE(it != rows[0].end());
        return static_cast<std::size_t>(it - rows[0].begin());
    };
    const std::size_t ct = col("t"), cx = col("x"), cy = col("y"), cphi = col("phi_deg"), cmode = col("mode"),
                      cxd = col("xd"), cyd = col("yd"), cphid = col("phid_deg_s"), cxdd = col("xdd"),
                      cydd = col("ydd"), cphidd = col("phidd_deg_s2"), ctau = col("tau1");
    const Geometry g = upright_geometry();
    const Mechanism m(g);
    const DynamicsModel model(m);
    DynamicsData data;
    const double limit = (*g.dynamics->max_torque)[0], unit = g.dynamics->length_unit_m;
    const double rad = deg_to_rad(1.0);
    double peak = 0.0;
    std::vector<Eigen::Vector3d> x;  // SI poses
    std::vector<double> t;
    std::vector<int> mode;
    for (std::size_t r = 1; r < rows.size(); ++r) {
        const auto& f = rows[r];
        auto num = [&](std::size_t c) { return std::stod(f[c]); };
        const Pose p{num(cx), num(cy), num(cphi) * rad};
        const Eigen::Vector3d v(num(cxd) * unit, num(cyd) * unit, num(cphid) * rad);
        const Eigen::Vector3d a(num(cxdd) * unit, num(cydd) * unit, num(cphidd) * rad);
        const int md = std::stoi(f[cmode]);
        const ModeTorques& tau = inverse_dynamics(model, data, p, v, a, Eigen::Vector3d::Zero())[md - 1];
        REQUIRE(tau.valid());
        for (int i = 0; i < 3; ++i) {
            // The CSV's digits: a relative 1e-6 of slack for the printed state.
            REQUIRE(std::abs(tau.torque[i]) <= limit * (1.0 + 1e-6));
            CHECK(std::abs(num(ctau + static_cast<std::size_t>(i))) <= limit);
        }
        peak = std::max(peak, tau.torque.cwiseAbs().maxCoeff());
        x.emplace_back(p.x * unit, p.y * unit, p.phi);
        t.push_back(num(ct));
        mode.push_back(md);
    }
    CHECK(peak > 0.99 * limit);  // the limit binds
    // Finite differences of the poses (100 Hz) give the same rates as the CSV's to the
    // difference error, and torques within the limit but for it.
    int checked = 0, within = 0;
    for (std::size_t j = 1; j + 1 < x.size(); ++j) {
        const double h = t[j + 1] - t[j];
        if (mode[j - 1] != mode[j + 1] || std::abs(h - (t[j] - t[j - 1])) > 1e-6) continue;
        const Eigen::Vector3d v = (x[j + 1] - x[j - 1]) / (2 * h), a = (x[j + 1] - 2 * x[j] + x[j - 1]) / (h * h);
        const Pose p{x[j][0] / unit, x[j][1] / unit, x[j][2]};
        const ModeTorques& tau = inverse_dynamics(model, data, p, v, a, Eigen::Vector3d::Zero())[mode[j] - 1];
        REQUIRE(tau.valid());
        if (tau.torque.cwiseAbs().maxCoeff() <= 1.02 * limit) ++within;
        ++checked;
    }
    REQUIRE(checked > 500);
    CHECK(within >= 0.97 * checked);
    const nlohmann::json plan = nlohmann::json::parse(slurp(dir / "p.json"));
    for (const auto& peak_i : plan["trajectory"]["max_abs_torque"]) CHECK(peak_i.get<double>() <= limit);
}

// Planned without a torque margin, this query's second motion grazed the static limit
// between its samples (actuator 1 needed 3.0000018 N m at rest against 3 N m in mode 8)
// and no timing could give it a trajectory; the planner's checks now hold static torques
// 1 % inside the limit (PlanningSettings::torque_margin).
TEST_CASE("vam plan --trajectory times a path planned within the static torque margin",
          "[cli][dynamics][torque][planner]") {
    const fs::path dir = setup("static");
    REQUIRE(run_vam("plan --geometry upright.json --start 3.446,0.296,6.2 --goal 7.423,3.863,22.3 --iterations 300 "
                    "--trajectory t.csv --out p.json",
                    dir) == 0);
    const auto rows = read_csv(slurp(dir / "t.csv"));
    REQUIRE(rows.size() > 10);
    auto col = [&](const std::string& name) {
        const auto it = std::find(rows[0].begin(), rows[0].end(), name);
        REQUIRE(it != rows[0].end());
        return static_cast<std::size_t>(it - rows[0].begin());
    };
    const std::size_t cx = col("x"), cy = col("y"), cphi = col("phi_deg"), cmode = col("mode"), ctau = col("tau1");
    const Geometry g = upright_geometry();
    const Mechanism m(g);
    const DynamicsModel model(m);
    DynamicsData data;
    const double limit = (*g.dynamics->max_torque)[0];
    for (std::size_t r = 1; r < rows.size(); ++r) {
        const auto& f = rows[r];
        const Pose p{std::stod(f[cx]), std::stod(f[cy]), deg_to_rad(std::stod(f[cphi]))};
        const ModeTorques st = static_torques(model, data, p, ActuatingMode::from_number(std::stoi(f[cmode])),
                                              Eigen::Vector3d::Zero());
        REQUIRE(st.valid());
        // At rest every sample's pose is within the limit (the CSV's digits: 1e-6 of slack).
        REQUIRE(st.torque.cwiseAbs().maxCoeff() < limit * (1.0 + 1e-6));
        for (int i = 0; i < 3; ++i) CHECK(std::abs(std::stod(f[ctau + static_cast<std::size_t>(i)])) <= limit);
    }
}

TEST_CASE("a pose the motors cannot hold is said to be so, mode by mode, with the load's share of the limit",
          "[cli][dynamics][torque][planner]") {
    const fs::path dir = scratch_dir("cli_torque_limits", "unheld");
    // Twenty times the payload: at the demonstration's start no mode holds it.
    nlohmann::json j = nlohmann::json::parse(slurp(fs::path(VAM_SOURCE_DIR) / "examples/geometries/tabletop.json"));
    j["dynamics"]["gravity"] = {0.0, -9.81};
    j["dynamics"]["payload"]["mass"] = 10.0;
    std::ofstream(dir / "heavy.json") << j.dump(2);
    REQUIRE(run_vam("plan --geometry heavy.json --iterations 100 --out p.json", dir) == 3);
    const std::string err = slurp(dir / "stderr.txt");
    INFO(err);
    REQUIRE(err.find("valid in no actuating mode") != std::string::npos);
    CHECK(err.find(": valid") == std::string::npos);  // no mode reads "valid" when none is
    // Each mode's share is vam indices' static_torque_ratio at that pose, in per cent.
    std::ofstream(dir / "start.csv") << "x,y,phi_deg,mode\n4.2,0.25,10,0\n";
    REQUIRE(run_vam("indices --geometry heavy.json --input start.csv", dir) == 0);
    const auto rows = read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(rows.size() == 9);
    const auto column = std::find(rows[0].begin(), rows[0].end(), "static_torque_ratio") - rows[0].begin();
    REQUIRE(static_cast<std::size_t>(column) < rows[0].size());
    for (std::size_t r = 1; r < rows.size(); ++r) {
        const double ratio = std::stod(rows[r].at(static_cast<std::size_t>(column)));
        REQUIRE(ratio >= 1.0);
        char expected[96];
        std::snprintf(expected, sizeof expected, "mode %zu: ", r);
        const auto at = err.find(expected);
        REQUIRE(at != std::string::npos);
        const std::string part = err.substr(at, err.find(';', at) - at);
        char share[64];
        std::snprintf(share, sizeof share, "the static load needs %.6g %%", 100.0 * ratio);
        CHECK_THAT(part, Catch::Contains(share));
    }
}

}  // namespace test_cli_torque_limits
