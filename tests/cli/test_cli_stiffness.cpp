// vam plan with stiffness (docs/elastostatics.md, "Planning with stiffness"):
// - --process-wrench adds plan.json's "deflection" and the trajectory CSV's last columns
//   dx,dy,dphi_deg, each recomputed here with the library at the row's pose and mode;
// - under --max-deflection every trajectory sample is within the bound, by the library;
// - a pose path the bound makes impossible is no path (status 2) naming the deflection;
// - --schedule stiffness reports a peak no larger than the default schedule's;
// - bad values and missing companions are status 3 naming the option.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "vam/elastostatics/compliance.hpp"

namespace test_cli_stiffness {

using namespace vam;
using namespace vam::test;

namespace {

const std::string kStiffGeometry = std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop_stiff.json";
const std::string kStraight = "--start 4.2,0.25,10 --goal 7.65,3.6,10";

std::string stiff_plan(const std::string& rest) { return "plan --geometry \"" + kStiffGeometry + "\" " + rest; }

// The columns of a CSV header.
int column(const std::vector<std::string>& header, const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

// Every row's |(dx, dy)| in geometry units, checked against the library at its pose and mode.
double check_rows(const std::vector<std::vector<std::string>>& rows, const Eigen::Vector3d& wrench) {
    const Mechanism mech(Geometry::load(kStiffGeometry));
    const ElastostaticModel model(mech);
    ElastostaticData data;
    const std::vector<std::string>& h = rows.front();
    const int n = static_cast<int>(h.size());
    REQUIRE(n > 3);
    REQUIRE(h[n - 3] == "dx");
    REQUIRE(h[n - 2] == "dy");
    REQUIRE(h[n - 1] == "dphi_deg");
    const int x = column(h, "x"), y = column(h, "y"), phi = column(h, "phi_deg"), mode = column(h, "mode");
    double peak = 0.0;
    for (std::size_t r = 1; r < rows.size(); ++r) {
        const auto& f = rows[r];
        REQUIRE(static_cast<int>(f.size()) == n);
        const Pose p{std::stod(f[x]), std::stod(f[y]), deg_to_rad(std::stod(f[phi]))};
        const ModeDeflection d =
            deflection(model, data, p, ActuatingMode::from_number(std::stoi(f[mode])), wrench);
        REQUIRE(d.bounded());
        const double unit = model.length_unit();
        CHECK(std::stod(f[n - 3]) == Approx(d.displacement.x() / unit).epsilon(1e-12));
        CHECK(std::stod(f[n - 2]) == Approx(d.displacement.y() / unit).epsilon(1e-12));
        CHECK(std::stod(f[n - 1]) == Approx(rad_to_deg(d.displacement.z())).epsilon(1e-12));
        peak = std::max(peak, d.translation() / unit);
    }
    return peak;
}

}  // namespace

TEST_CASE("vam plan --process-wrench gives the deflection in plan.json and the trajectory CSV",
          "[cli][stiffness][planner]") {
    const fs::path dir = scratch_dir("cli_stiffness", "columns");
    const Eigen::Vector3d wrench(3.0, -20.0, 0.5);
    REQUIRE(run_vam(stiff_plan(kStraight + " --iterations 500 --process-wrench 3,-20,0.5 --out p.json "
                                           "--trajectory t.csv"),
                    dir) == 0);
    const auto rows = read_csv(slurp(dir / "t.csv"));
    REQUIRE(rows.size() > 10);
    check_rows(rows, wrench);
    // plan.json: the peak is the library's deflection at the pose and mode it names, and
    // at least every waypoint's.
    const auto doc = nlohmann::json::parse(slurp(dir / "p.json"));
    REQUIRE(doc.contains("deflection"));
    const auto& d = doc["deflection"];
    const Mechanism mech(Geometry::load(kStiffGeometry));
    const ElastostaticModel model(mech);
    ElastostaticData data;
    const auto at = [&](const nlohmann::json& j) {
        const Pose p{j["x"].get<double>(), j["y"].get<double>(), deg_to_rad(j["phi_deg"].get<double>())};
        return deflection(model, data, p, ActuatingMode::from_number(j["mode"].get<int>()), wrench).translation() /
               model.length_unit();
    };
    CHECK(d["peak"]["value"].get<double>() == Approx(at(d["peak"])).epsilon(1e-12));
    for (const auto& w : doc["waypoints"]) CHECK(at(w) <= d["peak"]["value"].get<double>());
    CHECK(d["max_deflection"].is_null());

    // Without the option neither appears.
    REQUIRE(run_vam(stiff_plan(kStraight + " --iterations 500 --out q.json --trajectory u.csv"), dir) == 0);
    CHECK(column(read_csv(slurp(dir / "u.csv")).front(), "dx") == -1);
    CHECK_FALSE(nlohmann::json::parse(slurp(dir / "q.json")).contains("deflection"));
}

TEST_CASE("vam plan --max-deflection: every trajectory sample within the bound", "[cli][stiffness][planner]") {
    const fs::path dir = scratch_dir("cli_stiffness", "bound");
    for (const char* bound : {"0.008", "0.005"}) {
        INFO("--max-deflection " << bound);
        REQUIRE(run_vam(stiff_plan(kStraight + " --iterations 3000 --process-wrench 0,-20,0 --max-deflection " +
                                   bound + " --out p.json --trajectory t.csv"),
                        dir) == 0);
        const double peak = check_rows(read_csv(slurp(dir / "t.csv")), Eigen::Vector3d(0.0, -20.0, 0.0));
        CHECK(peak <= std::stod(bound));
        const auto doc = nlohmann::json::parse(slurp(dir / "p.json"));
        CHECK(doc["deflection"]["peak"]["value"].get<double>() <= std::stod(bound));
        CHECK(doc["deflection"]["max_deflection"].get<double>() == std::stod(bound));
    }
}

TEST_CASE("vam plan: a pose path the deflection bound makes impossible is no path", "[cli][stiffness]") {
    const fs::path dir = scratch_dir("cli_stiffness", "no_path");
    spit(dir / "line.csv", "x,y,phi_deg\n4.2,0.25,10\n5.925,1.925,10\n7.65,3.6,10\n");
    REQUIRE(run_vam(stiff_plan("--along line.csv --process-wrench 0,-20,0 --out p.json"), dir) == 0);
    CHECK(run_vam(stiff_plan("--along line.csv --process-wrench 0,-20,0 --max-deflection 0.004 --out p.json"), dir) ==
          2);
    CHECK_THAT(slurp(dir / "stdout.txt"), Catch::Contains("no path") && Catch::Contains("deflection"));
    CHECK(nlohmann::json::parse(slurp(dir / "p.json"))["status"] != "solved");
}

TEST_CASE("vam plan --schedule stiffness lowers the peak deflection of the default schedule",
          "[cli][stiffness][planner]") {
    const fs::path dir = scratch_dir("cli_stiffness", "schedule");
    const std::string run = kStraight + " --iterations 500 --process-wrench 0,-20,0 --seed 3";
    REQUIRE(run_vam(stiff_plan(run + " --out a.json"), dir) == 0);
    REQUIRE(run_vam(stiff_plan(run + " --schedule stiffness --out b.json"), dir) == 0);
    const auto a = nlohmann::json::parse(slurp(dir / "a.json")), b = nlohmann::json::parse(slurp(dir / "b.json"));
    REQUIRE(b["schedule"]["criterion"] == "stiffness");
    CHECK(b["schedule"]["peak_deflection"].get<double>() <= b["schedule"]["default_peak_deflection"].get<double>());
    // The re-check's denser samples of both plans: the stiffness schedule's peak is no larger.
    CHECK(b["deflection"]["peak"]["value"].get<double>() <= a["deflection"]["peak"]["value"].get<double>() * (1 + 1e-3));
}

TEST_CASE("vam plan: bad deflection options are status 3 naming the option", "[cli][stiffness][bad_input][planner]") {
    const fs::path dir = scratch_dir("cli_stiffness", "bad");
    const auto refused = [&](const std::string& args, const std::string& named) {
        INFO(args);
        CHECK(run_vam(args + " --iterations 10 --out p.json", dir) == 3);
        CHECK_THAT(slurp(dir / "stderr.txt"), Catch::Contains(named));
    };
    for (const char* bad : {"0", "-1", "x", "1e7", "nan"})
        refused(stiff_plan(kStraight + " --process-wrench 0,-20,0 --max-deflection " + bad), "--max-deflection");
    refused(stiff_plan(kStraight + " --max-deflection 0.01"), "--max-deflection");
    refused(stiff_plan(kStraight + " --max-deflection 0.01"), "--process-wrench");
    refused(stiff_plan(kStraight + " --schedule stiffness"), "--schedule");
    refused(stiff_plan(kStraight + " --process-wrench 0,-20"), "--process-wrench");
    refused(stiff_plan(kStraight + " --process-wrench 0,x,0"), "--process-wrench FY");
    // The paper's geometry has no elastostatics object.
    refused("plan " + kStraight + " --process-wrench 0,-20,0", "elastostatics");
}

}  // namespace test_cli_stiffness
