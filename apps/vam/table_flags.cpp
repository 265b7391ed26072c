#include "table_flags.hpp"

#include <algorithm>
#include <climits>

#include "cli_output.hpp"
#include "vam/io/number_format.hpp"
#include "vam/base/error.hpp"

namespace vam::cli {
namespace {

/// What --help shows for a table option's value.
std::string table_value_name(const requests::OptionSpec& spec) {
    using T = requests::OptionType;
    switch (spec.type) {
        case T::Real: return "FLOAT";
        case T::Integer: return "INT";
        case T::Pose: return "X,Y,PHI";
        case T::Triple: return "FX,FY,MZ";
        case T::Joints: return "FLOAT[,FLOAT,FLOAT]";
        case T::Modes: return "MODES";
        case T::Params: return "NAME=VALUE";
        case T::Choice: {
            std::string names;
            for (const std::string& c : spec.choices) names += (names.empty() ? "" : "|") + c;
            return names;
        }
        case T::Text:
            return spec.key == "index" || spec.key == "planner" || spec.key == "objective" ? "NAME" : "FILE";
        default: return "FILE";
    }
}

}  // namespace

bool TableFlags::given(const std::string& key) const {
    const auto it = options.find(key);
    return it != options.end() && it->second->count() > 0;
}

std::string TableFlags::text_of(const std::string& key) const {
    const auto it = text.find(key);
    return given(key) && it != text.end() ? it->second : requests::option(command, key).default_text;
}

requests::OptionValues TableFlags::values(const std::vector<std::string>& skip) const {
    requests::OptionValues values(command, requests::Spelling::Cli, true, true);
    for (const auto& [key, option] : options) {
        if (option->count() == 0 || std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
        if (flags.count(key)) values.set(key, flags.at(key));
        else if (lists.count(key)) values.set(key, lists.at(key));
        else values.set(key, text.at(key));
    }
    return values;
}

void add_table_flags(CLI::App& command, TableFlags& f,
                     const std::function<std::string(const requests::OptionSpec&)>& help_of) {
    for (const requests::OptionSpec* spec : requests::options_of(f.command, requests::kCli)) {
        const std::string bounds = requests::bounds_text(*spec);
        const std::string own = help_of ? help_of(*spec) : std::string();
        const std::string text = own.empty() ? spec->help : own;
        const std::string help = bounds.empty() ? text : text + " " + bounds;
        CLI::Option* option = nullptr;
        if (spec->type == requests::OptionType::Flag) {
            option = command.add_flag(spec->flag, f.flags[spec->key], help);
        } else if (spec->type == requests::OptionType::Params) {
            option = command.add_option(spec->flag, f.lists[spec->key], help)->type_name(table_value_name(*spec));
        } else {
            option = command.add_option(spec->flag, f.text[spec->key], help)->type_name(table_value_name(*spec));
            if (!spec->default_text.empty()) option->default_str(spec->default_text);
        }
        f.options[spec->key] = option;
    }
}

Thresholds read_thresholds(const requests::OptionValues& v) {
    std::vector<std::string> unusual;
    const Thresholds t = requests::read_thresholds(v, unusual);
    for (const std::string& line : unusual) warn(line);
    return t;
}

int int_option(const requests::OptionValues& v, const std::string& key) {
    const long long n = v.integer(key);
    return n < INT_MIN ? INT_MIN : n > INT_MAX ? INT_MAX : static_cast<int>(n);
}

}  // namespace vam::cli
