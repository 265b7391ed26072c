#include "dynamics_json.hpp"

#include "json_fields.hpp"

namespace vam::detail {
namespace {

using json = nlohmann::json;

Eigen::Vector2d read_vector(const json& j, const std::string& field) {
    if (!j.is_array() || j.size() != 2) throw_invalid(field, "must be a pair of numbers [x, y]");
    return {read_number(j[0], field + "[0]", Bound::Finite), read_number(j[1], field + "[1]", Bound::Finite)};
}

LinkInertia read_link(const json& j, const std::string& field) {
    LinkInertia link;
    read_object(j, field, "mass, com, inertia", [&](const std::string& key, const json& v, const std::string& f) {
        if (key == "mass") link.mass = read_legs(v, f, Bound::NonNegative);
        else if (key == "com") link.com = read_legs(v, f, Bound::Finite);
        else if (key == "inertia") link.inertia = read_legs(v, f, Bound::NonNegative);
        else return false;
        return true;
    });
    return link;
}

PlatformInertia read_platform(const json& j, const std::string& field) {
    PlatformInertia platform;
    read_object(j, field, "mass, inertia", [&](const std::string& key, const json& v, const std::string& f) {
        if (key == "mass") platform.mass = read_number(v, f, Bound::NonNegative);
        else if (key == "inertia") platform.inertia = read_number(v, f, Bound::NonNegative);
        else return false;
        return true;
    });
    return platform;
}

PayloadInertia read_payload(const json& j, const std::string& field) {
    PayloadInertia payload;
    read_object(j, field, "mass, inertia, offset", [&](const std::string& key, const json& v, const std::string& f) {
        if (key == "mass") payload.mass = read_number(v, f, Bound::NonNegative);
        else if (key == "inertia") payload.inertia = read_number(v, f, Bound::NonNegative);
        else if (key == "offset") payload.offset = read_vector(v, f);
        else return false;
        return true;
    });
    return payload;
}

ParallelogramInertia read_parallelogram(const json& j, const std::string& field) {
    ParallelogramInertia p;
    read_object(j, field, "crank_length, crank_mass, coupler_mass",
                [&](const std::string& key, const json& v, const std::string& f) {
                    if (key == "crank_length") p.crank_length = read_legs(v, f, Bound::Positive);
                    else if (key == "crank_mass") p.crank_mass = read_legs(v, f, Bound::NonNegative);
                    else if (key == "coupler_mass") p.coupler_mass = read_legs(v, f, Bound::NonNegative);
                    else return false;
                    return true;
                });
    return p;
}

json link_json(const LinkInertia& link) {
    json j{{"mass", legs_json(link.mass)}, {"com", legs_json(link.com)}};
    if (link.inertia) j["inertia"] = legs_json(*link.inertia);
    return j;
}

}  // namespace

DynamicsParameters read_dynamics(const json& j, const std::string& field) {
    DynamicsParameters d;
    read_object(j, field,
                "length_unit_m, proximal, distal, platform, payload, rotor_inertia, parallelogram, gravity, max_torque",
                [&](const std::string& key, const json& v, const std::string& f) {
                    if (key == "length_unit_m") d.length_unit_m = read_number(v, f, Bound::Positive);
                    else if (key == "proximal") d.proximal = read_link(v, f);
                    else if (key == "distal") d.distal = read_link(v, f);
                    else if (key == "platform") d.platform = read_platform(v, f);
                    else if (key == "payload") d.payload = read_payload(v, f);
                    else if (key == "rotor_inertia") d.rotor_inertia = read_legs(v, f, Bound::NonNegative);
                    else if (key == "parallelogram") d.parallelogram = read_parallelogram(v, f);
                    else if (key == "gravity") d.gravity = read_vector(v, f);
                    else if (key == "max_torque") d.max_torque = read_legs(v, f, Bound::Positive);
                    else return false;
                    return true;
                });
    return d;
}

json dynamics_json(const DynamicsParameters& d) {
    json j{{"length_unit_m", d.length_unit_m},
           {"proximal", link_json(d.proximal)},
           {"distal", link_json(d.distal)},
           {"platform", {{"mass", d.platform.mass}}},
           {"payload", {{"mass", d.payload.mass}, {"inertia", d.payload.inertia},
                        {"offset", {d.payload.offset.x(), d.payload.offset.y()}}}},
           {"rotor_inertia", legs_json(d.rotor_inertia)},
           {"gravity", {d.gravity.x(), d.gravity.y()}}};
    if (d.platform.inertia) j["platform"]["inertia"] = *d.platform.inertia;
    if (d.parallelogram) {
        json p{{"crank_mass", legs_json(d.parallelogram->crank_mass)},
               {"coupler_mass", legs_json(d.parallelogram->coupler_mass)}};
        if (d.parallelogram->crank_length) p["crank_length"] = legs_json(*d.parallelogram->crank_length);
        j["parallelogram"] = p;
    }
    if (d.max_torque) j["max_torque"] = legs_json(*d.max_torque);
    return j;
}

}  // namespace vam::detail
