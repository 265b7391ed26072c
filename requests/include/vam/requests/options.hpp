#pragma once
// The table of every user-facing option (docs/conventions.md section 6, "Options"): one
// entry per option with its name in each front end, its type, unit, bounds, default,
// help text and the commands that take it. The vam program declares its flags from it,
// the Python module its keyword arguments, the server its JSON keys; every value is
// checked against it by OptionValues (values.hpp), so the three accept and refuse alike
// and say so in the same words.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vam/io/option_notes.hpp"

namespace vam::requests {

using io::Spelling;

/// How an option's value is written.
enum class OptionType {
    Real,     ///< a finite decimal number
    Integer,  ///< a whole number, decimal digits only ("010" is ten)
    Choice,   ///< one of `choices`
    Text,     ///< free text (a file name, a planner name)
    Triple,   ///< three numbers: "FX,FY,MZ" on the command line, a sequence of three elsewhere
    Joints,   ///< one number per actuated joint, or one for all three: "V" or "V1,V2,V3" on the command line, a number or a sequence of three elsewhere
    Pose,     ///< x, y, phi_deg
    Modes,    ///< actuating modes 1-8: "1,4" on the command line, a sequence elsewhere
    Params,   ///< NAME=VALUE pairs: repeated on the command line, a dict / object elsewhere
    Poses,    ///< a pose path: a CSV file x,y,phi_deg on the command line, a sequence of poses elsewhere
    Document, ///< a geometry or scene: a file name, or (Python, JSON) its object
    Flag,     ///< on or off (a command-line flag without a value)
};

/// Which front ends take an option (a bit each).
enum FrontEnd : unsigned { kCli = 1u, kPython = 2u, kServer = 4u, kEveryFrontEnd = 7u };

struct OptionSpec {
    std::string key;   ///< the Python keyword and the JSON key: "switch_cost"
    std::string flag;  ///< the command-line flag: "--switch-cost"
    OptionType type = OptionType::Real;
    std::string unit;  ///< "s", "deg/s", "" ...
    double min = -1e308;     ///< smallest accepted value (numbers; for a triple, each magnitude's bound is max; for joints, each joint's)
    double max = 1e308;      ///< largest accepted value
    bool min_exclusive = false;  ///< min itself is refused
    bool zero_ok = false;        ///< 0 is accepted below min (it means "none")
    std::string default_text;    ///< the default as help shows it; empty: none (absent means "not given")
    std::string help;            ///< one line
    std::string why;             ///< why the bounds are what they are
    std::vector<std::string> commands;  ///< "plan", "roadmap build", ...
    unsigned front_ends = kEveryFrontEnd;
    std::string only_some;       ///< why a front end lacks it (empty when all three take it)
    std::vector<std::string> choices;  ///< for Choice

    bool in(const std::string& command) const;
    bool taken_by(FrontEnd front_end) const { return (front_ends & front_end) != 0; }
    /// "--switch-cost" or "switch_cost".
    const std::string& name(Spelling spelling) const { return spelling == Spelling::Cli ? flag : key; }
};

/// Every option, in the order of the documentation.
const std::vector<OptionSpec>& option_table();

/// The option `key` (or, with Spelling::Cli, `flag`) of `command`; throws
/// std::logic_error when the table has none (a front end asked for an option it does
/// not declare).
const OptionSpec& option(const std::string& command, const std::string& name, Spelling spelling = Spelling::Python);

/// The options of `command` that `front_end` takes, in table order.
std::vector<const OptionSpec*> options_of(const std::string& command, FrontEnd front_end);

/// The bound part of help text: "(0.1 to 1e6 deg/s)", "" when unbounded.
std::string bounds_text(const OptionSpec& spec);

/// An option's entry as JSON, for the front ends that list the table (vam.options(),
/// GET /api/options): key, flag, type ("real", "integer", ...), unit, min and max (null
/// when unbounded), min_exclusive, zero_ok, default (null: none), help, bounds
/// (bounds_text), why, commands, front_ends ("cli", "python", "server"), only_some, choices.
nlohmann::json option_document(const OptionSpec& option);

}  // namespace vam::requests
