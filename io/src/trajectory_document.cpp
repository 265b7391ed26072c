#include "vam/io/trajectory_document.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "vam/io/number_format.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace vam::io {
namespace {

/// The clutches a switch from `from` to `to` releases (with the arguments swapped: the
/// ones it engages): the joints `from` drives that `to` does not, e.g. ["alpha1", "delta3"].
nlohmann::json switch_clutches(ActuatingMode from, ActuatingMode to) {
    nlohmann::json joints = nlohmann::json::array();
    for (int leg = 0; leg < 3; ++leg) {
        if (from.actuation(leg) != to.actuation(leg)) joints.push_back(to_string(from.actuation(leg)) + std::to_string(leg + 1));
    }
    return joints;
}

}  // namespace

std::string trajectory_csv(const Mechanism& mechanism, const vam::Trajectory& trajectory) {
    const bool with_torques = trajectory.has_torques();
    const bool motor = mechanism.geometry().drive == DriveModel::Parallelogram;
    std::ostringstream out;
    out << "t,x,y,phi_deg,mode,q1,q2,q3,alpha1,alpha2,alpha3,delta1,delta2,delta3";
    if (motor) out << ",motor1,motor2,motor3";
    if (with_torques) out << ",tau1,tau2,tau3";
    // After the older columns, which stay in place: the platform's rates, then the joint
    // each leg drives in the sample's mode (Table 1): 1 its first joint (alpha_i), 2 its
    // second (delta_i; theta_i under the parallelogram drive). Numbers, so that every
    // field of the file stays numeric for readers that load it as a matrix.
    out << ",xd,yd,phid_deg_s,xdd,ydd,phidd_deg_s2,drive1,drive2,drive3\n";
    auto deg3 = [&](const std::array<double, 3>& v) {
        for (double a : v) out << ',' << format_double(rad_to_deg(a));
    };
    for (const auto& s : trajectory.samples) {
        out << format_double(s.t) << ',' << format_double(s.pose.x) << ',' << format_double(s.pose.y) << ','
            << format_double(rad_to_deg(s.pose.phi)) << ',' << s.mode.number();
        deg3(s.q);
        deg3(s.alpha);
        deg3(s.delta);
        if (motor) deg3(s.theta);
        if (with_torques) {
            for (double t : s.torque) out << ',' << format_double(t);
        }
        out << ',' << format_double(s.velocity[0]) << ',' << format_double(s.velocity[1]) << ','
            << format_double(rad_to_deg(s.velocity[2])) << ',' << format_double(s.acceleration[0]) << ','
            << format_double(s.acceleration[1]) << ',' << format_double(rad_to_deg(s.acceleration[2]));
        for (const Actuation a : s.mode.driven_joints()) out << ',' << (a == Actuation::Alpha ? '1' : '2');
        out << '\n';
    }
    return out.str();
}

nlohmann::json trajectory_summary(const vam::Trajectory& trajectory, const vam::TrajectoryOptions& options) {
    nlohmann::json j;
    j["duration_s"] = trajectory.duration;
    j["samples"] = trajectory.samples.size();
    // The limits in force per joint (legs 1-3), and each scalar as the largest of the three
    // (every joint's when they agree, as one number gives them), so that every joint stays
    // within the scalar.
    const std::array<double, 3> v = options.velocity_limits_deg_s(), a = options.acceleration_limits_deg_s2(),
                                jerk = options.jerk_limits_deg_s3();
    const auto largest = [](const std::array<double, 3>& x) { return std::max({x[0], x[1], x[2]}); };
    const bool jerk_limited = options.has_jerk_limit();
    j["limits"] = {{"max_velocity_deg_s", largest(v)},
                   {"max_acceleration_deg_s2", largest(a)},
                   {"max_jerk_deg_s3", jerk_limited ? nlohmann::json(largest(jerk)) : nlohmann::json(nullptr)},
                   {"max_joint_velocity_deg_s", v},
                   {"max_joint_acceleration_deg_s2", a},
                   {"max_joint_jerk_deg_s3", jerk_limited ? nlohmann::json(jerk) : nlohmann::json(nullptr)},
                   {"switch_duration_s", options.switch_duration_s},
                   {"dt_s", options.dt},
                   {"rate_hz", 1.0 / options.dt},
                   {"blend", options.blend ? nlohmann::json(*options.blend) : nlohmann::json(nullptr)}};
    if (trajectory.dynamic_torques) {  // docs/dynamics.md: the full torques of every sample
        j["limits"]["max_torque"] = trajectory.max_torque ? nlohmann::json(*trajectory.max_torque) : nlohmann::json(nullptr);
        j["max_abs_torque"] = trajectory.peak_torque;
    }
    j["stops"] = trajectory.stops.size();
    nlohmann::json stops = nlohmann::json::array();
    for (const auto& s : trajectory.stops) {
        stops.push_back({{"t_s", s.t},
                         {"x", s.pose.x},
                         {"y", s.pose.y},
                         {"phi_deg", rad_to_deg(s.pose.phi)},
                         {"mode", s.mode.number()},
                         {"reason", vam::to_string(s.reason)}});
    }
    j["stop_events"] = stops;
    j["blends"] = trajectory.blends;
    j["min_inv_kappa"] = trajectory.min_inv_kappa;
    j["max_psi_deg"] = trajectory.max_psi_deg;
    // With a scene (docs/conventions.md section 7) the library fills min_distance; without one it is absent.
    if (trajectory.min_distance) j["min_distance"] = *trajectory.min_distance;
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : trajectory.switches) {
        events.push_back({{"t_start_s", e.t_start},
                          {"t_end_s", e.t_end},
                          {"from_mode", e.from.number()},
                          {"to_mode", e.to.number()},
                          {"clutch_changes", e.from.clutch_changes_to(e.to)},
                          {"release", switch_clutches(e.from, e.to)},
                          {"engage", switch_clutches(e.to, e.from)},
                          {"x", e.pose.x},
                          {"y", e.pose.y},
                          {"phi_deg", rad_to_deg(e.pose.phi)}});
    }
    j["switch_events"] = events;
    if (const auto& w = trajectory.payload_wrench) {
        j["payload"] = {w->x(), w->y(), w->z()};
        j["peak_torque"] = trajectory.peak_torque;
    }
    return j;
}

}  // namespace vam::io
