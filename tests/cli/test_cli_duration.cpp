// `vam plan --objective duration` (docs/planner.md, "Plans chosen by duration"): plan.json
// says objective "duration" and its cost is the trajectory CSV's final time; the CSV keeps
// the velocity, acceleration and torque limits, checked by finite differences of its
// samples; a length plan's document has no objective key; a prepared roadmap plans by
// duration; bad combinations are refused naming the option.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace test_cli_duration {

using namespace vam;
using namespace vam::test;

namespace {

double value(const std::vector<std::string>& row, std::size_t i) { return std::stod(row.at(i)); }

/// The largest |k-th derivative| of the actuated joints (columns q1..q3, degrees) by
/// divided differences over k + 1 consecutive samples of one mode, times k!.
const std::string kUpright = "--geometry \"" + std::string(VAM_SOURCE_DIR) +
                             "/examples/geometries/tabletop_upright.json\" --max-joint-velocity 360 "
                             "--max-joint-acceleration 3600";

}  // namespace

TEST_CASE("vam plan --objective duration: cost is the CSV's duration and the CSV keeps every limit",
          "[cli][duration][planner]") {
    const fs::path dir = scratch_dir("cli_duration", "limits");
    REQUIRE(run_vam("plan " + kUpright + " --objective duration --iterations 300 --seed 2 --rate 200 "
                    "--out p.json --trajectory t.csv",
                    dir) == 0);
    const nlohmann::json plan = nlohmann::json::parse(slurp(dir / "p.json"));
    const auto csv = read_csv(slurp(dir / "t.csv"));
    REQUIRE(csv.size() > 20);
    CHECK(plan.at("objective") == "duration");
    const double cost = plan.at("cost").get<double>();
    CHECK(cost == plan.at("trajectory").at("duration_s").get<double>());
    CHECK(value(csv.back(), 0) == Approx(cost).epsilon(1e-9));
    CHECK(plan.at("duration").at("timed").get<int>() >= 1);
    CHECK(plan.at("duration").at("candidates").get<int>() >=
          plan.at("duration").at("timed").get<int>() + plan.at("duration").at("skipped").get<int>());
    // The limits, from the samples: velocity, acceleration (the tolerance of the other
    // trajectory tests), and the torques the CSV records within the geometry's 3 N m.
    CHECK(test::peak_csv_difference(csv, 1) <= 360.0 * 1.01);
    CHECK(test::peak_csv_difference(csv, 2) <= 3600.0 * 1.01);
    const auto& header = csv.front();
    const std::size_t tau = static_cast<std::size_t>(std::find(header.begin(), header.end(), "tau1") - header.begin());
    REQUIRE(tau + 2 < header.size());
    double peak_torque = 0.0;
    for (std::size_t j = 1; j < csv.size(); ++j)
        for (std::size_t c = tau; c < tau + 3; ++c) peak_torque = std::max(peak_torque, std::abs(value(csv[j], c)));
    CHECK(peak_torque <= 3.0 * (1.0 + 1e-6));
    CHECK(peak_torque > 0.0);
}

TEST_CASE("vam plan: a length plan's document has no objective, a duration plan's is no slower",
          "[cli][duration][planner]") {
    const fs::path dir = scratch_dir("cli_duration", "length");
    REQUIRE(run_vam("plan --iterations 300 --out l.json --trajectory l.csv", dir) == 0);
    REQUIRE(run_vam("plan --iterations 300 --objective duration --out d.json --trajectory d.csv", dir) == 0);
    const nlohmann::json l = nlohmann::json::parse(slurp(dir / "l.json"));
    const nlohmann::json d = nlohmann::json::parse(slurp(dir / "d.json"));
    CHECK_FALSE(l.contains("objective"));
    CHECK_FALSE(l.contains("duration"));
    CHECK(l.at("cost").get<double>() == Approx(l.at("length").get<double>() + l.at("switches").get<int>()));
    CHECK(d.at("cost").get<double>() <= l.at("trajectory").at("duration_s").get<double>());
    CHECK(value(read_csv(slurp(dir / "d.csv")).back(), 0) == Approx(d.at("cost").get<double>()).epsilon(1e-9));
}

TEST_CASE("vam plan --roadmap --objective duration plans by duration, clearance is refused",
          "[cli][duration][planner]") {
    const fs::path dir = scratch_dir("cli_duration", "roadmap");
    REQUIRE(run_vam("roadmap build --samples 800 --seed 3 --out r.vamrm", dir) == 0);
    REQUIRE(run_vam("plan --roadmap r.vamrm --objective duration --out d.json --trajectory d.csv", dir) == 0);
    const nlohmann::json d = nlohmann::json::parse(slurp(dir / "d.json"));
    CHECK(d.at("objective") == "duration");
    CHECK(d.at("cost").get<double>() == d.at("trajectory").at("duration_s").get<double>());
    CHECK(run_vam("plan --roadmap r.vamrm --objective clearance --out c.json", dir) != 0);
    CHECK_THAT(slurp(dir / "stderr.txt"), Catch::Contains("--objective") && Catch::Contains("duration"));
}

TEST_CASE("vam plan --objective: an unknown name lists duration, a pose path is refused naming --objective",
          "[cli][duration][planner]") {
    const fs::path dir = scratch_dir("cli_duration", "bad");
    CHECK(run_vam("plan --objective fastest", dir) != 0);
    CHECK_THAT(slurp(dir / "stderr.txt"), Catch::Contains("--objective") && Catch::Contains("duration"));
    {
        std::ofstream poses(dir / "along.csv");
        poses << "x,y,phi_deg\n4.2,0.25,10\n7.65,3.6,10\n";
    }
    CHECK(run_vam("plan --objective duration --along along.csv --out a.json", dir) != 0);
    CHECK_THAT(slurp(dir / "stderr.txt"), Catch::Contains("--objective") && Catch::Contains("schedule by time"));
}

}  // namespace test_cli_duration
