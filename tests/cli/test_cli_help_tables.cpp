// `vam indices --help` lists the columns `vam indices` writes, in the order it writes
// them; `vam plan --help` and `vam indices --help` print the paper's Table 1, compared
// here with the table as the paper prints it (not with the program's own output).

#include <catch2/catch.hpp>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace test_cli_help_tables {

namespace fs = std::filesystem;
using namespace vam::test;

namespace {

// The paper's Table 1 ("active angles"), row by row, as it prints it.
const std::array<std::array<const char*, 3>, 8> kTable1{{{"alpha1", "alpha2", "alpha3"},
                                                          {"alpha1", "alpha2", "delta3"},
                                                          {"alpha1", "delta2", "alpha3"},
                                                          {"delta1", "alpha2", "alpha3"},
                                                          {"alpha1", "delta2", "delta3"},
                                                          {"delta1", "delta2", "alpha3"},
                                                          {"delta1", "alpha2", "delta3"},
                                                          {"delta1", "delta2", "delta3"}}};

std::vector<std::string> split(const std::string& text, char by) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string f;
    while (std::getline(in, f, by)) out.push_back(f);
    return out;
}

std::vector<std::string> words(const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    std::string w;
    while (in >> w) out.push_back(w);
    return out;
}

// The rows of the Table 1 block that follows the line "Actuating modes (the paper's Table 1)".
std::vector<std::vector<std::string>> table1_of(const std::string& help) {
    std::vector<std::vector<std::string>> rows;
    const std::vector<std::string> lines = split(help, '\n');
    std::size_t i = 0;
    while (i < lines.size() && lines[i].find("Actuating modes (the paper's Table 1)") == std::string::npos) ++i;
    for (i += 2; i < lines.size(); ++i) {  // past the title and the "mode leg 1 ..." heading
        const std::vector<std::string> w = words(lines[i]);
        if (w.size() != 4 || w[0].size() != 1 || w[0][0] < '1' || w[0][0] > '8') break;
        rows.push_back(w);
    }
    return rows;
}

// The column names `vam indices --help` lists, in order.
std::vector<std::string> listed_columns(const std::string& help) {
    std::vector<std::string> columns;
    const std::vector<std::string> lines = split(help, '\n');
    std::size_t i = 0;
    while (i < lines.size() && lines[i].rfind("Output columns", 0) != 0) ++i;
    for (++i; i < lines.size() && lines[i].rfind("  ", 0) == 0; ++i) {
        const std::size_t colon = lines[i].find(": ");
        if (colon == std::string::npos) break;
        for (const std::string& name : split(lines[i].substr(2, colon - 2), ',')) columns.push_back(name);
    }
    return columns;
}

}  // namespace

TEST_CASE("vam plan --help and vam indices --help print the paper's Table 1", "[cli][help][planner]") {
    const fs::path dir = scratch_dir("test_cli_help_tables", "table1");
    for (const char* command : {"plan", "indices"}) {
        INFO(command);
        REQUIRE(run_vam(std::string(command) + " --help", dir) == 0);
        const auto rows = table1_of(slurp(dir / "stdout.txt"));
        REQUIRE(rows.size() == 8);
        for (int n = 1; n <= 8; ++n) {
            INFO("mode " << n);
            CHECK(rows[n - 1][0] == std::to_string(n));
            for (int leg = 0; leg < 3; ++leg) CHECK(rows[n - 1][leg + 1] == kTable1[n - 1][leg]);
        }
    }
}

TEST_CASE("vam indices --help lists the columns vam indices writes in their order", "[cli][help][indices]") {
    const fs::path dir = scratch_dir("test_cli_help_tables", "columns");
    REQUIRE(run_vam("indices --help", dir) == 0);
    const std::vector<std::string> listed = listed_columns(slurp(dir / "stdout.txt"));
    REQUIRE(listed.size() >= 8);
    std::ofstream(dir / "poses.csv") << "x,y,phi_deg,mode\n5,2.9,10,0\n";
    std::ofstream(dir / "limits.json") << R"({"joint_limits": {"elbow": [-170, 170]}})";
    const std::string stiff = std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop_stiff.json";
    const std::string scene = std::string(VAM_SOURCE_DIR) + "/examples/scenes/pegs.json";
    // Each header the program writes is a subsequence of the listed columns, and together
    // they use every listed column.
    const std::string runs[] = {"", "--geometry limits.json", "--scene \"" + scene + "\"", "--geometry \"" + stiff + "\"",
                                "--geometry \"" + stiff + "\" --process-wrench 3,-20,0.7",
                                "--geometry \"" + stiff + "\" --scene \"" + scene + "\" --process-wrench 3,-20,0.7"};
    std::vector<bool> used(listed.size(), false);
    for (const std::string& run : runs) {
        INFO(run);
        REQUIRE(run_vam("indices --input poses.csv " + run, dir) == 0);
        const auto rows = read_csv(slurp(dir / "stdout.txt"));
        REQUIRE(rows.size() == 9);
        std::size_t at = 0;
        for (const std::string& column : rows[0]) {
            INFO(column);
            while (at < listed.size() && listed[at] != column) ++at;
            REQUIRE(at < listed.size());
            used[at++] = true;
        }
    }
    for (std::size_t i = 0; i < listed.size(); ++i) {
        INFO(listed[i]);
        CHECK(used[i]);
    }
}

}  // namespace test_cli_help_tables
