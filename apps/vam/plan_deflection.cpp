#include "plan_deflection.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace vam::cli {
namespace {

// A geometry-unit value of plan.json in `unit`; +infinity for null (C unbounded).
double shown(const nlohmann::json& value, const DeflectionUnit& unit) {
    if (!value.is_number()) return std::numeric_limits<double>::infinity();
    return value.get<double>() * unit.per_geometry_unit;
}

std::string amount(double v, const DeflectionUnit& unit) {
    if (!std::isfinite(v)) return "unbounded";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.3g%s", v, unit.name == "mm" ? " mm" : "");
    return buffer;
}

}  // namespace

std::optional<DeflectionCurve> plan_deflection_curve(const PlanningSettings& settings, const vam::Trajectory& trajectory,
                                                     const nlohmann::json& document) {
    if (!settings.process_wrench || !document.contains("deflection")) return std::nullopt;
    const nlohmann::json& peak = document["deflection"]["peak"]["value"];
    return deflection_curve(settings.mechanism, trajectory, *settings.process_wrench,
                            peak.is_number() ? peak.get<double>() : std::numeric_limits<double>::infinity(),
                            settings.max_deflection);
}

std::string deflection_summary(const PlanningSettings& settings, const nlohmann::json& document) {
    if (!settings.process_wrench || !document.contains("deflection")) return "";
    const DeflectionUnit unit = deflection_unit(settings.mechanism);
    std::string text = "; peak deflection " + amount(shown(document["deflection"]["peak"]["value"], unit), unit);
    if (settings.max_deflection) text += " (bound " + amount(*settings.max_deflection * unit.per_geometry_unit, unit) + ")";
    const auto schedule = document.find("schedule");
    if (schedule != document.end() && schedule->value("criterion", "") == "stiffness") {
        const double now = shown((*schedule)["peak_deflection"], unit),
                     before = shown((*schedule)["default_peak_deflection"], unit);
        if (schedule->value("rescheduled", false)) {
            text += "; --schedule stiffness: peak " + amount(now, unit) + " against " + amount(before, unit);
            if (std::isfinite(now) && std::isfinite(before) && before > 0.0) {
                char buffer[64];
                std::snprintf(buffer, sizeof buffer, " (%.2g %% lower)", 100.0 * (1.0 - now / before));
                text += buffer;
            }
        } else {
            text += "; --schedule stiffness kept the planned modes (peak " + amount(before, unit) + ")";
        }
    }
    return text;
}

}  // namespace vam::cli
