#pragma once
// `vam plan --process-wrench`: P's deflection in the torque plot and the summary line
// (docs/elastostatics.md, "The outputs").

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "vam/path/settings.hpp"
#include "vam/render/deflection_plot.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::cli {

/// The deflection panel's curve for a plan with a process wrench, with plan.json's peak
/// (`document`'s "deflection") and the bound; empty without a process wrench or without
/// that object.
std::optional<DeflectionCurve> plan_deflection_curve(const PlanningSettings& settings, const vam::Trajectory& trajectory,
                                                     const nlohmann::json& document);

/// What the summary line says about the deflection: "; peak deflection P mm" (geometry
/// units when the geometry gives no length unit), " (bound B mm)" with --max-deflection,
/// and with --schedule stiffness "; --schedule stiffness: peak P mm against Q mm (G % lower)"
/// or why the planned modes stayed. "" without a process wrench.
std::string deflection_summary(const PlanningSettings& settings, const nlohmann::json& document);

}  // namespace vam::cli
