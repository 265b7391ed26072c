// vam plan --process-wrench with --svg (docs/elastostatics.md, "The outputs"):
// - plan-torques.svg gets a deflection panel, and none without the option; its axis, read
//   back from its ticks, covers the trajectory CSV's |(dx, dy)| within a factor of two;
//   its printed peak is plan.json's; the --max-deflection line is at the bound's height;
// - a geometry with elastostatics but no dynamics gets the panel alone, in its own units;
// - the summary line names the peak deflection, the bound, and what --schedule stiffness
//   gained, each equal to plan.json's figures.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../render/deflection_panel_read.hpp"
#include "../render/svg_parse.hpp"
#include "cli_support.hpp"

namespace test_cli_deflection_plot {

using namespace vam;
using namespace vam::test;

namespace {

const std::string kStiffGeometry = std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop_stiff.json";
const std::string kStraight = "--start 4.2,0.25,10 --goal 7.65,3.6,10 --iterations 500 --seed 3";
constexpr double kMmPerUnit = 50.0;  // the table-top arm's length_unit_m, 0.05 m

// The largest |(dx, dy)| of the trajectory CSV's rows, geometry units.
double csv_peak(const std::string& text) {
    const auto rows = read_csv(text);
    REQUIRE(rows.size() > 10);
    const auto& h = rows.front();
    const int n = static_cast<int>(h.size());
    REQUIRE(h[n - 3] == "dx");
    REQUIRE(h[n - 2] == "dy");
    double peak = 0.0;
    for (std::size_t r = 1; r < rows.size(); ++r) {
        REQUIRE(!rows[r][n - 3].empty());
        peak = std::max(peak, std::hypot(std::stod(rows[r][n - 3]), std::stod(rows[r][n - 2])));
    }
    return peak;
}

const SvgNode* find_panel(const SvgNode& svg) {
    const auto panels = nodes_with_class(svg, "g", "deflection-panel");
    return panels.size() == 1 ? panels[0] : nullptr;
}

// The number in `line` after `prefix` (a std::regex), or NaN.
double number_after(const std::string& line, const std::string& prefix) {
    std::smatch m;
    if (!std::regex_search(line, m, std::regex(prefix + "([-+0-9.eE]+)"))) return std::nan("");
    return std::stod(m[1].str());
}

}  // namespace

TEST_CASE("vam plan --process-wrench draws the deflection beside the torques", "[cli][deflection][planner]") {
    const fs::path dir = process_scratch_dir("cli_deflection_plot", "panel");
    for (const char* bound : {"", "0.012"}) {
        INFO("--max-deflection " << bound);
        const std::string bounded = *bound ? std::string(" --max-deflection ") + bound : std::string();
        REQUIRE(run_vam("plan --geometry \"" + kStiffGeometry + "\" " + kStraight + " --process-wrench 0,-20,0" + bounded +
                            " --out p.json --svg plan.svg --trajectory t.csv",
                        dir) == 0);
        const auto doc = nlohmann::json::parse(slurp(dir / "p.json"));
        const double peak_mm = doc["deflection"]["peak_mm"].get<double>();
        const double csv_mm = kMmPerUnit * csv_peak(slurp(dir / "t.csv"));
        const auto svg = parse_svg(slurp(dir / "plan-torques.svg"));
        const SvgNode* panel = find_panel(*svg);
        REQUIRE(panel);
        CHECK(panel->attr("data-unit") == "mm");
        CHECK(nodes_with_class(*svg, "polyline", "torque").size() == 3);  // the torques are still there

        const PanelAxis y = read_panel_axis(*panel, "deflection-ytick", true);
        const double top = *bound ? std::max(csv_mm, kMmPerUnit * std::stod(bound)) : csv_mm;
        CHECK(y.lo == 0.0);
        CHECK(y.hi >= csv_mm);
        CHECK(y.hi <= 2.0 * top);
        // The peak printed is plan.json's.
        CHECK(panel_peak_text(*panel) == Approx(peak_mm).epsilon(5e-3));
        CHECK(panel->number("data-peak") == Approx(peak_mm).epsilon(1e-12));
        const auto lines = nodes_with_class(*panel, "line", "deflection-bound");
        REQUIRE(lines.size() == (*bound ? 1u : 0u));
        if (*bound) {
            const double px = 0.03 / -y.slope;  // a few units of the last digit written
            CHECK(y.value_at(lines[0]->number("y1")) == Approx(kMmPerUnit * std::stod(bound)).margin(px));
            CHECK(peak_mm <= kMmPerUnit * std::stod(bound));
        }
        // The curve stays within the axis.
        for (const SvgNode* c : nodes_with_class(*panel, "polyline", "deflection"))
            for (const auto& p : svg_points(c->attr("points"))) {
                CHECK(y.value_at(p.second) >= -1e-9);
                CHECK(y.value_at(p.second) <= y.hi + 1e-9);
            }

        // The summary line names the peak and the bound, as plan.json has them.
        const std::string line = slurp(dir / "stdout.txt");
        CHECK(number_after(line, "peak deflection ") == Approx(peak_mm).epsilon(5e-3));
        if (*bound)
            CHECK(number_after(line, "peak deflection [-+0-9.eE]+ mm \\(bound ") == Approx(kMmPerUnit * std::stod(bound)));
        else
            CHECK(line.find("(bound") == std::string::npos);
    }
    // Without the option: no panel, and the line says nothing of it.
    REQUIRE(run_vam("plan --geometry \"" + kStiffGeometry + "\" " + kStraight + " --out p.json --svg plan.svg --trajectory t.csv",
                    dir) == 0);
    CHECK_FALSE(find_panel(*parse_svg(slurp(dir / "plan-torques.svg"))));
    CHECK(slurp(dir / "stdout.txt").find("deflection") == std::string::npos);
}

TEST_CASE("vam plan --process-wrench draws the deflection alone without a dynamics object", "[cli][deflection][planner]") {
    const fs::path dir = process_scratch_dir("cli_deflection_plot", "kinematic");
    nlohmann::json g = nlohmann::json::parse(slurp(fs::path(kStiffGeometry)));
    g.erase("dynamics");
    spit(dir / "g.json", g.dump());
    REQUIRE(run_vam("plan --geometry g.json " + kStraight + " --process-wrench 0,-20,0 --out p.json --svg plan.svg "
                    "--trajectory t.csv",
                    dir) == 0);
    const auto doc = nlohmann::json::parse(slurp(dir / "p.json"));
    const double peak = doc["deflection"]["peak"]["value"].get<double>();  // geometry units: no length unit given
    const auto svg = parse_svg(slurp(dir / "plan-torques.svg"));
    const SvgNode* panel = find_panel(*svg);
    REQUIRE(panel);
    CHECK(panel->attr("data-unit") == "geometry units");
    CHECK(nodes_with_class(*svg, "polyline", "torque").empty());
    const PanelAxis y = read_panel_axis(*panel, "deflection-ytick", true);
    const double csv = csv_peak(slurp(dir / "t.csv"));
    CHECK(y.hi >= csv);
    CHECK(y.hi <= 2.0 * csv);
    CHECK(panel_peak_text(*panel) == Approx(peak).epsilon(5e-3));
    const auto label = nodes_with_class(*panel, "text", "ylabel");
    REQUIRE(label.size() == 1);
    CHECK_THAT(label[0]->all_text(), Catch::Contains("(geometry units)"));
    const std::string line = slurp(dir / "stdout.txt");
    CHECK(number_after(line, "peak deflection ") == Approx(peak).epsilon(5e-3));
}

TEST_CASE("vam plan --schedule stiffness says in its summary what the schedule gained", "[cli][deflection]") {
    const fs::path dir = process_scratch_dir("cli_deflection_plot", "schedule");
    spit(dir / "line.csv", "x,y,phi_deg\n4.6,1.2,-10\n5.5,4.5,-10\n");
    REQUIRE(run_vam("plan --geometry \"" + kStiffGeometry + "\" --along line.csv --process-wrench 0,-20,0 "
                    "--schedule stiffness --out p.json",
                    dir) == 0);
    const auto doc = nlohmann::json::parse(slurp(dir / "p.json"));
    const auto& s = doc["schedule"];
    REQUIRE(s["criterion"] == "stiffness");
    REQUIRE(s["rescheduled"].get<bool>());
    const double now = kMmPerUnit * s["peak_deflection"].get<double>(),
                 before = kMmPerUnit * s["default_peak_deflection"].get<double>();
    const std::string line = slurp(dir / "stdout.txt");
    INFO(line);
    CHECK(number_after(line, "--schedule stiffness: peak ") == Approx(now).epsilon(5e-3));
    CHECK(number_after(line, "--schedule stiffness: peak [-+0-9.eE]+ mm against ") == Approx(before).epsilon(5e-3));
    CHECK(number_after(line, "against [-+0-9.eE]+ mm \\(") == Approx(100.0 * (1.0 - now / before)).epsilon(0.05));
    CHECK(now <= before);
    CHECK(number_after(line, "peak deflection ") ==
          Approx(kMmPerUnit * doc["deflection"]["peak"]["value"].get<double>()).epsilon(5e-3));
}

}  // namespace test_cli_deflection_plot
