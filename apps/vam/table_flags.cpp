#include "table_flags.hpp"

#include <climits>

#include "cli_output.hpp"
#include "vam/io/number_format.hpp"
#include "vam/kinematics/error.hpp"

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
        case T::Modes: return "MODES";
        case T::Params: return "NAME=VALUE";
        case T::Choice: {
            std::string names;
            for (const std::string& c : spec.choices) names += (names.empty() ? "" : "|") + c;
            return names;
        }
        case T::Text: return spec.key == "index" ? "NAME" : "FILE";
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

requests::OptionValues TableFlags::values() const {
    requests::OptionValues values(command, requests::Spelling::Cli, true, true);
    for (const auto& [key, option] : options) {
        if (option->count() == 0) continue;
        if (flags.count(key)) values.set(key, flags.at(key));
        else values.set(key, text.at(key));
    }
    return values;
}

void add_table_flags(CLI::App& command, TableFlags& f) {
    for (const requests::OptionSpec* spec : requests::options_of(f.command, requests::kCli)) {
        const std::string bounds = requests::bounds_text(*spec);
        const std::string help = bounds.empty() ? spec->help : spec->help + " " + bounds;
        CLI::Option* option = nullptr;
        if (spec->type == requests::OptionType::Flag) {
            option = command.add_flag(spec->flag, f.flags[spec->key], help);
        } else {
            option = command.add_option(spec->flag, f.text[spec->key], help)->type_name(table_value_name(*spec));
            if (!spec->default_text.empty()) option->default_str(spec->default_text);
        }
        f.options[spec->key] = option;
    }
}

Thresholds read_thresholds(const requests::OptionValues& v) {
    Thresholds t;
    t.min_inv_kappa = v.real("min_inv_kappa");
    t.max_psi_deg = v.real("max_psi");
    try {
        t.validate();
    } catch (const Error& e) {  // name the flag the user typed, not the library field
        const bool kappa = e.field() == "min_inv_kappa";
        throw Error(e.kind(), v.name(kappa ? "min_inv_kappa" : "max_psi"),
                    e.reason() + ", got " + io::format_double(kappa ? t.min_inv_kappa : t.max_psi_deg));
    }
    warn_unusual_thresholds(t.min_inv_kappa, t.max_psi_deg);
    return t;
}

IndexOptions read_index_options(const requests::OptionValues& v) {
    IndexOptions o;
    try {
        o.index = parse_condition_index(v.text("index"));
    } catch (const Error& e) {
        throw Error(e.kind(), v.name("index"), e.reason());
    }
    o.normalizing_length = v.real_if_given("length").value_or(0.0);
    try {
        o.validate();
    } catch (const Error& e) {
        throw Error(e.kind(), v.name("length"), e.reason() + ", got " + io::format_double(o.normalizing_length));
    }
    return o;
}

int int_option(const requests::OptionValues& v, const std::string& key) {
    const long long n = v.integer(key);
    return n < INT_MIN ? INT_MIN : n > INT_MAX ? INT_MAX : static_cast<int>(n);
}

}  // namespace vam::cli
