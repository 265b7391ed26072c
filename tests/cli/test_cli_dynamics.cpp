// vam indices with a torque limit: the static_torque_ratio column after the others,
// equal to the library's static torques over the limit; without one, no new column.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "vam/dynamics/dynamics.hpp"

namespace test_cli_dynamics {

using namespace vam;
using namespace vam::test;

namespace {

const char* kLoaded = R"({"dynamics": {"length_unit_m": 0.05, "proximal": {"mass": 0.25}, "distal": {"mass": 0.2},
  "platform": {"mass": 0.5}, "gravity": [0.0, -9.81], "max_torque": 0.3}})";

void write(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

}  // namespace

TEST_CASE("vam indices: static_torque_ratio with a torque limit", "[cli][dynamics][indices]") {
    const fs::path dir = scratch_dir("cli_dynamics", "indices_ratio");
    write(dir / "loaded.json", kLoaded);
    write(dir / "poses.csv", "x,y,phi_deg,mode\n5,2.9,10,0\n4.2,3.3,-20,0\n100,100,0,3\n");
    REQUIRE(run_vam("indices --geometry loaded.json --input poses.csv", dir) == 0);
    const auto rows = read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(rows.size() == 1 + 8 + 8 + 1);
    REQUIRE(rows[0] == std::vector<std::string>{"x", "y", "phi_deg", "mode", "reachable", "inv_kappa", "psi_deg",
                                                "valid", "static_torque_ratio"});
    const Mechanism m(Geometry::from_json(kLoaded));
    const DynamicsModel model(m);
    DynamicsData data;
    int over = 0;
    for (std::size_t r = 1; r + 1 < rows.size(); ++r) {
        const auto& f = rows[r];
        const Pose pose{std::stod(f[0]), std::stod(f[1]), std::stod(f[2]) * M_PI / 180.0};
        const ModeTorques t =
            static_torques(model, data, pose, ActuatingMode::from_number(std::stoi(f[3])), Eigen::Vector3d::Zero());
        INFO("row " << r);
        if (f.size() == 8) {  // empty: no static torques (a parallel singularity of the mode)
            REQUIRE_FALSE(t.valid());
            continue;
        }
        REQUIRE(t.valid());
        const double ratio = std::stod(f.at(8));
        REQUIRE(ratio == Approx(t.torque.cwiseAbs().maxCoeff() / 0.3).epsilon(1e-9));
        if (ratio >= 1.0) {
            REQUIRE(f[7] == "0");
            ++over;
        }
    }
    REQUIRE(over > 0);
    // Unreachable: no torques exist, the field is empty.
    REQUIRE(rows.back().size() == 8);  // the trailing empty field
    REQUIRE(rows.back()[4] == "0");
}

TEST_CASE("vam indices: no dynamics object, no new column", "[cli][dynamics][indices]") {
    const fs::path dir = scratch_dir("cli_dynamics", "indices_plain");
    write(dir / "poses.csv", "x,y,phi_deg,mode\n5,2.9,10,0\n");
    REQUIRE(run_vam("indices --input poses.csv", dir) == 0);
    const auto rows = read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(rows[0].size() == 8);
    REQUIRE(rows[0].back() == "valid");
}

TEST_CASE("vam plan --schedule time: never slower than the default, recorded in plan.json",
          "[cli][dynamics][schedule]") {
    const fs::path dir = scratch_dir("cli_dynamics", "schedule_time");
    write(dir / "along.csv", "x,y,phi_deg\n4.6,2.6,12\n5.2,3.0,18\n5.5,2.7,22\n5.0,2.4,5\n");
    const std::string common = "plan --along along.csv --switch-duration 0.1 --trajectory t.csv ";
    REQUIRE(run_vam(common + "--out default.json", dir) == 0);
    REQUIRE(run_vam(common + "--schedule time --out time.json", dir) == 0);
    const auto plain = nlohmann::json::parse(slurp(dir / "default.json"));
    const auto timed = nlohmann::json::parse(slurp(dir / "time.json"));
    CHECK_FALSE(plain.contains("schedule"));  // the default output is unchanged
    const auto& s = timed.at("schedule");
    CHECK(s.at("criterion") == "time");
    CHECK(s.at("default_duration_s").get<double>() == Approx(plain.at("trajectory").at("duration_s").get<double>()));
    CHECK(s.at("duration_s").get<double>() <= s.at("default_duration_s").get<double>());
    CHECK(timed.at("trajectory").at("duration_s").get<double>() == Approx(s.at("duration_s").get<double>()));
    CHECK(run_vam(common + "--schedule fastest --out bad.json", dir) != 0);
}

}  // namespace test_cli_dynamics
