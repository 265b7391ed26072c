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

std::size_t roadmap_bytes(std::size_t poses, std::size_t nodes, std::size_t motion_arcs, std::size_t switch_arcs) {
    // Stored pose + modes + offset + GNAT entry and node; stored edge per motion; CSR:
    // an index and a pose per vertex, a target and a length per arc, and while the arcs
    // are placed, one cursor per vertex.
    const std::size_t arc = sizeof(std::uint32_t) + sizeof(double);
    return poses * (sizeof(Pose) + 1 + sizeof(std::uint32_t) + sizeof(PoseEntry) + 4 * sizeof(void*)) +
           nodes * (3 * sizeof(std::uint32_t) + 1) + (motion_arcs + switch_arcs) * arc +
           motion_arcs / 2 * sizeof(StoredEdge);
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

void RoadmapQuery::validate() const {
    require_finite("start.x", start.x);
    require_finite("start.y", start.y);
    require_finite("start.phi", start.phi);
    require_finite("goal.x", goal.x);
    require_finite("goal.y", goal.y);
    require_finite("goal.phi", goal.phi);
    require_finite("switch_cost", switch_cost);
    if (switch_cost < 0.0) throw_invalid("switch_cost", "must be >= 0");
    if (seed == 0) throw_invalid("seed", "must be at least 1");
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

    // The CSR arrays, filled in place: the out-degree of each vertex (its motions, then
    // the switches to the other modes of its pose), its first arc, then each arc at its
    // vertex's cursor. Within a vertex, motion arcs come in the order of the stored
    // edges and switch arcs in mode order, so a roadmap and its loaded copy search alike.
    std::vector<std::uint32_t> rowstart(static_cast<std::size_t>(nv) + 1, 0);
    std::size_t motion_arc_count = 0;
    const auto for_each_mode = [](std::uint8_t bits, auto&& f) {
        for (unsigned b = bits; b != 0; b &= b - 1) f(static_cast<unsigned>(__builtin_ctz(b)));
    };
    // The vertex of pose p in the mode of bit `bit`: offsets[p] + the modes of p below it.
    const auto vertex_of = [this](std::uint32_t p, unsigned bit) {
        return offsets[p] + static_cast<std::uint32_t>(mode_count(static_cast<std::uint8_t>(modes[p] & ((1u << bit) - 1u))));
    };
    for (const StoredEdge& e : edges) {
        for_each_mode(e.modes, [&](unsigned bit) {
            ++rowstart[vertex_of(e.a, bit) + 1];
            ++rowstart[vertex_of(e.b, bit) + 1];
            motion_arc_count += 2;
        });
    }
    for (std::uint32_t p = 0; p < n; ++p)
        for (std::uint32_t v = offsets[p]; v < offsets[p + 1]; ++v) rowstart[v + 1] += offsets[p + 1] - offsets[p] - 1;
    for (std::uint32_t v = 0; v < nv; ++v) rowstart[v + 1] += rowstart[v];
    const std::size_t arc_count = rowstart[nv];
    std::vector<std::uint32_t> column(arc_count), cursor(rowstart.begin(), rowstart.end() - 1);
    arc_length.assign(arc_count, 0.0);
    const double rho = settings.mechanism.characteristic_length();
    for (const StoredEdge& e : edges) {
        const double length = pose_distance(poses[e.a], poses[e.b], rho);
        for_each_mode(e.modes, [&](unsigned bit) {
            const std::uint32_t va = vertex_of(e.a, bit), vb = vertex_of(e.b, bit);
            column[cursor[va]] = vb;
            arc_length[cursor[va]++] = length;
            column[cursor[vb]] = va;
            arc_length[cursor[vb]++] = length;
        });
    }
    for (std::uint32_t p = 0; p < n; ++p) {
        for (std::uint32_t i = offsets[p]; i < offsets[p + 1]; ++i) {
            for (std::uint32_t j = offsets[p]; j < offsets[p + 1]; ++j) {
                if (i == j) continue;
                column[cursor[i]] = j;
                arc_length[cursor[i]++] = kSwitchArc;
            }
        }
    }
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
    stats.memory_mb = static_cast<double>(roadmap_bytes(n, offsets[n], motion_arc_count, switch_arc_count)) / 1e6;
}

PreparedRoadmap::PreparedRoadmap(std::shared_ptr<const Data> data) : data_(std::move(data)) {}

const PlanningSettings& PreparedRoadmap::settings() const { return data_->settings; }
const RoadmapStats& PreparedRoadmap::stats() const { return data_->stats; }
std::uint32_t PreparedRoadmap::seed() const { return data_->seed; }
int PreparedRoadmap::neighbours() const { return data_->neighbours; }

PreparedRoadmap PreparedRoadmap::build(const PlanningSettings& settings, const RoadmapBuildOptions& options) {
    settings.validate();
    options.validate();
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
            if (roadmap_bytes(poses.size(), stats.nodes, motion_arcs, switch_arc_count) > budget ||
                motion_arcs + switch_arc_count + 8 * 7 * static_cast<std::size_t>(options.neighbours) > kMaxArcs) {
                stats.memory_limited = true;
                break;
            }
        }
        if (options.progress && seconds_since(t0) >= next_report) {
            stats.poses = poses.size();
            stats.motion_edges = motion_arcs / 2;
            stats.switch_edges = switch_arc_count / 2;
            stats.memory_mb = static_cast<double>(roadmap_bytes(poses.size(), stats.nodes, motion_arcs, switch_arc_count)) / 1e6;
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
