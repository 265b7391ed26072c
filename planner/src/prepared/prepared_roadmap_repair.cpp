// PreparedRoadmap::repaired(): the roadmap of one scene made valid for another by
// re-checking only what the changed obstacles can touch.
//
// A stored pose or motion passed the build's checks: the indices and the singularity
// signs of docs/conventions.md section 5 at its samples, which no scene changes, and the
// feasibility of section 7. With the same bodies (radii, clearance, layers), a scene that
// only gains obstacles changes the second alone, and only through the added obstacles:
// collision is a test of each body against each obstacle. So a pose stays valid in all
// its modes exactly when no body of its posture comes within the clearance of an added
// obstacle, and a motion when the conservative walk of Feasibility::check_motion
// certifies it against the added obstacles (the build's walk certified it against the
// rest). Both tests run on a collision model of the added obstacles alone, without
// joint limits or self-interference: far from them a walk takes the two steps of its
// ends. A motion that walk does not certify (it touches an added obstacle, or grazes
// one) gets the build's own walk in the new scene, whose verdict is the one a rebuild
// would reach.

#include <algorithm>
#include <chrono>
#include <memory>
#include <utility>
#include <vector>

#include "prepared_roadmap_data.hpp"
#include "vam/base/error.hpp"
#include "vam/collision/feasibility.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/collision/scene.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace vam::planner {
namespace {

bool same_obstacle(const Obstacle& a, const Obstacle& b) {
    return a.shape == b.shape && a.polygon == b.polygon && a.center == b.center && a.radius == b.radius &&
           a.layers == b.layers;
}

/// Every scene value but the obstacles.
bool same_bodies(const Scene& a, const Scene& b) {
    return a.link_radius == b.link_radius && a.platform_radius == b.platform_radius && a.clearance == b.clearance &&
           a.layers.proximal == b.layers.proximal && a.layers.distal == b.layers.distal &&
           a.layers.platform == b.layers.platform && a.self_interference == b.self_interference;
}

}  // namespace

PreparedRoadmap PreparedRoadmap::repaired(const PlanningSettings& settings, RoadmapRepair* report) const {
    const auto t0 = std::chrono::steady_clock::now();
    settings.validate();
    const Data& d = *data_;
    {
        PlanningSettings same_scene = settings;
        same_scene.scene = d.settings.scene;
        const std::string diff = difference(same_scene);
        if (!diff.empty()) throw_invalid("settings", "a roadmap is repaired for another scene only: " + diff);
    }
    RoadmapRepair r;
    const Scene* before = d.settings.scene.get();
    const Scene* after = settings.scene.get();
    const std::vector<Obstacle> none;
    const std::vector<Obstacle>& old_obstacles = before ? before->obstacles : none;
    const std::vector<Obstacle>& new_obstacles = after ? after->obstacles : none;
    std::vector<Obstacle> added;
    for (const Obstacle& o : new_obstacles) {
        if (std::none_of(old_obstacles.begin(), old_obstacles.end(), [&](const Obstacle& p) { return same_obstacle(o, p); }))
            added.push_back(o);
    }
    r.obstacles_added = added.size();
    for (const Obstacle& o : old_obstacles) {
        if (std::none_of(new_obstacles.begin(), new_obstacles.end(), [&](const Obstacle& p) { return same_obstacle(o, p); }))
            ++r.obstacles_removed;
    }
    // Without a scene nothing is checked but the indices and joint limits: dropping it
    // relaxes, and a removed obstacle only frees motions (those the build dropped are not
    // recovered). Gaining a scene, or new radii, layers or clearance, can touch anything:
    // then every pose and motion gets the new scene's feasibility check (the indices and
    // signs still hold: the thresholds are the same).
    r.full = after != nullptr && (before == nullptr || !same_bodies(*before, *after));

    const std::size_t n = d.poses.size();
    std::vector<std::uint8_t> modes = d.modes;
    std::vector<StoredEdge> edges;
    if (!r.full && added.empty()) {
        edges.reserve(d.edge_count());
        d.for_each_edge([&edges](const StoredEdge& e) { edges.push_back(e); });
    } else {
        // The new scene's model (the build's checks) and, for a scene that only gains
        // obstacles, one of the added obstacles alone.
        const Feasibility exact(settings.mechanism, settings.scene);
        std::unique_ptr<Feasibility> gained;
        if (!r.full) {
            Geometry free_joints = settings.mechanism.geometry();
            free_joints.joint_limits = JointLimits{};
            Scene only = *after;
            only.obstacles = added;
            only.self_interference = false;
            gained = std::make_unique<Feasibility>(Mechanism(free_joints), std::make_shared<const Scene>(only));
        }
        const Feasibility& test = gained ? *gained : exact;
        Posture q;
        r.poses_checked = n;
        for (std::size_t p = 0; p < n; ++p) {
            // A stored pose is reachable (the build kept it); an unreachable one would be
            // dropped all the same.
            const bool keep = inverse_kinematics(d.settings.mechanism, d.poses[p], q) && test.feasible(q);
            if (keep) continue;
            r.nodes_dropped += static_cast<std::size_t>(mode_count(d.modes[p]));
            ++r.poses_dropped;
            modes[p] = 0;
        }
        edges.reserve(d.edge_count());
        d.for_each_edge([&](const StoredEdge& e) {
            std::uint8_t m = static_cast<std::uint8_t>(e.modes & modes[e.a] & modes[e.b]);
            if (m != 0) {
                ++r.edges_checked;
                // As the build walked it: from the later pose to the earlier.
                const Pose& from = d.poses[e.b];
                const Pose& to = d.poses[e.a];
                // The added obstacles block it: infeasible for any sound check, a rebuild's
                // too. Not certified otherwise: the new scene's own walk decides.
                const MotionFeasibility near = test.check_motion(from, to);
                if (!near.feasible && (near.blocked || !gained || !exact.check_motion(from, to).feasible)) m = 0;
            }
            r.motion_edges_dropped += static_cast<std::size_t>(mode_count(e.modes) - mode_count(m));
            if (m != 0) edges.push_back({e.a, e.b, m});
        });
    }

    // The kept poses in their order, the edges renumbered.
    auto data = std::make_shared<Data>();
    data->settings = settings;
    data->settings.switch_cost = PlanningSettings{}.switch_cost;
    data->seed = d.seed;
    data->neighbours = d.neighbours;
    data->stats.samples = d.stats.samples;
    data->stats.memory_limited = d.stats.memory_limited;
    data->stats.repairs = d.stats.repairs + 1;
    std::vector<std::uint32_t> renumber(n, kNoPose);
    for (std::size_t p = 0; p < n; ++p) {
        if (modes[p] == 0) continue;
        renumber[p] = static_cast<std::uint32_t>(data->poses.size());
        data->poses.push_back(d.poses[p]);
        data->modes.push_back(modes[p]);
    }
    for (StoredEdge& e : edges) e = {renumber[e.a], renumber[e.b], e.modes};  // still in order: renumbering keeps it
    data->set_edges(edges);
    edges = {};
    data->derive();
    r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (report) *report = r;
    return PreparedRoadmap(std::move(data));
}

}  // namespace vam::planner
