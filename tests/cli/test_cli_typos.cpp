// A mistyped option or subcommand is named, with the closest one the program knows;
// --planner-help and the run's own hint describe a planner's switching the same way.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <string>

#include "cli_support.hpp"

namespace test_cli_typos {

namespace fs = std::filesystem;
using vam::test::run_vam;
using vam::test::scratch_dir;
using vam::test::slurp;

namespace {

fs::path dir_for(const std::string& name) { return vam::test::process_scratch_dir("test_cli_typos", name); }

std::string stderr_of(const std::string& args, const fs::path& dir, int expected_status) {
    CHECK(run_vam(args, dir) == expected_status);
    return slurp(dir / "stderr.txt");
}

}  // namespace

TEST_CASE("a mistyped option is named with the option meant", "[cli][typos][planner]") {
    const fs::path dir = dir_for("options");
    std::string err = stderr_of("plan --strat 1,2,3", dir, 3);
    CHECK(err.find("unknown option --strat (did you mean --start?)") != std::string::npos);
    CHECK(err.find("1,2,3") == std::string::npos);  // the unknown option's value is not a second complaint
    err = stderr_of("indices --geometri g.json", dir, 3);
    CHECK(err.find("unknown option --geometri (did you mean --geometry?)") != std::string::npos);
    err = stderr_of("plan --min-inv-kapa=0.2", dir, 3);
    CHECK(err.find("unknown option --min-inv-kapa (did you mean --min-inv-kappa?)") != std::string::npos);
    // Nothing close: named without a guess.
    err = stderr_of("plan --frobnicate", dir, 3);
    CHECK(err.find("unknown option --frobnicate") != std::string::npos);
    CHECK(err.find("did you mean") == std::string::npos);
}

TEST_CASE("a mistyped subcommand is named with the subcommand meant", "[cli][typos][planner]") {
    const fs::path dir = dir_for("subcommands");
    std::string err = stderr_of("plna", dir, 3);
    CHECK(err.find("unknown subcommand plna (did you mean plan?)") != std::string::npos);
    err = stderr_of("workspaec", dir, 3);
    CHECK(err.find("unknown subcommand workspaec (did you mean workspace?)") != std::string::npos);
    err = stderr_of("plan stray", dir, 3);
    CHECK(err.find("unexpected argument stray") != std::string::npos);
}

TEST_CASE("the planner help says each planner's switching once and as the run does", "[cli][typos][planner]") {
    const fs::path dir = dir_for("planner_help");
    REQUIRE(run_vam("plan --planner-help", dir) == 0);
    const std::string out = slurp(dir / "stdout.txt");
    CHECK(out.find("(the default)") == std::string::npos);  // "(default)" after the name says it
    CHECK(out.find("vamrm (default):") != std::string::npos);
    const auto bit = out.find("BITstar:");
    REQUIRE(bit != std::string::npos);
    const std::string bit_line = out.substr(bit, out.find('\n', bit) - bit);
    CHECK(bit_line.find("cannot switch actuating modes") != std::string::npos);
    CHECK(bit_line.find("switch-proposing sampler") == std::string::npos);
}

}  // namespace test_cli_typos
