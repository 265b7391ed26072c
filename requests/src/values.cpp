#include "vam/requests/values.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "vam/io/csv.hpp"
#include "vam/io/number_format.hpp"
#include "vam/io/option_notes.hpp"
#include "vam/base/error.hpp"
#include "vam/base/input_file.hpp"

namespace vam::requests {
namespace {

using nlohmann::json;

/// A value as the caller wrote it, for messages: text as typed, JSON as JSON.
std::string shown(const json& v) { return v.is_string() ? "\"" + v.get<std::string>() + "\"" : v.dump(); }

/// Comma-separated fields of a command-line value ("1,2,3"); a trailing comma is an empty field.
std::vector<std::string> fields_of(const std::string& text) {
    std::vector<std::string> fields;
    std::stringstream ss(text);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(field);
    if (!text.empty() && text.back() == ',') fields.push_back("");
    return fields;
}

/// Leading and trailing spaces off.
std::string trimmed(const std::string& s) {
    const std::size_t b = s.find_first_not_of(' '), e = s.find_last_not_of(' ');
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

}  // namespace

double decimal_number(const std::string& raw, const std::string& name) {
    const std::string text = trimmed(raw);
    const bool decimal = !text.empty() && text.find_first_not_of("0123456789+-.eE") == std::string::npos;
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = decimal ? std::strtod(begin, &end) : 0.0;
    if (!decimal || end == begin || *end != '\0') throw_invalid(name, "must be a decimal number, got \"" + raw + "\"");
    if (errno == ERANGE && std::fabs(v) > 1.0) throw_invalid(name, "must be a finite number, got \"" + raw + "\"");
    return v;
}

std::string bound_text(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", v);
    return text;
}

void check_bounds(const OptionSpec& s, double v, const std::string& text, const std::string& name) {
    // The value comes last, as the caller wrote it: what precedes it is the same in
    // every front end.
    const std::string unit = s.unit.empty() ? "" : " " + s.unit;
    const std::string why = s.why.empty() ? "" : " (" + s.why + ")";
    // A triple's bound is each component's magnitude's.
    if (s.type == OptionType::Triple) v = std::fabs(v);
    if (v > s.max) throw_invalid(name, "above the bound " + bound_text(s.max) + unit + why + ", got " + text);
    if (s.zero_ok && v == 0.0) return;
    if (s.min_exclusive && !(v > s.min)) throw_invalid(name, "must be above " + bound_text(s.min) + unit + ", got " + text);
    if (v < s.min)
        throw_invalid(name, "below the bound " + bound_text(s.min) + unit + (s.zero_ok ? " (0: none)" : "") + ", got " + text);
}

OptionValues::OptionValues(std::string command, Spelling spelling, bool text, bool read_files)
    : command_(std::move(command)), spelling_(spelling), text_(text), read_files_(read_files) {}

const OptionSpec& OptionValues::spec(const std::string& key) const { return option(command_, key); }

std::string OptionValues::name(const std::string& key) const { return spec(key).name(spelling_); }

void OptionValues::set(const std::string& key, json value) {
    spec(key);  // a key the table lacks is the front end's mistake: std::logic_error
    values_[key] = std::move(value);
}

void OptionValues::set_by_name(const std::string& name, json value, FrontEnd front_end) {
    for (const OptionSpec& o : option_table()) {
        if (o.in(command_) && o.taken_by(front_end) && o.name(spelling_) == name) {
            values_[o.key] = std::move(value);
            return;
        }
    }
    throw_invalid(name, spelling_ == Spelling::Cli ? "unknown option" : "unknown key");
}

std::vector<std::string> OptionValues::given() const {
    std::vector<std::string> out;
    for (const OptionSpec& o : option_table()) {
        if (o.in(command_) && values_.count(o.key)) out.push_back(o.key);
    }
    return out;
}

const json* OptionValues::value(const std::string& key) const {
    const auto it = values_.find(key);
    return it == values_.end() ? nullptr : &it->second;
}

void OptionValues::fail(const std::string& key, const std::string& reason) const { throw_invalid(name(key), reason); }

double OptionValues::number_of(const OptionSpec& s, const json& v, const std::string& n) const {
    // Text is read as a decimal number ("010" is ten, not C's octal eight; "0x10" is no
    // number); every value is then shown as the shortest text that reads back to it, so
    // the three front ends word a refusal alike.
    double d = 0.0;
    std::string text;
    if (text_ && v.is_string()) {
        text = trimmed(v.get<std::string>());
        if (s.type == OptionType::Integer) {
            // Decimal digits only: "010" is ten (not C's octal eight), "1e0" and "0x10" no whole number.
            const std::size_t i = (!text.empty() && (text[0] == '+' || text[0] == '-')) ? 1 : 0;
            if (i == text.size() || text.find_first_not_of("0123456789", i) != std::string::npos)
                throw_invalid(n, "must be a whole number, got \"" + v.get<std::string>() + "\" (decimal digits only)");
        }
        d = decimal_number(text, n);
    } else if (v.is_number() && !v.is_boolean()) {
        d = v.get<double>();
        text = v.is_number_float() ? io::format_double(d) : v.dump();
        if (!std::isfinite(d)) throw_invalid(n, "must be a finite number, got " + io::format_double(d));
    } else {
        throw_invalid(n, "must be a number, got " + shown(v));
    }
    if (s.type == OptionType::Integer && d != std::floor(d)) throw_invalid(n, "must be a whole number, got " + text);
    check_bounds(s, d, text, n);
    return d;
}

double OptionValues::real(const std::string& key) const {
    const std::optional<double> v = real_if_given(key);
    if (v) return *v;
    const OptionSpec& s = spec(key);
    if (s.default_text.empty()) throw std::logic_error("option " + key + " has no default");
    return std::strtod(s.default_text.c_str(), nullptr);
}

std::optional<double> OptionValues::real_if_given(const std::string& key) const {
    const json* v = value(key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    return number_of(spec(key), *v, name(key));
}

long long OptionValues::integer(const std::string& key) const {
    const json* v = value(key);
    const OptionSpec& s = spec(key);
    if (v == nullptr || v->is_null()) {
        if (s.default_text.empty()) throw std::logic_error("option " + key + " has no default");
        return std::strtoll(s.default_text.c_str(), nullptr, 10);
    }
    const double d = number_of(s, *v, name(key));
    // An option bounded on one side only may be given a number beyond long long.
    if (!(std::fabs(d) < 9.2e18)) throw_invalid(name(key), "is beyond the range of a whole number, got " + shown(*v));
    return static_cast<long long>(d);
}

std::string OptionValues::text(const std::string& key) const {
    const json* v = value(key);
    const OptionSpec& s = spec(key);
    if (v == nullptr || v->is_null()) return s.default_text;
    if (!v->is_string()) throw_invalid(name(key), "must be a string, got " + shown(*v));
    const std::string t = v->get<std::string>();
    if (s.type == OptionType::Choice) {
        for (const std::string& c : s.choices)
            if (c == t) return t;
        std::string list;
        for (const std::string& c : s.choices) list += (list.empty() ? "" : ", ") + c;
        throw_invalid(name(key), "must be one of " + list + ", got \"" + t + "\"");
    }
    return t;
}

bool OptionValues::flag(const std::string& key) const {
    const json* v = value(key);
    if (v == nullptr || v->is_null()) return false;
    if (!v->is_boolean()) throw_invalid(name(key), "must be true or false, got " + shown(*v));
    return v->get<bool>();
}

std::optional<Eigen::Vector3d> OptionValues::triple(const std::string& key) const {
    const json* v = value(key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    const OptionSpec& s = spec(key);
    const std::string n = name(key);
    const bool pose = s.type == OptionType::Pose;
    // A component is named as the caller writes the value: "--start Y", "start[1]".
    static const char* const pose_names[3] = {"X", "Y", "PHI"};
    static const char* const wrench_names[3] = {"FX", "FY", "MZ"};
    const char* const* names = pose ? pose_names : wrench_names;
    const std::string expected = pose ? "x, y, phi_deg: three numbers, phi in degrees" : "fx, fy, mz: three numbers";
    std::vector<json> parts;
    if (text_ && v->is_string()) {
        for (const std::string& f : fields_of(v->get<std::string>())) parts.emplace_back(f);
    } else if (v->is_array()) {
        for (const json& e : *v) parts.push_back(e);
    } else {
        throw_invalid(n, "expected " + expected + ", got " + shown(*v));
    }
    if (parts.size() != 3) throw_invalid(n, "expected " + expected + ", got " + shown(*v));
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
        const json& p = parts[static_cast<std::size_t>(i)];
        const std::string part = spelling_ == Spelling::Cli ? n + " " + names[i] : n + "[" + std::to_string(i) + "]";
        double d = 0.0;
        if (text_ && p.is_string()) {
            d = decimal_number(p.get<std::string>(), part);
        } else if (p.is_number() && !p.is_boolean()) {
            d = p.get<double>();
        } else {
            throw_invalid(part, "must be a number, got " + shown(p));
        }
        if (!std::isfinite(d)) throw_invalid(part, "must be a finite number, got " + io::format_double(d));
        if (!pose) check_bounds(s, d, p.is_string() ? trimmed(p.get<std::string>()) : io::format_double(d), part);
        out[i] = d;
    }
    return out;
}

std::string OptionValues::joint_name(const std::string& key, int index) const {
    const std::string n = name(key);
    return spelling_ == Spelling::Cli ? n + " Q" + std::to_string(index + 1) : n + "[" + std::to_string(index) + "]";
}

std::optional<std::array<double, 3>> OptionValues::joints(const std::string& key) const {
    const json* v = value(key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    const OptionSpec& s = spec(key);
    const std::string n = name(key);
    const std::string expected = "expected one number (every joint) or three (joints 1-3)";
    std::vector<json> parts;
    if (text_ && v->is_string()) {
        // One number reads as a Real option does, with the same messages.
        const std::vector<std::string> fields = fields_of(v->get<std::string>());
        if (fields.size() <= 1) {
            const double d = number_of(s, *v, n);
            return std::array<double, 3>{d, d, d};
        }
        for (const std::string& f : fields) parts.emplace_back(f);
    } else if (v->is_array()) {
        for (const json& e : *v) parts.push_back(e);
    } else {
        const double d = number_of(s, *v, n);
        return std::array<double, 3>{d, d, d};
    }
    if (parts.size() != 3) throw_invalid(n, expected + ", got " + shown(*v));
    std::array<double, 3> out{};
    for (int i = 0; i < 3; ++i) out[static_cast<std::size_t>(i)] = number_of(s, parts[static_cast<std::size_t>(i)], joint_name(key, i));
    // 0 means "no limit" for the three joints at once (the zero_ok options): one joint
    // without it beside the others with one is refused.
    if (s.zero_ok && (out[0] > 0.0 || out[1] > 0.0 || out[2] > 0.0)) {
        for (int i = 0; i < 3; ++i)
            if (out[static_cast<std::size_t>(i)] == 0.0)
                throw_invalid(joint_name(key, i), "must be positive when another joint has a limit (0 for all three: none)");
    }
    return out;
}

std::optional<Pose> OptionValues::pose(const std::string& key) const {
    const std::optional<Eigen::Vector3d> v = triple(key);
    if (!v) return std::nullopt;
    return Pose{(*v)[0], (*v)[1], deg_to_rad((*v)[2])};
}

std::optional<ModeSet> OptionValues::modes(const std::string& key) const {
    const json* v = value(key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    const std::string n = name(key);
    std::vector<int> numbers;
    const auto bad = [&] {
        throw_invalid(n, "must be actuating modes 1-8, got " + shown(*v));
    };
    if (text_ && v->is_string()) {
        for (const std::string& f : fields_of(v->get<std::string>())) {
            const std::string t = trimmed(f);
            if (t.size() != 1 || t[0] < '1' || t[0] > '8') bad();
            numbers.push_back(t[0] - '0');
        }
    } else if (v->is_array()) {
        for (const json& e : *v) {
            if (!e.is_number_integer() && !(e.is_number_float() && e.get<double>() == std::floor(e.get<double>()))) bad();
            const double d = e.get<double>();
            if (d < 1 || d > 8) bad();
            numbers.push_back(static_cast<int>(d));
        }
    } else {
        bad();
    }
    return ModeSet::of(numbers, n);
}

namespace {

/// A planner parameter's value is a decimal number (or true/false): the planner's own
/// reader would take "1=2" as 1 and "0x10" as 0.
void require_param_number(const std::string& field, const std::string& value) {
    if (value == "true" || value == "false") return;
    try {
        decimal_number(value, field);
    } catch (const Error&) {
        throw_invalid(field, "must be a decimal number (or true, false), got \"" + value + "\"");
    }
}

}  // namespace

std::map<std::string, std::string> OptionValues::params(const std::string& key) const {
    const json* v = value(key);
    std::map<std::string, std::string> out;
    if (v == nullptr || v->is_null()) return out;
    const std::string n = name(key);
    if (text_ && v->is_array()) {
        for (const json& e : *v) {
            const std::string p = e.get<std::string>();
            const std::size_t eq = p.find('=');
            if (eq == std::string::npos || eq == 0) throw_invalid(n, "must be NAME=VALUE, got \"" + p + "\"");
            require_param_number(n + " " + p.substr(0, eq), p.substr(eq + 1));
            if (!out.emplace(p.substr(0, eq), p.substr(eq + 1)).second)
                throw_invalid(n, "sets " + p.substr(0, eq) + " twice");
        }
    } else if (v->is_object()) {
        for (auto it = v->begin(); it != v->end(); ++it) {
            const json& x = it.value();
            if (x.is_string()) {
                require_param_number(n + "." + it.key(), x.get<std::string>());
                out[it.key()] = x.get<std::string>();
            }
            else if (x.is_number_integer() || x.is_boolean()) out[it.key()] = x.dump();
            else if (x.is_number_float()) out[it.key()] = io::format_double(x.get<double>());
            else throw_invalid(n + "." + it.key(), "must be a number or a string, got " + shown(x));
        }
    } else {
        throw_invalid(n, "must be a dict of parameter names to values, got " + shown(*v));
    }
    return out;
}

std::vector<Pose> OptionValues::poses(const std::string& key, std::vector<int>* lines) const {
    const json* v = value(key);
    std::vector<Pose> out;
    if (v == nullptr || v->is_null()) return out;
    const std::string n = name(key);
    if (read_files_ && v->is_string()) {
        // A CSV file x,y,phi_deg, bounded: the schedule's memory grows with the poses.
        const std::string path = v->get<std::string>();
        io::for_each_csv_row(read_input_file(path, kMaxPathPoses * io::kMaxCsvLineBytes), {"x", "y", "phi_deg"}, path,
                             [&](const io::CsvRow& row) {
                                 if (out.size() == kMaxPathPoses) {
                                     throw_invalid(n, path + " holds more than " + std::to_string(kMaxPathPoses) +
                                                          " poses, the bound of a given pose path (memory)");
                                 }
                                 out.push_back(Pose{io::parse_number(row, 0), io::parse_number(row, 1),
                                                    deg_to_rad(io::parse_number(row, 2))});
                                 if (lines) lines->push_back(row.line);
                             });
        if (out.size() < 2) throw_invalid(path, "needs at least two poses, got " + std::to_string(out.size()));
        return out;
    }
    if (!v->is_array()) throw_invalid(n, "must be a sequence of (x, y, phi_deg) poses, got " + shown(*v));
    if (v->size() > kMaxPathPoses)
        throw_invalid(n, "holds more than " + std::to_string(kMaxPathPoses) + " poses, the bound of a given pose path (memory)");
    OptionValues one(command_, spelling_, text_, false);
    for (std::size_t i = 0; i < v->size(); ++i) {
        one.values_["start"] = (*v)[i];
        try {
            out.push_back(*one.pose("start"));
        } catch (const Error& e) {
            throw_invalid(n + "[" + std::to_string(i) + "]", e.reason());
        }
    }
    if (out.size() < 2) throw_invalid(n, "needs at least two poses, got " + std::to_string(out.size()));
    return out;
}

Mechanism OptionValues::mechanism(const std::string& key) const {
    const json* v = value(key);
    if (v == nullptr || v->is_null()) return Mechanism{};
    // read_input_file rather than Geometry::load: it tells a directory or an endless
    // device from a malformed file (I/O, status 1, rather than invalid input).
    if (read_files_ && v->is_string()) return Mechanism{Geometry::from_json(read_input_file(v->get<std::string>()), v->get<std::string>())};
    if (v->is_object()) return Mechanism{Geometry::from_json(v->dump(), name(key))};
    throw_invalid(name(key), "must be None, a geometry file path or a dict in that file's form, got " + shown(*v));
}

std::shared_ptr<const Scene> OptionValues::scene(const std::string& key) const {
    const json* v = value(key);
    if (v == nullptr || v->is_null()) return nullptr;
    if (read_files_ && v->is_string())
        return std::make_shared<const Scene>(Scene::from_json(read_input_file(v->get<std::string>()), v->get<std::string>()));
    if (v->is_object()) return std::make_shared<const Scene>(Scene::from_json(v->dump(), name(key)));
    throw_invalid(name(key), std::string(read_files_ ? "must be None, a scene file path or a dict in that file's form"
                                                     : "must be a scene object") +
                                 ", got " + shown(*v));
}

Thresholds read_thresholds(const OptionValues& v, std::vector<std::string>& unusual) {
    Thresholds t;
    t.min_inv_kappa = v.real("min_inv_kappa");
    t.max_psi_deg = v.real("max_psi");
    try {
        t.validate();
    } catch (const Error& e) {  // the option as the caller spells it, not the library's field
        const bool kappa = e.field() == "min_inv_kappa";
        throw Error(e.kind(), v.name(kappa ? "min_inv_kappa" : "max_psi"),
                    e.reason() + ", got " + io::format_double(kappa ? t.min_inv_kappa : t.max_psi_deg));
    }
    for (std::string& line : io::unusual_thresholds(t, v.spelling())) unusual.push_back(std::move(line));
    return t;
}

IndexOptions read_index_options(const OptionValues& v) {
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

}  // namespace vam::requests
