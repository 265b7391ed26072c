#include "vam/io/trajectory_document.hpp"

#include <algorithm>

namespace vam::io {

nlohmann::json trajectory_samples(const vam::Trajectory& trajectory, std::size_t stride) {
    stride = std::max<std::size_t>(stride, 1);
    nlohmann::json t = nlohmann::json::array(), x = nlohmann::json::array(), y = nlohmann::json::array(),
                   phi = nlohmann::json::array(), mode = nlohmann::json::array(), q = nlohmann::json::array();
    auto add = [&](const TrajectorySample& s) {
        t.push_back(s.t);
        x.push_back(s.pose.x);
        y.push_back(s.pose.y);
        phi.push_back(rad_to_deg(s.pose.phi));
        mode.push_back(s.mode.number());
        q.push_back({rad_to_deg(s.q[0]), rad_to_deg(s.q[1]), rad_to_deg(s.q[2])});
    };
    const std::size_t n = trajectory.samples.size();
    for (std::size_t i = 0; i < n; i += stride) add(trajectory.samples[i]);
    if (n > 0 && (n - 1) % stride != 0) add(trajectory.samples[n - 1]);
    return {{"t", t}, {"x", x}, {"y", y}, {"phi_deg", phi}, {"mode", mode}, {"q_deg", q}};
}

}  // namespace vam::io
