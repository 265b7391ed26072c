#include "vam/kinematics/actuator_limits.hpp"

#include <string>

#include "actuator_limits_json.hpp"
#include "json_fields.hpp"
#include "vam/base/error.hpp"

namespace vam {

void ActuatorLimits::validate() const {
    using detail::Bound;
    const std::string a = "actuator_limits.";
    // Finite and positive; no bound beyond that here: the front ends check their own
    // bounds on the limits they take from a geometry.
    for (const auto& [key, legs] : {std::pair<const char*, const std::optional<LegValues>*>{"max_velocity_deg_s", &max_velocity_deg_s},
                                    {"max_acceleration_deg_s2", &max_acceleration_deg_s2}}) {
        if (!*legs) continue;
        for (int i = 0; i < 3; ++i) {
            const std::string f = a + key + "[" + std::to_string(i) + "]";
            require_finite(f, (**legs)[i]);
            if (!((**legs)[i] > 0.0)) throw_invalid(f, "must be > 0");
        }
    }
    if (max_jerk_deg_s3) {
        const LegValues& j = *max_jerk_deg_s3;
        for (int i = 0; i < 3; ++i) {
            const std::string f = a + "max_jerk_deg_s3[" + std::to_string(i) + "]";
            require_finite(f, j[i]);
            if (j[i] < 0.0) throw_invalid(f, "must be >= 0 (0: no jerk limit)");
        }
        if (j[0] > 0.0 || j[1] > 0.0 || j[2] > 0.0) {
            for (int i = 0; i < 3; ++i)
                if (j[i] == 0.0)
                    throw_invalid(a + "max_jerk_deg_s3[" + std::to_string(i) + "]",
                                  "must be > 0 when another leg has a jerk limit (0 for all three: none)");
        }
    }
}

namespace detail {

namespace {

// A per-leg rate: one number or three, each a finite number (validate() judges them).
LegValues read_rate(const nlohmann::json& j, const std::string& field) {
    if (j.is_number()) {
        const double v = j.get<double>();
        return {{v, v, v}};
    }
    if (!j.is_array() || j.size() != 3) throw_invalid(field, "must be a number (every leg) or an array of three numbers");
    LegValues out{};
    for (int i = 0; i < 3; ++i) {
        const std::string f = field + "[" + std::to_string(i) + "]";
        if (!j[static_cast<std::size_t>(i)].is_number()) throw_invalid(f, "must be a number");
        out[static_cast<std::size_t>(i)] = j[static_cast<std::size_t>(i)].get<double>();
    }
    return out;
}

}  // namespace

ActuatorLimits read_actuator_limits(const nlohmann::json& j, const std::string& field) {
    ActuatorLimits l;
    read_object(j, field, "max_velocity_deg_s, max_acceleration_deg_s2, max_jerk_deg_s3",
                [&](const std::string& key, const nlohmann::json& v, const std::string& f) {
                    if (key == "max_velocity_deg_s") l.max_velocity_deg_s = read_rate(v, f);
                    else if (key == "max_acceleration_deg_s2") l.max_acceleration_deg_s2 = read_rate(v, f);
                    else if (key == "max_jerk_deg_s3") l.max_jerk_deg_s3 = read_rate(v, f);
                    else return false;
                    return true;
                });
    return l;
}

nlohmann::json actuator_limits_json(const ActuatorLimits& l) {
    nlohmann::json j = nlohmann::json::object();
    if (l.max_velocity_deg_s) j["max_velocity_deg_s"] = legs_json(*l.max_velocity_deg_s);
    if (l.max_acceleration_deg_s2) j["max_acceleration_deg_s2"] = legs_json(*l.max_acceleration_deg_s2);
    if (l.max_jerk_deg_s3) j["max_jerk_deg_s3"] = legs_json(*l.max_jerk_deg_s3);
    return j;
}

}  // namespace detail
}  // namespace vam
