// `vam design` (docs/conventions.md section 10): the outputs and their shape, a best geometry that
// `--geometry` accepts, exit status 3 naming the bad value, nothing written then.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using vam::test::slurp;

namespace {

fs::path scratch(const std::string& name) { return vam::test::scratch_dir("test_cli_design", name); }

const std::string kSmall = "--budget 16 --global-grid 41 --local-grid 41 --seed 5 --out best.json --report report.json";

}  // namespace

TEST_CASE("vam design writes the best geometry, the report and two SVGs", "[cli][design]") {
    const fs::path dir = scratch("run");
    std::ofstream(dir / "design.json") << R"({"phi_step": 5})";
    REQUIRE(vam::test::run_vam("design --design design.json " + kSmall, dir) == 0);
    const auto report = nlohmann::json::parse(slurp(dir / "report.json"));
    for (const char* who : {"best", "default"}) {
        INFO(who);
        const auto& r = report.at(who);
        CHECK(r.at("variables").at("proximal_length").is_number());
        CHECK(r.at("variables").at("platform_radius").is_number());
        CHECK(r.at("rdw").at("center").size() == 2);
        CHECK(r.at("rdw").at("radius").get<double>() > 0.0);
        for (const char* k : {"1", "2", "3", "4", "5", "6", "7", "8", "VAM"}) {
            CHECK(r.at("table3").at(k).get<double>() <= r.at("table3").at("VAM").get<double>() + 1e-12);
        }
    }
    CHECK(report.at("best").at("rdw").at("radius").get<double>() >= report.at("default").at("rdw").at("radius").get<double>());
    CHECK(report.at("settings").at("grid_step").get<double>() <= 0.01);
    CHECK(report.at("settings").at("seed") == 5);
    CHECK(report.at("settings").at("criterion") == "both");
    const auto& evaluations = report.at("evaluations");
    CHECK(evaluations.at("count").get<int>() == static_cast<int>(evaluations.at("best_radius").size()));
    CHECK(evaluations.at("count").get<int>() <= 16);
    CHECK(slurp(dir / "report-convergence.svg").find("<svg") != std::string::npos);
    CHECK(slurp(dir / "report-rdw.svg").find("<svg") != std::string::npos);
    CHECK(slurp(dir / "stderr.txt").find("evaluations, best radius") != std::string::npos);
    // The best geometry is a geometry file, with the elbow limit used.
    const auto best = nlohmann::json::parse(slurp(dir / "best.json"));
    CHECK(best.at("joint_limits").at("elbow").size() >= 2);
    std::ofstream(dir / "poses.csv") << "x,y,phi_deg,mode\n5,2.9,15,0\n";
    CHECK(vam::test::run_vam("indices --geometry best.json < poses.csv", dir) == 0);
    // Deterministic for a seed.
    const fs::path again = scratch("again");
    std::ofstream(again / "design.json") << R"({"phi_step": 5})";
    REQUIRE(vam::test::run_vam("design --design design.json " + kSmall, again) == 0);
    CHECK(slurp(again / "best.json") == slurp(dir / "best.json"));
}

TEST_CASE("vam design: bad input is status 3 naming the value, and writes nothing", "[cli][design]") {
    const fs::path dir = scratch("bad");
    std::ofstream(dir / "bounds.json") << R"({"variables": {"proximal_length": [5, 1]}})";
    std::ofstream(dir / "unknown.json") << R"({"grid": 3})";
    const std::pair<std::string, std::string> cases[] = {
        {"--budget 0", "budget"},
        {"--criterion speed", "criterion"},
        {"--design bounds.json", "proximal_length"},
        {"--design unknown.json", "grid"},
        {"--global-grid 5", "grid"},
        {"--threads 0", "threads"},
    };
    for (const auto& [args, field] : cases) {
        INFO(args);
        CHECK(vam::test::run_vam("design " + args + " --out best.json --report report.json", dir) == 3);
        CHECK(slurp(dir / "stderr.txt").find(field) != std::string::npos);
        CHECK(!fs::exists(dir / "best.json"));
        CHECK(!fs::exists(dir / "report.json"));
    }
    CHECK(vam::test::run_vam("design --design missing.json --out best.json --report report.json", dir) == 1);
    CHECK(vam::test::run_vam("design --report report.json", dir) == 3);  // --out is required
}
