#pragma once
// Running the vam program from the CLI tests.

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_files.hpp"

namespace vam::test {

namespace fs = std::filesystem;

/// Runs `vam <args>` in `dir`, stdout and stderr to stdout.txt and stderr.txt there;
/// returns the exit status (-1 when it did not exit normally, e.g. a crash).
inline int run_vam(const std::string& args, const fs::path& dir) {
    const std::string command =
        "cd \"" + dir.string() + "\" && \"" + std::string(VAM_CLI) + "\" " + args + " > stdout.txt 2> stderr.txt";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// `vam <args>` as run_vam, killed after `limit_s` seconds (status 124 then, as
/// timeout(1) gives); `seconds` is the wall time it took.
struct TimedRun {
    int status = -1;
    double seconds = 0.0;
};
inline TimedRun run_vam_within(const std::string& args, const fs::path& dir, int limit_s) {
    const std::string command = "cd \"" + dir.string() + "\" && timeout -k 5 " + std::to_string(limit_s) + " \"" +
                                std::string(VAM_CLI) + "\" " + args + " > stdout.txt 2> stderr.txt";
    const auto t0 = std::chrono::steady_clock::now();
    const int status = std::system(command.c_str());
    TimedRun r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

/// Splits CSV text into rows of fields (no quoting: the project's CSV has none).
inline std::vector<std::vector<std::string>> read_csv(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::vector<std::string> fields;
        std::istringstream ls(line);
        std::string f;
        while (std::getline(ls, f, ',')) fields.push_back(f);
        rows.push_back(fields);
    }
    return rows;
}

}  // namespace vam::test
