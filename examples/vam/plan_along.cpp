#include "plan_along.hpp"

#include <vector>

#include "cli.hpp"
#include "option_limits.hpp"
#include "vam/io/csv.hpp"
#include "vam/kinematics/error.hpp"

namespace vam::cli {

vam::PlanResult plan_along(const std::string& csv_path, const planner::PlanRequest& request) {
    // Bounded (option_limits.hpp): the schedule's memory grows with the poses.
    std::vector<Pose> poses;
    std::vector<int> lines;
    io::for_each_csv_row(read_input_file(csv_path, kMaxAlongPoses * io::kMaxCsvLineBytes), {"x", "y", "phi_deg"},
                         csv_path, [&](const io::CsvRow& row) {
                             if (poses.size() == kMaxAlongPoses) {
                                 throw_invalid("--along", csv_path + " holds more than " + std::to_string(kMaxAlongPoses) +
                                                              " poses, the bound of a given pose path (memory)");
                             }
                             poses.push_back(Pose{io::parse_number(row, 0), io::parse_number(row, 1),
                                                  deg_to_rad(io::parse_number(row, 2))});
                             lines.push_back(row.line);
                         });
    if (poses.size() < 2) throw_invalid(csv_path, "needs at least two poses, got " + std::to_string(poses.size()));
    try {
        return planner::plan_along(request, poses);
    } catch (const Error& e) {
        // "pose 3" means the third data row; say which file and line that is.
        if (e.kind() != Error::Kind::InvalidInput || e.field().rfind("pose ", 0) != 0) throw;
        const std::size_t index = std::stoul(e.field().substr(5)) - 1;
        throw_invalid(csv_path + " line " + std::to_string(lines.at(index)), e.reason());
    }
}

}  // namespace vam::cli
