#include "vam/path/path.hpp"
#include "vam/path/plan_result.hpp"

#include <cmath>
#include <string>

#include "vam/base/error.hpp"

namespace vam {
namespace {

void require_positive(const char* field, double value) {
    require_finite(field, value);
    if (!(value > 0.0)) throw_invalid(field, "must be positive");
}

}  // namespace

void ModePath::require_finite_waypoints() const {
    if (waypoints.empty()) throw_invalid("path.waypoints", "is empty");
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
        const Pose& p = waypoints[i].pose;
        const std::string f = "path.waypoints[" + std::to_string(i) + "]";
        require_finite(f + ".x", p.x);
        require_finite(f + ".y", p.y);
        require_finite(f + ".phi", p.phi);
    }
}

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
