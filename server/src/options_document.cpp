#include "options_document.hpp"

#include <string>

#include "vam/requests/options.hpp"

namespace vam::server {
namespace {

const char* option_type_text(requests::OptionType type) {
    using T = requests::OptionType;
    switch (type) {
        case T::Real: return "real";
        case T::Integer: return "integer";
        case T::Choice: return "choice";
        case T::Text: return "text";
        case T::Triple: return "triple";
        case T::Pose: return "pose";
        case T::Modes: return "modes";
        case T::Params: return "params";
        case T::Poses: return "poses";
        case T::Document: return "document";
        case T::Flag: return "flag";
    }
    return "text";
}

}  // namespace

nlohmann::json options_document(const Thresholds& thresholds, bool torque_limit, bool roadmap) {
    nlohmann::json options = nlohmann::json::array();
    for (const requests::OptionSpec* o : requests::options_of("plan", requests::kServer)) {
        options.push_back({{"key", o->key},
                           {"flag", o->flag},
                           {"type", option_type_text(o->type)},
                           {"unit", o->unit},
                           {"min", o->min > -1e308 ? nlohmann::json(o->min) : nlohmann::json(nullptr)},
                           {"max", o->max < 1e308 ? nlohmann::json(o->max) : nlohmann::json(nullptr)},
                           {"min_exclusive", o->min_exclusive},
                           {"zero_ok", o->zero_ok},
                           {"default", o->default_text.empty() ? nlohmann::json(nullptr) : nlohmann::json(o->default_text)},
                           {"help", o->help},
                           {"bounds", requests::bounds_text(*o)},
                           {"choices", o->choices}});
    }
    return {{"command", "plan"},
            {"options", options},
            {"served",
             {{"min_inv_kappa", thresholds.min_inv_kappa},
              {"max_psi_deg", thresholds.max_psi_deg},
              {"torque_limit", torque_limit},
              {"roadmap", roadmap}}}};
}

}  // namespace vam::server
