#include "option_limits.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "vam/kinematics/error.hpp"

namespace vam::cli {
namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", v);
    return text;
}

std::string with_unit(double v, const char* unit) { return number(v) + (*unit ? std::string(" ") + unit : ""); }

/// Empty when `value` is within `limit`; otherwise why not.
std::string out_of_bound(const OptionLimit& limit, double value, const std::string& text) {
    if (std::isnan(value)) return "";  // the command's own check names it
    if (value > limit.max) {
        return text + " is above the bound " + with_unit(limit.max, limit.unit) + ": " + limit.why;
    }
    if (!std::isnan(limit.min) && value < limit.min && !(limit.zero_ok && value == 0.0)) {
        return text + " is below the bound " + with_unit(limit.min, limit.unit) +
               (limit.zero_ok ? " (0: no limit)" : "") + ": " + limit.why;
    }
    return "";
}

/// Checks the text of an integer option: decimal digits only, leading zeros dropped (so
/// "010" reads as ten, not as C's octal eight). Leaves a leading '-' to the command's own
/// check, which names the value.
std::string check_integer_text(const OptionLimit& limit, std::string& text) {
    std::size_t i = 0;
    const bool negative = !text.empty() && text[0] == '-';
    if (!text.empty() && (text[0] == '+' || text[0] == '-')) i = 1;
    if (i == text.size() || text.find_first_not_of("0123456789", i) != std::string::npos) {
        return "\"" + text + "\" is not a whole number in decimal digits";
    }
    const std::size_t first = std::min(text.find_first_not_of('0', i), text.size() - 1);
    const std::string digits = text.substr(first);
    text = (negative ? "-" : "") + digits;
    if (negative) return "";
    errno = 0;
    const unsigned long long v = std::strtoull(digits.c_str(), nullptr, 10);
    if (errno == ERANGE || static_cast<double>(v) > limit.max) {
        return digits + " is above the bound " + with_unit(limit.max, limit.unit) + ": " + limit.why;
    }
    return out_of_bound(limit, static_cast<double>(v), digits);
}

/// Checks the text of a real option: a decimal number (no hexadecimal), within the bound.
/// Non-numbers and NaN are left to CLI11 and to the command's own checks.
std::string check_real_text(const OptionLimit& limit, const std::string& text) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin || *end != '\0') return "";  // not a number: CLI11's message
    const bool words = text.find_first_not_of("0123456789+-.eE") != std::string::npos;
    const bool special = std::isinf(v) || std::isnan(v);
    if (words && !special) return "\"" + text + "\" is not a decimal number";
    return out_of_bound(limit, v, text);
}

}  // namespace

const std::vector<OptionLimit>& option_limits() {
    // The bounds keep every accepted input within about 1 GB of memory and within its
    // budget (docs/robustness.md, "Soak"); each reason says what a larger value would do.
    static const std::vector<OptionLimit> table{
        // vam plan: budgets.
        {"plan", "--time", false, kNone, 1e6, false, "s", "a budget of more than 11 days is no budget"},
        {"plan", "--iterations", true, kNone, 1e9, false, "", "vamrm runs about 1e5 iterations a second on the demonstration query: 1e9 take hours"},
        {"plan", "--max-memory", false, kNone, 1e6, false, "MB", "1 TB, beyond any machine's memory"},
        {"*", "--seed", true, kNone, 4294967295.0, false, "", "the random generators take a 32-bit seed"},
        {"plan", "--switch-cost", false, kNone, 1e6, false, "",
         "a switch costing more than 1e6 outweighs any path in the workspace (path lengths are below 1e3); larger "
         "values only overflow the cost sums"},
        {"plan", "--start-mode", true, kNone, 8, false, "", "actuating modes are 1 to 8"},
        {"plan", "--goal-mode", true, kNone, 8, false, "", "actuating modes are 1 to 8"},
        // vam plan: the trajectory. Sample count = duration x rate, bounded again by the
        // library (at most 1e6 samples: docs/conventions.md section 8).
        {"plan", "--rate", false, 1e-3, 1e4, false, "Hz",
         "faster than any servo loop, a rate only multiplies the samples (and far faster, the period vanishes "
         "beside the clock: 1e20 Hz gave 3 rows); slower, a sample is more than 1000 s from the next"},
        {"plan", "--dt", false, 1e-4, 1e3, false, "s", "the bounds of --rate, 1e-3 to 1e4 Hz"},
        {"plan", "--blend", false, kNone, 1e3, false, "", "the workspace is smaller than 1e3 in the path metric"},
        {"plan", "--max-joint-velocity", false, 0.1, 1e6, false, "deg/s",
         "slower joints make trajectories of hours whose timing exhausts memory; faster is beyond any actuator"},
        {"plan", "--max-joint-acceleration", false, 0.01, 1e8, false, "deg/s^2",
         "the same: the duration grows as the limit falls"},
        {"plan", "--max-joint-jerk", false, 1.0, 1e10, true, "deg/s^3",
         "the jerk-limited timing costs time in proportion to the duration, which grows as the limit falls"},
        {"plan", "--switch-duration", false, kNone, 3600, false, "s",
         "a clutch change of more than an hour; longer ones would swamp the trajectory's clock"},
        {"plan", "--payload", false, kNone, 1e9, false, "",
         "each component's magnitude; the static torques J^T w must stay finite in every pose"},
        // vam workspace and vam design.
        {"workspace", "--grid", true, kNone, 4001, false, "nodes a side", "16 M positions, the maps' memory guard"},
        {"workspace", "--threads", true, kNone, 256, false, "", "more threads than any machine's cores"},
        {"design", "--threads", true, kNone, 256, false, "", "more threads than any machine's cores"},
        {"design", "--budget", true, kNone, 100000, false, "evaluations", "each evaluation maps a workspace"},
        {"design", "--global-grid", true, kNone, 4001, false, "nodes a side", "the maps' memory guard"},
        {"design", "--local-grid", true, kNone, 4001, false, "nodes a side", "the maps' memory guard"},
        // vam roadmap build.
        {"build", "--time", false, kNone, 1e6, false, "s", "a budget of more than 11 days is no budget"},
        {"build", "--samples", true, kNone, 1e8, false, "", "the roadmap stops at --max-memory long before"},
        {"build", "--neighbours", true, kNone, 1000, false, "", "each pose is joined to at most 1000 others"},
        {"build", "--max-memory", false, kNone, 1e6, false, "MB", "1 TB, beyond any machine's memory"},
    };
    return table;
}

const OptionLimit& option_limit(const std::string& command, const std::string& flag) {
    for (const OptionLimit& l : option_limits()) {
        if ((command == l.command || std::string(l.command) == "*") && flag == l.flag) return l;
    }
    throw std::logic_error("no bound for " + command + " " + flag);
}

void apply_option_limits(CLI::App& command) {
    for (const OptionLimit& limit : option_limits()) {
        if (std::string(limit.flag) == "--payload") continue;  // three numbers: check_option_limit
        if (limit.command != command.get_name() && std::string(limit.command) != "*") continue;
        CLI::Option* option = command.get_option_no_throw(limit.flag);
        if (option == nullptr) continue;
        const OptionLimit* l = &limit;
        option->transform(CLI::Validator(
            [l](std::string& text) { return l->integer ? check_integer_text(*l, text) : check_real_text(*l, text); },
            "", "bound"));
    }
}

void check_option_limit(const std::string& command, const std::string& flag, double value) {
    const std::string reason = out_of_bound(option_limit(command, flag), std::fabs(value), number(value));
    if (!reason.empty()) throw_invalid(flag, reason);
}

void check_workspace_work(int grid, std::size_t orientations) {
    const double poses = static_cast<double>(grid) * grid * static_cast<double>(orientations);
    if (poses > kMaxWorkspacePoses) {
        throw_invalid("--grid and --phi-step",
                      "--grid " + std::to_string(grid) + " gives " + number(static_cast<double>(grid) * grid) +
                          " positions, times " + std::to_string(orientations) + " orientations = " + number(poses) +
                          " poses, above the bound " + number(kMaxWorkspacePoses) +
                          " (about 10 minutes on two cores); coarsen the grid or the orientation step");
    }
}

}  // namespace vam::cli
