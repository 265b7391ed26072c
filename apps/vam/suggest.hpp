#pragma once
// What the program says about arguments it does not know: each unknown option or
// subcommand by name, with the closest one it does know (docs/conventions.md section 6).

#include <string>

#include <CLI/CLI.hpp>

namespace vam::cli {

/// The message for arguments CLI11 left over after parsing `app` (CLI::ExtrasError):
/// "unknown option --strat (did you mean --start?)", "unknown subcommand plna (did you
/// mean plan?)", or "unexpected argument extra" for a stray value.
std::string unknown_arguments_message(const CLI::App& app);

/// Levenshtein distance between two names, for the suggestions above.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace vam::cli
