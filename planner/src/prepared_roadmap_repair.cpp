// PreparedRoadmap::repaired(): the roadmap of one scene made valid for another by
// re-checking only what the changed obstacles can touch.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include "prepared_roadmap_data.hpp"
#include "vam/kinematics/error.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/scene.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace vam::planner {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using Point = bg::model::point<double, 2, bg::cs::cartesian>;
using Box = bg::model::box<Point>;
using Hull = bg::model::polygon<Point>;
using Points = bg::model::multi_point<Point>;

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

Box obstacle_box(const Obstacle& o) {
    if (o.shape == Obstacle::Shape::Circle)
        return Box(Point(o.center.x() - o.radius, o.center.y() - o.radius),
                   Point(o.center.x() + o.radius, o.center.y() + o.radius));
    Box box(Point(o.polygon.front().x(), o.polygon.front().y()), Point(o.polygon.front().x(), o.polygon.front().y()));
    for (const Vec2& v : o.polygon) bg::expand(box, Point(v.x(), v.y()));
    return box;
}

Box grown(const Box& b, double by) {
    return Box(Point(b.min_corner().get<0>() - by, b.min_corner().get<1>() - by),
               Point(b.max_corner().get<0>() + by, b.max_corner().get<1>() + by));
}

/// The bodies of the mechanism at a pose by their skeletons: per leg the
/// proximal link A_iB_i and the distal link B_iC_i, then the platform triangle C_0C_1C_2.
constexpr std::size_t kBodies = 7;
struct Skeleton {
    std::array<Vec2, 9> joints;  ///< A_0..2, B_0..2, C_0..2
    bool reachable = false;
};
/// The joints of each body (2 for a link, 3 for the platform).
const std::array<std::vector<std::size_t>, kBodies>& bodies_joints() {
    static const std::array<std::vector<std::size_t>, kBodies> j = [] {
        std::array<std::vector<std::size_t>, kBodies> out;
        for (std::size_t i = 0; i < 3; ++i) {
            out[i] = {i, 3 + i};      // proximal: A_i, B_i
            out[3 + i] = {3 + i, 6 + i};  // distal: B_i, C_i
        }
        out[6] = {6, 7, 8};
        return out;
    }();
    return j;
}

Skeleton skeleton(const Mechanism& m, const Pose& pose) {
    Skeleton s;
    Posture q;
    s.reachable = inverse_kinematics(m, pose, q);
    if (!s.reachable) return s;
    for (std::size_t i = 0; i < 3; ++i) {
        s.joints[i] = q.a[i];
        s.joints[3 + i] = q.b[i];
        s.joints[6 + i] = q.c[i];
    }
    return s;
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
    std::vector<Box> added;
    for (const Obstacle& o : new_obstacles) {
        if (std::none_of(old_obstacles.begin(), old_obstacles.end(), [&](const Obstacle& p) { return same_obstacle(o, p); }))
            added.push_back(obstacle_box(o));
    }
    r.obstacles_added = added.size();
    for (const Obstacle& o : old_obstacles) {
        if (std::none_of(new_obstacles.begin(), new_obstacles.end(), [&](const Obstacle& p) { return same_obstacle(o, p); }))
            ++r.obstacles_removed;
    }
    // Without a scene nothing is checked but the indices and joint limits: dropping it
    // relaxes; gaining one (or new radii, layers, clearance) can touch anything.
    r.full = after != nullptr && (before == nullptr || !same_bodies(*before, *after));

    // The boxes of the added obstacles, grown by what keeps a body away from them: a
    // link (a capsule about its segment) or the grown platform touches an obstacle
    // within the clearance only if its segment or triangle comes within this of it.
    const double reach = after ? std::max(after->link_radius, after->platform_radius) + after->clearance : 0.0;
    std::vector<std::pair<Box, std::size_t>> boxes;
    for (std::size_t i = 0; i < added.size(); ++i) boxes.emplace_back(grown(added[i], reach), i);
    const bgi::rtree<std::pair<Box, std::size_t>, bgi::quadratic<16>> index(boxes.begin(), boxes.end());
    // Whether the convex hull of `points`, grown by `grow`, meets a grown obstacle box:
    // the R-tree gives the boxes near its bounding box, then each is tested exactly
    // against the hull (the box grown instead of the hull: the same test).
    const auto touches = [&index](const Points& points, double grow) {
        Box bounds;
        bg::envelope(points, bounds);
        Hull hull;
        bg::convex_hull(points, hull);
        for (auto it = index.qbegin(bgi::intersects(grown(bounds, grow))); it != index.qend(); ++it) {
            const Box near = grown(it->first, grow);
            if (points.size() <= 2 ? bg::intersects(bg::model::segment<Point>(points.front(), points.back()), near)
                                   : bg::intersects(hull, near))
                return true;
        }
        return false;
    };
    const auto body_points = [](const Skeleton& a, std::size_t k, Points& out) {
        for (const std::size_t j : bodies_joints()[k]) out.emplace_back(a.joints[j].x(), a.joints[j].y());
    };

    const std::size_t n = d.poses.size();
    const ModeEvaluator evaluator = settings.planning_evaluator();
    const double rho = d.settings.mechanism.characteristic_length();
    std::vector<Skeleton> bodies;
    if (!r.full && !added.empty()) {
        bodies.reserve(n);
        for (const Pose& p : d.poses) bodies.push_back(skeleton(d.settings.mechanism, p));
    }
    std::vector<std::uint8_t> modes = d.modes;
    if (r.full || !added.empty()) {
        for (std::size_t p = 0; p < n; ++p) {
            if (!r.full && bodies[p].reachable) {
                bool near = false;
                for (std::size_t k = 0; k < kBodies && !near; ++k) {
                    Points points;
                    body_points(bodies[p], k, points);
                    near = touches(points, 0.0);
                }
                if (!near) continue;
            }
            ++r.poses_checked;
            const std::uint8_t now = static_cast<std::uint8_t>(evaluator.valid_modes(d.poses[p]).bits() & d.modes[p]);
            r.nodes_dropped += static_cast<std::size_t>(mode_count(d.modes[p]) - mode_count(now));
            if (now == 0) ++r.poses_dropped;
            modes[p] = now;
        }
    }
    // A motion sweeps each body between its end postures: its box is the union of the
    // body's end boxes, grown by the farthest any of its joints moves between them (an
    // elbow may bulge off the straight line between its end positions by up to about
    // that much on a motion as short as a roadmap edge). The re-check of every plan
    // stays exact whatever this leaves out.
    std::vector<StoredEdge> edges;
    edges.reserve(d.edges.size());
    for (const StoredEdge& e : d.edges) {
        std::uint8_t m = static_cast<std::uint8_t>(e.modes & modes[e.a] & modes[e.b]);
        if (m != 0 && (r.full || !added.empty())) {
            bool check = r.full;
            if (!check) {
                const Skeleton& a = bodies[e.a];
                const Skeleton& b = bodies[e.b];
                if (!a.reachable || !b.reachable) {
                    check = true;
                } else {
                    for (std::size_t k = 0; k < kBodies && !check; ++k) {
                        double moved = 0.0;
                        for (const std::size_t j : bodies_joints()[k])
                            moved = std::max(moved, (a.joints[j] - b.joints[j]).norm());
                        Points points;  // the body at both ends: the hull of its swept skeleton, to first order
                        body_points(a, k, points);
                        body_points(b, k, points);
                        check = touches(points, moved);
                    }
                }
            }
            if (check) {
                ++r.edges_checked;
                // As the build checked it: from the later pose to the earlier.
                m = motion::motion_valid_modes(evaluator, d.poses[e.b], d.poses[e.a], ModeSet(m), rho,
                                               settings.check_step)
                        .bits();
            }
        }
        r.motion_edges_dropped += static_cast<std::size_t>(mode_count(e.modes) - mode_count(m));
        if (m != 0) edges.push_back({e.a, e.b, m});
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
    data->edges.reserve(edges.size());
    for (const StoredEdge& e : edges) data->edges.push_back({renumber[e.a], renumber[e.b], e.modes});
    data->derive();
    r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (report) *report = r;
    return PreparedRoadmap(std::move(data));
}

}  // namespace vam::planner
