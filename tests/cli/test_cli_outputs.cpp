// What a failed run leaves behind: files that existed before keep their bytes, special
// files stay where they are, two outputs cannot share a path, deep documents are
// refused and a failed stdout is a failure.

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_support.hpp"

namespace test_cli_outputs {

namespace fs = std::filesystem;
using vam::test::run_vam;
using vam::test::scratch_dir;
using vam::test::slurp;

namespace {

const std::string kQuery = "plan --start 5,2.9,0 --goal 5.3,2.9,0 --iterations 200 --seed 1";

using vam::test::spit;

}  // namespace

TEST_CASE("vam plan: a failed output leaves the files that existed byte-identical", "[cli][outputs][planner]") {
    const fs::path dir = vam::test::process_scratch_dir("test_cli_outputs", "existing");
    spit(dir / "p.json", "ORIGINAL\n");
    CHECK(run_vam(kQuery + " --out p.json --svg /proc/x.svg", dir) == 1);
    CHECK(slurp(dir / "stderr.txt").find("/proc/x.svg") != std::string::npos);
    CHECK(slurp(dir / "p.json") == "ORIGINAL\n");
    // Only what the test made is there: no temporary survives.
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename() != "stdout.txt" && e.path().filename() != "stderr.txt";
    CHECK(n == 1);
    // The same run with good paths replaces it.
    CHECK(run_vam(kQuery + " --out p.json --svg p.svg", dir) == 0);
    CHECK(slurp(dir / "p.json").find("\"solved\"") != std::string::npos);
}

TEST_CASE("vam plan: an output in a missing folder is status 1 and no summary says it was written",
          "[cli][outputs][planner]") {
    const fs::path dir = vam::test::process_scratch_dir("test_cli_outputs", "missing");
    CHECK(run_vam(kQuery + " --out no-such-folder/p.json", dir) == 1);
    CHECK(slurp(dir / "stderr.txt").find("no-such-folder/p.json") != std::string::npos);
    CHECK(slurp(dir / "stdout.txt").find("wrote") == std::string::npos);
    CHECK_FALSE(fs::exists(dir / "no-such-folder"));
    // The same with the folder there: the summary names the file, which exists.
    fs::create_directory(dir / "folder");
    CHECK(run_vam(kQuery + " --out folder/p.json", dir) == 0);
    CHECK(slurp(dir / "stdout.txt").find("wrote folder/p.json") != std::string::npos);
    CHECK(fs::exists(dir / "folder" / "p.json"));
}

TEST_CASE("vam plan: a FIFO given as an output is never removed", "[cli][outputs][planner]") {
    const fs::path dir = vam::test::process_scratch_dir("test_cli_outputs", "fifo");
    REQUIRE(::mkfifo((dir / "pipe.json").c_str(), 0600) == 0);
    CHECK(run_vam(kQuery + " --out pipe.json --svg /proc/x.svg", dir) == 1);
    CHECK(fs::is_fifo(dir / "pipe.json"));
}

TEST_CASE("Two outputs on one path are status 3 before any work", "[cli][outputs][bad-input]") {
    const fs::path dir = vam::test::process_scratch_dir("test_cli_outputs", "same");
    CHECK(run_vam(kQuery + " --out x.json --svg x.json", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("--svg") != std::string::npos);
    CHECK(run_vam(kQuery + " --out x.json --trajectory ./x.json", dir) == 3);
    CHECK_FALSE(fs::exists(dir / "x.json"));
    CHECK(run_vam("design --budget 1 --out r.json --report r.json", dir) == 3);
    CHECK_FALSE(fs::exists(dir / "r.json"));
}

TEST_CASE("vam design: a design file nested 100 000 deep is invalid input, not a crash", "[cli][outputs][bad-input]") {
    const fs::path dir = vam::test::process_scratch_dir("test_cli_outputs", "deep");
    spit(dir / "deep.json", "{\"geometry\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
    CHECK(run_vam("design --design deep.json --out best.json --report report.json", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("depth limit") != std::string::npos);
    spit(dir / "deep_geometry.json", std::string(100000, '[') + std::string(100000, ']'));
    CHECK(run_vam("indices --geometry deep_geometry.json < /dev/null", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("depth limit") != std::string::npos);
}

TEST_CASE("A stdout that cannot be written is status 1", "[cli][outputs]") {
    if (!fs::exists("/dev/full")) {
        WARN("no /dev/full on this machine: skipped");
        return;
    }
    const fs::path dir = vam::test::process_scratch_dir("test_cli_outputs", "full");
    const std::string command = "cd \"" + dir.string() + "\" && printf 'x,y,phi_deg,mode\\n5,2.9,0,0\\n' | \"" +
                                std::string(VAM_CLI) + "\" indices > /dev/full 2> stderr.txt";
    const int status = std::system(command.c_str());
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    CHECK(slurp(dir / "stderr.txt").find("stdout") != std::string::npos);
}

}  // namespace test_cli_outputs
