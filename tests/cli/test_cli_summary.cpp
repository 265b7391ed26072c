// The summary line of a timed plan says what plan.json says about the motion: its
// duration, its switch holds and stops, each motor's peak torque against its limit and
// the margin, and what --schedule time gained; the numbers are checked against plan.json.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace test_cli_summary {

using namespace vam::test;

namespace {

fs::path dir_for(const std::string& name) { return vam::test::process_scratch_dir("test_cli_summary", name); }

/// The examples' table-top geometry stood upright (gravity along -y).
void write_upright(const fs::path& path) {
    nlohmann::json g = nlohmann::json::parse(slurp(fs::path(VAM_SOURCE_DIR) / "examples/geometries/tabletop.json"));
    g["dynamics"]["gravity"] = {0.0, -9.81};
    std::ofstream(path) << g.dump(1);
}

/// The number after `label` in `line`, as %.3g printed it.
double number_after(const std::string& line, const std::string& label) {
    const auto at = line.find(label);
    REQUIRE(at != std::string::npos);
    return std::stod(line.substr(at + label.size()));
}

/// `value` as the summary prints it (three significant digits).
double three_digits(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", value);
    return std::stod(text);
}

}  // namespace

TEST_CASE("the summary of a torque-limited plan gives its duration and each motor's peak against the limit",
          "[cli][summary][planner]") {
    const fs::path dir = dir_for("torques");
    write_upright(dir / "up.json");
    REQUIRE(run_vam("plan --geometry up.json --payload 0,-4.905,0 --max-joint-velocity 360 --max-joint-acceleration 3600 "
                    "--iterations 300 --trajectory t.csv --out p.json",
                    dir) == 0);
    const std::string line = slurp(dir / "stdout.txt");
    INFO(line);
    const nlohmann::json plan = nlohmann::json::parse(slurp(dir / "p.json"));
    const nlohmann::json& t = plan.at("trajectory");
    CHECK(number_after(line, "; motion ") == three_digits(t.at("duration_s").get<double>()));
    const auto peak = t.at("max_abs_torque").get<std::vector<double>>();
    const auto limit = t.at("limits").at("max_torque").get<std::vector<double>>();
    REQUIRE(peak.size() == 3);
    const auto at = line.find("; peak torque ");
    REQUIRE(at != std::string::npos);
    double printed[3];
    REQUIRE(std::sscanf(line.c_str() + at, "; peak torque %lf, %lf, %lf", &printed[0], &printed[1], &printed[2]) == 3);
    double margin = 1.0;
    for (int i = 0; i < 3; ++i) {
        CHECK(printed[i] == three_digits(peak[i]));
        CHECK(peak[i] <= limit[i] * (1.0 + 1e-9));
        margin = std::min(margin, 1.0 - peak[i] / limit[i]);
    }
    CHECK(number_after(line, " of ") == three_digits(limit[0]));
    char expected[32];
    std::snprintf(expected, sizeof expected, "margin %.2g %%", 100.0 * margin);
    CHECK(line.find(expected) != std::string::npos);
    CHECK((line.find("the torque limit binds") != std::string::npos) == (margin < 0.05));
}

TEST_CASE("the summary of a kinematic plan gives its duration and switch holds without torques",
          "[cli][summary][planner]") {
    const fs::path dir = dir_for("kinematic");
    REQUIRE(run_vam("plan --iterations 300 --trajectory t.csv --schedule time --out p.json", dir) == 0);
    const std::string line = slurp(dir / "stdout.txt");
    INFO(line);
    const nlohmann::json plan = nlohmann::json::parse(slurp(dir / "p.json"));
    const nlohmann::json& t = plan.at("trajectory");
    CHECK(number_after(line, "; motion ") == three_digits(t.at("duration_s").get<double>()));
    const std::size_t holds = t.at("switch_events").size();
    if (holds > 0) CHECK(line.find(std::to_string(holds) + " switch hold") != std::string::npos);
    CHECK(line.find("peak torque") == std::string::npos);
    const nlohmann::json& schedule = plan.at("schedule");
    CHECK(number_after(line, "; --schedule time: ") == three_digits(schedule.at("duration_s").get<double>()));
    CHECK(number_after(line, " s against ") == three_digits(schedule.at("default_duration_s").get<double>()));
}

TEST_CASE("under the duration objective the summary gives the duration in seconds and names the options it ignores",
          "[cli][summary][planner]") {
    const fs::path dir = dir_for("duration");
    REQUIRE(run_vam("plan --objective duration --iterations 300 --switch-cost 3 --max-joint-velocity 90 --out p.json", dir) == 0);
    const std::string line = slurp(dir / "stdout.txt");
    const std::string err = slurp(dir / "stderr.txt");
    INFO(line << err);
    const nlohmann::json plan = nlohmann::json::parse(slurp(dir / "p.json"));
    CHECK(plan.at("objective") == "duration");
    char expected[64];
    std::snprintf(expected, sizeof expected, ": duration %.6g s (length ", plan.at("cost").get<double>());
    CHECK(line.find(expected) != std::string::npos);
    // The switch cost weighs nothing here; the timing limits do, though no trajectory is written.
    CHECK(err.find("--switch-cost has no effect with --objective duration") != std::string::npos);
    CHECK(err.find("--max-joint-velocity") == std::string::npos);
    // The length objective's summary is unchanged, and its timing options without a trajectory are named.
    REQUIRE(run_vam("plan --iterations 300 --max-joint-velocity 90 --out q.json", dir) == 0);
    CHECK(slurp(dir / "stdout.txt").find(": cost ") != std::string::npos);
    CHECK(slurp(dir / "stderr.txt").find("--max-joint-velocity has no effect without") != std::string::npos);
}

}  // namespace test_cli_summary
