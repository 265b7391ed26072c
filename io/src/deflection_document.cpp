#include "vam/io/deflection_document.hpp"

#include <cmath>

#include "vam/elastostatics/compliance.hpp"
#include "vam/io/number_format.hpp"
#include "vam/base/error.hpp"
#include "vam/path/motion_check.hpp"

namespace vam::io {

PathDeflection path_deflection(const PlanningSettings& settings, const ModePath& path) {
    if (!settings.process_wrench) throw_invalid("settings.process_wrench", "is needed to report the deflection");
    const ElastostaticModel model(settings.mechanism);
    ElastostaticData data;
    const Eigen::Vector3d wrench = *settings.process_wrench;
    const double rho = settings.mechanism.characteristic_length();
    PathDeflection out;
    out.step = verification_step(rho);
    bool first = true;
    const auto weigh = [&](const Pose& p, ActuatingMode m, int waypoint, int sample) {
        const double t = deflection(model, data, p, m, wrench).translation() / model.length_unit();
        ++out.samples;
        if (first || t > out.peak) out.peak_at = PathLocation{waypoint, sample, p, m};
        if (first || t > out.peak) out.peak = t;
        first = false;
    };
    const std::vector<Waypoint>& w = path.waypoints;
    for (std::size_t k = 0; k < w.size(); ++k) {
        const int at = static_cast<int>(k);
        if (k + 1 == w.size() || w[k].mode != w[k + 1].mode) {
            weigh(w[k].pose, w[k].mode, at, -1);
            continue;
        }
        const int steps = motion::segment_count(pose_distance(w[k].pose, w[k + 1].pose, rho), out.step);
        for (int j = 0; j < steps; ++j) weigh(motion::motion_sample(w[k].pose, w[k + 1].pose, j, steps), w[k].mode, at, j);
    }
    return out;
}

nlohmann::json path_deflection_document(const PlanningSettings& settings, const ModePath& path) {
    const PathDeflection d = path_deflection(settings, path);
    const Eigen::Vector3d& w = *settings.process_wrench;
    nlohmann::json j;
    j["process_wrench"] = {w[0], w[1], w[2]};
    j["max_deflection"] = settings.max_deflection ? nlohmann::json(*settings.max_deflection) : nlohmann::json();
    const bool bounded = std::isfinite(d.peak);
    j["peak"] = {{"value", bounded ? nlohmann::json(d.peak) : nlohmann::json()},
                 {"x", d.peak_at.pose.x},
                 {"y", d.peak_at.pose.y},
                 {"phi_deg", rad_to_deg(d.peak_at.pose.phi)},
                 {"mode", d.peak_at.mode.number()}};
    const double unit = ElastostaticModel(settings.mechanism).length_unit();
    j["peak_mm"] = bounded ? nlohmann::json(1e3 * d.peak * unit) : nlohmann::json();
    j["samples"] = d.samples;
    j["step"] = d.step;
    return j;
}

std::string with_deflection_columns(const std::string& csv, const Mechanism& mechanism,
                                    const vam::Trajectory& trajectory, const Eigen::Vector3d& wrench) {
    const ElastostaticModel model(mechanism);
    ElastostaticData data;
    const double unit = model.length_unit();
    std::string out;
    out.reserve(csv.size() + 40 * trajectory.samples.size());
    std::size_t row = 0, begin = 0;
    while (begin < csv.size()) {
        std::size_t end = csv.find('\n', begin);
        if (end == std::string::npos) end = csv.size();
        out.append(csv, begin, end - begin);
        if (row == 0) {
            out += ",dx,dy,dphi_deg";
        } else {
            if (row > trajectory.samples.size())
                throw Error(Error::Kind::Internal, "trajectory", "the CSV has more rows than the trajectory has samples");
            const TrajectorySample& s = trajectory.samples[row - 1];
            const ModeDeflection d = deflection(model, data, s.pose, s.mode, wrench);
            if (d.bounded()) {
                out += ',' + format_double(d.displacement.x() / unit) + ',' + format_double(d.displacement.y() / unit) +
                       ',' + format_double(rad_to_deg(d.displacement.z()));
            } else {
                out += ",,,";
            }
        }
        out += '\n';
        ++row;
        begin = end + 1;
    }
    if (row != trajectory.samples.size() + 1)
        throw Error(Error::Kind::Internal, "trajectory", "the CSV's rows are not the trajectory's samples");
    return out;
}

}  // namespace vam::io
