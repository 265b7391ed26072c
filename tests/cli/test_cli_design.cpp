// `vam design` (docs/conventions.md section 10): the outputs and their shape, a best geometry that
// `--geometry` accepts, exit status 3 naming the bad value, nothing written then.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace test_cli_design {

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
    std::ofstream(dir / "psi.json") << R"({"thresholds": {"max_psi_deg": 95}})";
    std::ofstream(dir / "range.json") << R"({"phi_range": [25, 5]})";
    std::ofstream(dir / "step.json") << R"({"phi_step": 0})";
    std::ofstream(dir / "kappa.json") << R"({"thresholds": {"min_inv_kappa": 2}})";
    std::ofstream(dir / "limits.json") << R"({"joint_limits": {"elbow": [10, 5, 3]}})";
    std::ofstream(dir / "nested.json") << R"({"geometry": {"joint_limits": {"elbow": [10, 5, 3]}}})";
    // Each message names what the user typed: the flag, or the file and its key.
    const std::pair<std::string, std::string> cases[] = {
        {"--budget 0", "invalid input: --budget: "},
        {"--criterion speed", "invalid input: --criterion: "},
        {"--design bounds.json", "invalid input: bounds.json.variables.proximal_length: "},
        {"--design unknown.json", "invalid input: unknown.json.grid: unknown key"},
        {"--design psi.json", "invalid input: psi.json.thresholds.max_psi_deg: "},
        {"--design range.json", "invalid input: range.json.phi_range: "},
        {"--design step.json", "invalid input: step.json.phi_step: "},
        {"--design kappa.json", "invalid input: kappa.json.thresholds.min_inv_kappa: must lie in [0, 1), got 2"},
        // A limit is named where the file has it: beside "geometry" or inside it.
        {"--design limits.json", "invalid input: limits.json.joint_limits.elbow[0]: "},
        {"--design nested.json", "invalid input: nested.json.geometry.joint_limits.elbow[0]: "},
        {"--global-grid 5", "invalid input: --global-grid: "},
        {"--local-grid 5", "invalid input: --local-grid: "},
        {"--global-grid 5 --local-grid 5", "invalid input: --global-grid: "},
        {"--threads 0", "invalid input: --threads: "},
    };
    for (const auto& [args, message] : cases) {
        INFO(args);
        CHECK(vam::test::run_vam("design " + args + " --out best.json --report report.json", dir) == 3);
        CHECK_THAT(slurp(dir / "stderr.txt"), Catch::Contains(message));
        CHECK(!fs::exists(dir / "best.json"));
        CHECK(!fs::exists(dir / "report.json"));
    }
    // A final step too fine for the largest design's box is refused before the search,
    // and named as the file has it.
    std::ofstream(dir / "fine.json") << R"({"final_step": 1e-9, "phi_step": 5})";
    CHECK(vam::test::run_vam("design --design fine.json --budget 2 --global-grid 21 --local-grid 21 --out best.json "
                             "--report report.json",
                             dir) == 3);
    CHECK_THAT(slurp(dir / "stderr.txt"), Catch::Contains("invalid input: fine.json.final_step: a step of 1e-09"));
    CHECK(!fs::exists(dir / "best.json"));
    CHECK(vam::test::run_vam("design --design missing.json --out best.json --report report.json", dir) == 1);
    CHECK(vam::test::run_vam("design --report report.json", dir) == 3);  // --out is required
}

TEST_CASE("vam design: the messages docs/design.md quotes are the program's", "[cli][design]") {
    const fs::path dir = scratch("doc_messages");
    std::ofstream(dir / "d.json") << R"({"variables": {"proximal_length": [5, 1]}})";
    const std::string doc = slurp(fs::path(VAM_SOURCE_DIR) / "docs/design.md");
    const std::pair<std::string, std::string> quoted[] = {
        {"--budget 0", "vam: invalid input: --budget: must lie in [1, 100000] evaluations, got 0"},
        {"--design d.json", "vam: invalid input: d.json.variables.proximal_length: must be a number (fixed) or "
                            "[lo, hi] (free) with lo < hi, got [5, 1]"},
    };
    for (const auto& [args, message] : quoted) {
        INFO(args);
        CHECK_THAT(doc, Catch::Contains("`" + message + "`"));
        CHECK(vam::test::run_vam("design " + args + " --out best.json --report report.json", dir) == 3);
        CHECK(slurp(dir / "stderr.txt") == message + "\n");
    }
}

}  // namespace test_cli_design
