// The elastostatic model's cost (docs/elastostatics.md) on the stiff table-top example
// (examples/geometries/tabletop_stiff.json): the compliance of all eight modes of one
// pose in one call, one mode, the deflections of all eight under a wrench, and 10^6
// poses in one pass, on one thread and on two. The poses are a fixed seeded workload
// (workload.hpp). Run with --benchmark_format=json for machine-readable output;
// items/s counts poses.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "vam/elastostatics/compliance.hpp"
#include "vam/base/parallel.hpp"
#include "item_loop.hpp"
#include "workload.hpp"

namespace {

using namespace vam;
using bench::each_item;

constexpr std::uint64_t kSeed = 20241223;
constexpr std::size_t kMillion = 1000000;

struct Workload {
    Mechanism mechanism{Geometry::load(VAM_SOURCE_DIR "/examples/geometries/tabletop_stiff.json")};
    ElastostaticModel model{mechanism};
    std::vector<Pose> poses = bench::seeded_reachable_poses(mechanism, 4096, kSeed);
};

const Workload& workload() {
    static const Workload w;
    return w;
}

const std::vector<Pose>& million_poses() {
    static const std::vector<Pose> poses = bench::seeded_reachable_poses(workload().mechanism, kMillion, kSeed + 1);
    return poses;
}

void compliance_all_modes(benchmark::State& st) {
    const Workload& w = workload();
    ElastostaticData data;
    each_item(st, w.poses, [&](const Pose& p, std::size_t) { benchmark::DoNotOptimize(compliances(w.model, data, p).data()); });
}
BENCHMARK(compliance_all_modes);

void compliance_one_mode(benchmark::State& st) {
    const Workload& w = workload();
    ElastostaticData data;
    each_item(st, w.poses, [&](const Pose& p, std::size_t i) {
        benchmark::DoNotOptimize(compliance(w.model, data, p, ActuatingMode::from_number(1 + int(i % 8))).matrix);
    });
}
BENCHMARK(compliance_one_mode);

void deflection_all_modes(benchmark::State& st) {
    const Workload& w = workload();
    ElastostaticData data;
    const Eigen::Vector3d wrench(20.0, -5.0, 0.3);
    each_item(st, w.poses, [&](const Pose& p, std::size_t) {
        benchmark::DoNotOptimize(deflections(w.model, data, p, wrench).data());
    });
}
BENCHMARK(deflection_all_modes);

// 10^6 poses, all eight modes each, per iteration; the threads each keep their own data.
void million_poses_all_modes(benchmark::State& st) {
    const Workload& w = workload();
    const std::vector<Pose>& poses = million_poses();
    const int threads = static_cast<int>(st.range(0));
    std::vector<double> sink(static_cast<std::size_t>(threads), 0.0);
    for (auto _ : st) {
        parallel_for_ranges(poses.size(), threads, 1, [&](std::size_t begin, std::size_t end, int worker) {
            ElastostaticData data;
            double s = 0.0;
            for (std::size_t k = begin; k < end; ++k) s += compliances(w.model, data, poses[k])[7].matrix(0, 0);
            sink[static_cast<std::size_t>(worker)] += s;
        });
        benchmark::DoNotOptimize(sink.data());
    }
    st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * poses.size()));
}
BENCHMARK(million_poses_all_modes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
