#include "forward.hpp"

#include <cmath>

#include "vam/base/error.hpp"
#include "vam/base/json_document.hpp"
#include "vam/requests/values.hpp"

namespace vam::server {
namespace {

using nlohmann::json;

/// A reading {"mode": m, "q": [q1, q2, q3]} (degrees) of `doc`; keys named with `prefix`.
Reading reading_of(const json& doc, const std::string& prefix) {
    if (!doc.contains("mode")) throw_invalid(prefix + "mode", "is required: the actuating mode 1 to 8");
    if (!doc.contains("q")) throw_invalid(prefix + "q", "is required: [q1, q2, q3] in degrees");
    const json& m = doc["mode"];
    const bool whole = m.is_number_integer() || (m.is_number_float() && std::isfinite(m.get<double>()) &&
                                                 m.get<double>() == std::floor(m.get<double>()));
    if (!whole || m.get<double>() < 1 || m.get<double>() > 8) {
        throw_invalid(prefix + "mode", "must be an actuating mode 1 to 8 (Table 1), got " + m.dump());
    }
    const json& q = doc["q"];
    if (!q.is_array() || q.size() != 3) throw_invalid(prefix + "q", "must be [q1, q2, q3], three numbers in degrees");
    std::array<double, 3> v{};
    for (std::size_t i = 0; i < 3; ++i) {
        const std::string key = prefix + "q[" + std::to_string(i) + "]";
        if (!q[i].is_number()) throw_invalid(key, "must be a number, got " + q[i].dump());
        const double d = q[i].get<double>();
        require_finite(key, d);
        v[i] = deg_to_rad(d);
    }
    return Reading::from(static_cast<int>(m.get<double>()), v);
}

}  // namespace

ForwardRequest parse_forward_request(const std::string& body, const ServerSettings& settings) {
    const json doc = parse_json_object(body, "request body");
    ForwardRequest r;
    // The options are the table's ("forward"); a key it does not give the server is
    // "unknown key", as in a plan's body.
    requests::OptionValues values("forward", requests::Spelling::Python, false, false);
    for (auto it = doc.begin(); it != doc.end(); ++it) {
        if (it.key() != "mode" && it.key() != "q" && it.key() != "readings")
            values.set_by_name(it.key(), it.value(), requests::kServer);
    }
    const std::string wm = values.text("working_mode");
    if (!wm.empty()) r.options.working_mode = WorkingMode::parse(wm);
    if (doc.contains("readings")) {
        if (doc.contains("mode") || doc.contains("q")) {
            throw_invalid("readings", "is given with mode or q: give one reading (mode, q) or readings, not both");
        }
        const json& list = doc["readings"];
        if (!list.is_array()) throw_invalid("readings", "must be an array of {\"mode\": m, \"q\": [q1, q2, q3]}");
        if (list.size() > settings.max_poses) {
            throw_invalid("readings", "at most " + std::to_string(settings.max_poses) + " readings per request, got " +
                                          std::to_string(list.size()));
        }
        r.many = true;
        r.readings.reserve(list.size());
        for (std::size_t k = 0; k < list.size(); ++k) {
            const std::string prefix = "readings[" + std::to_string(k) + "]";
            if (!list[k].is_object()) throw_invalid(prefix, "must be {\"mode\": m, \"q\": [q1, q2, q3]}");
            for (auto it = list[k].begin(); it != list[k].end(); ++it) {
                if (it.key() != "mode" && it.key() != "q") throw_invalid(prefix + "." + it.key(), "unknown key");
            }
            r.readings.push_back(reading_of(list[k], prefix + "."));
        }
    } else {
        r.readings.push_back(reading_of(doc, ""));
    }
    return r;
}

json forward_document(const Mechanism& mechanism, const ForwardRequest& request) {
    json x = json::array(), y = json::array(), phi = json::array(), wm = json::array(), inv_kappa = json::array(),
         psi = json::array(), parallel = json::array(), row = json::array(), near = json::array(),
         offsets = json::array({0});
    bool near_one = false;
    std::size_t count = 0;
    for (std::size_t k = 0; k < request.readings.size(); ++k) {
        const ForwardResult r = forward_kinematics(mechanism, request.readings[k], request.options);
        near_one = r.near_singularity;
        for (const ForwardSolution& s : r.solutions) {
            x.push_back(s.pose.x);
            y.push_back(s.pose.y);
            phi.push_back(rad_to_deg(s.pose.phi));
            wm.push_back(s.working_mode.str());
            inv_kappa.push_back(s.inv_kappa);
            psi.push_back(s.psi_deg);
            parallel.push_back(s.parallel_singularity);
            row.push_back(k);
            near.push_back(r.near_singularity);
        }
        count += r.solutions.size();
        offsets.push_back(count);
    }
    json doc = {{"x", x}, {"y", y}, {"phi_deg", phi}, {"working_mode", wm}, {"inv_kappa", inv_kappa},
                {"psi_deg", psi}, {"parallel_singularity", parallel}};
    if (request.many) {
        doc["row"] = row;
        doc["near_singularity"] = near;
        doc["offsets"] = offsets;
    } else {
        doc["near_singularity"] = near_one;
    }
    return doc;
}

}  // namespace vam::server
