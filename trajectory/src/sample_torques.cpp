#include "sample_torques.hpp"

#include <cstdio>
#include <string>

#include "vam/base/error.hpp"
#include "vam/kinematics/pose_text.hpp"

namespace vam::detail {

std::array<double, 3> sample_torques(const DynamicsModel& model, const Pose& pose, ActuatingMode mode,
                                     const Eigen::Vector3d& velocity, const Eigen::Vector3d& acceleration,
                                     const Eigen::Vector3d& wrench) {
    const Eigen::Vector3d si(model.length_unit(), model.length_unit(), 1.0);  // geometry units -> metres
    DynamicsData data;
    const ModeTorques& t = inverse_dynamics(model, data, pose, velocity.cwiseProduct(si),
                                            acceleration.cwiseProduct(si), wrench)[mode.number() - 1];
    if (!t.valid()) {
        const std::string where = pose_text(pose) + " in mode " + std::to_string(mode.number());
        const char* why = t.status == DynamicsStatus::ParallelSingularity ? "a parallel singularity"
                          : t.status == DynamicsStatus::SerialSingularity ? "a serial singularity"
                                                                          : "an unreachable pose";
        throw Error(Error::Kind::InvalidInput, "path",
                    std::string("passes through ") + why + " at " + where + ": its torques do not exist");
    }
    return {t.torque[0], t.torque[1], t.torque[2]};
}

}  // namespace vam::detail
