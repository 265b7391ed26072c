#pragma once
// Whether two mode paths are the same, bit for bit: every waypoint's pose and mode.

#include <cstddef>

#include "vam/path/path.hpp"

namespace vam::test {

inline bool same_path(const ModePath& a, const ModePath& b) {
    if (a.waypoints.size() != b.waypoints.size()) return false;
    for (std::size_t k = 0; k < a.waypoints.size(); ++k) {
        const Waypoint& u = a.waypoints[k];
        const Waypoint& v = b.waypoints[k];
        if (!(u.mode == v.mode && u.pose.x == v.pose.x && u.pose.y == v.pose.y && u.pose.phi == v.pose.phi))
            return false;
    }
    return true;
}

}  // namespace vam::test
