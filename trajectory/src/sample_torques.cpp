#include "sample_torques.hpp"

#include <cstdio>
#include <string>

#include "vam/base/error.hpp"
#include "vam/kinematics/pose_text.hpp"

namespace vam::detail {

namespace {

[[noreturn]] void throw_sample_without_torques(const Pose& pose, ActuatingMode mode, DynamicsStatus status) {
    const std::string where = pose_text(pose) + " in mode " + std::to_string(mode.number());
    const char* why = status == DynamicsStatus::ParallelSingularity ? "a parallel singularity"
                      : status == DynamicsStatus::SerialSingularity ? "a serial singularity"
                                                                    : "an unreachable pose";
    throw Error(Error::Kind::InvalidInput, "path",
                std::string("passes through ") + why + " at " + where + ": its torques do not exist");
}

}  // namespace

std::array<double, 3> sample_torques(const DynamicsModel& model, const Pose& pose, ActuatingMode mode,
                                     const Eigen::Vector3d& velocity, const Eigen::Vector3d& acceleration,
                                     const Eigen::Vector3d& wrench) {
    DynamicsData data;
    return sample_torques(model, data, pose, mode, velocity, acceleration, wrench);
}

// Only the mode's torques are solved for: the same numbers as inverse_dynamics gives it.
std::array<double, 3> sample_torques(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                     ActuatingMode mode, const Eigen::Vector3d& velocity,
                                     const Eigen::Vector3d& acceleration, const Eigen::Vector3d& wrench) {
    const Eigen::Vector3d si(model.length_unit(), model.length_unit(), 1.0);  // geometry units -> metres
    const DynamicsStatus state = compute_dynamics_state(model, data, pose, velocity.cwiseProduct(si));
    if (state != DynamicsStatus::Ok) throw_sample_without_torques(pose, mode, state);
    const ModeTorques t = mode_inverse_dynamics(model, data, mode, acceleration.cwiseProduct(si), wrench);
    if (!t.valid()) throw_sample_without_torques(pose, mode, t.status);
    return {t.torque[0], t.torque[1], t.torque[2]};
}

}  // namespace vam::detail
