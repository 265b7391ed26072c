#include "elastostatics_json.hpp"

#include "json_fields.hpp"

namespace vam::detail {
namespace {

using json = nlohmann::json;

LinkStiffness read_link_stiffness(const json& j, const std::string& field) {
    LinkStiffness link;
    read_object(j, field, "EA, EI", [&](const std::string& key, const json& v, const std::string& f) {
        if (key == "EA") link.axial = read_legs(v, f, Bound::Positive);
        else if (key == "EI") link.bending = read_legs(v, f, Bound::Positive);
        else return false;
        return true;
    });
    return link;
}

json link_stiffness_json(const LinkStiffness& link) {
    json j = json::object();
    if (link.axial) j["EA"] = legs_json(*link.axial);
    if (link.bending) j["EI"] = legs_json(*link.bending);
    return j;
}

}  // namespace

ElastostaticsParameters read_elastostatics(const json& j, const std::string& field) {
    ElastostaticsParameters e;
    read_object(j, field, "length_unit_m, actuator_stiffness, proximal, distal",
                [&](const std::string& key, const json& v, const std::string& f) {
                    if (key == "length_unit_m") e.length_unit_m = read_number(v, f, Bound::Positive);
                    else if (key == "actuator_stiffness") e.actuator_stiffness = read_legs(v, f, Bound::Positive);
                    else if (key == "proximal") e.proximal = read_link_stiffness(v, f);
                    else if (key == "distal") e.distal = read_link_stiffness(v, f);
                    else return false;
                    return true;
                });
    return e;
}

json elastostatics_json(const ElastostaticsParameters& e) {
    json j = json::object();
    if (e.length_unit_m) j["length_unit_m"] = *e.length_unit_m;
    if (e.actuator_stiffness) j["actuator_stiffness"] = legs_json(*e.actuator_stiffness);
    if (!e.proximal.rigid()) j["proximal"] = link_stiffness_json(e.proximal);
    if (!e.distal.rigid()) j["distal"] = link_stiffness_json(e.distal);
    return j;
}

}  // namespace vam::detail
