#pragma once
// The field readers the geometry file's optional objects share ("dynamics",
// "elastostatics"): a number checked against a bound, per-leg values, an object whose
// keys are all known. Every error names the key.

#include <string>

#include <nlohmann/json.hpp>

#include "dynamics_checks.hpp"
#include "vam/base/error.hpp"

namespace vam::detail {

double read_number(const nlohmann::json& j, const std::string& field, Bound bound);
/// A number applies to every leg, an array of three to each.
LegValues read_legs(const nlohmann::json& j, const std::string& field, Bound bound);
/// Per-leg values written back as read_legs reads them: one number when all three agree.
nlohmann::json legs_json(const LegValues& values);

/// Calls read(key, value, field) for each key of the object `j`; `read` returns false
/// for a key it does not know, which is then an error listing `expected`.
template <class F>
void read_object(const nlohmann::json& j, const std::string& field, const char* expected, F&& read) {
    if (!j.is_object()) throw_invalid(field, std::string("must be an object with keys ") + expected);
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string f = field + "." + it.key();
        if (!read(it.key(), *it, f)) throw_invalid(f, std::string("unknown key (expected ") + expected + ")");
    }
}

}  // namespace vam::detail
