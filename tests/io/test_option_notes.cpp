// The warnings about options (vam/io/option_notes.hpp): one rule in two spellings, the
// vam program's flags and the Python module's arguments, with the same words.

#include <catch2/catch.hpp>

#include <cctype>
#include <string>
#include <vector>

#include "vam/io/option_notes.hpp"

namespace test_option_notes {

using vam::io::PlanOption;
using vam::io::PlanRun;
using vam::io::Spelling;

namespace {

/// A CLI line in the Python module's spelling: "--max-joint-jerk" as "max_joint_jerk",
/// "--max-psi 74.48" as "max_psi=74.48", "--trajectory or --animate" as "trajectory".
std::string as_python(std::string line) {
    const auto replace = [&line](const std::string& from, const std::string& to) {
        for (std::size_t at = line.find(from); at != std::string::npos; at = line.find(from, at + to.size()))
            line.replace(at, from.size(), to);
    };
    replace("--trajectory or --animate", "trajectory");
    for (std::size_t at = line.find("--max-psi "); at != std::string::npos; at = line.find("--max-psi ", at + 1))
        if (at + 10 < line.size() && std::isdigit(static_cast<unsigned char>(line[at + 10])))
            line.replace(at, 10, "max_psi=");  // a value set, not the option named
    for (std::size_t at = line.find("--"); at != std::string::npos; at = line.find("--", at)) {
        line.erase(at, 2);
        for (std::size_t i = at; i < line.size() && (std::isalnum(static_cast<unsigned char>(line[i])) || line[i] == '-'); ++i)
            if (line[i] == '-') line[i] = '_';
    }
    return line;
}

}  // namespace

TEST_CASE("options with no effect: the planner's with a given path, timing without a timed path") {
    using O = PlanOption;
    const auto cli = [](const std::vector<O>& given, const PlanRun& run) {
        return vam::io::ineffective_plan_options(given, run, Spelling::Cli);
    };
    CHECK(cli({O::Planner, O::Seed}, PlanRun{true, false, false, false}) ==
          std::vector<std::string>{"--planner and --seed have no effect with --along: the given pose path is "
                                   "scheduled, not planned"});
    CHECK(cli({O::Time, O::Iterations}, PlanRun{}) ==
          std::vector<std::string>{"--time has no effect with --iterations: the work budget replaces the time limit"});
    CHECK(cli({O::Time, O::Iterations}, PlanRun{false, true, false, false}).empty());  // a roadmap's own budget
    CHECK(cli({O::MaxJointJerk}, PlanRun{}) ==
          std::vector<std::string>{"--max-joint-jerk has no effect without --trajectory or --animate (no timed path "
                                   "is made)"});
    CHECK(cli({O::MaxJointJerk}, PlanRun{false, false, true, false}).empty());
    // --schedule time times every run: only the sampling has no effect then.
    CHECK(cli({O::MaxJointJerk, O::Rate, O::Dt}, PlanRun{false, false, false, true}) ==
          std::vector<std::string>{"--rate and --dt have no effect without --trajectory or --animate (no timed path "
                                   "is made)"});
    CHECK(cli({O::Planner, O::Time, O::Seed}, PlanRun{}).empty());  // a planned path: they count
    CHECK(cli({}, PlanRun{true, false, false, false}).empty());

    // The Python module's words are the program's, in its names.
    const std::vector<std::vector<O>> givens{{O::Planner, O::Seed, O::MaxMemory}, {O::Time, O::Iterations},
                                             {O::Blend, O::SwitchDuration, O::MaxJointAcceleration}};
    for (const auto& given : givens) {
        for (const PlanRun run : {PlanRun{true, false, false, false}, PlanRun{}}) {
            const auto c = cli(given, run);
            const auto p = vam::io::ineffective_plan_options(given, run, Spelling::Python);
            REQUIRE(c.size() == p.size());
            for (std::size_t i = 0; i < c.size(); ++i) CHECK(as_python(c[i]) == p[i]);
        }
    }
}

TEST_CASE("thresholds that validate but make little sense") {
    const auto notes = [](double max_psi, Spelling s) { return vam::io::unusual_thresholds({0.15, max_psi}, s); };
    REQUIRE(notes(1.3, Spelling::Cli).size() == 1);
    CHECK(notes(1.3, Spelling::Cli)[0] ==
          "--max-psi is in degrees: psi < 1.3 deg holds almost nowhere, so (nearly) every pose is invalid; if 1.3 "
          "was meant in radians, that is --max-psi 74.48");
    CHECK(as_python(notes(1.3, Spelling::Cli)[0]) == notes(1.3, Spelling::Python)[0]);
    REQUIRE(notes(3.0, Spelling::Python).size() == 1);
    CHECK(notes(3.0, Spelling::Python)[0] == "max_psi=3 deg leaves few valid poses (the paper's threshold is 75 deg)");
    CHECK(as_python(notes(3.0, Spelling::Cli)[0]) == notes(3.0, Spelling::Python)[0]);
    CHECK(notes(75.0, Spelling::Cli).empty());
    CHECK(notes(5.0, Spelling::Python).empty());
    CHECK(vam::io::listed({"a", "b", "c"}) == "a, b and c");
}

}  // namespace test_option_notes
