// Forward kinematics (docs/forward-kinematics.md): the time to find every solution of
// one reading, and the time of one tracking step, on fixed workloads, for both drive
// models. Prints one JSON object per measurement, one a line.
//
// Workloads: `--readings` reachable poses from a fixed seed (workload.hpp), each read
// in the actuating mode (k mod 8) + 1 through the inverse kinematics, so that every
// reading has at least one solution; and a closed path of `--steps` rows (a Lissajous
// figure about the base centre, phi swinging by 0.5 rad), each row read in a mode
// valid there (the previous row's mode while it stays valid), as a planned trajectory
// would switch. The work is timed in chunks of 1000 readings or rows, each chunk's
// figure the fastest of `--repeat` runs (the machine is shared: see chunked_min_seconds).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>

#include "vam/kinematics/forward_kinematics.hpp"
#include "vam/validity/mode_evaluator.hpp"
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

// The workload is cut into chunks of `chunk` items and every run times each chunk; a
// chunk's figure is its fastest run, so that time the process spent descheduled (the
// machine is shared) counts once at most. Returns the sum of the chunks' figures.
template <class F>
double chunked_min_seconds(std::size_t items, std::size_t chunk, int repeat, F&& run) {
    std::vector<double> best((items + chunk - 1) / chunk, 1e300);
    for (int r = 0; r < repeat; ++r) {
        for (std::size_t c = 0; c < best.size(); ++c) {
            const auto t0 = Clock::now();
            run(r, c * chunk, std::min(items, (c + 1) * chunk));
            best[c] = std::min(best[c], std::chrono::duration<double>(Clock::now() - t0).count());
        }
    }
    double total = 0.0;
    for (double b : best) total += b;
    return total;
}

void bench(const char* drive, const vam::Mechanism& m, std::size_t readings_count, int steps, int repeat) {
    const std::vector<vam::Reading> readings =
        readings_of_poses(m, vam::bench::seeded_reachable_poses(m, readings_count, 29));
    std::size_t solutions = 0, near = 0;
    const double all = chunked_min_seconds(readings.size(), 1000, repeat, [&](int run, std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) {
            const vam::ForwardResult result = vam::forward_kinematics(m, readings[k]);
            if (run == 0) {
                solutions += result.solutions.size();
                near += result.near_singularity;
            }
        }
    });
    std::printf("{\"benchmark\": \"forward_all_solutions\", \"build_type\": \"%s\", \"drive\": \"%s\", "
                "\"readings\": %zu, \"solutions\": %zu, \"near_singularity\": %zu, \"seconds\": %.6f, "
                "\"us_per_reading\": %.4f}\n",
                VAM_BUILD_TYPE, drive, readings.size(), solutions, near, all, all / readings.size() * 1e6);

    // Each run tracks the whole path from its start; chunk c is the same rows every run.
    const Path path = tracking_path(m, steps);
    const std::size_t rows = path.readings.size() - 1;
    std::optional<vam::ForwardTracker> tracker;
    std::size_t tracked = 0, fast = 0;
    double worst = 0.0;
    bool refused = false;
    const double track = chunked_min_seconds(rows, 1000, repeat, [&](int, std::size_t b, std::size_t e) {
        if (b == 0) {
            tracker.emplace(m, path.poses[0], path.readings[0]);
            tracked = 1;
            refused = false;
        }
        for (std::size_t k = b + 1; k < e + 1 && !refused; ++k) {
            if (tracker->update(path.readings[k]) != vam::TrackStatus::Ok) {
                refused = true;
                break;
            }
            worst = std::max(worst, vam::pose_distance(tracker->current().pose, path.poses[k], m.characteristic_length()));
            ++tracked;
        }
        fast = tracker->fast_steps();
    });
    std::printf("{\"benchmark\": \"forward_tracking_step\", \"build_type\": \"%s\", \"drive\": \"%s\", "
                "\"steps\": %zu, \"tracked\": %zu, \"mode_switches\": %d, \"newton_steps\": %zu, "
                "\"max_pose_error\": %.3g, \"seconds\": %.6f, \"us_per_step\": %.4f}\n",
                VAM_BUILD_TYPE, drive, rows, tracked, path.switches, fast, worst, track, track / rows * 1e6);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Forward kinematics: all solutions of a reading, and one tracking step"};
    std::size_t readings = 100000;
    int steps = 100000, repeat = 5;
    app.add_option("--readings", readings, "Readings solved (seeded reachable poses)")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--steps", steps, "Rows of the tracked path")->capture_default_str()->check(CLI::Range(2, 100000000));
    app.add_option("--repeat", repeat, "Timed runs (each chunk of 1000 keeps its fastest)")->capture_default_str()->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);

    vam::Geometry g;
    bench("relative", vam::Mechanism(g), readings, steps, repeat);
    g.drive = vam::DriveModel::Parallelogram;
    bench("parallelogram", vam::Mechanism(g), readings, steps, repeat);
    return 0;
}
