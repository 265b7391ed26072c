#include "vam/path/path.hpp"
#include "vam/path/plan_result.hpp"

#include <cmath>

#include "vam/kinematics/error.hpp"

namespace vam {
namespace {

void require_positive(const char* field, double value) {
    require_finite(field, value);
    if (!(value > 0.0)) throw_invalid(field, "must be positive");
}

}  // namespace

double ModePath::length(double rho) const {
    require_positive("rho", rho);
    double total = 0.0;
    for (std::size_t i = 1; i < waypoints.size(); ++i)
        if (waypoints[i].mode == waypoints[i - 1].mode)  // a motion (docs/conventions.md section 5)
            total += pose_distance(waypoints[i - 1].pose, waypoints[i].pose, rho);
    return total;
}

int ModePath::switches() const {
    int n = 0;
    for (std::size_t i = 1; i < waypoints.size(); ++i)
        if (waypoints[i].mode != waypoints[i - 1].mode) ++n;
    return n;
}

int ModePath::clutch_changes() const {
    int n = 0;
    for (std::size_t i = 1; i < waypoints.size(); ++i)
        n += waypoints[i - 1].mode.clutch_changes_to(waypoints[i].mode);
    return n;
}

double ModePath::cost(double rho, double switch_cost) const {
    require_finite("switch_cost", switch_cost);
    if (switch_cost < 0.0) throw_invalid("switch_cost", "must not be negative");
    return length(rho) + switch_cost * switches();
}

std::string to_string(PlanStatus status) { return status == PlanStatus::Solved ? "solved" : "no_path"; }

}  // namespace vam
