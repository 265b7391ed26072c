// What a command-line user expects of `vam`: --version, --quiet, a planner list, a
// summary naming every file written, the demonstration's picture beside --out, the
// shortest numbers that read back, and warnings for options that have no effect.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "sanitizers.hpp"

namespace test_cli_conventions {

namespace fs = std::filesystem;
using vam::test::run_vam;
using vam::test::scratch_dir;
using vam::test::slurp;

namespace {

fs::path dir_for(const std::string& name) { return vam::test::process_scratch_dir("test_cli_conventions", name); }

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) out.push_back(line);
    return out;
}

/// The significant digits of a decimal number's text ("0.0300" -> "3", "1.25e-3" -> "125").
std::string significant_digits(const std::string& text) {
    std::string digits;
    for (char c : text) {
        if (c == 'e' || c == 'E') break;
        if (c >= '0' && c <= '9') digits += c;
    }
    const std::size_t first = digits.find_first_not_of('0');
    if (first == std::string::npos) return "0";
    digits = digits.substr(first);
    return digits.substr(0, digits.find_last_not_of('0') + 1);
}

/// The number of significant digits of the shortest %.Ng text that reads back to v.
std::size_t shortest_digits(double v) {
    for (int p = 1; p <= 17; ++p) {
        char buffer[40];
        std::snprintf(buffer, sizeof buffer, "%.*g", p, v);
        if (std::strtod(buffer, nullptr) == v) return significant_digits(buffer).size();
    }
    return 17;
}

const std::string kQuiet = "plan --start 4.6,2.6,12 --goal 5.5,2.7,22 --iterations 300 ";

}  // namespace

TEST_CASE("vam --version prints the project's version", "[cli][conventions]") {
    const fs::path dir = dir_for("version");
    // The version the build was configured with, read from the top-level CMakeLists.txt.
    const std::string cmake = slurp(fs::path(VAM_SOURCE_DIR) / "CMakeLists.txt");
    std::smatch m;
    REQUIRE(std::regex_search(cmake, m, std::regex(R"(project\(vam VERSION ([0-9]+\.[0-9]+\.[0-9]+))")));
    REQUIRE(run_vam("--version", dir) == 0);
    CHECK(slurp(dir / "stdout.txt") == "vam " + m[1].str() + "\n");
}

TEST_CASE("vam --quiet silences the summary, not errors or documents", "[cli][conventions][planner]") {
    const fs::path dir = dir_for("quiet");
    REQUIRE(run_vam(kQuiet + "--out p.json", dir) == 0);
    CHECK(slurp(dir / "stdout.txt").find("wrote p.json") != std::string::npos);
    // Before the subcommand and after it alike.
    for (const std::string& args : {"--quiet " + kQuiet + "--out q.json", kQuiet + "--out q.json -q"}) {
        INFO(args);
        fs::remove(dir / "q.json");
        REQUIRE(run_vam(args, dir) == 0);
        CHECK(slurp(dir / "stdout.txt").empty());
        CHECK(slurp(dir / "stderr.txt").empty());
        CHECK(fs::exists(dir / "q.json"));
    }
    // Errors are still printed.
    CHECK(run_vam("--quiet plan --time -1", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("--time") != std::string::npos);
    // Progress on stderr goes.
    REQUIRE(run_vam("workspace --table 3 --grid 41 --phi-step 5", dir) == 0);
    CHECK(slurp(dir / "stderr.txt").find("%") != std::string::npos);
    REQUIRE(run_vam("--quiet workspace --table 3 --grid 41 --phi-step 5", dir) == 0);
    CHECK(slurp(dir / "stderr.txt").empty());
    CHECK(slurp(dir / "stdout.txt").find("Table 3") != std::string::npos);  // the table is the document
}

TEST_CASE("vam plan --list-planners names every planner --planner-help describes", "[cli][conventions][planner]") {
    const fs::path dir = dir_for("list");
    REQUIRE(run_vam("plan --planner-help", dir) == 0);
    std::vector<std::string> described;
    for (const std::string& line : lines(slurp(dir / "stdout.txt"))) {
        if (line[0] == ' ') continue;  // a parameter line
        std::string name = line.substr(0, line.find(':'));
        const std::size_t paren = name.find(" (");
        described.push_back(name.substr(0, paren));
    }
    REQUIRE(run_vam("plan --list-planners", dir) == 0);
    const std::vector<std::string> listed = lines(slurp(dir / "stdout.txt"));
    CHECK(listed == described);
    REQUIRE(listed.size() >= 3);
    CHECK(listed.front() == "vamrm");
    for (const char* name : {"lattice", "BITstar", "RRTConnect"})
        CHECK(std::find(listed.begin(), listed.end(), name) != listed.end());
}

TEST_CASE("the summary line names every file written, and the demonstration's plan.svg goes beside --out",
          "[cli][conventions][planner]") {
    const fs::path dir = dir_for("summary");
    fs::create_directories(dir / "out");
    REQUIRE(run_vam("plan --iterations 400 --out out/p.json --trajectory t.csv --animate a.html", dir) == 0);
    const std::string out = slurp(dir / "stdout.txt");
    for (const char* file : {"out/p.json", "out/plan.svg", "t.csv", "a.html"}) {
        INFO(file << " in: " << out);
        CHECK(out.find(file) != std::string::npos);
        CHECK(fs::is_regular_file(dir / file));
    }
    CHECK_FALSE(fs::exists(dir / "plan.svg"));
    // --svg still chooses.
    REQUIRE(run_vam("plan --iterations 400 --out out/r.json --svg pic.svg", dir) == 0);
    CHECK(fs::exists(dir / "pic.svg"));
    CHECK(slurp(dir / "stdout.txt").find("out/r.json and pic.svg") != std::string::npos);
}

TEST_CASE("numbers are the shortest text that reads back", "[cli][conventions][planner]") {
    const fs::path dir = dir_for("numbers");
    {
        std::ofstream(dir / "poses.csv") << "x,y,phi_deg,mode\n5,2.5,3.2,1\n4.9,2.7,0.1,2\n";
    }
    REQUIRE(run_vam("indices --input poses.csv", dir) == 0);
    const auto rows = vam::test::read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(rows.size() == 3);
    CHECK(rows[1][2] == "3.2");  // echoed as typed
    CHECK(rows[2][0] == "4.9");
    CHECK(rows[2][2] == "0.1");
    // Every number of a trajectory CSV reads back, with no more digits than needed.
    REQUIRE(run_vam(kQuiet + "--trajectory t.csv --rate 100", dir) == 0);
    const auto traj = vam::test::read_csv(slurp(dir / "t.csv"));
    REQUIRE(traj.size() > 5);
    std::size_t checked = 0;
    for (std::size_t r = 1; r < traj.size(); ++r) {
        for (const std::string& field : traj[r]) {
            const double v = std::strtod(field.c_str(), nullptr);
            INFO(field);
            CHECK(significant_digits(field).size() == shortest_digits(v));
            ++checked;
        }
    }
    CHECK(checked > 50);
    CHECK(traj[4][0] == "0.03");  // t = 3 / 100 s
}

TEST_CASE("options with no effect are warned about, and a normal run has no warning", "[cli][conventions][planner]") {
    const fs::path dir = dir_for("warnings");
    {
        std::ofstream(dir / "poses.csv") << "x,y,phi_deg,mode\n5,2.5,3.2,1\n";
    }
    REQUIRE(run_vam(kQuiet, dir) == 0);
    CHECK(slurp(dir / "stderr.txt").empty());

    REQUIRE(run_vam(kQuiet + "--max-joint-jerk 500 --switch-duration 0.2", dir) == 0);
    std::string err = slurp(dir / "stderr.txt");
    CHECK(err.find("warning") != std::string::npos);
    CHECK(err.find("--max-joint-jerk") != std::string::npos);
    CHECK(err.find("--switch-duration") != std::string::npos);
    // With a trajectory they count: no warning.
    REQUIRE(run_vam(kQuiet + "--max-joint-jerk 500 --trajectory t.csv", dir) == 0);
    CHECK(slurp(dir / "stderr.txt").empty());

    {
        std::ofstream(dir / "along.csv") << "x,y,phi_deg\n4.6,2.6,12\n5.2,3.0,18\n5.5,2.7,22\n";
    }
    REQUIRE(run_vam("plan --along along.csv --planner RRTConnect --seed 3", dir) == 0);
    err = slurp(dir / "stderr.txt");
    CHECK(err.find("--planner and --seed have no effect with --along") != std::string::npos);
    REQUIRE(run_vam("plan --along along.csv", dir) == 0);
    CHECK(slurp(dir / "stderr.txt").empty());

    // A threshold in radians by mistake: every pose invalid, and the hint in degrees.
    CHECK(run_vam("plan --start 4.6,2.6,12 --goal 5.5,2.7,22 --iterations 100 --max-psi 1.3", dir) == 3);
    err = slurp(dir / "stderr.txt");
    CHECK(err.find("warning: --max-psi is in degrees") != std::string::npos);
    CHECK(err.find("--max-psi 74.48") != std::string::npos);
    // On indices it is a warning, not an error: the run succeeds, the hint is given, and
    // the threshold applies as written (the pose, psi above 1.3 deg, is reported invalid;
    // it is valid at the default threshold).
    REQUIRE(run_vam("indices --max-psi 1.3 --input poses.csv", dir) == 0);
    err = slurp(dir / "stderr.txt");
    CHECK(err.find("warning: --max-psi is in degrees") != std::string::npos);
    CHECK(err.find("--max-psi 74.48") != std::string::npos);
    const auto strict = vam::test::read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(run_vam("indices --input poses.csv", dir) == 0);
    CHECK(slurp(dir / "stderr.txt").empty());
    const auto plain = vam::test::read_csv(slurp(dir / "stdout.txt"));
    REQUIRE(strict.size() == 2);
    REQUIRE(plain.size() == 2);
    const auto column = [&](const std::string& name) {
        const auto at = std::find(strict[0].begin(), strict[0].end(), name);
        REQUIRE(at != strict[0].end());
        return static_cast<std::size_t>(at - strict[0].begin());
    };
    const std::size_t psi = column("psi_deg"), valid = column("valid");
    CHECK(std::stod(strict[1][psi]) > 1.3);
    CHECK(strict[1][psi] == plain[1][psi]);  // the same pose, the same index
    CHECK(strict[1][valid] == "0");
    CHECK(plain[1][valid] == "1");
}

TEST_CASE("the lattice plans the demonstration query within --time 5 at the default budget",
          "[cli][lattice][planner]") {
    const fs::path dir = dir_for("lattice");
    // Under the sanitizers the program runs several times slower: the budget scales (the
    // lattice solves there after about 6 s; it plans until the budget ends).
    const double budget = vam::test::kSanitized ? 25.0 : 5.0;
    const auto t0 = std::chrono::steady_clock::now();
    REQUIRE(run_vam("plan --planner lattice --time " + std::to_string(budget) + " --out p.json", dir) == 0);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string plan = slurp(dir / "p.json");
    CHECK(plan.find("\"status\": \"solved\"") != std::string::npos);
    CHECK(plan.find("\"planner\": \"lattice\"") != std::string::npos);
    CHECK(plan.find("\"max_memory_mb\": 160") != std::string::npos);
    // The limit plus the re-check, simplification and start-up, on a loaded machine.
    CHECK(secs < budget + 5.0);
}

TEST_CASE("workspace and design errors name the flags, not the library's fields", "[cli][conventions]") {
    const fs::path dir = dir_for("flags");
    const std::pair<std::string, std::string> cases[] = {
        {"workspace --table 2 --grid 4002", "--grid: "},
        {"workspace --table 3 --grid 21 --phi-step 0", "--phi-step: "},
        {"workspace --table 2 --grid 21 --threads 0", "--threads: "},
        {"design --budget 0 --out a.json --report r.json", "--budget: "},
        {"design --global-grid 5 --out a.json --report r.json", "--global-grid: "},
        {"design --local-grid 5 --out a.json --report r.json", "--local-grid: "},
        {"design --threads 0 --out a.json --report r.json", "--threads: "},
    };
    for (const auto& [args, flag] : cases) {
        INFO(args);
        CHECK(run_vam(args, dir) == 3);
        CHECK(slurp(dir / "stderr.txt").find("vam: invalid input: " + flag) != std::string::npos);
    }
    // Design files: in docs/design.md's words ("a number (fixed) or [lo, hi] (free)"), numbers as typed.
    {
        std::ofstream(dir / "bounds.json") << R"({"variables": {"proximal_length": [5, 1.5]}})";
        std::ofstream(dir / "step.json") << R"({"final_step": 0.25})";
    }
    CHECK(run_vam("design --design bounds.json --out a.json --report r.json", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("proximal_length: must be a number (fixed) or [lo, hi] (free) with lo < hi, "
                                         "got [5, 1.5]") != std::string::npos);
    CHECK(run_vam("design --design step.json --out a.json --report r.json", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("final_step: must lie in (0, 0.01]") != std::string::npos);
    CHECK(slurp(dir / "stderr.txt").find("got 0.25") != std::string::npos);
}

TEST_CASE("workspace: the paper's numbers only beside the paper's model, and the header names the joint limits",
          "[cli][conventions]") {
    const fs::path dir = dir_for("paper");
    REQUIRE(run_vam("workspace --table 2 --grid 41", dir) == 0);
    std::string out = slurp(dir / "stdout.txt");
    CHECK(out.find("the paper's geometry") != std::string::npos);
    CHECK(out.find("joint limits none") != std::string::npos);
    CHECK(out.find("project    paper     diff") != std::string::npos);
    CHECK(out.find("Paper values:") != std::string::npos);
    {
        std::ofstream(dir / "g.json") << R"({"joint_limits": {"elbow": [-150, 150]}})";
    }
    for (const std::string& args : {std::string("--geometry g.json"), std::string("--max-psi 70")}) {
        INFO(args);
        REQUIRE(run_vam("workspace --table 2 --grid 41 " + args, dir) == 0);
        out = slurp(dir / "stdout.txt");
        CHECK(out.find("paper     diff") == std::string::npos);
        CHECK(out.find("Paper values:") == std::string::npos);
        CHECK(out.find("The paper's values are not shown") != std::string::npos);
    }
    REQUIRE(run_vam("workspace --table 2 --grid 41 --geometry g.json", dir) == 0);
    out = slurp(dir / "stdout.txt");
    CHECK(out.find("geometry g.json") != std::string::npos);
    CHECK(out.find("joint limits {\"elbow\":") != std::string::npos);
}

TEST_CASE("BIT* says that it cannot switch modes, and OMPL's per-call warnings stay out",
          "[cli][conventions][planner]") {
    const fs::path dir = dir_for("bitstar");
    // The demonstration query needs a switch: BIT*, which cannot switch, never solves it.
    CHECK(run_vam("plan --planner BITstar --time 0.3 --out p.json", dir) == 2);
    const std::string err = slurp(dir / "stderr.txt");
    CHECK(err.find("warning: BITstar cannot switch actuating modes") != std::string::npos);
    CHECK(err.find("Warning:") == std::string::npos);  // OMPL's own "Warning: ..." lines
    CHECK(slurp(dir / "stdout.txt").find("no path: ") != std::string::npos);
    // A planner that plans switches gets no such hint when it runs out of budget.
    CHECK(run_vam("plan --max-psi 25 --start 5,2.9,0 --goal 5,2.9,-60 --iterations 300 --out q.json", dir) == 2);
    CHECK(slurp(dir / "stderr.txt").find("switch") == std::string::npos);
}

}  // namespace test_cli_conventions
