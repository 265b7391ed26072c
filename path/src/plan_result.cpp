#include "vam/path/plan_result.hpp"

#include <utility>

namespace vam {

void PlanResult::take_checked_path(ModePath checked, const PathCheck& check, double rho) {
    path = std::move(checked);
    length = path.length(rho);
    switches = path.switches();
    clutch_changes = path.clutch_changes();
    min_inv_kappa = check.min_inv_kappa;
    min_inv_kappa_at = check.min_inv_kappa_at;
    max_psi_deg = check.max_psi_deg;
    max_psi_at = check.max_psi_at;
}

}  // namespace vam
