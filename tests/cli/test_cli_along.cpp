// vam plan --along FILE, which needs no planner: these cases run in every tree, the
// planner-off one included (docs/building.md, "Without the planner"). The path written
// is checked against the file it was given (its poses, in order, at its ends), the
// trajectory against the path's ends, and bad input by its exit status and the words
// that name it. Without the planner, a plan that is not along a given path is refused
// naming --along.

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace test_cli_along {

using namespace vam::test;

namespace {

constexpr int kInvalidInput = 3;

// The demonstration's ends and a pose between them (x, y, phi_deg).
const std::vector<std::array<double, 3>> kLine = {{4.2, 0.25, 10.0}, {5.925, 1.925, 10.0}, {7.65, 3.6, 10.0}};

std::string poses_csv(const std::vector<std::array<double, 3>>& poses) {
    std::string text = "x,y,phi_deg\n";
    for (const auto& p : poses)
        text += std::to_string(p[0]) + "," + std::to_string(p[1]) + "," + std::to_string(p[2]) + "\n";
    return text;
}

bool at(const nlohmann::json& w, const std::array<double, 3>& p) {
    return std::abs(w.at("x").get<double>() - p[0]) < 1e-9 && std::abs(w.at("y").get<double>() - p[1]) < 1e-9 &&
           std::abs(w.at("phi_deg").get<double>() - p[2]) < 1e-9;
}

}  // namespace

TEST_CASE("vam plan --along schedules the poses of its file and times them", "[cli][along]") {
    const fs::path dir = process_scratch_dir("cli_along", "schedules");
    spit(dir / "poses.csv", poses_csv(kLine));
    REQUIRE(run_vam("plan --along poses.csv --out plan.json --trajectory motion.csv --svg plan.svg", dir) == 0);
    const nlohmann::json plan = nlohmann::json::parse(slurp(dir / "plan.json"));
    CHECK(plan.at("status") == "solved");
    CHECK(plan.at("planner") == "schedule");
    CHECK(plan.at("simplified") == false);
    const nlohmann::json& w = plan.at("waypoints");
    REQUIRE(w.size() >= kLine.size());
    CHECK(at(w.front(), kLine.front()));
    CHECK(at(w.back(), kLine.back()));
    // Every given pose is a waypoint, in the file's order.
    std::size_t next = 0;
    for (const nlohmann::json& p : w)
        if (next < kLine.size() && at(p, kLine[next])) ++next;
    CHECK(next == kLine.size());
    // The switches the document counts are the waypoints' changes of mode.
    int switches = 0;
    for (std::size_t i = 1; i < w.size(); ++i) switches += w[i].at("mode") != w[i - 1].at("mode");
    CHECK(plan.at("switches") == switches);
    CHECK(switches >= 1);  // the ends share no mode
    CHECK(plan.at("trajectory").at("duration_s").get<double>() > 0.0);

    // The trajectory starts and ends at the path's ends.
    const auto rows = read_csv(slurp(dir / "motion.csv"));
    REQUIRE(rows.size() > 2);
    const std::vector<std::string>& h = rows.front();
    const auto column = [&](const std::string& name) {
        for (std::size_t i = 0; i < h.size(); ++i)
            if (h[i] == name) return static_cast<int>(i);
        return -1;
    };
    const int x = column("x"), y = column("y"), phi = column("phi_deg");
    REQUIRE(x >= 0);
    REQUIRE(y >= 0);
    REQUIRE(phi >= 0);
    for (const auto& [row, pose] : {std::pair{rows[1], kLine.front()}, std::pair{rows.back(), kLine.back()}}) {
        CHECK(std::stod(row[x]) == Approx(pose[0]).margin(1e-6));
        CHECK(std::stod(row[y]) == Approx(pose[1]).margin(1e-6));
        CHECK(std::stod(row[phi]) == Approx(pose[2]).margin(1e-6));
    }
    CHECK(slurp(dir / "plan.svg").find("<svg") != std::string::npos);
}

TEST_CASE("vam plan --along names the line of a pose that cannot carry the path", "[cli][along]") {
    const fs::path dir = process_scratch_dir("cli_along", "bad_pose");
    spit(dir / "poses.csv", poses_csv({kLine[0], kLine[1], {100.0, 100.0, 0.0}, kLine[2]}));
    CHECK(run_vam("plan --along poses.csv --out plan.json", dir) == kInvalidInput);
    CHECK(slurp(dir / "stderr.txt").find("poses.csv line 4") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "plan.json"));
}

TEST_CASE("vam plan --along refuses what does not go with a given path naming the option", "[cli][along]") {
    const fs::path dir = process_scratch_dir("cli_along", "refused");
    spit(dir / "poses.csv", poses_csv(kLine));
    CHECK(run_vam("plan --along poses.csv --start 4.2,0.25,10 --goal 7.65,3.6,10 --out plan.json", dir) == kInvalidInput);
    CHECK(slurp(dir / "stderr.txt").find("--along") != std::string::npos);
    CHECK(run_vam("plan --along poses.csv --objective duration --out plan.json", dir) == kInvalidInput);
    CHECK(slurp(dir / "stderr.txt").find("--objective") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "plan.json"));
}

TEST_CASE("vam plan without the planner plans only along a given path", "[cli][along]") {
    if (has_planner()) return;
    const fs::path dir = process_scratch_dir("cli_along", "no_planner");
    CHECK(run_vam("plan --start 4.2,0.25,10 --goal 7.65,3.6,10 --out plan.json", dir) == kInvalidInput);
    const std::string err = slurp(dir / "stderr.txt");
    CHECK(err.find("--start") != std::string::npos);
    CHECK(err.find("--along") != std::string::npos);
    CHECK(run_vam("plan --out plan.json", dir) == kInvalidInput);  // the demonstration needs the planner
    CHECK(slurp(dir / "stderr.txt").find("--along") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "plan.json"));
}

}  // namespace test_cli_along
