#pragma once
// The flags of a subcommand declared from the option table (vam/requests/options.hpp,
// docs/architecture.md, "The request layer, and how an option is added"): each flag
// holds its text until the request layer reads it, so that its type, bounds and
// messages are the table's.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/indices.hpp"
#include "vam/requests/values.hpp"

namespace vam::cli {

struct TableFlags {
    std::string command;                               ///< the table's command: "indices", "workspace"
    std::map<std::string, std::string> text;           ///< key -> the flag's text
    std::map<std::string, std::vector<std::string>> lists;  ///< key -> a repeatable (Params) flag's texts
    std::map<std::string, bool> flags;                 ///< key -> a Flag option's state
    std::map<std::string, const CLI::Option*> options;  ///< key -> the CLI11 option

    bool given(const std::string& key) const;
    /// The flag's text when given, else the table's default.
    std::string text_of(const std::string& key) const;
    /// Every given flag's text, read by the request layer as command-line text (files read),
    /// except the keys in `skip` (outputs the program writes itself).
    requests::OptionValues values(const std::vector<std::string>& skip = {}) const;
};

/// Declares on `command` one CLI11 option per entry of the table's `flags.command` that
/// the program takes, in table order, with its help (or `help_of(spec)` when that is not
/// empty), its bounds and its default.
void add_table_flags(CLI::App& command, TableFlags& flags,
                     const std::function<std::string(const requests::OptionSpec&)>& help_of = {});

/// --min-inv-kappa and --max-psi as thresholds (requests::read_thresholds), warning about
/// unusual values; --index and --length are requests::read_index_options.
Thresholds read_thresholds(const requests::OptionValues& values);
using requests::read_index_options;
/// An integer option as an int: its value, or the nearest int beyond int's range (which
/// the library's own bound on the value then refuses, naming the flag).
int int_option(const requests::OptionValues& values, const std::string& key);

/// A subcommand `name` of `parent` whose flags are the option table's entries of
/// `table_command` (add_table_flags, with `help_of`); when parsed, it sets `job` to
/// run(flags). Returns the subcommand, for a footer.
template <class Job, class Run>
CLI::App* add_table_command(CLI::App& parent, const std::string& name, const std::string& table_command,
                            const std::string& description, Job& job, Run run,
                            const std::function<std::string(const requests::OptionSpec&)>& help_of = {}) {
    auto flags = std::make_shared<TableFlags>();
    flags->command = table_command;
    CLI::App* command = parent.add_subcommand(name, description);
    add_table_flags(*command, *flags, help_of);
    command->callback([flags, run, &job] { job = [flags, run] { return run(*flags); }; });
    return command;
}

}  // namespace vam::cli
