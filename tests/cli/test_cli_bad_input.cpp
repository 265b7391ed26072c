// The bad-input matrix of docs/conventions.md section 6 for every vam subcommand: status 3 for bad
// input with stderr naming the value, 1 for I/O, never a crash, and no output file (nor
// a temporary one) left behind on 1 or 3. Also what the CSV reader accepts, a linear-
// time check on a large input, and determinism of `vam plan` under an iteration budget.

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "sanitizers.hpp"
#include "test_files.hpp"

namespace test_cli_bad_input {

namespace fs = std::filesystem;

namespace {

// Sanitizer builds run the suite several times slower: they get the smaller inputs.
using vam::test::kSanitized;

using vam::test::has_planner;
using vam::test::has_subcommand;
using vam::test::slurp;
using vam::test::spit;

fs::path scratch(const std::string& name) { return vam::test::scratch_dir("test_cli_bad_input", name); }

struct Run {
    int status = -1;  // exit status; 128 + signal when killed
    std::string out, err;
};

// Runs `vam <args>` in `dir` with stdin from the file `in` (or /dev/null). A run that
// outlives `limit_s` is killed (status 124 or 137): bad input must fail fast, not hang.
Run vam_run(const std::string& args, const fs::path& dir, const std::string& in = "/dev/null", int limit_s = 120) {
    const std::string command = "cd \"" + dir.string() + "\" && timeout -k 5 " + std::to_string(limit_s) + " \"" VAM_CLI
                                "\" " + args + " < \"" + in + "\" > stdout.txt 2> stderr.txt";
    const int raw = std::system(command.c_str());
    Run r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    r.out = slurp(dir / "stdout.txt");
    r.err = slurp(dir / "stderr.txt");
    return r;
}

// Runs `vam indices <args>` on `csv`.
Run indices(const std::string& csv, const fs::path& dir, const std::string& args = "") {
    spit(dir / "input.csv", csv);
    return vam_run("indices " + args, dir, (dir / "input.csv").string());
}

// Files in `dir` other than the ones the test itself made.
std::vector<std::string> stray_files(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name != "stdout.txt" && name != "stderr.txt" && name != "input.csv" && name != "geometry.json" &&
            name != "adir")
            out.push_back(name);
    }
    return out;
}

// Status `status`, stderr mentioning `named`, no output file. Strays are removed so
// that one failure does not spill into the next case.
void require_rejected(const Run& r, int status, const std::string& named, const fs::path& dir) {
    INFO("stderr: " << r.err);
    CHECK(r.status == status);
    CHECK(r.err.find(named) != std::string::npos);
    const std::vector<std::string> strays = stray_files(dir);
    CHECK(strays.empty());
    for (const std::string& name : strays) fs::remove_all(dir / name);
}

const std::string kHeader = "x,y,phi_deg,mode\n";
const std::string kRow = "5,2.9,0,1\n";

// Options every subcommand shares, each wrong: {args, named in stderr, status}.
struct Case {
    std::string args, named;
    int status = 3;
};
std::vector<Case> model_option_cases(const fs::path& dir) {
    spit(dir / "geometry.json", R"({"distal_lengths": [3, 3, -1]})");
    fs::create_directories(dir / "adir");
    return {
        {"--min-inv-kappa nan", "--min-inv-kappa"},  {"--min-inv-kappa inf", "--min-inv-kappa"},
        {"--min-inv-kappa -0.1", "--min-inv-kappa"}, {"--min-inv-kappa 1", "--min-inv-kappa"},
        {"--min-inv-kappa abc", "--min-inv-kappa"},  {"--max-psi 0", "--max-psi"},
        {"--max-psi 90.5", "--max-psi"},             {"--max-psi -inf", "--max-psi"},
        {"--max-psi 1e400", "--max-psi"},            {"--index Q", "--index"},
        {"--length -1", "--length"},                 {"--length nan", "--length"},
        {"--geometry geometry.json", "distal_lengths[2]"},
        {"--geometry /dev/null", "/dev/null"},       {"--geometry no-such.json", "no-such.json", 1},
        {"--geometry adir", "adir", 1},              {"--no-such-flag", "--no-such-flag"},
    };
}

}  // namespace

TEST_CASE("vam: no subcommand, an unknown one or an unknown flag is status 3", "[cli][bad-input]") {
    const fs::path dir = scratch("top");
    CHECK(vam_run("", dir).status == 3);
    require_rejected(vam_run("frobnicate", dir), 3, "frobnicate", dir);
    require_rejected(vam_run("--frobnicate", dir), 3, "frobnicate", dir);
    CHECK(vam_run("--help", dir).status == 0);
}

TEST_CASE("vam indices: bad rows name the line and column, write nothing", "[cli][bad-input][indices]") {
    const fs::path dir = scratch("indices_rows");
    const std::vector<Case> cases{
        {"", "input: is empty"},
        {"\n\n  \n", "input: is empty"},
        {"x,y,phi_deg\n5,2.9,0\n", "line 1"},
        {"x,y,phi_deg,mode,extra\n5,2.9,0,1,0\n", "line 1"},
        {"y,x,phi_deg,mode\n" + kRow, "line 1"},
        {kHeader + "5,2.9,0\n", "line 2"},
        {kHeader + "5,2.9,0,1,\n", "line 2"},
        {kHeader + kRow + "nan,2.9,0,1\n", "line 3, column x"},
        {kHeader + "5,inf,0,1\n", "line 2, column y"},
        {kHeader + "5,2.9,-Infinity,1\n", "line 2, column phi_deg"},
        {kHeader + "1e400,2.9,0,1\n", "line 2, column x"},
        {kHeader + "0x10,2.9,0,1\n", "line 2, column x"},
        {kHeader + "5,2.9,,1\n", "line 2, column phi_deg"},
        {kHeader + "5,2.9,1.2.3,1\n", "line 2, column phi_deg"},
        {kHeader + "\"5\",2.9,0,1\n", "line 2, column x"},
        {kHeader + "5,2 .9,0,1\n", "line 2, column y"},
        {kHeader + "5,2.9,0,9\n", "line 2, column mode"},
        {kHeader + "5,2.9,0,-1\n", "line 2, column mode"},
        {kHeader + "5,2.9,0,1.5\n", "line 2, column mode"},
        {kHeader + "5,2.9,0,99999999999999999999\n", "line 2, column mode"},
        {kHeader + std::string("5,2.9,0,1\0\n", 11), "line 2"},
    };
    for (const Case& c : cases) {
        INFO("input: " << c.args);
        const Run r = indices(c.args, dir);
        require_rejected(r, 3, c.named, dir);
        CHECK(r.out.empty());
    }
    require_rejected(vam_run("indices", dir), 3, "input: is empty", dir);  // stdin is /dev/null
    require_rejected(vam_run("indices --geometry", dir), 3, "--geometry", dir);  // the value is missing
}

TEST_CASE("vam indices: shared options and input files", "[cli][bad-input][indices]") {
    const fs::path dir = scratch("indices_options");
    for (const Case& c : model_option_cases(dir)) {
        INFO(c.args);
        const Run r = indices(kHeader + kRow, dir, c.args);
        require_rejected(r, c.status, c.named, dir);
        CHECK(r.out.empty());
    }
    require_rejected(vam_run("indices --input no-such.csv", dir), 1, "no-such.csv", dir);
    require_rejected(vam_run("indices --input adir", dir), 1, "adir", dir);
    // stdout that cannot take the output is an I/O failure, not a crash.
    spit(dir / "input.csv", kHeader + kRow);
    const int raw = std::system(("\"" VAM_CLI "\" indices < \"" + (dir / "input.csv").string() + "\" > /dev/full 2> \"" +
                                 (dir / "stderr.txt").string() + "\"").c_str());
    CHECK((WIFEXITED(raw) && WEXITSTATUS(raw) == 1));
    CHECK(slurp(dir / "stderr.txt").find("stdout") != std::string::npos);
}

TEST_CASE("vam indices accepts BOM, CRLF, blank lines and padded fields", "[cli][indices]") {
    const fs::path dir = scratch("indices_accept");
    const Run plain = indices(kHeader + kRow, dir);
    REQUIRE(plain.status == 0);
    for (const std::string& csv : std::vector<std::string>{"\xEF\xBB\xBF" + kHeader + kRow, std::string("x,y,phi_deg,mode\r\n5,2.9,0,1\r\n"),
                                   "\n" + kHeader + "\n" + kRow + "\n\n\r\n  \n", " x , y ,phi_deg,\tmode\n 5,2.9 ,0,1\n",
                                   kHeader + "+5,2.90,0e0,01\n", kHeader + "5.,29e-1,0.,1\n"}) {
        INFO("input: " << csv);
        const Run r = indices(csv, dir);
        INFO("stderr: " << r.err);
        CHECK(r.status == 0);
        CHECK(r.out.substr(r.out.find('\n')) == plain.out.substr(plain.out.find('\n')));
    }
    // Below the smallest double reads as its nearest double, not an error.
    const Run tiny = indices(kHeader + "5,2.9,1e-400,1\n", dir);
    CHECK(tiny.status == 0);
    // A far pose, a huge angle, an empty table: worst values or no rows, never NaN.
    const Run far = indices(kHeader + "1e300,-1e300,1e300,0\n", dir);
    CHECK(far.status == 0);
    CHECK(far.out.find("nan") == std::string::npos);
    CHECK(far.out.find(",0,0,90,0\n") != std::string::npos);
    CHECK(indices(kHeader, dir).out == "x,y,phi_deg,mode,reachable,inv_kappa,psi_deg,valid\n");
}

TEST_CASE("vam indices reads a large input in linear time", "[cli][indices][large]") {
    const fs::path dir = scratch("indices_large");
    const int large = kSanitized ? 200000 : 2000000;
    auto time_rows = [&](int rows) {
        {
            std::ofstream out(dir / "input.csv", std::ios::binary);
            out << kHeader;
            const std::string block = [&] {
                std::string b;
                for (int i = 0; i < 1000; ++i) b += kRow;
                return b;
            }();
            for (int i = 0; i < rows / 1000; ++i) out << block;
        }
        const auto t0 = std::chrono::steady_clock::now();
        const std::string command = "\"" VAM_CLI "\" indices < \"" + (dir / "input.csv").string() +
                                    "\" | wc -l > \"" + (dir / "lines.txt").string() + "\"";
        REQUIRE(std::system(command.c_str()) == 0);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        CHECK(std::stol(slurp(dir / "lines.txt")) == rows + 1);
        return seconds;
    };
    const double small = time_rows(large / 10);
    const double big = time_rows(large);
    WARN(large << " rows in " << big << " s; " << large / 10 << " rows in " << small << " s");
    // Linear time: ten times the rows takes about ten times as long (the bound leaves
    // room for a shared, busy machine; a quadratic reader would be ~100 times).
    CHECK(big < 30.0 * std::max(small, 0.05));
    fs::remove(dir / "input.csv");
}

TEST_CASE("vam workspace: bad values, files and output paths", "[cli][bad-input][workspace]") {
    if (!has_subcommand("workspace")) {
        WARN("vam workspace is not built; its bad-input matrix is skipped");
        return;
    }
    const fs::path dir = scratch("workspace");
    const std::string quick = " --grid 21 --phi-step 5 --table 2";
    for (const Case& c : model_option_cases(dir)) {
        INFO(c.args);
        require_rejected(vam_run("workspace " + c.args + quick + " --json out.json", dir), c.status, c.named, dir);
    }
    // Each message names the flag as typed ("--grid: ", not the library's "grid: ").
    const std::vector<Case> cases{
        {"--grid 1000000000", "invalid input: --grid: "}, {"--grid 4002", "invalid input: --grid: "},
        {"--grid -1", "invalid input: --grid: "},          {"--grid 5", "invalid input: --grid: "},
        {"--grid 1e9", "invalid input: --grid: "},         {"--grid abc", "invalid input: --grid: "},
        {"--phi nan", "invalid input: --phi: must be a decimal number, got \"nan\""},
        {"--phi inf", "invalid input: --phi: "},
        {"--phi-step 0", "invalid input: --phi-step: must be positive, got 0"},
        {"--phi-step 1e-9", "invalid input: --phi-step: gives more than 10000 orientations, got 1e-09"},
        {"--phi-step -inf", "invalid input: --phi-step: "}, {"--threads 0", "invalid input: --threads: "},
        {"--threads 300", "invalid input: --threads: "},   {"--table 5", "invalid input: --table: "},
        {"--length -1", "invalid input: --length: "},
    };
    for (const Case& c : cases) {
        INFO(c.args);
        // --grid once: twice would be CLI11's "At Most 1 required" whatever the value.
        const std::string grid = c.args.rfind("--grid", 0) == 0 ? "" : " --grid 21";
        require_rejected(vam_run("workspace " + c.args + grid + " --json out.json", dir), 3, c.named, dir);
    }
    for (const std::string& path : std::vector<std::string>{"/proc/vam-no-such/out.json", "missing/dir/out.json", "adir"}) {
        INFO(path);
        require_rejected(vam_run("workspace" + quick + " --json " + path, dir), 1, path, dir);
    }
    require_rejected(vam_run("workspace" + quick + " --svg /proc/vam-no-such", dir), 1, "/proc/vam-no-such", dir);
}

TEST_CASE("vam plan: bad values, files and output paths", "[cli][bad-input][plan]") {
    if (!has_planner()) {
        WARN("built without the planner; the bad-input matrix of vam plan is skipped");
        return;
    }
    const fs::path dir = scratch("plan");
    const std::string query = " --start 4.6,2.6,12 --goal 5.5,2.7,22 --iterations 300";
    for (const Case& c : model_option_cases(dir)) {
        INFO(c.args);
        require_rejected(vam_run("plan " + c.args + query + " --out out.json", dir), c.status, c.named, dir);
    }
    const std::vector<Case> cases{
        {"--start nan,2.6,12 --goal 5.5,2.7,22", "--start"},   {"--start 4.6,inf,12 --goal 5.5,2.7,22", "--start"},
        {"--start 4.6,2.6,12 --goal 5.5,2.7,1e400", "--goal"}, {"--start 4.6,2.6,12 --goal '5.5,2.7,2 2'", "--goal"},
        {"--start 4.6,2.6,12 --goal 0x5,2.7,22", "--goal"},
        {"--start 4.6,2.6, --goal 5.5,2.7,22", "--start"},     {"--start ,, --goal 5.5,2.7,22", "--start"},
        {"--start 4.6,2.6,12 --goal 5.5,2.7,22,", "--goal"},   {"--start 1e300,0,0 --goal 5.5,2.7,22", "start"},
        {"--goal 5.5,2.7,22", "--start"},
    };
    for (const Case& c : cases) {
        INFO(c.args);
        require_rejected(vam_run("plan " + c.args + " --iterations 300 --out out.json", dir), 3, c.named, dir);
    }
    for (const Case& c : std::vector<Case>{{"--time 0", "--time"}, {"--time -1", "--time"}, {"--time nan", "--time"},
                                           {"--time inf", "--time"}, {"--time abc", "--time"}, {"--seed 0", "--seed"},
                                           {"--seed -1", "--seed"}, {"--seed 4294967296", "--seed"},
                                           {"--iterations -5", "--iterations"}, {"--iterations x", "--iterations"},
                                           {"--switch-cost nan", "--switch-cost"}, {"--switch-cost inf", "--switch-cost"},
                                           {"--start-mode 9", "--start-mode"}, {"--goal-mode -1", "--goal-mode"},
                                           {"--planner ''", "--planner"}}) {
        INFO(c.args);
        require_rejected(vam_run("plan --start 4.6,2.6,12 --goal 5.5,2.7,22 " + c.args + " --out out.json", dir), 3,
                         c.named, dir);
    }
    for (const std::string& path : std::vector<std::string>{"/proc/vam-no-such/plan.json", "missing/dir/plan.json", "adir"}) {
        INFO(path);
        require_rejected(vam_run("plan" + query + " --out " + path, dir), 1, path, dir);
        // The plan is written first: a failing SVG must take it away again.
        require_rejected(vam_run("plan" + query + " --out plan.json --svg " + path, dir), 1, path, dir);
    }
    // A device is written in place, never replaced by a rename (we may run as root).
    require_rejected(vam_run("plan" + query + " --out /dev/full", dir), 1, "/dev/full", dir);
    struct stat st {};
    REQUIRE(::stat("/dev/full", &st) == 0);
    CHECK(S_ISCHR(st.st_mode));
}

TEST_CASE("vam plan: an iteration budget and a seed give identical waypoints", "[cli][plan][determinism]") {
    if (!has_planner()) {
        WARN("built without the planner; the determinism test of vam plan is skipped");
        return;
    }
    const fs::path dir = scratch("determinism");
    // The demonstration's ends need a switch (vamrm); the lattice, a search over a
    // fixed grid, gets a shorter query that it solves in a few thousand expansions.
    // --time differs between the runs: with --iterations no clock is consulted.
    struct Query {
        std::string planner, query;
    };
    for (const Query& q : {Query{"vamrm", "--start 4.2,0.25,10 --goal 7.65,3.6,10 --iterations 1500"},
                           Query{"lattice", "--start 4.6,2.6,12 --goal 5.5,2.7,22 --iterations 20000"}}) {
        INFO(q.planner);
        const std::string args = "plan " + q.query + " --seed 11 --planner " + q.planner;
        REQUIRE(vam_run(args + " --time 0.01 --out a.json", dir).status == 0);
        REQUIRE(vam_run(args + " --time 30 --out b.json", dir).status == 0);
        const auto a = nlohmann::json::parse(slurp(dir / "a.json"));
        const auto b = nlohmann::json::parse(slurp(dir / "b.json"));
        REQUIRE(a.at("waypoints").size() >= 2);
        CHECK(a.at("waypoints") == b.at("waypoints"));
        for (const char* key : {"cost", "length", "switches"}) CHECK(a.at(key) == b.at(key));
    }
}

TEST_CASE("vam serve: a bad setting is refused before it listens, naming the flag and the bound", "[cli][bad-input][serve]") {
    if (!has_subcommand("serve")) return;  // built without the server
    const fs::path dir = scratch("serve_flags");
    const std::vector<Case> cases{
        {"--max-body -5", "--max-body: below the bound 1 bytes, got -5"},
        {"--max-body 0x10", "--max-body: \"0x10\" is not a whole number"},
        {"--max-body 1e3", "--max-body: \"1e3\" is not a whole number"},
        {"--max-body 99999999999999999999", "--max-body: above the bound 1000000000 bytes"},
        {"--port 70000", "--port: above the bound 65535"},
        {"--port -1", "--port: below the bound 0"},
        {"--threads 0", "--threads: below the bound 1"},
        {"--threads 2000", "--threads: above the bound 1024"},
        {"--max-plan-time 0", "--max-plan-time: must be above 0 s"},
        {"--max-plan-time nan", "--max-plan-time"},
        {"--plan-wait -1", "--plan-wait: below the bound 0 s"},
        {"--request-timeout 0.01", "--request-timeout: below the bound 0.1 s"},
        {"--request-memory inf", "--request-memory"},
    };
    for (const Case& c : cases) {
        INFO("serve " << c.args);
        // A setting accepted by mistake would serve: the time limit ends it, and the status fails.
        const std::string port = c.args.rfind("--port", 0) == 0 ? "" : "--port 0 ";
        require_rejected(vam_run("serve " + port + c.args, dir, "/dev/null", 10), c.status, c.named, dir);
    }
}

TEST_CASE("vam plan: a planner parameter's value is a decimal number", "[cli][bad-input][plan][planner]") {
    const fs::path dir = scratch("planner_params");
    // OMPL's own reader takes "1=2" as 1 and "0x10" as 0: both used to pass silently.
    for (const char* value : {"1=2", "0x10", "inf", "two"}) {
        INFO(value);
        require_rejected(vam_run(std::string("plan --iterations 50 --planner-param edge_probes=") + value, dir), 3,
                         "--planner-param edge_probes: must be a decimal number", dir);
    }
    CHECK(vam_run("plan --iterations 50 --planner-param edge_probes=2 --out p.json", dir).status == 0);
}

}  // namespace test_cli_bad_input
