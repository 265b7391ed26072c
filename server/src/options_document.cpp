#include "options_document.hpp"

#include <string>

#include "vam/requests/options.hpp"

namespace vam::server {

nlohmann::json options_document(const Thresholds& thresholds, bool torque_limit, bool roadmap) {
    nlohmann::json options = nlohmann::json::array();
    for (const requests::OptionSpec* o : requests::options_of("plan", requests::kServer)) {
        options.push_back(requests::option_document(*o));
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
