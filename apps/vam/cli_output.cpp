#include "cli_output.hpp"

#include <iostream>

#include "vam/io/option_notes.hpp"

namespace vam::cli {
namespace {
bool quiet_flag = false;
}  // namespace

void set_quiet(bool quiet) { quiet_flag = quiet; }
bool quiet() { return quiet_flag; }

void warn(const std::string& message) { std::cerr << "vam: warning: " << message << "\n"; }

void warn_unusual_thresholds(double min_inv_kappa, double max_psi_deg) {
    for (const std::string& line : io::unusual_thresholds(Thresholds{min_inv_kappa, max_psi_deg}, io::Spelling::Cli))
        warn(line);
}

void summary(const std::string& line) {
    if (!quiet_flag) std::cout << line << "\n";
}

std::string file_list(const std::vector<std::string>& paths) { return io::listed(paths); }

}  // namespace vam::cli
