// Inverse dynamics per state, all eight modes in one call, on the table-top example
// (examples/geometries/tabletop.json): a fixed workload of 4096 seeded reachable poses
// (workload.hpp) with seeded twists and accelerations. Run with
// --benchmark_format=json for machine-readable output; items/s counts states.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "vam/dynamics/dynamics.hpp"
#include "item_loop.hpp"
#include "workload.hpp"

namespace {

using namespace vam;
using bench::each_item;

constexpr std::uint64_t kSeed = 20240917;

struct State {
    Pose pose;
    Eigen::Vector3d twist, accel;
};

struct Workload {
    Mechanism mechanism{Geometry::load(VAM_SOURCE_DIR "/examples/geometries/tabletop.json")};
    DynamicsModel model{mechanism};
    std::vector<State> states;

    Workload() {
        std::mt19937_64 rng(kSeed);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (const Pose& p : bench::seeded_reachable_poses(mechanism, 4096, kSeed)) {
            const double a = u(rng), b = u(rng), c = u(rng), d = u(rng), e = u(rng), f = u(rng);
            states.push_back({p, Eigen::Vector3d(0.5 * a, 0.5 * b, 3.0 * c), Eigen::Vector3d(2.0 * d, 2.0 * e, 20.0 * f)});
        }
    }
};

const Workload& workload() {
    static const Workload w;
    return w;
}

void inverse_dynamics_all_modes(benchmark::State& st) {
    const Workload& w = workload();
    DynamicsData data;
    const Eigen::Vector3d wrench(1.0, -2.0, 0.1);
    each_item(st, w.states, [&](const State& s, std::size_t) {
        benchmark::DoNotOptimize(inverse_dynamics(w.model, data, s.pose, s.twist, s.accel, wrench).data());
    });
}
BENCHMARK(inverse_dynamics_all_modes);

void mass_matrix_one_mode(benchmark::State& st) {
    const Workload& w = workload();
    DynamicsData data;
    each_item(st, w.states, [&](const State& s, std::size_t i) {
        benchmark::DoNotOptimize(mass_matrix(w.model, data, s.pose, ActuatingMode::from_number(1 + int((i + 1) % 8))));
    });
}
BENCHMARK(mass_matrix_one_mode);

}  // namespace

BENCHMARK_MAIN();
