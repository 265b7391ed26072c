// PreparedRoadmap: building over the whole workspace, and queries.

#include "vam/planner/prepared_roadmap.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/property_map/function_property_map.hpp>

#include "planner_internal.hpp"
#include "prepared_roadmap_data.hpp"
#include "vam/kinematics/error.hpp"
#include "vam/kinematics/number_text.hpp"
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

std::size_t roadmap_bytes(std::size_t poses, std::size_t nodes, std::size_t edges, std::size_t motion_arcs,
                          std::size_t switch_arcs) {
    // Stored pose + modes + offset + GNAT entry and node; stored edge per motion; CSR:
    // an index, a pose and a mode per vertex, a target and a length per arc, and while the
    // arcs are placed, a pose-level copy of the edges (an entry per edge end).
    const std::size_t arc = sizeof(std::uint32_t) + sizeof(float);
    return poses * (sizeof(Pose) + 1 + sizeof(std::uint32_t) + sizeof(PoseEntry) + 4 * sizeof(void*)) +
           nodes * (3 * sizeof(std::uint32_t) + 1) + (motion_arcs + switch_arcs) * arc +
           edges * (sizeof(StoredEdge) + 2 * (sizeof(std::uint32_t) + 1 + sizeof(float)));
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

void PreparedRoadmap::Data::derive() {
    const std::size_t n = poses.size();
    offsets.assign(n + 1, 0);
    std::size_t switch_count = 0, switch_arc_count = 0;
    for (std::size_t p = 0; p < n; ++p) {
        const int count = mode_count(modes[p]);
        offsets[p + 1] = offsets[p] + static_cast<std::uint32_t>(count);
        switch_count += switch_arcs(count) / 2;
        switch_arc_count += switch_arcs(count);
    }
    const std::uint32_t nv = offsets[n];
    vertex_pose.resize(nv);
    vertex_bit.resize(nv);
    for (std::uint32_t p = 0; p < n; ++p) {
        std::uint32_t v = offsets[p];
        for (unsigned b = modes[p]; b != 0; b &= b - 1) {
            vertex_pose[v] = p;
            vertex_bit[v++] = static_cast<std::uint8_t>(__builtin_ctz(b));
        }
    }

    // The arcs of each vertex, written in vertex order (one pass, sequential writes, each
    // array allocated once at its final size): first the motions of its pose's stored
    // edges in its mode, in the order of the edges, then the switches to the other modes
    // of its pose in mode order. A roadmap and its loaded copy search alike. The stored
    // edges are first grouped by pose (a pose-level adjacency, one entry per edge end).
    const double rho = settings.mechanism.characteristic_length();
    std::vector<std::uint32_t> pose_start(n + 1, 0);
    std::size_t motion_arc_count = 0;
    for (const StoredEdge& e : edges) {
        ++pose_start[e.a + 1];
        ++pose_start[e.b + 1];
        motion_arc_count += 2 * static_cast<std::size_t>(mode_count(e.modes));
    }
    for (std::size_t p = 0; p < n; ++p) pose_start[p + 1] += pose_start[p];
    std::vector<std::uint32_t> other(2 * edges.size());
    std::vector<std::uint8_t> other_modes(2 * edges.size());
    std::vector<float> other_length(2 * edges.size());
    {
        std::vector<std::uint32_t> cursor(pose_start.begin(), pose_start.end() - 1);
        for (const StoredEdge& e : edges) {
            const float length = static_cast<float>(pose_distance(poses[e.a], poses[e.b], rho));
            const std::uint32_t i = cursor[e.a]++, j = cursor[e.b]++;
            other[i] = e.b;
            other[j] = e.a;
            other_modes[i] = other_modes[j] = e.modes;
            other_length[i] = other_length[j] = length;
        }
    }
    const std::size_t arc_count = motion_arc_count + switch_arc_count;
    std::vector<std::uint32_t> rowstart(static_cast<std::size_t>(nv) + 1, 0), column(arc_count);
    arc_length.resize(arc_count);
    std::size_t at = 0;
    for (std::uint32_t p = 0; p < n; ++p) {
        for (std::uint32_t v = offsets[p]; v < offsets[p + 1]; ++v) {
            rowstart[v] = static_cast<std::uint32_t>(at);
            const std::uint8_t bit = static_cast<std::uint8_t>(1u << vertex_bit[v]);
            const std::uint8_t below = static_cast<std::uint8_t>(bit - 1u);
            for (std::uint32_t i = pose_start[p]; i < pose_start[p + 1]; ++i) {
                if ((other_modes[i] & bit) == 0) continue;
                const std::uint32_t q = other[i];
                column[at] = offsets[q] + static_cast<std::uint32_t>(mode_count(static_cast<std::uint8_t>(modes[q] & below)));
                arc_length[at++] = other_length[i];
            }
            for (std::uint32_t u = offsets[p]; u < offsets[p + 1]; ++u) {
                if (u == v) continue;
                column[at] = u;
                arc_length[at++] = static_cast<float>(kSwitchArc);
            }
        }
    }
    rowstart[nv] = static_cast<std::uint32_t>(at);
    // Boost's CSR graph keeps exactly these two arrays (its row starts and targets are
    // public members for this use); building it through its edge-list constructor would
    // sort a copy of every arc.
    graph = PreparedGraph();
    graph.m_forward.m_rowstart = std::move(rowstart);
    graph.m_forward.m_column = std::move(column);
    nearest = make_pose_index(rho);
    std::vector<PoseEntry> all(n);
    for (std::uint32_t p = 0; p < n; ++p) all[p] = {poses[p], p};
    nearest->add(all);

    stats.poses = n;
    stats.nodes = offsets[n];
    stats.motion_edges = motion_arc_count / 2;
    stats.switch_edges = switch_count;
    stats.memory_mb = static_cast<double>(roadmap_bytes(n, offsets[n], edges.size(), motion_arc_count, switch_arc_count)) / 1e6;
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
                data->edges.push_back({q, index, ok.bits()});
                motion_arcs += 2 * static_cast<std::size_t>(ok.size());
            }
            nearest->add({pose, index});
            if (roadmap_bytes(poses.size(), stats.nodes, data->edges.size(), motion_arcs, switch_arc_count) > budget ||
                motion_arcs + switch_arc_count + 8 * 7 * static_cast<std::size_t>(options.neighbours) > kMaxArcs) {
                stats.memory_limited = true;
                break;
            }
        }
        if (options.progress && seconds_since(t0) >= next_report) {
            stats.poses = poses.size();
            stats.motion_edges = motion_arcs / 2;
            stats.switch_edges = switch_arc_count / 2;
            stats.memory_mb = static_cast<double>(roadmap_bytes(poses.size(), stats.nodes, data->edges.size(), motion_arcs, switch_arc_count)) / 1e6;
            stats.build_time_s = seconds_since(t0);
            options.progress(stats);
            next_report = stats.build_time_s + options.progress_interval_s;
        }
    }
    data->derive();
    stats.build_time_s = seconds_since(t0);
    if (options.progress) options.progress(stats);
    return PreparedRoadmap(std::move(data));
}


}  // namespace vam::planner
