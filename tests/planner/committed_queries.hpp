#pragma once
// The committed benchmark query set (benchmarks/queries/queries.csv), read for tests.

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "vam/kinematics/pose.hpp"

namespace vam::test {

struct CommittedQuery {
    std::string id, cls;
    Pose start, goal;  ///< phi in radians
};

inline std::vector<CommittedQuery> committed_queries() {
    const std::string path = std::string(VAM_SOURCE_DIR) + "/benchmarks/queries/queries.csv";
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    std::string line;
    std::getline(in, line);  // header: id,class,start_x,start_y,start_phi_deg,goal_x,goal_y,goal_phi_deg,...
    std::vector<CommittedQuery> out;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::stringstream row(line);
        std::vector<std::string> f;
        for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
        if (f.size() < 8) throw std::runtime_error(path + ": short row " + line);
        CommittedQuery q;
        q.id = f[0];
        q.cls = f[1];
        q.start = {std::stod(f[2]), std::stod(f[3]), deg_to_rad(std::stod(f[4]))};
        q.goal = {std::stod(f[5]), std::stod(f[6]), deg_to_rad(std::stod(f[7]))};
        out.push_back(q);
    }
    return out;
}

}  // namespace vam::test
