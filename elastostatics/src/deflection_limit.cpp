#include "vam/elastostatics/deflection_limit.hpp"

#include <cmath>
#include <cstdio>
#include "vam/base/error.hpp"
#include "wrench_check.hpp"

namespace vam {

DeflectionLimit::DeflectionLimit(const ElastostaticModel& model, const Eigen::Vector3d& wrench,
                                 double max_translation_m)
    : model_(model), wrench_(wrench), max_translation_(max_translation_m) {
    detail::check_wrench(wrench);
    require_finite("max_deflection", max_translation_m);
    if (!(max_translation_m > 0.0)) throw_invalid("max_deflection", "must be > 0");
}

std::array<double, 8> DeflectionLimit::translations(const Pose& pose) const {
    ElastostaticData data;
    const auto& d = deflections(model_, data, pose, wrench_);
    std::array<double, 8> out{};
    for (int n = 0; n < 8; ++n) out[n] = d[n].translation();
    return out;
}

unsigned DeflectionLimit::within_modes(const Pose& pose) const {
    const std::array<double, 8> t = translations(pose);
    unsigned bits = 0;
    for (int n = 0; n < 8; ++n)
        if (passes(t[n])) bits |= 1u << n;
    return bits;
}

std::string DeflectionLimit::why_fails(const Pose& pose, ActuatingMode mode) const {
    const double t = translations(pose)[static_cast<std::size_t>(mode.number() - 1)];
    if (passes(t)) return {};
    char text[160];
    if (!std::isfinite(t)) {
        std::snprintf(text, sizeof text,
                      "P's deflection under the process wrench is unbounded (unreachable, or a parallel singularity "
                      "of the mode), against the bound %.6g mm",
                      1e3 * max_translation_);
    } else {
        std::snprintf(text, sizeof text, "P's deflection under the process wrench is %.6g mm, over the bound %.6g mm",
                      1e3 * t, 1e3 * max_translation_);
    }
    return text;
}

}  // namespace vam
