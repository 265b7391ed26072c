#include "cli_output.hpp"

#include <cstdio>
#include <iostream>

#include "vam/io/number_format.hpp"

namespace vam::cli {
namespace {
bool quiet_flag = false;
// Above this, kappa_F^-1 (Eq. (9)) holds in few poses of the default mechanism in any
// mode (docs/conventions.md section 6).
constexpr double kUnusualMinInvKappa = 0.6;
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
    } else if (max_psi_deg < 10.0) {
        warn("--max-psi " + io::format_double(max_psi_deg) +
             " deg leaves very few valid poses (the paper's threshold is 75 deg)");
    }
    if (min_inv_kappa >= kUnusualMinInvKappa) {
        warn("--min-inv-kappa " + io::format_double(min_inv_kappa) +
             " leaves very few valid poses (the paper's threshold is 0.15)");
    }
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
