// Microbenchmarks of the kinematics hot paths, each beside the straightforward Eigen
// implementation of the same maths (reference.hpp) in the same run, so that the
// speed-up is a ratio measured on one machine at one time. Names are
// <operation>/<workload>/<vam|reference>; benchmarks/summarize_microbench.py turns the
// JSON output (--benchmark_format=json) into the table of BENCHMARKS.md.
//
// Workloads (workload.hpp), fixed by seed: `grid`, 200 x 200 nodes over the reachable
// box at phi = 17.5 deg (Table 2's orientation; about a third unreachable);
// `reachable`, 4096 seeded reachable poses at any phi; `motions`, 256 seeded same-mode
// motions of length 0.5, valid throughout, sampled at the planner's step 0.01.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "reference.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "workload.hpp"

#ifdef VAM_HAVE_PLANNER
#include "vam/path/settings.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"
#endif

namespace {

using namespace vam;

constexpr std::uint64_t kSeed = 20240917;
constexpr double kMotionLength = 0.5;
constexpr double kMotionStep = 0.01;  // PlanningSettings::check_step's default

struct Workload {
    Mechanism mechanism;
    IndexOptions index;
    Thresholds thresholds;        // the exact ones (docs/conventions.md section 3)
    Thresholds motion_thresholds; // tightened by the planner's default margins
    double length;
    std::vector<Pose> grid, reachable;
    std::vector<bench::Motion> motions;

    Workload()
        : motion_thresholds(Thresholds{}.tightened(0.005, 0.5)),
          length(index.length(mechanism)),
          grid(bench::grid_poses(mechanism, deg_to_rad(17.5), 200)),
          reachable(bench::seeded_reachable_poses(mechanism, 4096, kSeed)),
          motions(bench::seeded_valid_motions(ModeEvaluator(mechanism, index, motion_thresholds), 256, kMotionLength,
                                              kMotionStep, kSeed)) {}
};

const Workload& workload() {
    static const Workload w;
    return w;
}

ActuatingMode mode_of(std::size_t i) { return ActuatingMode::from_number(1 + static_cast<int>(i % 8)); }

void set_items(benchmark::State& state, std::size_t per_iteration) {
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(per_iteration));
}

// Share of the (pose, mode) validity decisions on which the two implementations agree.
double agreement(const std::vector<Pose>& poses) {
    const Workload& w = workload();
    const ModeEvaluator ev(w.mechanism, w.index, w.thresholds);
    std::size_t same = 0;
    for (const Pose& p : poses) {
        const unsigned diff = ev.valid_modes(p).bits() ^
                              bench::reference::valid_modes(w.mechanism.geometry(), p, w.index, w.length, w.thresholds);
        same += 8 - static_cast<std::size_t>(__builtin_popcount(diff));
    }
    return static_cast<double>(same) / (8.0 * static_cast<double>(poses.size()));
}

// --- all eight modes at a pose ---

void valid_modes_vam(benchmark::State& state, const std::vector<Pose>* poses) {
    const Workload& w = workload();
    const ModeEvaluator ev(w.mechanism, w.index, w.thresholds);
    for (auto _ : state) {
        for (const Pose& p : *poses) benchmark::DoNotOptimize(ev.valid_modes(p));
    }
    set_items(state, poses->size());
}

void valid_modes_reference(benchmark::State& state, const std::vector<Pose>* poses) {
    const Workload& w = workload();
    for (auto _ : state) {
        for (const Pose& p : *poses) {
            benchmark::DoNotOptimize(
                bench::reference::valid_modes(w.mechanism.geometry(), p, w.index, w.length, w.thresholds));
        }
    }
    set_items(state, poses->size());
    state.counters["agreement"] = agreement(*poses);
}

// kappa_F^-1 and psi in degrees (one acos per mode) of all eight modes.
void indices_vam(benchmark::State& state, const std::vector<Pose>* poses) {
    const Workload& w = workload();
    const ModeEvaluator ev(w.mechanism, w.index, w.thresholds);
    PoseEvaluation e;
    for (auto _ : state) {
        for (const Pose& p : *poses) {
            ev.evaluate(p, e);
            for (const ModeIndices& m : e.modes) benchmark::DoNotOptimize(m.psi_deg());
            benchmark::DoNotOptimize(e);
        }
    }
    set_items(state, poses->size());
}

void indices_reference(benchmark::State& state, const std::vector<Pose>* poses) {
    const Workload& w = workload();
    const Geometry& g = w.mechanism.geometry();
    bench::reference::Posture q;
    for (auto _ : state) {
        for (const Pose& p : *poses) {
            if (!bench::reference::inverse_kinematics(g, p, q)) continue;
            for (const ActuatingMode& m : all_actuating_modes()) {
                benchmark::DoNotOptimize(bench::reference::evaluate(g, q, m, w.index, w.length, w.thresholds));
            }
        }
    }
    set_items(state, poses->size());
}

// --- inverse kinematics ---

void ik_vam(benchmark::State& state, const std::vector<Pose>* poses) {
    const Mechanism& m = workload().mechanism;
    Posture q;
    for (auto _ : state) {
        for (const Pose& p : *poses) {
            benchmark::DoNotOptimize(inverse_kinematics(m, p, q));
            benchmark::DoNotOptimize(q);
        }
    }
    set_items(state, poses->size());
}

void ik_reference(benchmark::State& state, const std::vector<Pose>* poses) {
    const Geometry& g = workload().mechanism.geometry();
    bench::reference::Posture q;
    for (auto _ : state) {
        for (const Pose& p : *poses) {
            benchmark::DoNotOptimize(bench::reference::inverse_kinematics(g, p, q));
            benchmark::DoNotOptimize(q);
        }
    }
    set_items(state, poses->size());
}

// --- one mode at a pose (what a state validity checker asks) ---

void is_valid_vam(benchmark::State& state, const std::vector<Pose>* poses) {
    const Workload& w = workload();
    const ModeEvaluator ev(w.mechanism, w.index, w.thresholds);
    for (auto _ : state) {
        for (std::size_t i = 0; i < poses->size(); ++i) benchmark::DoNotOptimize(ev.is_valid((*poses)[i], mode_of(i)));
    }
    set_items(state, poses->size());
}

void is_valid_reference(benchmark::State& state, const std::vector<Pose>* poses) {
    const Workload& w = workload();
    const Geometry& g = w.mechanism.geometry();
    bench::reference::Posture q;
    for (auto _ : state) {
        for (std::size_t i = 0; i < poses->size(); ++i) {
            const bool ok = bench::reference::inverse_kinematics(g, (*poses)[i], q) &&
                            bench::reference::evaluate(g, q, mode_of(i), w.index, w.length, w.thresholds).valid;
            benchmark::DoNotOptimize(ok);
        }
    }
    set_items(state, poses->size());
}

// --- a same-mode motion at the planner's resolution (items: samples) ---

std::size_t total_samples() {
    const Workload& w = workload();
    std::size_t n = 0;
    for (const bench::Motion& m : w.motions) n += bench::motion_samples(m, w.mechanism.characteristic_length(), kMotionStep);
    return n;
}

template <class Valid>
bool check_motion(const bench::Motion& m, double rho, Valid valid) {
    const int n = bench::motion_samples(m, rho, kMotionStep);
    for (int i = 0; i < n; ++i) {
        if (!valid(interpolate(m.from, m.to, static_cast<double>(i) / (n - 1)), m.mode)) return false;
    }
    return true;
}

void motion_vam(benchmark::State& state) {
    const Workload& w = workload();
    const ModeEvaluator ev(w.mechanism, w.index, w.motion_thresholds);
    const double rho = w.mechanism.characteristic_length();
    for (auto _ : state) {
        for (const bench::Motion& m : w.motions) {
            benchmark::DoNotOptimize(check_motion(m, rho, [&](const Pose& p, ActuatingMode mode) { return ev.is_valid(p, mode); }));
        }
    }
    set_items(state, total_samples());
}

void motion_reference(benchmark::State& state) {
    const Workload& w = workload();
    const Geometry& g = w.mechanism.geometry();
    const double rho = w.mechanism.characteristic_length();
    bench::reference::Posture q;
    std::size_t valid = 0;
    for (auto _ : state) {
        for (const bench::Motion& m : w.motions) {
            valid += check_motion(m, rho, [&](const Pose& p, ActuatingMode mode) {
                return bench::reference::inverse_kinematics(g, p, q) &&
                       bench::reference::evaluate(g, q, mode, w.index, w.length, w.motion_thresholds).valid;
            });
        }
    }
    set_items(state, total_samples());
    state.counters["valid_motions"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}

#ifdef VAM_HAVE_PLANNER
// The planner's own motion validator on the same motions (OMPL states, its step),
// without a scene or with a committed one (examples/scenes/, docs/conventions.md section 7).
void motion_validator(benchmark::State& state, const std::string& scene) {
    const Workload& w = workload();
    vam::PlanningSettings settings;
    settings.check_step = kMotionStep;
    if (!scene.empty())
        settings.scene = std::make_shared<const Scene>(Scene::load(std::string(VAM_SOURCE_DIR) + "/examples/scenes/" + scene));
    const auto si = planner::make_space_information(settings);
    std::vector<std::pair<ompl::base::State*, ompl::base::State*>> states;
    for (const bench::Motion& m : w.motions) {
        states.emplace_back(si->allocState(), si->allocState());
        planner::ModeStateSpace::set(states.back().first, m.from, m.mode);
        planner::ModeStateSpace::set(states.back().second, m.to, m.mode);
    }
    std::size_t valid = 0;
    for (auto _ : state) {
        for (const auto& s : states) valid += si->checkMotion(s.first, s.second);
    }
    for (const auto& s : states) {
        si->freeState(s.first);
        si->freeState(s.second);
    }
    set_items(state, total_samples());
    state.counters["valid_motions"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}
#endif

void register_all() {
    const Workload& w = workload();
    const std::vector<Pose>* grid = &w.grid;
    const std::vector<Pose>* reachable = &w.reachable;
    benchmark::RegisterBenchmark("valid_modes/grid/vam", valid_modes_vam, grid);
    benchmark::RegisterBenchmark("valid_modes/grid/reference", valid_modes_reference, grid);
    benchmark::RegisterBenchmark("valid_modes/reachable/vam", valid_modes_vam, reachable);
    benchmark::RegisterBenchmark("valid_modes/reachable/reference", valid_modes_reference, reachable);
    benchmark::RegisterBenchmark("indices_psi_deg/grid/vam", indices_vam, grid);
    benchmark::RegisterBenchmark("indices_psi_deg/grid/reference", indices_reference, grid);
    benchmark::RegisterBenchmark("inverse_kinematics/grid/vam", ik_vam, grid);
    benchmark::RegisterBenchmark("inverse_kinematics/grid/reference", ik_reference, grid);
    benchmark::RegisterBenchmark("is_valid/reachable/vam", is_valid_vam, reachable);
    benchmark::RegisterBenchmark("is_valid/reachable/reference", is_valid_reference, reachable);
    benchmark::RegisterBenchmark("motion_check/motions/vam", motion_vam);
    benchmark::RegisterBenchmark("motion_check/motions/reference", motion_reference);
#ifdef VAM_HAVE_PLANNER
    benchmark::RegisterBenchmark("motion_check/motions/ModeMotionValidator", motion_validator, std::string());
    benchmark::RegisterBenchmark("motion_check/motions/ModeMotionValidator+pegs", motion_validator,
                                 std::string("pegs.json"));
    benchmark::RegisterBenchmark("motion_check/motions/ModeMotionValidator+wall_gap", motion_validator,
                                 std::string("wall_gap.json"));
#endif
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::AddCustomContext("vam_build_type", VAM_BUILD_TYPE);
    benchmark::AddCustomContext("vam_workload_seed", std::to_string(kSeed));
    benchmark::AddCustomContext("vam_motions", std::to_string(workload().motions.size()));
    register_all();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
