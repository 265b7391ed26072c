#include "vam/design/problem.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "grid_nodes.hpp"

#include "vam/base/error.hpp"
#include "vam/base/number_text.hpp"
#include "vam/base/input_file.hpp"
#include "vam/base/json_document.hpp"
#include "vam/validity/workspace.hpp"

namespace vam::design {

std::string to_string(Criterion criterion) {
    switch (criterion) {
        case Criterion::Both: return "both";
        case Criterion::Psi: return "psi";
        case Criterion::Kappa: return "kappa";
    }
    return "?";
}

Criterion parse_criterion(const std::string& text) {
    if (text == "both") return Criterion::Both;
    if (text == "psi") return Criterion::Psi;
    if (text == "kappa") return Criterion::Kappa;
    throw_invalid("criterion", "must be both, psi or kappa, got \"" + text + "\"");
}

double circumradius(const std::array<Vec2, 3>& p) {
    const double a = (p[1] - p[2]).norm(), b = (p[0] - p[2]).norm(), c = (p[0] - p[1]).norm();
    const Vec2 u = p[1] - p[0], v = p[2] - p[0];
    const double area2 = std::abs(u.x() * v.y() - u.y() * v.x());
    return a * b * c / (2.0 * area2);
}

DesignProblem::DesignProblem() {
    // docs/conventions.md section 10: without an elbow limit the optimum folds the legs flat.
    base.joint_limits.elbow = {AngleInterval{-160.0, 160.0}, AngleInterval{-160.0, 160.0}, AngleInterval{-160.0, 160.0}};
}

void DesignProblem::validate() const {
    for (const Variable& v : variables) {
        const std::string field = "variables." + v.name;
        require_finite(field, v.lo);
        require_finite(field, v.hi);
        if (!(v.lo > 0.0)) throw_invalid(field, "must be positive, got " + number_text(v.lo));
        if (v.hi < v.lo)
            throw_invalid(field, "must be [lo, hi] with lo < hi, got [" + number_text(v.lo) + ", " + number_text(v.hi) + "]");
    }
    // l2 = sum - l1 must stay positive over the whole box.
    if (!(variables[kProximalLength].hi < variables[kLegLengthSum].lo)) {
        throw_invalid("variables.proximal_length", "must stay below leg_length_sum (the distal length l2 = sum - l1 > 0)");
    }
    base.validate();
    // Errors name the design file's keys (docs/design.md), not the library's fields.
    try {
        thresholds.validate();
    } catch (const Error& e) {
        const double value = e.field() == "min_inv_kappa" ? thresholds.min_inv_kappa : thresholds.max_psi_deg;
        throw_invalid("thresholds." + e.field(), e.reason() + ", got " + number_text(value));
    }
    try {
        sweep.validate();
    } catch (const Error& e) {
        const std::string key = e.field() == "phi step"          ? "phi_step"
                                : e.field() == "phi range start" ? "phi_range[0]"
                                : e.field() == "phi range end"   ? "phi_range[1]"
                                                                 : "phi_range";
        throw_invalid(key, e.reason());
    }
    if (!(final_step > 0.0) || !std::isfinite(final_step) || final_step > 0.01) {
        throw_invalid("final_step",
                      "must lie in (0, 0.01] (the grid step of the reported radius, docs/design.md), got " +
                          number_text(final_step));
    }
    // The final grid covers the best design's reachable box. That box lies inside the box
    // over every orientation, which grows with l1 + l2 and with the platform's radius: a
    // step too fine for that box at their upper bounds is refused here, before a search.
    DesignPoint largest = centre();
    largest[kLegLengthSum] = variables[kLegLengthSum].hi;
    largest[kPlatformRadius] = variables[kPlatformRadius].hi;
    const Box2 box = Mechanism(geometry_at(largest)).reachable_box();
    const double nodes = detail::grid_nodes_per_axis(box, final_step);
    if (!(nodes <= PositionGrid::kMaxGridSize)) {
        throw_invalid("final_step", "a step of " + number_text(final_step) + " needs more than " +
                                        std::to_string(PositionGrid::kMaxGridSize) +
                                        " nodes per axis over the reachable box of the largest design in the bounds "
                                        "(leg_length_sum " + number_text(largest[kLegLengthSum]) + ", platform_radius " +
                                        number_text(largest[kPlatformRadius]) + ")");
    }
}

std::vector<int> DesignProblem::free_variables() const {
    std::vector<int> out;
    for (int i = 0; i < kVariableCount; ++i) {
        if (variables[i].free()) out.push_back(i);
    }
    return out;
}

DesignPoint DesignProblem::centre() const {
    DesignPoint p{};
    for (int i = 0; i < kVariableCount; ++i) p[i] = 0.5 * (variables[i].lo + variables[i].hi);
    return p;
}

DesignPoint DesignProblem::paper_point() { return {3.0, 6.0, 5.0 / std::sqrt(3.0)}; }

Geometry DesignProblem::geometry_at(const DesignPoint& point) const {
    Geometry g = base;
    const double l1 = point[kProximalLength], l2 = point[kLegLengthSum] - point[kProximalLength];
    g.proximal_lengths = {l1, l1, l1};
    g.distal_lengths = {l2, l2, l2};
    const double scale = point[kPlatformRadius] / circumradius(base.platform_points);
    for (auto& c : g.platform_points) c *= scale;
    g.validate();
    return g;
}

namespace {

using nlohmann::json;

double number(const json& j, const std::string& field) {
    if (!j.is_number()) throw_invalid(field, "must be a number");
    return j.get<double>();
}

Variable read_variable(const json& j, const std::string& name, const std::string& field) {
    if (j.is_number()) {
        const double v = j.get<double>();
        return {name, v, v};
    }
    if (!j.is_array() || j.size() != 2) throw_invalid(field, "must be a number (fixed) or [lo, hi] (free)");
    const double lo = number(j[0], field + "[0]"), hi = number(j[1], field + "[1]");
    if (!(lo < hi))
        throw_invalid(field, "must be a number (fixed) or [lo, hi] (free) with lo < hi, got [" + number_text(lo) + ", " +
                                 number_text(hi) + "]");
    return {name, lo, hi};
}

}  // namespace

DesignProblem DesignProblem::from_json(const std::string& text, const std::string& source) {
    const json j = parse_json_object(text, source);
    DesignProblem p;
    json geometry = json::object();
    bool limits_given = false;
    bool limits_top_level = false;  // "joint_limits" beside "geometry": its errors name it there
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& key = it.key();
        const std::string field = source + "." + key;
        const json& v = *it;
        if (key == "variables") {
            if (!v.is_object()) throw_invalid(field, "must be an object");
            for (auto var = v.begin(); var != v.end(); ++var) {
                int index = -1;
                for (int i = 0; i < kVariableCount; ++i) {
                    if (p.variables[i].name == var.key()) index = i;
                }
                if (index < 0) {
                    throw_invalid(field + "." + var.key(),
                                  "unknown variable (expected proximal_length, leg_length_sum, platform_radius)");
                }
                p.variables[index] = read_variable(*var, var.key(), field + "." + var.key());
            }
        } else if (key == "geometry") {
            if (!v.is_object()) throw_invalid(field, "must be an object with the keys of a geometry file");
            geometry = v;
            limits_given = limits_given || v.contains("joint_limits");
        } else if (key == "joint_limits") {
            geometry["joint_limits"] = v;
            limits_given = true;
            limits_top_level = true;
        } else if (key == "criterion") {
            if (!v.is_string()) throw_invalid(field, "must be a string");
            try {
                p.criterion = parse_criterion(v.get<std::string>());
            } catch (const Error& e) {
                throw_invalid(field, e.reason());
            }
        } else if (key == "thresholds") {
            if (!v.is_object()) throw_invalid(field, "must be an object");
            for (auto t = v.begin(); t != v.end(); ++t) {
                if (t.key() == "min_inv_kappa") p.thresholds.min_inv_kappa = number(*t, field + ".min_inv_kappa");
                else if (t.key() == "max_psi_deg") p.thresholds.max_psi_deg = number(*t, field + ".max_psi_deg");
                else throw_invalid(field + "." + t.key(), "unknown key (expected min_inv_kappa, max_psi_deg)");
            }
        } else if (key == "phi_range") {
            if (!v.is_array() || v.size() != 2) throw_invalid(field, "must be [lo, hi] in degrees");
            p.sweep.lo_deg = number(v[0], field + "[0]");
            p.sweep.hi_deg = number(v[1], field + "[1]");
        } else if (key == "phi_step") {
            p.sweep.step_deg = number(v, field);
        } else if (key == "final_step") {
            p.final_step = number(v, field);
        } else {
            throw_invalid(field, "unknown key (expected variables, geometry, joint_limits, criterion, thresholds, "
                                 "phi_range, phi_step, final_step)");
        }
    }
    const JointLimits default_limits = p.base.joint_limits;
    try {
        p.base = Geometry::from_json(geometry.dump(), source + ".geometry");
    } catch (const Error& e) {
        const std::string nested = source + ".geometry.joint_limits";
        if (!limits_top_level || e.field().rfind(nested, 0) != 0) throw;
        throw Error(e.kind(), source + ".joint_limits" + e.field().substr(nested.size()), e.reason());
    }
    if (!limits_given) p.base.joint_limits = default_limits;
    try {
        p.validate();
    } catch (const Error& e) {
        throw_invalid(source + "." + e.field(), e.reason());
    }
    return p;
}

DesignProblem DesignProblem::load(const std::string& path) {
    return from_json(read_input_file(path, kMaxJsonBytes), path);
}

}  // namespace vam::design
