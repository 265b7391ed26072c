// Budgets and bounds of the vam program (docs/conventions.md section 6, "Bounds of the
// numeric options"): each input that exhausted memory, ran for hours, overflowed a
// clock or gave a silently wrong answer is now refused up front naming the flag and the
// bound (status 3, nothing written), or answered correctly within its budget.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "sanitizers.hpp"

namespace test_cli_limits {

namespace fs = std::filesystem;
using vam::test::has_planner;
using vam::test::has_subcommand;
using vam::test::run_vam;
using vam::test::run_vam_within;
using vam::test::scratch_dir;
using vam::test::slurp;

namespace {

const std::string kQuery = "plan --start 4.6,2.6,12 --goal 5.5,2.7,22 --iterations 300";

fs::path folder(const std::string& name) { return vam::test::process_scratch_dir("test_cli_limits", name); }

void spit(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// Files in `dir` other than the test's own.
std::vector<std::string> outputs_in(const fs::path& dir, const std::vector<std::string>& inputs = {}) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name == "stdout.txt" || name == "stderr.txt") continue;
        if (std::find(inputs.begin(), inputs.end(), name) != inputs.end()) continue;
        out.push_back(name);
    }
    return out;
}

/// Status 3 within a few seconds, stderr naming each of `named`, no output written.
void require_refused(const std::string& args, const std::vector<std::string>& named, const fs::path& dir,
                     const std::vector<std::string>& inputs = {}) {
    INFO("vam " << args);
    const auto r = run_vam_within(args, dir, 60);
    const std::string err = slurp(dir / "stderr.txt");
    INFO("stderr: " << err);
    CHECK(r.status == 3);
    CHECK(r.seconds < 20.0);
    for (const std::string& n : named) CHECK(err.find(n) != std::string::npos);
    CHECK(outputs_in(dir, inputs).empty());
    for (const std::string& name : outputs_in(dir, inputs)) fs::remove_all(dir / name);
}

}  // namespace

TEST_CASE("vam plan --time beyond the clock: a bound, and a huge budget is not over at once", "[cli][limits][budget]") {
    if (!has_planner()) return;
    const fs::path dir = folder("time");
    // The clock counts nanoseconds in 64 bits: now + 1e10 s wrapped, and the demonstration
    // query reported "no path" at once.
    require_refused("plan --time 1e10 --out o.json", {"--time", "1e10", "bound"}, dir);
    // At the bound the planner runs: still planning when killed after 3 s.
    const auto r = run_vam_within("plan --time 1e6 --out o.json --svg o.svg", dir, 3);
    INFO(slurp(dir / "stdout.txt") << slurp(dir / "stderr.txt"));
    CHECK(r.status == 124);
    CHECK(slurp(dir / "stdout.txt").find("no path") == std::string::npos);
}

TEST_CASE("vam plan --max-memory above its bound is refused, whichever planner", "[cli][limits][budget]") {
    if (!has_planner()) return;
    const fs::path dir = folder("memory");
    for (const std::string planner : {"vamrm", "lattice"}) {
        require_refused(kQuery + " --planner " + planner + " --max-memory 2e13 --out o.json", {"--max-memory", "bound"}, dir);
    }
    // The library's internal field is never what the user reads.
    CHECK(slurp(dir / "stderr.txt").find("vamrm.") == std::string::npos);
}

TEST_CASE("vam plan: a scene beyond the vertex bound is refused, and one at the bound keeps --time", "[cli][limits][scene]") {
    if (!has_planner()) return;
    const fs::path dir = folder("scene");
    const auto circle = [](std::size_t n) {
        nlohmann::json pts = nlohmann::json::array();
        for (std::size_t k = 0; k < n; ++k) {
            const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
            pts.push_back({8.5 + 0.3 * std::cos(a), 5.5 + 0.3 * std::sin(a)});
        }
        nlohmann::json obstacle = nlohmann::json::object();
        obstacle["polygon"] = pts;
        nlohmann::json scene = nlohmann::json::object();
        scene["obstacles"] = nlohmann::json::array({obstacle});
        return scene.dump();
    };
    spit(dir / "big.json", circle(200000));
    require_refused("plan --scene big.json --time 1 --out o.json", {"big.json", "vertices", "256"}, dir, {"big.json"});
    // At the bound, the demonstration query with its plan.svg (a map of the scene).
    spit(dir / "bound.json", circle(256));
    const auto r = run_vam_within("plan --scene bound.json --time 1 --out o.json", dir, 60);
    INFO(slurp(dir / "stderr.txt"));
    CHECK(r.status == 0);
    WARN("plan --time 1 with a 256-vertex polygon: " << r.seconds << " s");
    // The budget plus 1 s on an idle machine; slack for a loaded one, twelve times that
    // under the sanitizers (the work after the budget, the scene's map, runs there 12x
    // slower or more: 23 s on CI).
    CHECK(r.seconds < 1.0 + (vam::test::kSanitized ? 36.0 : 3.0));
}

TEST_CASE("vam workspace: a grid and phi step whose work takes hours are refused", "[cli][limits][workspace]") {
    const fs::path dir = folder("workspace");
    require_refused("workspace --grid 4001 --phi-step 0.002 --json w.json", {"--grid", "--phi-step", "bound"}, dir);
}

TEST_CASE("vam plan: inputs that exhausted memory are refused up front, naming the bound", "[cli][limits][memory]") {
    if (!has_planner()) return;
    const fs::path dir = folder("memory_inputs");
    require_refused(kQuery + " --switch-cost 1.79e308 --out o.json", {"--switch-cost", "1.79e308", "bound 1000000"}, dir);
    require_refused(kQuery + " --trajectory t.csv --rate 1e6 --out o.json", {"--rate", "1e6", "bound 10000 Hz"}, dir);
    require_refused(kQuery + " --trajectory t.csv --max-joint-jerk 0.001 --out o.json",
                    {"--max-joint-jerk", "0.001", "bound 1 deg/s^3"}, dir);
    // An --along file of 100 000 poses (3.6 GB before).
    {
        std::ofstream along(dir / "along.csv");
        along << "x,y,phi_deg\n";
        for (int i = 0; i <= 100000; ++i) along << 4.6 + 0.9 * i / 100000.0 << "," << 2.6 + 0.1 * i / 100000.0 << "," << 12 + 10.0 * i / 100000.0 << "\n";
    }
    require_refused("plan --along along.csv --out o.json", {"--along", "20000 poses"}, dir, {"along.csv"});
}

TEST_CASE("vam indices: a 100 MB CSV line is refused without reading it into fields", "[cli][limits][memory]") {
    const fs::path dir = folder("csv_line");
    spit(dir / "big.csv", "x,y,phi_deg,mode\n" + std::string(100u << 20, ','));
    require_refused("indices --input big.csv", {"line 2", "4096 bytes"}, dir, {"big.csv"});
}

TEST_CASE("vam design --design /dev/zero is refused at the input size limit, writing nothing", "[cli][limits][memory]") {
    const fs::path dir = folder("design_zero");
    // An endless file: read up to the bound of a JSON document, then refused.
    require_refused("design --design /dev/zero --out d.json --report r.json", {"/dev/zero", "64 MiB"}, dir);
}

TEST_CASE("vam plan: values that gave a silently wrong trajectory are refused", "[cli][limits][wrong]") {
    if (!has_planner()) return;
    const fs::path dir = folder("wrong");
    // Each gave a trajectory of 3 rows, or inf torques, with status 0.
    require_refused(kQuery + " --trajectory t.csv --rate 1e20 --out o.json", {"--rate", "bound"}, dir);
    require_refused(kQuery + " --trajectory t.csv --dt 1e-320 --out o.json", {"--dt", "1e-320", "bound"}, dir);
    require_refused(kQuery + " --trajectory t.csv --switch-duration 1e308 --out o.json", {"--switch-duration", "bound 3600 s"}, dir);
    require_refused(kQuery + " --trajectory t.csv --payload 1e308,0,0 --out o.json", {"--payload", "bound"}, dir);
    // A very slow joint was an internal error ("time scaling stalls"), status 1.
    require_refused(kQuery + " --trajectory t.csv --max-joint-velocity 1e-300 --out o.json",
                    {"--max-joint-velocity", "bound 0.1 deg/s"}, dir);
    // Within the bounds the trajectory is sampled at the rate asked for.
    REQUIRE(run_vam(kQuery + " --trajectory t.csv --rate 10000 --out o.json", dir) == 0);
    const auto rows = vam::test::read_csv(slurp(dir / "t.csv"));
    const double duration = nlohmann::json::parse(slurp(dir / "o.json")).at("trajectory").at("duration_s").get<double>();
    CHECK(static_cast<double>(rows.size() - 1) >= duration * 10000.0);
}

TEST_CASE("vam: integer options are decimal and range-checked", "[cli][limits][parsing]") {
    if (!has_planner()) return;
    const fs::path dir = folder("integers");
    // "010" is ten (C would read eight), "0x10" is not a decimal number.
    REQUIRE(run_vam(kQuery + " --seed 010 --out o.json", dir) == 0);
    CHECK(nlohmann::json::parse(slurp(dir / "o.json")).at("seed") == 10);
    fs::remove(dir / "o.json");
    require_refused(kQuery + " --seed 0x10 --out o.json", {"--seed", "0x10", "decimal"}, dir);
    require_refused("plan --start 4.6,2.6,12 --goal 5.5,2.7,22 --iterations 18446744073709551617 --out o.json",
                    {"--iterations", "18446744073709551617", "bound"}, dir);
    require_refused(kQuery + " --start-mode 1e0 --out o.json", {"--start-mode"}, dir);
    require_refused("workspace --grid 0x20 --json w.json", {"--grid", "decimal"}, dir);
}

TEST_CASE("vam plan: a layer number beyond int is refused, not truncated", "[cli][limits][scene]") {
    if (!has_planner()) return;
    const fs::path dir = folder("layers");
    // 4294967298 truncated to int is 2: the platform's layer.
    spit(dir / "s.json", R"({"obstacles": [{"circle": {"center": [9, 9], "radius": 0.1}, "layers": [4294967298]}]})");
    require_refused(kQuery + " --scene s.json --out o.json", {"s.json", "4294967298"}, dir, {"s.json"});
    spit(dir / "s.json", R"({"layers": {"platform": -4294967294}})");
    require_refused(kQuery + " --scene s.json --out o.json", {"platform", "-4294967294"}, dir, {"s.json"});
}

TEST_CASE("vam workspace: a failed run takes away the SVG folder it made", "[cli][limits][outputs]") {
    const fs::path dir = folder("svg_folder");
    const auto r = run_vam_within("workspace --grid 21 --phi-step 5 --svg maps/deeper --json /proc/x.json", dir, 120);
    CHECK(r.status == 1);
    CHECK(!fs::exists(dir / "maps"));
    // A folder that was there stays, empty as it was.
    fs::create_directories(dir / "kept");
    CHECK(run_vam_within("workspace --grid 21 --phi-step 5 --svg kept --json /proc/x.json", dir, 120).status == 1);
    CHECK(fs::is_directory(dir / "kept"));
    CHECK(fs::is_empty(dir / "kept"));
}

TEST_CASE("vam plan > /dev/full writes no plan.json", "[cli][limits][outputs]") {
    if (!has_planner()) return;
    const fs::path dir = folder("dev_full");
    const std::string command = "cd \"" + dir.string() + "\" && \"" VAM_CLI "\" " + kQuery + " --out p.json > /dev/full 2> stderr.txt";
    const int raw = std::system(command.c_str());
    CHECK((WIFEXITED(raw) && WEXITSTATUS(raw) == 1));
    CHECK(slurp(dir / "stderr.txt").find("stdout") != std::string::npos);
    CHECK(!fs::exists(dir / "p.json"));
}

TEST_CASE("vam indices: the indices are invariant under a uniform scaling within the accepted lengths", "[cli][limits][geometry]") {
    const fs::path dir = folder("scaling");
    const auto scaled = [&](double s) {
        char text[600];
        std::snprintf(text, sizeof text,
                      R"({"base_points": [[0, 0], [%.17g, 0], [%.17g, %.17g]],)"
                      R"( "platform_points": [[%.17g, %.17g], [%.17g, %.17g], [0, %.17g]],)"
                      R"( "proximal_lengths": [%.17g, %.17g, %.17g], "distal_lengths": [%.17g, %.17g, %.17g]})",
                      10 * s, 5 * s, 8.660254037844386 * s, -2.5 * s, -1.4433756729740645 * s, 2.5 * s,
                      -1.4433756729740645 * s, 2.886751345948129 * s, 3 * s, 3 * s, 3 * s, 3 * s, 3 * s, 3 * s);
        spit(dir / "g.json", text);
        char csv[200];
        std::snprintf(csv, sizeof csv, "x,y,phi_deg,mode\n%.17g,%.17g,0,0\n%.17g,%.17g,20,0\n", 5 * s, 2.9 * s, 4.4 * s, 2.2 * s);
        spit(dir / "in.csv", csv);
        return run_vam("indices --geometry g.json --input in.csv", dir);
    };
    REQUIRE(scaled(1.0) == 0);
    const auto reference = vam::test::read_csv(slurp(dir / "stdout.txt"));
    for (double s : {1e-8, 1e-3, 1e3, 1e8}) {
        INFO("scale " << s);
        REQUIRE(scaled(s) == 0);
        const auto rows = vam::test::read_csv(slurp(dir / "stdout.txt"));
        REQUIRE(rows.size() == reference.size());
        for (std::size_t r = 1; r < rows.size(); ++r) {
            CHECK(rows[r][4] == reference[r][4]);  // reachable
            CHECK(rows[r][7] == reference[r][7]);  // valid
            CHECK(std::stod(rows[r][5]) == Approx(std::stod(reference[r][5])).margin(1e-9));  // inv_kappa
            CHECK(std::stod(rows[r][6]) == Approx(std::stod(reference[r][6])).margin(1e-7));  // psi_deg
        }
    }
    // Scaled by 1e14 it gave kappa_F^-1 = 1 with valid = 0; now outside the accepted range.
    CHECK(scaled(1e14) == 3);
    const std::string err = slurp(dir / "stderr.txt");
    INFO(err);
    CHECK(err.find("g.json") != std::string::npos);
    CHECK(err.find("accepted range of lengths") != std::string::npos);
}

TEST_CASE("vam plan: start and goal 1e-13 apart give a trajectory, not an internal error", "[cli][limits][wrong]") {
    if (!has_planner()) return;
    const fs::path dir = folder("near_ends");
    // Was status 1, "a smoothed curve without pieces".
    REQUIRE(run_vam("plan --start 4.6,2.6,12 --goal 4.6000000000001,2.6,12 --iterations 300 --trajectory t.csv --out o.json",
                    dir) == 0);
    const auto rows = vam::test::read_csv(slurp(dir / "t.csv"));
    REQUIRE(rows.size() >= 2);
    // The motion is below the trajectory's smallest line: the mechanism rests at the pose.
    for (std::size_t r = 1; r < rows.size(); ++r) CHECK(std::fabs(std::stod(rows[r][1]) - 4.6) < 1e-12);
}

TEST_CASE("vam plan: bounds found while planning name the flag, not the library's field", "[cli][limits][messages]") {
    if (!has_planner()) return;
    const fs::path dir = folder("messages");
    // A slow joint at a high rate: more samples than the trajectory's bound.
    require_refused("plan --start 4.2,0.25,10 --goal 7.65,3.6,10 --iterations 3000 --trajectory t.csv "
                    "--max-joint-velocity 0.1 --rate 10000 --out o.json",
                    {"--rate", "500000 samples"}, dir);
    CHECK(slurp(dir / "stderr.txt").find("dt:") == std::string::npos);
    // Thresholds that leave no room for the planning margins were "settings.inv_kappa_margin".
    require_refused(kQuery + " --min-inv-kappa 0.999 --out o.json", {"--min-inv-kappa"}, dir);
    require_refused(kQuery + " --max-psi 0.3 --out o.json", {"--max-psi"}, dir);
    CHECK(slurp(dir / "stderr.txt").find("settings.") == std::string::npos);
}

TEST_CASE("vam indices: a folded leg is unreachable, whichever way it is approached", "[cli][limits][geometry]") {
    const fs::path dir = folder("folded");
    // C1 within 1e-12 of A1 = (0, 0) at phi = 0 (c1 = (-2.5, -1.4433756729740645)): the
    // elbow's direction is 0/0. It was valid in modes 4 and 7 from one side, 6 and 7
    // from the other.
    spit(dir / "in.csv", "x,y,phi_deg,mode\n2.500000000001,1.4433756729740645,0,0\n2.5,1.443375672975064,0,0\n"
                         "2.4999999999995,1.4433756729735,0,0\n");
    REQUIRE(run_vam("indices --input in.csv", dir) == 0);
    const auto rows = vam::test::read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(rows.size() == 1 + 3 * 8);
    for (std::size_t r = 1; r < rows.size(); ++r) {
        INFO("row " << r);
        CHECK(rows[r][4] == "0");  // reachable
        CHECK(rows[r][7] == "0");  // valid
    }
    // A leg merely close to folded (1e-6 of its length) is still reachable.
    spit(dir / "in.csv", "x,y,phi_deg,mode\n2.500006,1.4433756729740645,0,1\n");
    REQUIRE(run_vam("indices --input in.csv", dir) == 0);
    CHECK(vam::test::read_csv(slurp(dir / "stdout.txt")).at(1).at(4) == "1");
}

}  // namespace test_cli_limits
