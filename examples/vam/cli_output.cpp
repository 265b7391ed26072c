#include "cli_output.hpp"

#include <cstdio>
#include <iostream>

#include "vam/io/number_format.hpp"

namespace vam::cli {
namespace {
bool quiet_flag = false;
}  // namespace

void set_quiet(bool quiet) { quiet_flag = quiet; }
bool quiet() { return quiet_flag; }

void warn(const std::string& message) { std::cerr << "vam: warning: " << message << "\n"; }

void warn_unusual_thresholds(double min_inv_kappa, double max_psi_deg) {
    constexpr double kPi = 3.14159265358979323846;
    if (max_psi_deg <= kPi / 2.0) {
        char degrees[32];
        std::snprintf(degrees, sizeof degrees, "%.4g", max_psi_deg * 180.0 / kPi);  // a hint: 4 digits
        warn("--max-psi is in degrees: psi < " + io::format_double(max_psi_deg) +
             " deg holds almost nowhere, so (nearly) every pose is invalid; if " + io::format_double(max_psi_deg) +
             " was meant in radians, that is --max-psi " + degrees);
    } else if (max_psi_deg < 5.0) {
        // psi < 5 deg holds in some mode at 0-8 % of the reachable positions of the
        // paper's mechanism for phi in [-60, 60] deg (psi < 20 deg: up to 99.7 %).
        warn("--max-psi " + io::format_double(max_psi_deg) +
             " deg leaves few valid poses (the paper's threshold is 75 deg)");
    }
    // No such check for --min-inv-kappa: every value of its range [0, 1) is met somewhere
    // (kappa_F^-1 > 0.6 holds in some mode at 69-94 % of the reachable positions of the
    // paper's mechanism for phi in [-60, 60] deg), and it has no unit to confuse.
    (void)min_inv_kappa;
}

void summary(const std::string& line) {
    if (!quiet_flag) std::cout << line << "\n";
}

std::string file_list(const std::vector<std::string>& paths) {
    std::string text;
    for (std::size_t i = 0; i < paths.size(); ++i) {
        if (i > 0) text += i + 1 == paths.size() ? " and " : ", ";
        text += paths[i];
    }
    return text;
}

}  // namespace vam::cli
