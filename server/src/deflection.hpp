#pragma once
// The deflection part of POST /api/indices (docs/serve.md): P's small displacement
// d = C w under the body's process wrench, in every mode or one (docs/elastostatics.md).

#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam::server {

/// One entry per pose: for `mode` 0 eight entries (modes 1..8), else one; each
/// [dx, dy, dphi_deg] in the geometry's units and degrees, as `vam indices
/// --process-wrench` writes them, or null where C is unbounded (an unreachable pose, a
/// parallel singularity). Throws vam::Error naming "process_wrench" when the geometry
/// has no elastostatics object.
nlohmann::json deflection_document(const Mechanism& mechanism, const std::vector<Pose>& poses, int mode,
                                   const Eigen::Vector3d& wrench);

}  // namespace vam::server
