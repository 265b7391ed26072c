#pragma once
// POST /api/forward (docs/serve.md, docs/forward-kinematics.md): readings of the
// actuated joints to the poses that give them, on the served mechanism.

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vam/kinematics/forward_kinematics.hpp"
#include "vam/server/server.hpp"

namespace vam::server {

struct ForwardRequest {
    std::vector<Reading> readings;
    bool many = false;  ///< given as "readings" (the answer has "row" and "offsets")
    ForwardOptions options;
};

/// {"mode": m, "q": [q1, q2, q3]} or {"readings": [{"mode": m, "q": [...]}, ...]} (q in
/// degrees), with "working_mode" as the option table has it; at most
/// settings.max_poses readings. Throws vam::Error naming the key ("readings[3].q[1]").
ForwardRequest parse_forward_request(const std::string& body, const ServerSettings& settings);

/// The answer: the keys of Python's forward_kinematics, one array entry per solution
/// (x, y, phi_deg, working_mode, inv_kappa, psi_deg, parallel_singularity), and
/// near_singularity (one bool for one reading; per solution, with row and offsets, for
/// readings).
nlohmann::json forward_document(const Mechanism& mechanism, const ForwardRequest& request);

}  // namespace vam::server
