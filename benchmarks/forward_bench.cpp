// Forward kinematics (docs/forward-kinematics.md): the time to find every solution of
// one reading, and the time of one tracking step, on fixed workloads, for both drive
// models. Prints one JSON object per measurement, one a line.
//
// Workloads: `--readings` reachable poses from a fixed seed (workload.hpp), each read
// in the actuating mode (k mod 8) + 1 through the inverse kinematics, so that every
// reading has at least one solution; and a closed path of `--steps` rows (a Lissajous
// figure about the base centre, phi swinging by 0.5 rad), each row read in a mode
// valid there (the previous row's mode while it stays valid), as a planned trajectory
// would switch. Each run is timed `--repeat` times; the minimum is the figure.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <CLI/CLI.hpp>

#include "vam/kinematics/forward_kinematics.hpp"
#include "vam/kinematics/indices.hpp"
#include "workload.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::vector<vam::Reading> readings_of_poses(const vam::Mechanism& m, const std::vector<vam::Pose>& poses) {
    std::vector<vam::Reading> out;
    vam::Posture q;
    for (std::size_t k = 0; k < poses.size(); ++k) {
        vam::inverse_kinematics(m, poses[k], q);
        const vam::ActuatingMode mode = vam::ActuatingMode::from_number(static_cast<int>(k % 8) + 1);
        out.push_back({mode, vam::actuated_joints(m, q, mode)});
    }
    return out;
}

struct Path {
    std::vector<vam::Pose> poses;
    std::vector<vam::Reading> readings;
    int switches = 0;
};

Path tracking_path(const vam::Mechanism& m, int steps) {
    const vam::ModeEvaluator evaluator(m);
    const double pi = vam::kPi;
    Path path;
    vam::ActuatingMode mode;
    vam::Posture q;
    for (int k = 0; k < steps; ++k) {
        const double s = static_cast<double>(k) / steps;
        const vam::Pose p{5.0 + 1.8 * std::cos(6.0 * pi * s), 2.9 + 1.5 * std::sin(4.0 * pi * s),
                          0.5 * std::sin(2.0 * pi * s)};
        if (!evaluator.is_valid(p, mode)) {
            for (const vam::ActuatingMode candidate : vam::all_actuating_modes()) {
                if (evaluator.is_valid(p, candidate)) {
                    path.switches += candidate != mode;
                    mode = candidate;
                    break;
                }
            }
        }
        vam::inverse_kinematics(m, p, q);
        path.poses.push_back(p);
        path.readings.push_back({mode, vam::actuated_joints(m, q, mode)});
    }
    return path;
}

template <class F>
double min_seconds(int repeat, F&& run) {
    double best = 1e300;
    for (int r = 0; r < repeat; ++r) {
        const auto t0 = Clock::now();
        run();
        best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
    }
    return best;
}

void bench(const char* drive, const vam::Mechanism& m, std::size_t readings_count, int steps, int repeat) {
    const std::vector<vam::Reading> readings =
        readings_of_poses(m, vam::bench::seeded_reachable_poses(m, readings_count, 29));
    std::size_t solutions = 0, near = 0;
    const double all = min_seconds(repeat, [&] {
        solutions = near = 0;
        for (const vam::Reading& r : readings) {
            const vam::ForwardResult result = vam::forward_kinematics(m, r);
            solutions += result.solutions.size();
            near += result.near_singularity;
        }
    });
    std::printf("{\"benchmark\": \"forward_all_solutions\", \"build_type\": \"%s\", \"drive\": \"%s\", "
                "\"readings\": %zu, \"solutions\": %zu, \"near_singularity\": %zu, \"seconds\": %.6f, "
                "\"us_per_reading\": %.4f}\n",
                VAM_BUILD_TYPE, drive, readings.size(), solutions, near, all, all / readings.size() * 1e6);

    const Path path = tracking_path(m, steps);
    std::size_t fast = 0, tracked = 0;
    double worst = 0.0;
    const double track = min_seconds(repeat, [&] {
        vam::ForwardTracker tracker(m, path.poses[0], path.readings[0]);
        tracked = 1;
        for (std::size_t k = 1; k < path.readings.size(); ++k) {
            if (tracker.update(path.readings[k]) != vam::TrackStatus::Ok) break;
            worst = std::max(worst, vam::pose_distance(tracker.current().pose, path.poses[k], m.characteristic_length()));
            ++tracked;
        }
        fast = tracker.fast_steps();
    });
    std::printf("{\"benchmark\": \"forward_tracking_step\", \"build_type\": \"%s\", \"drive\": \"%s\", "
                "\"steps\": %zu, \"tracked\": %zu, \"mode_switches\": %d, \"newton_steps\": %zu, "
                "\"max_pose_error\": %.3g, \"seconds\": %.6f, \"us_per_step\": %.4f}\n",
                VAM_BUILD_TYPE, drive, path.readings.size() - 1, tracked, path.switches, fast, worst, track,
                track / (path.readings.size() - 1) * 1e6);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Forward kinematics: all solutions of a reading, and one tracking step"};
    std::size_t readings = 100000;
    int steps = 100000, repeat = 5;
    app.add_option("--readings", readings, "Readings solved (seeded reachable poses)")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--steps", steps, "Rows of the tracked path")->capture_default_str()->check(CLI::Range(2, 100000000));
    app.add_option("--repeat", repeat, "Timed runs (the minimum is printed)")->capture_default_str()->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);

    vam::Geometry g;
    bench("relative", vam::Mechanism(g), readings, steps, repeat);
    g.drive = vam::DriveModel::Parallelogram;
    bench("parallelogram", vam::Mechanism(g), readings, steps, repeat);
    return 0;
}
