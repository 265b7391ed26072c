#include "suggest.hpp"

#include <algorithm>
#include <vector>

namespace vam::cli {

std::size_t edit_distance(const std::string& a, const std::string& b) {
    // Optimal string alignment: insertions, deletions, substitutions and swaps of two
    // neighbouring characters ("plna" is one edit from "plan") each cost one.
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        for (std::size_t j = 1; j <= b.size(); ++j) {
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    }
    return d[a.size()][b.size()];
}

namespace {

/// The known name closest to `typed`, if it is close enough to be a typo: at most a
/// third of the typed length, and at most 3, edits away; "" otherwise.
std::string closest(const std::string& typed, const std::vector<std::string>& known) {
    std::string best;
    std::size_t best_distance = std::min<std::size_t>(3, std::max<std::size_t>(1, typed.size() / 3)) + 1;
    for (const std::string& name : known) {
        const std::size_t d = edit_distance(typed, name);
        if (d < best_distance) best_distance = d, best = name;
    }
    return best;
}

std::string with_hint(const std::string& what, const std::string& suggestion) {
    return suggestion.empty() ? what : what + " (did you mean " + suggestion + "?)";
}

}  // namespace

std::string unknown_arguments_message(const CLI::App& app) {
    const CLI::App* command = &app;
    const std::vector<CLI::App*> parsed = app.get_subcommands();
    if (!parsed.empty()) command = parsed.front();

    std::vector<std::string> options;
    for (const CLI::Option* option : command->get_options()) {
        for (const std::string& name : option->get_lnames()) options.push_back("--" + name);
    }
    if (command != &app) {  // the program's own flags may follow the subcommand
        for (const CLI::Option* option : app.get_options()) {
            for (const std::string& name : option->get_lnames()) options.push_back("--" + name);
        }
    }
    std::vector<std::string> subcommands;
    for (const CLI::App* sub : app.get_subcommands({})) subcommands.push_back(sub->get_name());

    std::vector<std::string> parts;
    bool after_unknown_option = false;
    // With fallthrough, what the subcommand does not know may be left to the program.
    std::vector<std::string> left = command->remaining();
    if (command != &app) {
        for (const std::string& arg : app.remaining()) left.push_back(arg);
    }
    for (const std::string& arg : left) {
        if (arg.rfind("--", 0) == 0 && arg.size() > 2) {
            const std::string name = arg.substr(0, arg.find('='));
            parts.push_back(with_hint("unknown option " + name, closest(name, options)));
            after_unknown_option = arg.find('=') == std::string::npos;
        } else if (after_unknown_option) {
            after_unknown_option = false;  // the unknown option's value: named with it
        } else if (command == &app) {
            parts.push_back(with_hint("unknown subcommand " + arg, closest(arg, subcommands)));
        } else {
            parts.push_back("unexpected argument " + arg);
        }
    }
    std::string message;
    for (const std::string& part : parts) message += (message.empty() ? "" : "; ") + part;
    return message.empty() ? "unexpected arguments" : message;
}

}  // namespace vam::cli
