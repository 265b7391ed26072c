#include "json_fields.hpp"

namespace vam::detail {

double read_number(const nlohmann::json& j, const std::string& field, Bound bound) {
    if (!j.is_number()) throw_invalid(field, "must be a number");
    const double v = j.get<double>();
    check_value(field, v, bound);
    return v;
}

LegValues read_legs(const nlohmann::json& j, const std::string& field, Bound bound) {
    if (j.is_number()) {
        const double v = read_number(j, field, bound);
        return {{v, v, v}};
    }
    if (!j.is_array() || j.size() != 3) throw_invalid(field, "must be a number (every leg) or an array of three numbers");
    LegValues out{};
    for (int i = 0; i < 3; ++i) out[i] = read_number(j[i], field + "[" + std::to_string(i) + "]", bound);
    return out;
}

nlohmann::json legs_json(const LegValues& v) {
    if (v[0] == v[1] && v[1] == v[2]) return v[0];
    return nlohmann::json::array({v[0], v[1], v[2]});
}

}  // namespace vam::detail
