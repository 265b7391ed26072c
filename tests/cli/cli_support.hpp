#pragma once
// Running the vam program from the CLI tests.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_files.hpp"

namespace vam::test {

namespace fs = std::filesystem;

/// A fresh scratch folder of `suite` for the calling process: ctest runs a file's test
/// cases in parallel processes, which must not share one.
inline fs::path process_scratch_dir(const std::string& suite, const std::string& name) {
    return scratch_dir(suite, name + "_" + std::to_string(::getpid()));
}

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

/// Whether this build's `vam` has the subcommand `name` (the server, for one, is
/// optional). `vam NAME --help` prints the program's own help with status 0 when NAME is
/// unknown, so the subcommand's own usage line is what says it exists.
inline bool has_subcommand(const std::string& name) {
    const fs::path dir = process_scratch_dir("cli_probe", name);
    return run_vam(name + " --help", dir) == 0 &&
           slurp(dir / "stdout.txt").find(" " + name + " [OPTIONS]") != std::string::npos;
}

/// Whether this build's `vam` has the planner: `vam roadmap` exists exactly then, while
/// `vam plan` exists in every build (without the planner it plans only along a given
/// pose path, --along).
inline bool has_planner() { return has_subcommand("roadmap"); }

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

/// Largest |k-th divided difference| x k! of the joint angles of a trajectory CSV
/// (`vam plan --trajectory`: columns t, ..., mode, q1, q2, q3 found by name) over windows
/// of k + 1 rows in one mode, rows more than 1e-4 s apart. By the mean-value theorem for
/// divided differences it never exceeds the largest |d^k q / dt^k|. `joint` 1-3: that
/// joint only; 0: all three.
inline double peak_csv_difference(const std::vector<std::vector<std::string>>& csv, int k, int joint = 0) {
    if (csv.empty()) return 0.0;
    const auto& header = csv.front();
    const auto column = [&header](const std::string& name) {
        return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    };
    const std::size_t t_col = column("t"), mode_col = column("mode"), q1 = column("q1");
    if (t_col >= header.size() || mode_col >= header.size() || q1 + 2 >= header.size()) return NAN;
    const auto num = [](const std::vector<std::string>& row, std::size_t i) { return std::stod(row.at(i)); };
    double peak = 0.0;
    for (std::size_t j = static_cast<std::size_t>(k) + 1; j < csv.size(); ++j) {
        bool same = true;
        for (int i = 1; i <= k; ++i)
            same = same && csv[j - i][mode_col] == csv[j][mode_col] && num(csv[j - i + 1], t_col) - num(csv[j - i], t_col) > 1e-4;
        if (!same) continue;
        for (std::size_t c = q1; c < q1 + 3; ++c) {
            if (joint != 0 && c != q1 + static_cast<std::size_t>(joint - 1)) continue;
            std::vector<double> d, t;
            for (int i = k; i >= 0; --i) {
                d.push_back(num(csv[j - static_cast<std::size_t>(i)], c));
                t.push_back(num(csv[j - static_cast<std::size_t>(i)], t_col));
            }
            for (int order = 1; order <= k; ++order)
                for (int i = k; i >= order; --i) d[i] = (d[i] - d[i - 1]) / (t[i] - t[i - order]);
            double factorial = 1.0;
            for (int i = 2; i <= k; ++i) factorial *= i;
            peak = std::max(peak, std::abs(d[static_cast<std::size_t>(k)]) * factorial);
        }
    }
    return peak;
}

}  // namespace vam::test
