// `vam workspace` (docs/conventions.md section 6): JSON shape, SVG files, exit statuses, and that a
// rejected invocation writes nothing.

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace test_cli_workspace {

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) { return vam::test::scratch_dir("test_cli_workspace", name); }

// Runs `vam workspace <args>` in `dir`, stdout and stderr into files there; returns the exit status.
int run_workspace(const std::string& args, const fs::path& dir) { return vam::test::run_vam("workspace " + args, dir); }

using vam::test::slurp;

}  // namespace

TEST_CASE("vam workspace --json has every key of both tables", "[cli][workspace]") {
    const fs::path dir = scratch("json");
    const fs::path out = dir / "tables.json";
    REQUIRE(run_workspace("--grid 81 --phi-step 5 --json \"" + out.string() + "\"", dir) == 0);
    const auto doc = nlohmann::json::parse(slurp(out));
    for (const char* criterion : {"psi", "kappa_J", "kappa_A"}) {
        INFO(criterion);
        for (int n = 1; n <= 8; ++n) {
            const auto& ratio = doc.at("table2").at(criterion).at(std::to_string(n));
            REQUIRE(ratio.is_number());
            CHECK((ratio.get<double>() > 0.0 && ratio.get<double>() <= 100.0));
            REQUIRE(doc.at("table3").at(criterion).at(std::to_string(n)).is_number());
        }
        const double vam = doc.at("table3").at(criterion).at("VAM").get<double>();
        CHECK(vam > 1.0);
        CHECK(vam <= doc.at("reachability_bound").at("radius").get<double>() + 1e-12);
        CHECK(doc.at("table3").at(criterion).size() == 9);
        CHECK(doc.at("table2").at(criterion).size() == 8);
    }
    const std::string text = slurp(dir / "stdout.txt");
    CHECK(text.find("Table 2") != std::string::npos);
    CHECK(text.find("Table 3") != std::string::npos);
    CHECK(text.find("reachability only") != std::string::npos);
    CHECK(text.find("L = 8") != std::string::npos);  // the A index's length beside its numbers
}

TEST_CASE("vam workspace --table 2 writes only Table 2, and --length applies to --index", "[cli][workspace]") {
    const fs::path dir = scratch("table2");
    const fs::path out = dir / "t2.json";
    REQUIRE(run_workspace("--table 2 --grid 61 --index A --length 6 --json \"" + out.string() + "\"", dir) == 0);
    const auto doc = nlohmann::json::parse(slurp(out));
    CHECK(doc.contains("table2"));
    CHECK_FALSE(doc.contains("table3"));
    CHECK(doc.at("settings").at("lengths").at("kappa_A").get<double>() == 6.0);
    CHECK(slurp(dir / "stdout.txt").find("L = 6") != std::string::npos);
}

TEST_CASE("vam workspace --svg writes the maps of Figures 3 and 4", "[cli][workspace]") {
    const fs::path dir = scratch("svg");
    const fs::path maps = dir / "maps" / "nested";  // created if missing
    REQUIRE(run_workspace("--grid 61 --phi-step 5 --svg \"" + maps.string() + "\"", dir) == 0);
    int count = 0;
    for (const char* criterion : {"psi", "kappa_J", "kappa_A"}) {
        for (const char* who : {"am1", "am2", "am5", "am8", "vam"}) {
            const std::string svg = slurp(maps / ("rdw_" + std::string(criterion) + "_" + who + ".svg"));
            INFO(criterion << " " << who);
            CHECK(svg.rfind("<svg", 0) == 0);
            CHECK(svg.find("</svg>") != std::string::npos);
            CHECK(svg.find("<circle") != std::string::npos);
            ++count;
        }
    }
    CHECK(count == 15);
    CHECK(fs::exists(maps / "workspace_phi.svg"));
}

TEST_CASE("vam workspace rejects bad input with status 3 and writes nothing", "[cli][workspace]") {
    const fs::path dir = scratch("bad");
    const fs::path out = dir / "never.json";
    const fs::path svg = dir / "never_svg";
    const std::string outputs = " --json \"" + out.string() + "\" --svg \"" + svg.string() + "\"";
    for (const std::string args : {"--grid 9", "--grid 5000", "--grid abc", "--table 4", "--no-such-flag",
                                   "--phi-step 0", "--phi-step -1", "--threads 0", "--max-psi 95",
                                   "--min-inv-kappa 1.5", "--index Q", "--length -2", "--phi nan"}) {
        INFO(args);
        CHECK(run_workspace(args + outputs, dir) == 3);
        CHECK_FALSE(fs::exists(out));
        CHECK_FALSE(fs::exists(svg));
        CHECK_FALSE(slurp(dir / "stderr.txt").empty());
    }
}

}  // namespace test_cli_workspace
