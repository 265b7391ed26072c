#pragma once
// The bounds of the vam program's numeric options: one table (option_limits.cpp), each
// bound with its reason, listed in docs/conventions.md section 6 ("Bounds of the
// numeric options"). A value outside its bound is invalid input (status 3) whose message
// names the flag, the value, the bound and why. Integer options are read in decimal only
// ("010" is ten, "0x10" is an error).

#include <cstddef>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace vam::cli {

/// One bounded option of one subcommand.
struct OptionLimit {
    const char* command;  ///< "plan", "workspace", ... ("*": every subcommand that has the flag)
    const char* flag;     ///< "--rate"
    bool integer;         ///< whole numbers only, read in decimal
    double min;           ///< smallest accepted value (NaN: no lower bound here; the command checks it)
    double max;           ///< largest accepted value
    bool zero_ok;         ///< 0 is accepted below `min` (it means "no limit")
    const char* unit;     ///< "s", "MB", "" ...
    const char* why;      ///< the reason for the bound
};

/// Every bound, in the order of the documentation.
const std::vector<OptionLimit>& option_limits();

/// The bound of `flag` in `command`; throws std::logic_error when there is none.
const OptionLimit& option_limit(const std::string& command, const std::string& flag);

/// Attaches the bound of every flag of `command` that the table lists (call once, after
/// the options are added): the text is checked before CLI11 converts it.
void apply_option_limits(CLI::App& command);

/// Throws vam::Error(InvalidInput) naming `flag` when `value` is outside its bound (for
/// values the command reads itself, such as each component of --payload).
void check_option_limit(const std::string& command, const std::string& flag, double value);

/// The work of `vam workspace`: grid^2 positions times the orientations of Table 3 (and
/// one of Table 2) are evaluated in eight modes; refused above kMaxWorkspacePoses.
constexpr double kMaxWorkspacePoses = 4e9;
void check_workspace_work(int grid, std::size_t orientations);

/// A pose path given with --along holds at most this many poses.
constexpr std::size_t kMaxAlongPoses = 20000;

}  // namespace vam::cli
