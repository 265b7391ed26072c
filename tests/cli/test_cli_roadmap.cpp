// `vam roadmap build`, `vam roadmap repair` and `vam plan --roadmap` (docs/conventions.md section 13): the
// file is written whole, plans from it are the usual plan.json, and a damaged file or
// other settings are exit 3 naming the cause, with nothing written.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace test_cli_roadmap {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using vam::test::run_vam;
using vam::test::slurp;

namespace {

/// One roadmap for the file, built once (seeded, by sample count).
const fs::path& roadmap_file() {
    static const fs::path file = [] {
        // One folder per process: ctest runs the test cases in parallel processes.
        const fs::path dir = vam::test::process_scratch_dir("test_cli_roadmap", "built");
        const int status = run_vam("roadmap build --samples 4000 --seed 2 --out rm.bin", dir);
        INFO(slurp(dir / "stderr.txt"));
        REQUIRE(status == 0);
        return dir / "rm.bin";
    }();
    return file;
}

bool only_logs(const fs::path& dir) {
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name != "stdout.txt" && name != "stderr.txt" && name != "rm.bin") return false;
    }
    return true;
}

/// A copy of the roadmap in `dir` with `edit` applied to its bytes.
void write_copy(const fs::path& dir, void (*edit)(std::string&)) {
    std::string bytes = slurp(roadmap_file());
    edit(bytes);
    std::ofstream(dir / "rm.bin", std::ios::binary) << bytes;
}

}  // namespace

TEST_CASE("vam roadmap build writes a roadmap and says what it holds", "[cli][roadmap][planner]") {
    const std::string bytes = slurp(roadmap_file());
    CHECK(bytes.substr(0, 8) == std::string("VAMRMAP\0", 8));
    CHECK_THAT(slurp(roadmap_file().parent_path() / "stdout.txt"), Contains("poses") && Contains("wrote rm.bin"));
}

TEST_CASE("vam plan --roadmap writes the usual plan.json", "[cli][roadmap][planner]") {
    const fs::path dir = vam::test::scratch_dir("test_cli_roadmap", "plan");
    const std::string rm = "--roadmap " + roadmap_file().string();
    REQUIRE(run_vam("plan " + rm + " --start 4.2,0.25,10 --goal 7.65,3.6,10 --svg p.svg", dir) == 0);
    const nlohmann::json doc = nlohmann::json::parse(slurp(dir / "plan.json"));
    CHECK(doc["status"] == "solved");
    CHECK(doc["planner"] == "roadmap");
    CHECK(doc["switches"].get<int>() >= 1);
    CHECK(doc["waypoints"].front()["x"].get<double>() == 4.2);
    CHECK(doc["waypoints"].back()["y"].get<double>() == 3.6);
    CHECK(fs::exists(dir / "p.svg"));
}

TEST_CASE("vam plan --roadmap refuses other settings than the file's", "[cli][roadmap][planner]") {
    const fs::path dir = vam::test::scratch_dir("test_cli_roadmap", "mismatch");
    const std::string rm = "plan --roadmap " + roadmap_file().string() + " --start 4.2,0.25,10 --goal 7.65,3.6,10 ";
    CHECK(run_vam(rm + "--min-inv-kappa 0.2", dir) == 3);
    CHECK_THAT(slurp(dir / "stderr.txt"), Contains("min_inv_kappa: the roadmap was built for 0.15, not 0.2"));
    std::ofstream(dir / "g.json") << R"({"proximal_lengths": [3.2, 3.0, 3.0]})";
    CHECK(run_vam(rm + "--geometry g.json", dir) == 3);
    CHECK_THAT(slurp(dir / "stderr.txt"), Contains("geometry") && Contains("proximal_lengths"));
    fs::remove(dir / "g.json");
    CHECK(only_logs(dir));
}

TEST_CASE("vam plan --roadmap refuses a damaged file with exit 3 and writes nothing", "[cli][roadmap][planner]") {
    const fs::path dir = vam::test::scratch_dir("test_cli_roadmap", "damaged");
    const std::string args = "plan --roadmap rm.bin --start 4.2,0.25,10 --goal 7.65,3.6,10";
    SECTION("truncated") {
        write_copy(dir, [](std::string& b) { b.resize(b.size() / 2); });
        CHECK(run_vam(args, dir) == 3);
        CHECK_THAT(slurp(dir / "stderr.txt"), Contains("rm.bin: truncated"));
    }
    SECTION("a flipped byte") {
        write_copy(dir, [](std::string& b) { b[b.size() - 100] = static_cast<char>(b[b.size() - 100] ^ 1); });
        CHECK(run_vam(args, dir) == 3);
        CHECK_THAT(slurp(dir / "stderr.txt"), Contains("checksum mismatch"));
    }
    SECTION("another version") {
        write_copy(dir, [](std::string& b) { b[8] = 1; });
        CHECK(run_vam(args, dir) == 3);
        CHECK_THAT(slurp(dir / "stderr.txt"), Contains("format version 1, this program reads 2"));
    }
    CHECK(only_logs(dir));
}

TEST_CASE("vam roadmap build refuses bad options and writes nothing", "[cli][roadmap][planner]") {
    const fs::path dir = vam::test::scratch_dir("test_cli_roadmap", "bad");
    CHECK(run_vam("roadmap build --samples 0 --out r.bin", dir) == 3);
    CHECK_THAT(slurp(dir / "stderr.txt"), Contains("--samples"));
    CHECK(run_vam("roadmap build --samples 10 --seed 0 --out r.bin", dir) == 3);
    CHECK(run_vam("roadmap build --samples 10", dir) == 3);  // no --out
    CHECK(run_vam("roadmap build --samples 10 --time 1 --out r.bin", dir) == 3);
    CHECK(run_vam("roadmap build --samples 100 --out no/such/folder/r.bin", dir) == 1);
    CHECK(only_logs(dir));
}

TEST_CASE("a roadmap built for a scene keeps it, and the same scene repairs nothing",
          "[cli][roadmap][scene][planner]") {
    const fs::path dir = vam::test::scratch_dir("test_cli_roadmap", "scene");
    const std::string scenes = std::string(VAM_SOURCE_DIR) + "/examples/scenes/";
    REQUIRE(run_vam("roadmap build --quiet --samples 3000 --scene " + scenes + "pegs.json --out rm.bin", dir) == 0);
    const std::string query = "plan --roadmap rm.bin --start 4.2,0.25,10 --goal 7.65,3.6,10 ";
    REQUIRE(run_vam(query + "--out a.json", dir) == 0);  // the file's scene
    REQUIRE(run_vam(query + "--scene " + scenes + "pegs.json --out b.json", dir) == 0);
    const nlohmann::json a = nlohmann::json::parse(slurp(dir / "a.json"));
    const nlohmann::json b = nlohmann::json::parse(slurp(dir / "b.json"));
    CHECK(a["waypoints"] == b["waypoints"]);
    CHECK_FALSE(a.contains("roadmap_repair"));
    CHECK_FALSE(b.contains("roadmap_repair"));
    CHECK(slurp(dir / "stderr.txt").find("repaired") == std::string::npos);
}

TEST_CASE("vam roadmap repair makes a roadmap plan in another scene", "[cli][roadmap][scene][planner]") {
    const fs::path dir = vam::test::scratch_dir("test_cli_roadmap", "repair");
    const std::string scenes = std::string(VAM_SOURCE_DIR) + "/examples/scenes/";
    REQUIRE(run_vam("roadmap build --quiet --samples 3000 --scene " + scenes + "pegs.json --out rm.bin", dir) == 0);
    REQUIRE(run_vam("roadmap repair --roadmap rm.bin --scene " + scenes + "wall_gap.json --out wall.bin", dir) == 0);
    CHECK_THAT(slurp(dir / "stdout.txt"), Contains("2 obstacles added, 3 removed") && Contains("re-checked"));
    const std::string query = "plan --roadmap wall.bin --start 4.2,0.25,10 --goal 7.65,3.6,10 --scene " + scenes +
                              "wall_gap.json --out w.json";
    REQUIRE(run_vam(query, dir) == 0);
    CHECK(nlohmann::json::parse(slurp(dir / "w.json"))["planner"] == "roadmap");
    // A damaged input is exit 3 naming the cause, with nothing written.
    std::ofstream(dir / "bad.bin") << "not a roadmap";
    CHECK(run_vam("roadmap repair --roadmap bad.bin --out x.bin", dir) == 3);
    CHECK_THAT(slurp(dir / "stderr.txt"), Contains("not a roadmap file"));
    CHECK_FALSE(fs::exists(dir / "x.bin"));
}

namespace {

/// Checks that every motion of plan.json's waypoints keeps every pose valid in its mode
/// in `scene`, by `vam indices --scene` (the indices, the thresholds and the collision
/// check, none of the planner's code) at poses 0.01 apart in the path metric; switches
/// stay at one pose.
void check_plan_valid(const nlohmann::json& plan, const fs::path& dir, const std::string& scene) {
    const double rho = 5.0 / std::sqrt(3.0);  // the default platform's circumradius (the metric's weight on phi)
    const nlohmann::json& w = plan["waypoints"];
    REQUIRE(w.size() >= 2);
    std::string csv = "x,y,phi_deg,mode\n";
    std::size_t rows = 0;
    const auto add_row = [&](double x, double y, double phi_deg, int mode) {
        char row[160];
        std::snprintf(row, sizeof row, "%.17g,%.17g,%.17g,%d\n", x, y, phi_deg, mode);
        csv += row;
        ++rows;
    };
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        const double x0 = w[i]["x"], y0 = w[i]["y"], p0 = w[i]["phi_deg"];
        const double x1 = w[i + 1]["x"], y1 = w[i + 1]["y"], p1 = w[i + 1]["phi_deg"];
        const int mode = w[i]["mode"];
        if (mode != w[i + 1]["mode"].get<int>()) {
            CHECK((x0 == x1 && y0 == y1 && p0 == p1));
            add_row(x0, y0, p0, w[i + 1]["mode"].get<int>());
            continue;
        }
        const double dphi = std::remainder(p1 - p0, 360.0);
        const double length = std::hypot(std::hypot(x1 - x0, y1 - y0), rho * dphi * std::acos(-1.0) / 180.0);
        const int n = std::max(1, static_cast<int>(std::ceil(length / 0.01)));
        for (int k = 0; k <= n; ++k) {
            const double t = static_cast<double>(k) / n;
            add_row(x0 + t * (x1 - x0), y0 + t * (y1 - y0), p0 + t * dphi, mode);
        }
    }
    std::ofstream(dir / "along.csv") << csv;
    REQUIRE(run_vam("indices --input along.csv --scene " + scene, dir) == 0);
    const auto table = vam::test::read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(table.size() == rows + 1);
    REQUIRE(table[0][7] == "valid");
    std::size_t invalid = 0;
    for (std::size_t r = 1; r < table.size(); ++r) invalid += table[r][7] != "1";
    CHECK(invalid == 0);
}

/// plan.json's roadmap_repair, with counts that agree with each other.
nlohmann::json checked_repair(const nlohmann::json& plan) {
    REQUIRE(plan.contains("roadmap_repair"));
    const nlohmann::json& r = plan["roadmap_repair"];
    for (const char* key : {"obstacles_added", "obstacles_removed", "poses", "poses_checked", "poses_dropped",
                            "nodes_dropped", "edges_checked", "motion_edges_dropped"}) {
        INFO(key);
        REQUIRE(r.contains(key));
        REQUIRE(r[key].is_number_unsigned());
    }
    REQUIRE(r["full"].is_boolean());
    REQUIRE(r["time_s"].is_number());
    const auto n = [&r](const char* key) { return r[key].get<std::size_t>(); };
    CHECK(n("poses_checked") <= n("poses"));
    CHECK(n("poses_dropped") <= n("poses_checked"));
    CHECK(n("nodes_dropped") >= n("poses_dropped"));       // a dropped pose loses all its modes
    CHECK(n("nodes_dropped") <= 8 * n("poses_checked"));   // at most eight modes a pose
    CHECK(n("motion_edges_dropped") <= 8 * n("edges_checked"));
    CHECK(r["time_s"].get<double>() >= 0.0);
    return r;
}

}  // namespace

TEST_CASE("vam plan --roadmap --scene repairs the roadmap for another scene and plans in it",
          "[cli][roadmap][scene][planner]") {
    const fs::path dir = vam::test::scratch_dir("test_cli_roadmap", "plan_repair");
    const std::string scenes = std::string(VAM_SOURCE_DIR) + "/examples/scenes/";
    const std::string ends = " --start 4.2,0.25,10 --goal 7.65,3.6,10 ";

    SECTION("a roadmap without a scene: every pose re-checked") {
        const std::string query = "plan --roadmap " + roadmap_file().string() + ends;
        REQUIRE(run_vam(query + "--scene " + scenes + "pegs.json --out p.json", dir) == 0);
        CHECK_THAT(slurp(dir / "stderr.txt"), Contains("repaired in") && Contains("3 obstacles added, 0 removed"));
        const nlohmann::json plan = nlohmann::json::parse(slurp(dir / "p.json"));
        CHECK(plan["status"] == "solved");
        CHECK(plan["planner"] == "roadmap");
        const nlohmann::json r = checked_repair(plan);
        CHECK(r["full"] == true);
        CHECK(r["obstacles_added"] == 3);
        CHECK(r["poses_checked"] == r["poses"]);
        CHECK(r["poses_dropped"].get<int>() > 0);  // the pegs take poses away
        check_plan_valid(plan, dir, scenes + "pegs.json");
        // --quiet: the same plan, no line on stderr.
        REQUIRE(run_vam("--quiet " + query + "--scene " + scenes + "pegs.json --out q.json", dir) == 0);
        CHECK(slurp(dir / "stderr.txt").empty());
        CHECK(nlohmann::json::parse(slurp(dir / "q.json"))["waypoints"] == plan["waypoints"]);
    }

    SECTION("a roadmap for one scene planned in another: only what the new obstacles touch re-checked") {
        REQUIRE(run_vam("roadmap build --quiet --samples 3000 --scene " + scenes + "pegs.json --out rm.bin", dir) == 0);
        REQUIRE(run_vam("plan --roadmap rm.bin" + ends + "--scene " + scenes + "wall_gap.json --out w.json", dir) == 0);
        const nlohmann::json plan = nlohmann::json::parse(slurp(dir / "w.json"));
        CHECK(plan["status"] == "solved");
        const nlohmann::json r = checked_repair(plan);
        CHECK(r["full"] == false);
        CHECK(r["obstacles_added"] == 2);
        CHECK(r["obstacles_removed"] == 3);
        // Every pose tested against the added walls alone; some were in their way.
        CHECK(r["poses_checked"] == r["poses"]);
        CHECK(r["poses_dropped"].get<std::size_t>() > 0);
        CHECK(r["poses_dropped"].get<std::size_t>() < r["poses"].get<std::size_t>());
        check_plan_valid(plan, dir, scenes + "wall_gap.json");
        // The same counts as vam roadmap repair's, which writes the repaired roadmap.
        REQUIRE(run_vam("roadmap repair --roadmap rm.bin --scene " + scenes + "wall_gap.json --out wall.bin", dir) == 0);
        const std::string line = slurp(dir / "stdout.txt");
        const std::string counts = "re-checked " + std::to_string(r["poses_checked"].get<std::size_t>()) + " of " +
                                   std::to_string(r["poses"].get<std::size_t>()) + " poses (" +
                                   std::to_string(r["poses_dropped"].get<std::size_t>()) + " dropped, " +
                                   std::to_string(r["nodes_dropped"].get<std::size_t>()) + " nodes) and " +
                                   std::to_string(r["edges_checked"].get<std::size_t>()) + " motions (" +
                                   std::to_string(r["motion_edges_dropped"].get<std::size_t>()) + " pose-mode";
        CHECK_THAT(line, Contains(counts));
        // The repaired file plans the same path, with nothing left to repair.
        REQUIRE(run_vam("plan --roadmap wall.bin" + ends + "--scene " + scenes + "wall_gap.json --out v.json", dir) == 0);
        const nlohmann::json again = nlohmann::json::parse(slurp(dir / "v.json"));
        CHECK_FALSE(again.contains("roadmap_repair"));
        CHECK(again["waypoints"] == plan["waypoints"]);
    }

    SECTION("another geometry is still exit 3, whatever the scene") {
        std::ofstream(dir / "g.json") << R"({"proximal_lengths": [3.2, 3.0, 3.0]})";
        const std::string query = "plan --roadmap " + roadmap_file().string() + ends + "--out x.json ";
        CHECK(run_vam(query + "--geometry g.json --scene " + scenes + "pegs.json", dir) == 3);
        CHECK_THAT(slurp(dir / "stderr.txt"), Contains("geometry") && Contains("proximal_lengths"));
        CHECK(run_vam(query + "--min-inv-kappa 0.2 --scene " + scenes + "pegs.json", dir) == 3);
        CHECK_THAT(slurp(dir / "stderr.txt"), Contains("min_inv_kappa: the roadmap was built for 0.15, not 0.2"));
        CHECK(slurp(dir / "stderr.txt").find("repaired") == std::string::npos);
        CHECK_FALSE(fs::exists(dir / "x.json"));
    }
}

}  // namespace test_cli_roadmap
