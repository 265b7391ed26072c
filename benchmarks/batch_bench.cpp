// The batch evaluator (vam/validity/batch.hpp) beside the scalar ModeEvaluator, per
// pose, with the flops each pose costs and the machine's measured multiply-add
// throughput, so that the distance from the machine's limit is a measured ratio; and
// one VAM RDW evaluation of the design search (grid 201^2, phi every 1 deg over
// [5, 25] deg, criterion both). Google Benchmark; --benchmark_format=json for the
// machine-readable output that BENCHMARKS.md quotes.
//
// Names: batch/<output>/<workload>/<threads>, scalar/valid/<workload>,
// rdw/<geometry>/grid201, peak/mul_add/<isa>.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "vam/design/rdw.hpp"
#include "vam/validity/batch.hpp"
#include "workload.hpp"

namespace {

using namespace vam;

constexpr std::uint64_t kSeed = 20240917;

// Arithmetic operations (+, -, *, /, sqrt; comparisons and selections not counted)
// per pose of batch_kernel.cpp, counted from its source: inverse kinematics 31 per
// leg, leg terms 37 per leg, 12 pair rows of 27, 3 for the kappa scale, and per mode
// 27 shared + 5 (validity) or + 8 (criteria: the divisions and square roots of the
// values).
constexpr double kFlopsValid = 3 * 68 + 12 * 27 + 3 + 8 * (27 + 5);
constexpr double kFlopsCriteria = 3 * 68 + 12 * 27 + 3 + 8 * (27 + 8);

struct Workload {
    Mechanism mechanism;
    PoseBatch grid, reachable;
    Workload() {
        for (const Pose& p : bench::grid_poses(mechanism, deg_to_rad(17.5), 200)) grid.push_back(p);
        for (const Pose& p : bench::seeded_reachable_poses(mechanism, 1 << 16, kSeed)) reachable.push_back(p);
    }
};

const Workload& workload() {
    static const Workload w;
    return w;
}

void items(benchmark::State& state, std::size_t poses, double flops) {
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(poses));
    state.counters["flops_per_pose"] = flops;
    state.counters["flop_rate"] = benchmark::Counter(flops * static_cast<double>(poses), benchmark::Counter::kIsIterationInvariantRate);
}

void batch(benchmark::State& state, const PoseBatch* poses, unsigned wanted, int threads) {
    const BatchEvaluator ev(workload().mechanism);
    BatchEvaluation out;
    for (auto _ : state) {
        ev.evaluate(*poses, out, wanted, threads);
        benchmark::DoNotOptimize(out.feasible.data());
    }
    items(state, poses->size(), wanted == kBatchValid ? kFlopsValid : kFlopsCriteria);
    state.SetLabel(BatchEvaluator::simd_target());
}

void scalar(benchmark::State& state, const PoseBatch* poses) {
    const ModeEvaluator ev(workload().mechanism);
    for (auto _ : state) {
        for (std::size_t i = 0; i < poses->size(); ++i) benchmark::DoNotOptimize(ev.valid_modes(poses->at(i)));
    }
    items(state, poses->size(), kFlopsValid);
}

void rdw(benchmark::State& state, bool elbow_limit) {
    const design::DesignProblem problem;
    Geometry g = problem.geometry_at(design::DesignProblem::paper_point());
    if (!elbow_limit) g.joint_limits = JointLimits{};
    const Mechanism m(g);
    design::RdwSettings s;  // grid 201, [5, 25] every 1 deg, both, 2 threads
    double radius = 0.0;
    for (auto _ : state) radius = design::regular_dextrous_workspace(m, s).vam.radius;
    state.counters["radius"] = radius;
    state.counters["threads"] = s.threads;
}

// 16 independent multiply-add chains (a = a * b + c, no fused multiply-add), 8 doubles
// per vector with AVX-512: what the floating-point units sustain on this core.
using V8 = double __attribute__((vector_size(64)));
__attribute__((target("avx512f"), optimize("fp-contract=off"), noinline)) double mul_add_avx512(std::int64_t rounds, double scale, double shift) {
    V8 a[16], b = V8{} + scale, c = V8{} + shift;
    for (int k = 0; k < 16; ++k) a[k] = V8{} + (1.0 + k);
    for (std::int64_t r = 0; r < rounds; ++r) {
        for (int k = 0; k < 16; ++k) a[k] = a[k] * b + c;
    }
    double s = 0.0;
    for (int k = 0; k < 16; ++k) s += a[k][0];
    return s;
}

void peak(benchmark::State& state) {
    if (!__builtin_cpu_supports("avx512f")) {
        state.SkipWithError("no AVX-512");
        return;
    }
    constexpr std::int64_t kRounds = 1 << 16;
    volatile double scale = 0.999999, shift = 1e-7;  // unknown to the compiler: nothing folds
    for (auto _ : state) benchmark::DoNotOptimize(mul_add_avx512(kRounds, scale, shift));
    state.counters["flop_rate"] =
        benchmark::Counter(2.0 * 8 * 16 * static_cast<double>(kRounds), benchmark::Counter::kIsIterationInvariantRate);
}

void register_all() {
    const Workload& w = workload();
    for (int threads : {1, 2}) {
        const std::string t = "/" + std::to_string(threads);
        benchmark::RegisterBenchmark(("batch/valid/grid" + t).c_str(), batch, &w.grid, kBatchValid, threads)->UseRealTime();
        benchmark::RegisterBenchmark(("batch/valid/reachable" + t).c_str(), batch, &w.reachable, kBatchValid, threads)->UseRealTime();
        benchmark::RegisterBenchmark(("batch/criteria/reachable" + t).c_str(), batch, &w.reachable, kBatchCriteria, threads)
            ->UseRealTime();
    }
    benchmark::RegisterBenchmark("scalar/valid/grid", scalar, &w.grid);
    benchmark::RegisterBenchmark("scalar/valid/reachable", scalar, &w.reachable);
    benchmark::RegisterBenchmark("rdw/paper_elbow160/grid201", rdw, true)->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("rdw/paper_unlimited/grid201", rdw, false)->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("peak/mul_add/avx512", peak);
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::AddCustomContext("vam_build_type", VAM_BUILD_TYPE);
    benchmark::AddCustomContext("vam_simd_target", BatchEvaluator::simd_target());
    register_all();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
