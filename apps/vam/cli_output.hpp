#pragma once
// What the vam program tells the user besides its documents (docs/conventions.md
// section 6): the one-line summaries and progress that --quiet silences, and the
// warnings about options that have no effect, which it does not.

#include <string>
#include <vector>

namespace vam::cli {

/// --quiet: no summary line on stdout, no progress on stderr. Errors and warnings are
/// still printed; documents written to stdout (indices, workspace tables) are data.
void set_quiet(bool quiet);
bool quiet();

/// "vam: warning: <message>" on stderr (also under --quiet).
void warn(const std::string& message);

/// Warnings for thresholds that validate but make little sense: a --max-psi that looks
/// like radians (every pose would be invalid) or leaves very few valid poses.
void warn_unusual_thresholds(double min_inv_kappa, double max_psi_deg);

/// `line` and a newline on stdout, unless --quiet.
void summary(const std::string& line);

/// "a", "a and b", "a, b and c": the files a command wrote, for its summary line.
std::string file_list(const std::vector<std::string>& paths);

}  // namespace vam::cli
