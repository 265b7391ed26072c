#include "plan_along.hpp"

#include <vector>

#include "cli.hpp"
#include "csv.hpp"
#include "vam/kinematics/error.hpp"

namespace vam::cli {

planner::PlanResult plan_along(const std::string& csv_path, const planner::PlanRequest& request) {
    const CsvTable table = parse_csv(read_file(csv_path), {"x", "y", "phi_deg"}, csv_path);
    std::vector<Pose> poses;
    for (const CsvRow& row : table.rows) {
        poses.push_back(Pose{parse_number(row, 0), parse_number(row, 1), deg_to_rad(parse_number(row, 2))});
    }
    if (poses.size() < 2) throw_invalid(csv_path, "needs at least two poses, got " + std::to_string(poses.size()));
    try {
        return planner::plan_along(request, poses);
    } catch (const Error& e) {
        // "pose 3" means the third data row; say which file and line that is.
        if (e.kind() != Error::Kind::InvalidInput || e.field().rfind("pose ", 0) != 0) throw;
        const std::size_t index = std::stoul(e.field().substr(5)) - 1;
        throw_invalid(csv_path + " line " + std::to_string(table.rows.at(index).line), e.reason());
    }
}

}  // namespace vam::cli
