// A timed trajectory with a mode switch, written as the trajectory CSV and read back as
// motor readings (mode, q1..q3 in degrees), tracked by the forward kinematics
// (docs/forward-kinematics.md): every row must come back as the CSV's own pose, through
// the switch, under both drive models.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "vam/io/trajectory_document.hpp"
#include "vam/kinematics/forward_kinematics.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_forward_tracking {

using namespace vam;

namespace {

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
}

struct CsvRows {
    std::vector<Pose> poses;
    std::vector<Reading> readings;
};

// The columns a robot's log would give: the pose, and the mode with its q columns.
CsvRows read_rows(const std::string& csv) {
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split(line);
    auto column = [&](const std::string& name) {
        for (std::size_t k = 0; k < header.size(); ++k)
            if (header[k] == name) return k;
        FAIL("no column " << name);
        return std::size_t{0};
    };
    const std::size_t x = column("x"), y = column("y"), phi = column("phi_deg"), mode = column("mode"),
                      q1 = column("q1");
    CsvRows rows;
    while (std::getline(in, line)) {
        const std::vector<std::string> cells = split(line);
        rows.poses.push_back({std::strtod(cells[x].c_str(), nullptr), std::strtod(cells[y].c_str(), nullptr),
                              deg_to_rad(std::strtod(cells[phi].c_str(), nullptr))});
        std::array<double, 3> q{};
        for (int i = 0; i < 3; ++i) q[i] = deg_to_rad(std::strtod(cells[q1 + i].c_str(), nullptr));
        rows.readings.push_back(Reading::from(std::atoi(cells[mode].c_str()), q));
    }
    return rows;
}

}  // namespace

TEST_CASE("a timed trajectory with a switch comes back as its own poses through its motor readings") {
    for (const DriveModel drive : {DriveModel::Relative, DriveModel::Parallelogram}) {
        Geometry g;
        g.drive = drive;
        const Mechanism m(g);
        const ModeEvaluator ev(m);
        const Pose a{4.6, 2.6, deg_to_rad(12.0)}, b{5.2, 3.0, deg_to_rad(18.0)}, c{5.5, 2.7, deg_to_rad(22.0)};
        const ActuatingMode first = ActuatingMode::from_number(1), second = ActuatingMode::from_number(8);
        REQUIRE(ev.is_valid(a, first));
        REQUIRE(ev.is_valid(b, first));
        REQUIRE(ev.is_valid(b, second));
        REQUIRE(ev.is_valid(c, second));
        PlanningSettings settings;
        settings.mechanism = m;
        const Trajectory tr =
            time_parameterize(settings, ModePath{{{a, first}, {b, first}, {b, second}, {c, second}}}, TrajectoryOptions{});
        REQUIRE(tr.switches.size() == 1);
        const CsvRows rows = read_rows(io::trajectory_csv(m, tr));
        REQUIRE(rows.poses.size() == tr.samples.size());
        REQUIRE(rows.poses.size() > 100);

        const TrackingResult r = track_forward(m, rows.poses.front(), rows.readings);
        INFO(to_string(drive) << " drive: " << r.message);
        REQUIRE(r.status == TrackStatus::Ok);
        REQUIRE(r.poses.size() == rows.poses.size());
        bool both_modes = false;
        for (std::size_t k = 0; k < r.poses.size(); ++k) {
            CHECK(pose_distance(r.poses[k].pose, rows.poses[k], m.characteristic_length()) <= 1e-9);
            CHECK(r.poses[k].working_mode == g.working_mode);
            both_modes = both_modes || rows.readings[k].mode != rows.readings[0].mode;
        }
        CHECK(both_modes);
    }
}

}  // namespace test_forward_tracking
