// docs/conventions.md section 7 on the command line: --scene on indices, plan and workspace, the
// feasibility columns, status 3 naming the cause, nothing written on failure.

#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "vam/collision/feasibility.hpp"

namespace test_cli_scene {

using namespace vam;
using namespace vam::test;

namespace {

const std::string kScenes = std::string(VAM_SOURCE_DIR) + "/examples/scenes/";

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST_CASE("vam indices --scene appends within_limits,collision_free and valid includes them", "[cli][scene]") {
    const fs::path dir = scratch_dir("cli_scene", "indices");
    // Poses along the demonstration's straight motion, which the pegs block somewhere.
    std::string input = "x,y,phi_deg,mode\n";
    for (int k = 0; k <= 20; ++k) {
        const double t = k / 20.0;
        input += std::to_string(4.2 + t * 3.45) + "," + std::to_string(0.25 + t * 3.35) + ",10,0\n";
    }
    write(dir / "in.csv", input);
    REQUIRE(run_vam("indices --input in.csv", dir) == 0);
    const auto plain = read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(run_vam("indices --input in.csv --scene " + kScenes + "pegs.json", dir) == 0);
    const auto with = read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(plain.size() == with.size());
    CHECK(plain[0].size() == 8);
    REQUIRE(with[0] == std::vector<std::string>{"x", "y", "phi_deg", "mode", "reachable", "inv_kappa", "psi_deg",
                                                 "valid", "within_limits", "collision_free"});
    const Feasibility f(Mechanism{}, std::make_shared<const Scene>(Scene::load(kScenes + "pegs.json")));
    int removed = 0;
    for (std::size_t r = 1; r < with.size(); ++r) {
        REQUIRE(with[r].size() == 10);
        // Everything but the new columns and valid is unchanged.
        for (int c = 0; c < 7; ++c) CHECK(with[r][c] == plain[r][c]);
        const bool free = with[r][9] == "1";
        CHECK(with[r][8] == "1");
        const Pose p{std::stod(with[r][0]), std::stod(with[r][1]), deg_to_rad(std::stod(with[r][2]))};
        CHECK(free == f.check(p).feasible());
        CHECK(with[r][7] == (plain[r][7] == "1" && free ? "1" : "0"));
        removed += plain[r][7] == "1" && !free;
    }
    CHECK(removed > 0);
}

TEST_CASE("vam indices with joint limits in the geometry appends the columns too", "[cli][scene]") {
    const fs::path dir = scratch_dir("cli_scene", "limits");
    write(dir / "g.json", R"({"joint_limits": {"elbow": [-60, 60]}})");
    write(dir / "in.csv", "x,y,phi_deg,mode\n5,2.8867513459481287,0,1\n");
    REQUIRE(run_vam("indices --input in.csv --geometry g.json", dir) == 0);
    const auto rows = read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(rows.size() == 2);
    REQUIRE(rows[0].size() == 10);
    CHECK(rows[1][8] == "0");  // the home pose's elbows are near -120 degrees
    CHECK(rows[1][7] == "0");
}

TEST_CASE("vam plan --scene: a feasible plan, status 3 naming the cause, nothing written", "[cli][scene][planner]") {
    const fs::path dir = scratch_dir("cli_scene", "plan");
    REQUIRE(run_vam("plan --iterations 3000 --scene " + kScenes + "wall_gap.json --out p.json --svg p.svg --animate a.html",
                    dir) == 0);
    const nlohmann::json j = nlohmann::json::parse(slurp(dir / "p.json"));
    CHECK(j["status"] == "solved");
    const std::string svg = slurp(dir / "p.svg");
    // What they block, the legend's entry wrapped on two lines.
    CHECK(svg.find(">obstacles 1, 2: block the links</text>") != std::string::npos);
    CHECK(svg.find(">and the platform</text>") != std::string::npos);
    CHECK(svg.find("platform, swept") != std::string::npos);
    // The animation page says it too, beside the obstacles' colour.
    const std::string page = slurp(dir / "a.html");
    CHECK(page.find("background:#a0522d\"></span> obstacles 1, 2: block the links and the platform") != std::string::npos);

    // A disc under the start's platform, on every layer.
    write(dir / "s.json", R"({"obstacles": [{"circle": {"center": [3.2, 0.9], "radius": 0.25}}]})");
    CHECK(run_vam("plan --iterations 300 --scene s.json --out q.json", dir) == 3);
    const std::string err = slurp(dir / "stderr.txt");
    CHECK(err.find("start: platform and obstacle 1 are -0.25 apart (clearance 0)") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "q.json"));

    // A bad scene file names the item.
    write(dir / "bad.json", R"({"obstacles": [{"polygon": [[0, 0], [1, 1]]}]})");
    CHECK(run_vam("plan --iterations 300 --scene bad.json --out q.json", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("bad.json obstacle 1: polygon has 2 vertices") != std::string::npos);
    CHECK(run_vam("plan --iterations 300 --scene missing.json --out q.json", dir) == 1);
    CHECK_FALSE(fs::exists(dir / "q.json"));
}

TEST_CASE("vam workspace --scene maps where the scene removes poses", "[cli][scene]") {
    const fs::path dir = scratch_dir("cli_scene", "workspace");
    REQUIRE(run_vam("workspace --table 2 --grid 101 --scene " + kScenes + "pegs.json --svg maps --json w.json", dir) == 0);
    CHECK(slurp(dir / "stdout.txt").find("the tables above ignore the scene") != std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(slurp(dir / "w.json"));
    CHECK(j["scene"]["removed_positions"].get<long>() > 0);
    CHECK(fs::exists(dir / "maps" / "scene_phi.svg"));
}

}  // namespace test_cli_scene
