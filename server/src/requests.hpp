#pragma once
// The API's requests, read strictly (docs/conventions.md section 12): the project's bounded
// JSON reader, unknown keys and wrong types are errors naming the key, every value
// checked by the validator the CLI uses.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vam/kinematics/pose.hpp"
#include "vam/server/server.hpp"

namespace vam::server {

struct IndicesRequest {
    std::vector<Pose> poses;  ///< phi in radians
    int mode = 0;             ///< 1-8, or 0 for all eight
    std::shared_ptr<const Scene> scene;  ///< the body's scene; null: the served one
    /// The process wrench [Fx, Fy, Mz] at P (N, N m) whose deflections the answer adds; none: no deflections.
    std::optional<Eigen::Vector3d> process_wrench;
};
/// {"poses": [[x, y, phi_deg], ...], "mode": 0..8, "scene": {...}, "process_wrench":
/// [Fx, Fy, Mz]}; throws vam::Error naming the key.
IndicesRequest parse_indices_request(const std::string& body, const ServerSettings& settings);

struct MapRequest {
    double phi = 0.0;  ///< radians
    int grid = 101;
    std::shared_ptr<const Scene> scene;  ///< the body's scene; null: the served one
};
/// ?phi_deg=F&grid=N, both optional; a grid over settings.max_grid names the cap.
MapRequest parse_map_request(const std::multimap<std::string, std::string>& query, const ServerSettings& settings);
/// The body of POST /api/map: {"phi_deg": F, "grid": N, "scene": {...}}, all optional.
MapRequest parse_map_body(const std::string& body, const ServerSettings& settings);

}  // namespace vam::server
