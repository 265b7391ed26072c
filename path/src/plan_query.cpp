// The query every plan answers (PlanQuery) and the checks of its start and goal.

#include "vam/path/plan_query.hpp"

#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "vam/base/error.hpp"
#include "vam/collision/feasibility.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/pose_text.hpp"

namespace vam {
namespace {

/// Six significant digits: enough to tell poses apart in a message.
std::string rounded_text(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
}

std::string rounded_pose_text(const Pose& p) {
    return "(" + rounded_text(p.x) + ", " + rounded_text(p.y) + ", " + rounded_text(rad_to_deg(p.phi)) + " deg)";
}

/// "mode 2: kappa_F^-1 = 0.1234 <= 0.15 (short by 0.0266), psi = 80.1 deg >= 75 deg
/// (over by 5.1 deg)", the static torque when the load exceeds the motors' limit, or
/// "mode 2: valid" when every condition holds.
std::string describe_mode(const ModeEvaluator& evaluator, const Pose& pose, ActuatingMode mode) {
    const ModeIndices m = evaluator.evaluate(pose, mode);
    const Thresholds& t = evaluator.thresholds();
    std::string out = "mode " + std::to_string(mode.number()) + ": ";
    std::vector<std::string> fails;
    if (!(m.inv_kappa > t.min_inv_kappa)) {
        fails.push_back("kappa_F^-1 = " + rounded_text(m.inv_kappa) + " <= " + rounded_text(t.min_inv_kappa) + " (short by " +
                        rounded_text(t.min_inv_kappa - m.inv_kappa) + ")");
    }
    const double psi = m.psi_deg();
    if (!(psi < t.max_psi_deg)) {
        fails.push_back("psi = " + rounded_text(psi) + " deg >= " + rounded_text(t.max_psi_deg) + " deg (over by " +
                        rounded_text(psi - t.max_psi_deg) + " deg)");
    }
    // The per-mode criteria: the static load (gravity, the payload wrench) against the
    // motors' limit, the deflection under a process wrench against its bound.
    for (const auto& criterion : evaluator.criteria()) {
        std::string why = criterion->why_fails(pose, mode);
        if (!why.empty()) fails.push_back(std::move(why));
    }
    if (fails.empty()) return out + "valid";
    for (std::size_t i = 0; i < fails.size(); ++i) out += (i ? ", " : "") + fails[i];
    return out;
}

std::string describe_modes(const ModeEvaluator& evaluator, const Pose& pose, ModeSet only) {
    std::string out;
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (!only.contains(m)) continue;
        out += (out.empty() ? "" : "; ") + describe_mode(evaluator, pose, m);
    }
    return out;
}


void require_finite_pose(const std::string& what, const Pose& pose) {
    require_finite(what + ".x", pose.x);
    require_finite(what + ".y", pose.y);
    require_finite(what + ".phi", pose.phi);
}

}  // namespace

std::string describe_endpoint_problem(const std::string& what, const Pose& pose,
                                      const std::optional<ActuatingMode>& mode, const PlanningSettings& settings) {
    settings.validate();
    require_finite(what + ".x", pose.x);
    require_finite(what + ".y", pose.y);
    require_finite(what + ".phi", pose.phi);
    const std::string at = "the pose " + rounded_pose_text(pose);
    const Reachability reach = reachability(settings.mechanism, pose);
    if (!reach.reachable) return at + " is not reachable: " + reach.describe();

    const ModeEvaluator exact = settings.exact_evaluator();
    const ModeEvaluator planning = settings.planning_evaluator();
    // The cause alone (docs/conventions.md section 7), e.g. "elbow of leg 1 at 171.2° is
    // outside [-170, 170]".
    if (const Feasibility* f = exact.feasibility()) {
        const FeasibilityReport fr = f->check(pose);
        if (!fr.feasible()) return fr.cause;
    }
    const ModeSet valid = exact.valid_modes(pose);
    const ModeSet usable = planning.valid_modes(pose);
    if (valid.empty() && !(settings.modes == ModeSet::all())) {
        const ModeSet elsewhere = exact.restricted_to(ModeSet::all()).valid_modes(pose);
        if (!elsewhere.empty()) {
            return at + " is valid in modes " + elsewhere.str() + ", none of which the plan may use (modes " +
                   settings.modes.str() + ")";
        }
    }
    if (valid.empty()) {
        return at + " is reachable but valid in no actuating mode: " + describe_modes(exact, pose, ModeSet::all());
    }
    if (usable.empty()) {
        return at + " is valid in modes " + valid.str() +
               " only inside the planning margins (kappa_F^-1 margin " + rounded_text(settings.inv_kappa_margin) +
               ", psi margin " + rounded_text(settings.psi_margin_deg) + " deg): " +
               describe_modes(planning, pose, valid);
    }
    if (mode && !usable.contains(*mode)) {
        const ModeSet one = ModeSet::of(*mode);
        const std::string why = valid.contains(*mode) ? "only inside the planning margins: " : "";
        return at + " is not valid in actuating mode " + std::to_string(mode->number()) + " (" + why +
               describe_modes(valid.contains(*mode) ? planning : exact, pose, one) + "); it is valid in modes " +
               usable.str();
    }
    return {};
}

ModeSet endpoint_modes(const std::string& what, const Pose& pose, const std::optional<ActuatingMode>& mode,
                       const PlanningSettings& settings) {
    const std::string problem = describe_endpoint_problem(what, pose, mode, settings);
    if (!problem.empty()) throw_invalid(what, problem);
    if (mode) return ModeSet::of(*mode);
    return settings.planning_evaluator().valid_modes(pose);
}

void PlanQuery::set_along(std::vector<Pose> poses) {
    along = std::move(poses);
    if (!along.empty()) {
        start = along.front();
        goal = along.back();
    }
}

void PlanQuery::validate() const {
    require_finite_pose("start", start);
    require_finite_pose("goal", goal);
    if (!along.empty()) {
        if (along.size() < 2) throw_invalid("along", "a pose path needs at least two poses");
        for (std::size_t i = 0; i < along.size(); ++i) require_finite_pose("along[" + std::to_string(i) + "]", along[i]);
        const auto same = [](const Pose& a, const Pose& b) { return a.x == b.x && a.y == b.y && a.phi == b.phi; };
        if (!same(start, along.front()) || !same(goal, along.back()))
            throw_invalid("along", "its first and last poses must be start and goal (PlanQuery::set_along sets all three)");
    }
}

}  // namespace vam
