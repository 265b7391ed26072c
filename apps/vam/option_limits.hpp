#pragma once
// The bounds of the vam program's numeric options are the option table's
// (vam/requests/options.hpp, docs/conventions.md section 6, "Bounds of the numeric
// options"): `vam plan`, `vam indices` and `vam workspace` read their options through
// the request layer, the other subcommands attach the table's bound to their typed
// CLI11 options here. A value
// outside its bound is invalid input (status 3) whose message names the flag, the value,
// the bound and why. Numbers are read in decimal only ("010" is ten, "0x10" is an error).

#include <cstddef>

#include <CLI/CLI.hpp>

namespace vam::cli {

/// Attaches the table's bound of every flag of `command` that the table lists for it
/// (call once, after the options are added): the text is checked before CLI11 converts it.
void apply_option_limits(CLI::App& command);

/// The work of `vam workspace`: grid^2 positions times the orientations of Table 3 (and
/// one of Table 2) are evaluated in eight modes; refused above kMaxWorkspacePoses.
constexpr double kMaxWorkspacePoses = 4e9;
void check_workspace_work(int grid, std::size_t orientations);

}  // namespace vam::cli
