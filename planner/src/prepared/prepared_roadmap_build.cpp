// PreparedRoadmap: the layout of its data and its accessors, and building over the whole
// workspace (the file, queries and repairs are prepared_roadmap_file.cpp, _query.cpp and
// _repair.cpp).

#include "vam/planner/prepared_roadmap.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

#include "planner_internal.hpp"
#include "prepared_roadmap_data.hpp"
#include "vam/base/error.hpp"
#include "vam/base/number_text.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/planner/planner.hpp"

namespace vam::planner {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int mode_rank(std::uint8_t bits, ActuatingMode mode) {
    return mode_count(static_cast<std::uint8_t>(bits & ((1u << (mode.number() - 1)) - 1u)));
}

/// Directed switch arcs at a pose with `count` valid modes.
std::size_t switch_arcs(int count) { return static_cast<std::size_t>(count) * static_cast<std::size_t>(count - 1); }

}  // namespace

std::unique_ptr<PoseIndex> make_pose_index(double rho) {
    auto index = std::make_unique<PoseIndex>();
    index->setDistanceFunction(
        [rho](const PoseEntry& a, const PoseEntry& b) { return pose_distance(a.pose, b.pose, rho); });
    return index;
}

std::size_t roadmap_bytes(std::size_t poses, std::size_t edges) {
    // Per pose: the pose, its modes, its offset, adjacency start and k-d tree index, and
    // the build's GNAT (an entry, with its share of the nodes: about three). Per edge:
    // the build's edge list, counted twice (a growing vector's slack), and the
    // adjacency's two ends (a neighbour and its modes each), which exist together at the
    // end of a build. The search's arcs are read off the adjacency, never stored.
    // (A build of 680 000 samples, 73 442 poses and 1.1 M edges: 47 MB estimated, a peak
    // RSS of 58.5 MB of which about 10 MB is the program's own.)
    return poses * (sizeof(Pose) + 1 + 3 * sizeof(std::uint32_t) + 3 * sizeof(PoseEntry)) +
           edges * (2 * sizeof(StoredEdge) + 2 * (sizeof(std::uint32_t) + 1));
}

void RoadmapBuildOptions::validate() const {
    require_finite("time_limit_s", time_limit_s);
    if (samples == 0 && !(time_limit_s > 0.0))
        throw_invalid("time_limit_s", "must be positive when no sample count is given");
    if (seed == 0) throw_invalid("seed", "must be at least 1");
    if (neighbours < 1 || neighbours > 1000)
        throw_invalid("neighbours", "must be 1 to 1000, got " + std::to_string(neighbours));
    require_finite("max_memory_mb", max_memory_mb);
    if (!(max_memory_mb >= kMinMemoryBudgetMb))
        throw_invalid("max_memory_mb", "must be at least " + std::to_string(static_cast<int>(kMinMemoryBudgetMb)) + " MB");
    require_finite("progress_interval_s", progress_interval_s);
    if (!(progress_interval_s > 0.0)) throw_invalid("progress_interval_s", "must be positive");
}

std::uint32_t PreparedRoadmap::Data::vertex(std::uint32_t pose, ActuatingMode mode) const {
    return offsets[pose] + static_cast<std::uint32_t>(mode_rank(modes[pose], mode));
}

PreparedRoadmap::Data::VertexAt PreparedRoadmap::Data::at(std::uint32_t v) const {
    const std::uint32_t p =
        static_cast<std::uint32_t>(std::upper_bound(offsets.begin(), offsets.end(), v) - offsets.begin() - 1);
    unsigned bits = modes[p];
    for (std::uint32_t r = v - offsets[p]; r > 0; --r) bits &= bits - 1;  // drop the modes below
    return {p, static_cast<std::uint8_t>(__builtin_ctz(bits))};
}

float PreparedRoadmap::Data::motion_length(std::uint32_t p, std::uint32_t q) const {
    const double rho = settings.mechanism.characteristic_length();
    return static_cast<float>(p < q ? pose_distance(poses[p], poses[q], rho) : pose_distance(poses[q], poses[p], rho));
}

void PreparedRoadmap::Data::set_edges(const std::vector<StoredEdge>& edges) {
    // A compressed-sparse-row adjacency in two passes: count each pose's edge ends, then
    // place them in edge order (adjacency[p] runs ahead as p's cursor and is shifted back).
    const std::size_t n = poses.size();
    adjacency.assign(n + 1, 0);
    for (const StoredEdge& e : edges) {
        ++adjacency[e.a + 1];
        ++adjacency[e.b + 1];
    }
    for (std::size_t p = 0; p < n; ++p) adjacency[p + 1] += adjacency[p];
    neighbour.resize(2 * edges.size());
    neighbour_modes.resize(2 * edges.size());
    for (const StoredEdge& e : edges) {
        const std::uint32_t i = adjacency[e.a]++, j = adjacency[e.b]++;
        neighbour[i] = e.b;
        neighbour[j] = e.a;
        neighbour_modes[i] = neighbour_modes[j] = e.modes;
    }
    for (std::size_t p = n; p > 0; --p) adjacency[p] = adjacency[p - 1];
    adjacency[0] = 0;
}

void PreparedRoadmap::Data::derive() {
    const std::size_t n = poses.size();
    offsets.assign(n + 1, 0);
    std::size_t switch_count = 0;
    for (std::size_t p = 0; p < n; ++p) {
        const int count = mode_count(modes[p]);
        offsets[p + 1] = offsets[p] + static_cast<std::uint32_t>(count);
        switch_count += switch_arcs(count) / 2;
    }
    if (adjacency.size() != n + 1) adjacency.assign(n + 1, 0);
    std::size_t motion_arc_count = 0;
    for (const std::uint8_t m : neighbour_modes) motion_arc_count += static_cast<std::size_t>(mode_count(m));
    nearest.build(poses, settings.mechanism.characteristic_length());

    stats.poses = n;
    stats.nodes = offsets[n];
    stats.motion_edges = motion_arc_count / 2;
    stats.switch_edges = switch_count;
    stats.memory_mb = static_cast<double>(roadmap_bytes(n, edge_count())) / 1e6;
}

PreparedRoadmap::PreparedRoadmap(std::shared_ptr<const Data> data) : data_(std::move(data)) {}

const PlanningSettings& PreparedRoadmap::settings() const { return data_->settings; }
const RoadmapStats& PreparedRoadmap::stats() const { return data_->stats; }
std::uint32_t PreparedRoadmap::seed() const { return data_->seed; }
int PreparedRoadmap::neighbours() const { return data_->neighbours; }

PreparedRoadmap PreparedRoadmap::build(const PlanningSettings& settings, const RoadmapBuildOptions& options) {
    settings.validate();
    options.validate();
    // What the file does not record cannot be part of what it was built for.
    if (!(settings.modes == ModeSet::all()))
        throw_invalid("settings.modes", "a prepared roadmap serves every actuating mode, got " + settings.modes.str());
    if (settings.payload_wrench)
        throw_invalid("settings.payload_wrench", "a prepared roadmap is built without a payload wrench");
    if (settings.max_deflection)
        throw_invalid("settings.max_deflection", "a prepared roadmap is built without a deflection bound");
    if (settings.process_wrench)
        throw_invalid("settings.process_wrench", "a prepared roadmap is built without a process wrench");
    if (settings.torque_margin != PlanningSettings{}.torque_margin) {
        throw_invalid("settings.torque_margin", "a prepared roadmap is built with the default torque margin " +
                                                    number_text(PlanningSettings{}.torque_margin));
    }
    const Clock::time_point t0 = Clock::now();
    auto data = std::make_shared<Data>();
    data->settings = settings;
    data->settings.switch_cost = PlanningSettings{}.switch_cost;
    data->seed = options.seed;
    data->neighbours = options.neighbours;

    const ModeEvaluator evaluator = settings.planning_evaluator();
    const double rho = settings.mechanism.characteristic_length();
    const Box2 box = settings.mechanism.reachable_box();
    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> ux(box.lo.x(), box.hi.x()), uy(box.lo.y(), box.hi.y()),
        uphi(-kPi, kPi);

    std::vector<Pose>& poses = data->poses;
    const std::unique_ptr<PoseIndex> nearest = make_pose_index(rho);
    RoadmapStats& stats = data->stats;
    std::size_t motion_arcs = 0, switch_arc_count = 0;
    const std::size_t budget = static_cast<std::size_t>(options.max_memory_mb * 1e6);
    double next_report = options.progress_interval_s;
    std::vector<PoseEntry> near;
    std::vector<StoredEdge> edges;  // in the order StoredEdge describes: q < index, by index
    for (;;) {
        if (options.samples > 0 ? stats.samples >= options.samples
                                : seconds_since(t0) >= options.time_limit_s)
            break;
        ++stats.samples;
        // Draws in a fixed order, so a seed gives one sequence of poses.
        const double x = ux(rng), y = uy(rng), phi = uphi(rng);
        const Pose pose{x, y, phi};
        const ModeSet valid = evaluator.valid_modes(pose);
        if (!valid.empty()) {
            const std::uint32_t index = static_cast<std::uint32_t>(poses.size());
            poses.push_back(pose);
            data->modes.push_back(valid.bits());
            switch_arc_count += switch_arcs(valid.size());
            stats.nodes += static_cast<std::size_t>(valid.size());
            if (nearest->size() > 0)
                nearest->nearestK({pose, index}, static_cast<std::size_t>(options.neighbours), near);
            else
                near.clear();
            for (const PoseEntry& entry : near) {
                const std::uint32_t q = entry.index;
                const ModeSet candidates = valid & ModeSet(data->modes[q]);
                if (candidates.empty()) continue;
                const ModeSet ok = motion::motion_valid_modes(evaluator, pose, poses[q], candidates, rho,
                                                              settings.check_step);
                if (ok.empty()) continue;
                edges.push_back({q, index, ok.bits()});
                motion_arcs += 2 * static_cast<std::size_t>(ok.size());
            }
            nearest->add({pose, index});
            if (roadmap_bytes(poses.size(), edges.size()) > budget ||
                motion_arcs + switch_arc_count + 8 * 7 * static_cast<std::size_t>(options.neighbours) > kMaxArcs) {
                stats.memory_limited = true;
                break;
            }
        }
        if (options.progress && seconds_since(t0) >= next_report) {
            stats.poses = poses.size();
            stats.motion_edges = motion_arcs / 2;
            stats.switch_edges = switch_arc_count / 2;
            stats.memory_mb = static_cast<double>(roadmap_bytes(poses.size(), edges.size())) / 1e6;
            stats.build_time_s = seconds_since(t0);
            options.progress(stats);
            next_report = stats.build_time_s + options.progress_interval_s;
        }
    }
    data->set_edges(edges);
    edges = {};
    data->derive();
    stats.build_time_s = seconds_since(t0);
    if (options.progress) options.progress(stats);
    return PreparedRoadmap(std::move(data));
}


}  // namespace vam::planner
