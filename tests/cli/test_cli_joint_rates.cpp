// vam plan --trajectory with limits per joint: --max-joint-velocity (and acceleration,
// jerk) take one number or three; the geometry's actuator_limits are the defaults and the
// options replace them; plan.json shows the limits in force per joint; the CSV's joint
// rates (by finite differences) keep each joint within its own limit, the lowered one
// binding; bad values exit 3 naming the option (and the joint).

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace test_cli_joint_rates {

using namespace vam::test;

namespace {

const std::string kQuery = "plan --start 4.2,0.25,10 --goal 7.65,3.6,10 --iterations 300 --seed 7 ";

// Largest |dq_i/dt| over consecutive rows of one mode (degrees per second).
std::array<double, 3> peak_rates(const fs::path& csv) {
    const auto rows = read_csv(slurp(csv));
    REQUIRE(rows.size() > 10);
    const auto col = [&](const std::string& name) {
        const auto it = std::find(rows[0].begin(), rows[0].end(), name);
        REQUIRE(it != rows[0].end());
        return static_cast<std::size_t>(it - rows[0].begin());
    };
    const std::size_t t = col("t"), mode = col("mode");
    const std::array<std::size_t, 3> q{col("q1"), col("q2"), col("q3")};
    std::array<double, 3> out{};
    for (std::size_t r = 2; r < rows.size(); ++r) {
        const double dt = std::stod(rows[r][t]) - std::stod(rows[r - 1][t]);
        if (rows[r][mode] != rows[r - 1][mode] || !(dt > 1e-6)) continue;
        for (int i = 0; i < 3; ++i)
            out[static_cast<std::size_t>(i)] =
                std::max(out[static_cast<std::size_t>(i)],
                         std::abs(std::stod(rows[r][q[static_cast<std::size_t>(i)]]) - std::stod(rows[r - 1][q[static_cast<std::size_t>(i)]])) / dt);
    }
    return out;
}

nlohmann::json limits_of(const fs::path& plan) {
    return nlohmann::json::parse(slurp(plan)).at("trajectory").at("limits");
}

}  // namespace

TEST_CASE("vam plan --max-joint-velocity with three numbers keeps each joint within its own",
          "[cli][trajectory][planner]") {
    const fs::path dir = scratch_dir("cli_joint_rates", "velocity");
    REQUIRE(run_vam(kQuery + "--trajectory equal.csv --out equal.json", dir) == 0);
    REQUIRE(run_vam(kQuery + "--max-joint-velocity 45,45,45 --trajectory three.csv --out three.json", dir) == 0);
    // Three equal numbers are the one number, to the byte.
    CHECK(slurp(dir / "equal.csv") == slurp(dir / "three.csv"));
    const std::array<double, 3> p0 = peak_rates(dir / "equal.csv");
    CHECK(limits_of(dir / "equal.json").at("max_joint_velocity_deg_s") == nlohmann::json({45.0, 45.0, 45.0}));
    CHECK(limits_of(dir / "equal.json").at("max_velocity_deg_s") == 45.0);
    for (int joint = 0; joint < 3; ++joint) {
        std::array<double, 3> limits{45.0, 45.0, 45.0};
        limits[static_cast<std::size_t>(joint)] = std::round(0.5 * p0[static_cast<std::size_t>(joint)]);
        const std::string value = std::to_string(limits[0]) + "," + std::to_string(limits[1]) + "," + std::to_string(limits[2]);
        REQUIRE(run_vam(kQuery + "--max-joint-velocity " + value + " --trajectory low.csv --out low.json", dir) == 0);
        const nlohmann::json shown = limits_of(dir / "low.json");
        CHECK(shown.at("max_joint_velocity_deg_s") == nlohmann::json(limits));
        CHECK(shown.at("max_velocity_deg_s") == 45.0);  // the largest: every joint within it
        const std::array<double, 3> p = peak_rates(dir / "low.csv");
        CAPTURE(joint, p[0], p[1], p[2], limits[0], limits[1], limits[2]);
        for (int i = 0; i < 3; ++i) CHECK(p[static_cast<std::size_t>(i)] <= 1.01 * limits[static_cast<std::size_t>(i)]);
        // The timing keeps 97 % of the limits (limit_fraction): the lowered joint reaches it.
        CHECK(p[static_cast<std::size_t>(joint)] >= 0.95 * limits[static_cast<std::size_t>(joint)]);
        CHECK(nlohmann::json::parse(slurp(dir / "low.json")).at("trajectory").at("duration_s").get<double>() >=
              nlohmann::json::parse(slurp(dir / "equal.json")).at("trajectory").at("duration_s").get<double>());
    }
}

TEST_CASE("the geometry's actuator_limits are the timing's defaults and the options replace them",
          "[cli][trajectory][planner]") {
    const fs::path dir = scratch_dir("cli_joint_rates", "geometry");
    std::ofstream(dir / "limited.json")
        << R"({"actuator_limits": {"max_velocity_deg_s": [45, 30, 45], "max_acceleration_deg_s2": 80, "max_jerk_deg_s3": [3000, 2500, 3000]}})";
    REQUIRE(run_vam(kQuery + "--geometry limited.json --trajectory g.csv --out g.json", dir) == 0);
    const nlohmann::json g = limits_of(dir / "g.json");
    CHECK(g.at("max_joint_velocity_deg_s") == nlohmann::json({45.0, 30.0, 45.0}));
    CHECK(g.at("max_joint_acceleration_deg_s2") == nlohmann::json({80.0, 80.0, 80.0}));
    CHECK(g.at("max_joint_jerk_deg_s3") == nlohmann::json({3000.0, 2500.0, 3000.0}));
    CHECK(g.at("max_jerk_deg_s3") == 3000.0);
    const std::array<double, 3> p = peak_rates(dir / "g.csv");
    CHECK(p[1] <= 30.0 * 1.01);
    // The command line replaces the file's limit it names, and only that one.
    REQUIRE(run_vam(kQuery + "--geometry limited.json --max-joint-velocity 40 --max-joint-jerk 0 --out o.json "
                             "--trajectory o.csv",
                    dir) == 0);
    const nlohmann::json o = limits_of(dir / "o.json");
    CHECK(o.at("max_joint_velocity_deg_s") == nlohmann::json({40.0, 40.0, 40.0}));
    CHECK(o.at("max_joint_acceleration_deg_s2") == nlohmann::json({80.0, 80.0, 80.0}));
    CHECK(o.at("max_joint_jerk_deg_s3").is_null());
    // The file's values are held to the options' bounds, named by their key.
    std::ofstream(dir / "slow.json") << R"({"actuator_limits": {"max_velocity_deg_s": [45, 0.01, 45]}})";
    CHECK(run_vam(kQuery + "--geometry slow.json --trajectory s.csv", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("--geometry actuator_limits.max_velocity_deg_s[1]: below the bound 0.1") !=
          std::string::npos);
    // Bad values in the file are named by key.
    const std::vector<std::pair<std::string, std::string>> bad = {
        {R"({"actuator_limits": {"max_velocity_deg_s": [45, 45]}})", "actuator_limits.max_velocity_deg_s"},
        {R"({"actuator_limits": {"max_velocity_deg_s": [45, -1, 45]}})", "actuator_limits.max_velocity_deg_s[1]"},
        {R"({"actuator_limits": {"max_acceleration_deg_s2": "fast"}})", "actuator_limits.max_acceleration_deg_s2"},
        {R"({"actuator_limits": {"max_jerk_deg_s3": [100, 0, 100]}})", "actuator_limits.max_jerk_deg_s3[1]"},
        {R"({"actuator_limits": {"max_speed": 3}})", "actuator_limits.max_speed"},
    };
    for (const auto& [text, key] : bad) {
        std::ofstream(dir / "bad.json") << text;
        CAPTURE(text);
        CHECK(run_vam(kQuery + "--geometry bad.json", dir) == 3);
        CHECK(slurp(dir / "stderr.txt").find(key + ":") != std::string::npos);
    }
}

TEST_CASE("bad per-joint limits exit 3 naming the option", "[cli][trajectory][planner]") {
    const fs::path dir = scratch_dir("cli_joint_rates", "bad");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"--max-joint-velocity 45,45", "--max-joint-velocity: expected one number (every joint) or three"},
        {"--max-joint-velocity 45,45,45,45", "--max-joint-velocity: expected one number (every joint) or three"},
        {"--max-joint-velocity -5", "--max-joint-velocity: below the bound 0.1"},
        {"--max-joint-velocity 45,-5,45", "--max-joint-velocity Q2: below the bound 0.1"},
        {"--max-joint-velocity nan", "--max-joint-velocity: must be a decimal number"},
        {"--max-joint-velocity 45,45,nan", "--max-joint-velocity Q3: must be a decimal number"},
        {"--max-joint-acceleration fast", "--max-joint-acceleration: must be a decimal number"},
        {"--max-joint-acceleration 90,,90", "--max-joint-acceleration Q2: must be a decimal number"},
        {"--max-joint-jerk 100,0,100", "--max-joint-jerk Q2: must be positive when another joint has a limit"},
    };
    for (const auto& [args, message] : cases) {
        CAPTURE(args);
        CHECK(run_vam(kQuery + args + " --trajectory t.csv --out p.json", dir) == 3);
        CHECK(slurp(dir / "stderr.txt").find(message) != std::string::npos);
        CHECK_FALSE(fs::exists(dir / "t.csv"));
        CHECK_FALSE(fs::exists(dir / "p.json"));
    }
}

}  // namespace test_cli_joint_rates
