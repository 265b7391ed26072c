// `vam roadmap build`, `vam roadmap repair` and `vam plan --roadmap` (docs/conventions.md section 13): the
// file is written whole, plans from it are the usual plan.json, and a damaged file or
// other settings are exit 3 naming the cause, with nothing written.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using vam::test::run_vam;
using vam::test::slurp;

namespace {

/// One roadmap for the file, built once (seeded, by sample count).
const fs::path& roadmap_file() {
    static const fs::path file = [] {
        // One folder per process: ctest runs the test cases in parallel processes.
        const fs::path dir = vam::test::scratch_dir("test_cli_roadmap", "built_" + std::to_string(::getpid()));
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

TEST_CASE("vam roadmap build writes a roadmap and says what it holds", "[cli][roadmap]") {
    const std::string bytes = slurp(roadmap_file());
    CHECK(bytes.substr(0, 8) == std::string("VAMRMAP\0", 8));
    CHECK_THAT(slurp(roadmap_file().parent_path() / "stdout.txt"), Contains("poses") && Contains("wrote rm.bin"));
}

TEST_CASE("vam plan --roadmap writes the usual plan.json", "[cli][roadmap]") {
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

TEST_CASE("vam plan --roadmap refuses other settings than the file's", "[cli][roadmap]") {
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

TEST_CASE("vam plan --roadmap refuses a damaged file with exit 3 and writes nothing", "[cli][roadmap]") {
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
        write_copy(dir, [](std::string& b) { b[8] = 2; });
        CHECK(run_vam(args, dir) == 3);
        CHECK_THAT(slurp(dir / "stderr.txt"), Contains("format version 2, this program reads 1"));
    }
    CHECK(only_logs(dir));
}

TEST_CASE("vam roadmap build refuses bad options and writes nothing", "[cli][roadmap]") {
    const fs::path dir = vam::test::scratch_dir("test_cli_roadmap", "bad");
    CHECK(run_vam("roadmap build --samples 0 --out r.bin", dir) == 3);
    CHECK_THAT(slurp(dir / "stderr.txt"), Contains("--samples"));
    CHECK(run_vam("roadmap build --samples 10 --seed 0 --out r.bin", dir) == 3);
    CHECK(run_vam("roadmap build --samples 10", dir) == 3);  // no --out
    CHECK(run_vam("roadmap build --samples 10 --time 1 --out r.bin", dir) == 3);
    CHECK(run_vam("roadmap build --samples 100 --out no/such/folder/r.bin", dir) == 1);
    CHECK(only_logs(dir));
}

TEST_CASE("a roadmap built for a scene keeps it, and another scene is exit 3", "[cli][roadmap][scene]") {
    const fs::path dir = vam::test::scratch_dir("test_cli_roadmap", "scene");
    const std::string scenes = std::string(VAM_SOURCE_DIR) + "/examples/scenes/";
    REQUIRE(run_vam("roadmap build --quiet --samples 3000 --scene " + scenes + "pegs.json --out rm.bin", dir) == 0);
    const std::string query = "plan --roadmap rm.bin --start 4.2,0.25,10 --goal 7.65,3.6,10 ";
    REQUIRE(run_vam(query + "--out a.json", dir) == 0);  // the file's scene
    REQUIRE(run_vam(query + "--scene " + scenes + "pegs.json --out b.json", dir) == 0);
    CHECK(nlohmann::json::parse(slurp(dir / "a.json"))["waypoints"] ==
          nlohmann::json::parse(slurp(dir / "b.json"))["waypoints"]);
    CHECK(run_vam(query + "--scene " + scenes + "wall_gap.json --out c.json", dir) == 3);
    CHECK_THAT(slurp(dir / "stderr.txt"), Contains("the roadmap was built for another scene"));
    CHECK_FALSE(fs::exists(dir / "c.json"));
}

TEST_CASE("vam roadmap repair makes a roadmap plan in another scene", "[cli][roadmap][scene]") {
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
