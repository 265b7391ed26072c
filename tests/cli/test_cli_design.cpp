// `vam design` (docs/conventions.md section 10): the outputs and their shape, a best geometry that
// `--geometry` accepts, exit status 3 naming the bad value, nothing written then.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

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
    CHECK(slurp(dir / "stderr.txt").find("evaluations (global stage, grid 41), best radius so far") != std::string::npos);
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

TEST_CASE("vam design: the progress never goes down and the summary says how the search ended", "[cli][design]") {
    const fs::path dir = scratch("progress");
    std::ofstream(dir / "design.json") << R"({"phi_step": 5})";
    // Folders and names of the user's choosing: the summary names each file as written.
    fs::create_directories(dir / "out");
    REQUIRE(vam::test::run_vam("design --design design.json --budget 40 --global-grid 41 --local-grid 41 --seed 5 "
                               "--out out/best.json --report out/r.json",
                               dir) == 0);
    const std::string err = slurp(dir / "stderr.txt");
    const std::string out = slurp(dir / "stdout.txt");
    const auto report = nlohmann::json::parse(slurp(dir / "out/r.json"));
    const auto& log = report.at("evaluations").at("log");
    // Every progress line's number is the best radius of the evaluations so far, from the log.
    const std::regex line(R"(vam design: (\d+)/40 evaluations \((\w+) stage, grid (\d+)\), best radius so far ([0-9.e+-]+))");
    int lines = 0;
    double last = 0.0;
    for (auto it = std::sregex_iterator(err.begin(), err.end(), line); it != std::sregex_iterator(); ++it) {
        const int n = std::stoi((*it)[1]);
        const double shown = std::stod((*it)[4]);
        INFO((*it)[0]);
        REQUIRE(n <= static_cast<int>(log.size()));
        double best = 0.0;
        for (int i = 0; i < n; ++i) best = std::max(best, log[i].at("radius").get<double>());
        CHECK(shown == Approx(best).epsilon(1e-3));
        CHECK(log[n - 1].at("stage") == (*it)[2].str());
        CHECK(log[n - 1].at("grid").get<int>() == std::stoi((*it)[3]));
        CHECK(shown >= last);
        last = shown;
        ++lines;
    }
    CHECK(lines >= 3);
    // Each stage's end is printed with its reason, and the stages add up to the count.
    int sum = 0;
    for (const auto& stage : report.at("evaluations").at("stages")) {
        INFO(stage.dump());
        sum += stage.at("evaluations").get<int>();
        const std::string reason = stage.at("stop");
        CHECK((reason == "budget" || reason == "converged" || reason == "round-off" || reason == "skipped"));
        CHECK_THAT(err, Catch::Contains("vam design: " + stage.at("stage").get<std::string>() + " stage (grid " +
                                        std::to_string(stage.at("grid").get<int>()) + ") "));
        if (reason == "budget") CHECK(stage.at("evaluations") == stage.at("allotted"));
    }
    const int count = report.at("evaluations").at("count");
    CHECK(sum == count);
    CHECK_THAT(out, Catch::Contains("vam design: " + std::to_string(count) + " of 40 evaluations"));
    // An early stop is said, with the reason; a full run says none.
    const std::string early = report.at("evaluations").at("early_stop");
    CHECK(early.empty() == (count == 40));
    if (!early.empty()) CHECK_THAT(out, Catch::Contains("(stopped early: " + early + ")"));
    // The result names the final grid, and where it differs from the search's radius, says so.
    const double final_radius = report.at("best").at("rdw").at("radius");
    const double search_radius = report.at("evaluations").at("search_radius");
    CHECK_THAT(out, Catch::Contains("on the final grid (step "));
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", search_radius);
    const std::string search_text = b;
    std::snprintf(b, sizeof b, "%.4g", final_radius);
    if (search_text != b) CHECK_THAT(out, Catch::Contains("re-evaluated from " + search_text + " on the "));
    // Every file written is named, and every file named exists.
    CHECK_THAT(out, Catch::Contains("wrote out/best.json, out/r.json, out/r-convergence.svg and out/r-rdw.svg"));
    for (const char* f : {"out/best.json", "out/r.json", "out/r-convergence.svg", "out/r-rdw.svg"}) {
        INFO(f);
        CHECK(fs::exists(dir / f));
    }
}

TEST_CASE("vam design: a search that converges before its budget says so", "[cli][design]") {
    // One free variable on a coarse grid: the local stages reach NLopt's tolerance long
    // before a large budget.
    const fs::path dir = scratch("early");
    std::ofstream(dir / "design.json")
        << R"({"phi_step": 10, "variables": {"proximal_length": 3, "leg_length_sum": 6, "platform_radius": [2, 3]}})";
    REQUIRE(vam::test::run_vam("design --design design.json --budget 2000 --global-grid 21 --local-grid 21 "
                               "--out best.json --report report.json",
                               dir) == 0);
    const auto report = nlohmann::json::parse(slurp(dir / "report.json"));
    const int count = report.at("evaluations").at("count");
    INFO(slurp(dir / "stdout.txt") << slurp(dir / "stderr.txt"));
    REQUIRE(count < 2000);
    const std::string early = report.at("evaluations").at("early_stop");
    CHECK_THAT(early, Catch::Contains(std::to_string(2000 - count) + " of the budget unused"));
    CHECK_THAT(slurp(dir / "stdout.txt"), Catch::Contains(std::to_string(count) + " of 2000 evaluations"));
    CHECK_THAT(slurp(dir / "stdout.txt"), Catch::Contains("(stopped early: " + early + ")"));
}

}  // namespace test_cli_design
