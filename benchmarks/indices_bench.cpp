// The C++ side of the Python bindings' benchmark (benchmarks/python_indices.py): the
// indices of every pose of a fixed grid in all eight modes, written into arrays as
// Mechanism.indices writes them (reachable, inv_kappa, psi_deg, valid), split over
// `--threads` threads the same way. Prints one JSON object.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "vam/validity/mode_evaluator.hpp"
#include "workload.hpp"

namespace {

// Allocated and touched once, before the timed runs: the timings are the library's
// work alone. (Fresh 4 KiB pages would cost more than the evaluation on a virtual
// machine; numpy asks the kernel for huge pages for the module's result arrays.)
struct Outputs {
    explicit Outputs(std::size_t n) : reachable(n), inv_kappa(n * 8), psi_deg(n * 8), valid(n * 8) {}
    std::vector<std::uint8_t> reachable;
    std::vector<double> inv_kappa, psi_deg;
    std::vector<std::uint8_t> valid;
};

void evaluate(const vam::ModeEvaluator& evaluator, const std::vector<vam::Pose>& poses, Outputs& out,
              std::size_t begin, std::size_t end) {
    vam::PoseEvaluation e;
    for (std::size_t i = begin; i < end; ++i) {
        evaluator.evaluate(poses[i], e);
        out.reachable[i] = e.reachable ? 1 : 0;
        for (std::size_t m = 0; m < 8; ++m) {
            out.inv_kappa[i * 8 + m] = e.modes[m].inv_kappa;
            out.psi_deg[i * 8 + m] = e.modes[m].psi_deg();
            out.valid[i * 8 + m] = e.modes[m].valid ? 1 : 0;
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Indices of a grid of poses in all eight modes (the C++ counterpart of python_indices.py)"};
    int side = 1000, repeat = 5, threads = 1;
    app.add_option("--side", side, "Grid nodes per side at phi = 17.5 deg (side^2 poses)")->capture_default_str();
    app.add_option("--repeat", repeat, "Timed runs")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--threads", threads, "Threads")->capture_default_str()->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);

    const vam::Mechanism mechanism;
    const vam::ModeEvaluator evaluator(mechanism);
    const std::vector<vam::Pose> poses = vam::bench::grid_poses(mechanism, vam::deg_to_rad(17.5), side);
    const std::size_t n = poses.size();
    std::vector<double> seconds;
    Outputs out(n);
    for (int r = 0; r < repeat; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::size_t chunk = (n + static_cast<std::size_t>(threads) - 1) / static_cast<std::size_t>(threads);
        std::vector<std::thread> pool;
        for (int w = 1; w < threads; ++w) {
            const std::size_t begin = std::min(n, static_cast<std::size_t>(w) * chunk), end = std::min(n, begin + chunk);
            pool.emplace_back([&, begin, end] { evaluate(evaluator, poses, out, begin, end); });
        }
        evaluate(evaluator, poses, out, 0, std::min(n, chunk));
        for (auto& t : pool) t.join();
        seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    // What the Python side checks it computed the same: the valid count and sums of the
    // indices in units of 2^-20, integers, so the order of summation does not matter.
    long long valid = 0, sum_inv_kappa = 0, sum_psi = 0;
    for (std::size_t k = 0; k < n * 8; ++k) {
        valid += out.valid[k];
        sum_inv_kappa += static_cast<long long>(std::floor(out.inv_kappa[k] * 1048576.0));
        sum_psi += static_cast<long long>(std::floor(out.psi_deg[k] * 1048576.0));
    }
    std::printf("{\"benchmark\": \"indices_cpp\", \"build_type\": \"%s\", \"poses\": %zu, \"modes\": 8, \"threads\": %d, "
                "\"seconds\": [",
                VAM_BUILD_TYPE, n, threads);
    for (std::size_t r = 0; r < seconds.size(); ++r) std::printf("%s%.6f", r ? ", " : "", seconds[r]);
    std::printf("], \"seconds_min\": %.6f, \"valid\": %lld, \"sum_inv_kappa\": %lld, \"sum_psi_deg\": %lld}\n",
                *std::min_element(seconds.begin(), seconds.end()), valid, sum_inv_kappa, sum_psi);
    return 0;
}
