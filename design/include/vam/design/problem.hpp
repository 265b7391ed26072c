#pragma once
// The design problem of docs/conventions.md section 10: which geometry gives the VAM the largest
// regular dextrous workspace. Its variables, their bounds, and everything the
// evaluation of one design needs (criterion, thresholds, orientation range, limits).

#include <array>
#include <string>
#include <vector>

#include "vam/kinematics/geometry.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/validity/workspace.hpp"

namespace vam::design {

/// What must hold at a pose for it to count (docs/conventions.md section 10). Both: kappa_F^-1(J) >
/// min and psi < max in the same mode (ModeEvaluator's validity, as the planner uses);
/// Psi, Kappa: each alone, as Table 3 (kappa_F^-1 of J normalised by the design's rho).
enum class Criterion { Both, Psi, Kappa };
std::string to_string(Criterion criterion);
Criterion parse_criterion(const std::string& text);  ///< "both", "psi", "kappa"

/// One design variable: fixed (lo == hi) or free in [lo, hi].
struct Variable {
    std::string name;
    double lo = 0.0, hi = 0.0;
    bool free() const noexcept { return hi > lo; }
};

/// The default variables, in this order: the proximal length l1 (all legs), the sum
/// l1 + l2 (all legs), the platform's circumradius r_p (the base geometry's platform
/// triangle scaled about P).
enum VariableIndex : int { kProximalLength = 0, kLegLengthSum = 1, kPlatformRadius = 2 };
constexpr int kVariableCount = 3;

/// Values of all variables (fixed ones included), by VariableIndex.
using DesignPoint = std::array<double, kVariableCount>;

struct DesignProblem {
    std::array<Variable, kVariableCount> variables{{
        {"proximal_length", 1.0, 5.0},
        {"leg_length_sum", 6.0, 6.0},
        {"platform_radius", 1.0, 5.0},
    }};
    /// Base, working mode, drive and the platform's shape (its size is a variable);
    /// the default joint limits: elbow in [-160, 160] on every leg.
    Geometry base;
    Criterion criterion = Criterion::Both;
    Thresholds thresholds;
    OrientationSweep sweep;  ///< [5, 25] deg every 1 deg
    /// Position grid of the reported radius: step at most this (docs/conventions.md section 10).
    double final_step = 0.01;

    DesignProblem();  ///< the defaults of docs/conventions.md section 10

    /// Throws vam::Error naming the field: bad bounds, l1 not below l1 + l2, ...
    void validate() const;
    /// A design file (JSON, every key optional): {"variables": {"proximal_length": 3 |
    /// [lo, hi], "leg_length_sum": ..., "platform_radius": ...}, "geometry": {geometry
    /// file keys}, "joint_limits": {...}, "criterion": "both"|"psi"|"kappa",
    /// "thresholds": {"min_inv_kappa": k, "max_psi_deg": p}, "phi_range": [lo, hi],
    /// "phi_step": s, "final_step": h}. Unknown keys are errors. `joint_limits` (top
    /// level or inside "geometry") replaces the default elbow limit.
    static DesignProblem from_json(const std::string& text, const std::string& source = "design");
    static DesignProblem load(const std::string& path);

    std::vector<int> free_variables() const;  ///< indices of the free variables
    /// The variables' midpoints, fixed ones at their value.
    DesignPoint centre() const;
    /// The geometry of a design point (validated; throws vam::Error if impossible).
    Geometry geometry_at(const DesignPoint& point) const;
    /// The design point of the paper's mechanism (l1 = l2 = 3, r_p = 5/sqrt(3)).
    static DesignPoint paper_point();
};

/// Circumradius of a triangle.
double circumradius(const std::array<Vec2, 3>& points);

}  // namespace vam::design
