#pragma once
// The flags of a subcommand declared from the option table (vam/requests/options.hpp,
// docs/architecture.md, "The request layer, and how an option is added"): each flag
// holds its text until the request layer reads it, so that its type, bounds and
// messages are the table's.

#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/indices.hpp"
#include "vam/requests/values.hpp"

namespace vam::cli {

struct TableFlags {
    std::string command;                               ///< the table's command: "indices", "workspace"
    std::map<std::string, std::string> text;           ///< key -> the flag's text
    std::map<std::string, bool> flags;                 ///< key -> a Flag option's state
    std::map<std::string, const CLI::Option*> options;  ///< key -> the CLI11 option

    bool given(const std::string& key) const;
    /// The flag's text when given, else the table's default.
    std::string text_of(const std::string& key) const;
    /// Every given flag's text, read by the request layer as command-line text (files read).
    requests::OptionValues values() const;
};

/// Declares on `command` one CLI11 option per entry of the table's `flags.command` that
/// the program takes, in table order, with its help, its bounds and its default.
void add_table_flags(CLI::App& command, TableFlags& flags);

/// --min-inv-kappa and --max-psi as thresholds (validated; unusual values warned about).
Thresholds read_thresholds(const requests::OptionValues& values);
/// --index and --length (validated).
IndexOptions read_index_options(const requests::OptionValues& values);
/// An integer option as an int: its value, or the nearest int beyond int's range (which
/// the library's own bound on the value then refuses, naming the flag).
int int_option(const requests::OptionValues& values, const std::string& key);

}  // namespace vam::cli
