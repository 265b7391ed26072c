#include "vam/collision/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "collision_model.hpp"
#include "distance_kernel.hpp"
#include "vam/base/error.hpp"

namespace vam {
namespace {

namespace bg = boost::geometry;
using detail::BgBox;
using detail::BgPoint;

// The bodies' cores at a posture: segments for the links, the triangle for the platform.
struct Cores {
    std::array<std::array<Vec2, 2>, 3> proximal, distal;
    std::array<Vec2, 3> tri;
};

Cores cores_of(const Posture& q) {
    Cores c;
    for (int i = 0; i < 3; ++i) {
        c.proximal[i] = {q.a[i], q.b[i]};
        c.distal[i] = {q.b[i], q.c[i]};
        c.tri[i] = q.c[i];
    }
    return c;
}

const std::array<Vec2, 2>& segment_of(const Cores& c, const Body& b) {
    return b.kind == Body::Kind::Proximal ? c.proximal[b.leg] : c.distal[b.leg];
}

// Core distance from a body to obstacle k: >= 0 for a polygon (0 when they meet),
// negative for a disc the core enters (minus the depth of its nearest point).
double core_obstacle_distance(const Feasibility::Model& m, const Cores& c, const Body& b, int k) {
    const Obstacle& o = m.scene->obstacles[k];
    if (o.shape == Obstacle::Shape::Circle) {
        double d;
        if (b.kind == Body::Kind::Platform) {
            d = detail::triangle_point(c.tri, o.center);
        } else {
            const auto& s = segment_of(c, b);
            d = std::sqrt(detail::point_segment_sq(o.center, s[0], s[1]));
        }
        return d - o.radius;
    }
    if (b.kind == Body::Kind::Platform) return detail::triangle_polygon(c.tri, o.polygon);
    const auto& s = segment_of(c, b);
    return detail::segment_polygon(s[0], s[1], o.polygon);
}

double core_body_distance(const Cores& c, const Body& a, const Body& b) {
    const auto& s = segment_of(c, a);
    if (b.kind == Body::Kind::Platform) return detail::triangle_segment(c.tri, s[0], s[1]);
    const auto& t = segment_of(c, b);
    return detail::segment_segment(s[0], s[1], t[0], t[1]);
}

Box envelope_of(const Cores& c, const Body& b) {
    Box box{INFINITY, INFINITY, -INFINITY, -INFINITY};
    auto add = [&box](const Vec2& p) {
        box.lo_x = std::min(box.lo_x, p.x());
        box.lo_y = std::min(box.lo_y, p.y());
        box.hi_x = std::max(box.hi_x, p.x());
        box.hi_y = std::max(box.hi_y, p.y());
    };
    if (b.kind == Body::Kind::Platform) {
        for (const Vec2& p : c.tri) add(p);
    } else {
        for (const Vec2& p : segment_of(c, b)) add(p);
    }
    return box;
}

// A lower bound of the distance between anything in two boxes.
double box_distance(const Box& a, const Box& b) {
    const double dx = std::max({0.0, b.lo_x - a.hi_x, a.lo_x - b.hi_x});
    const double dy = std::max({0.0, b.lo_y - a.hi_y, a.lo_y - b.hi_y});
    return std::sqrt(dx * dx + dy * dy);
}

std::string format(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

}  // namespace

std::string Body::name() const {
    switch (kind) {
        case Kind::Proximal: return "proximal link " + std::to_string(leg + 1);
        case Kind::Distal: return "distal link " + std::to_string(leg + 1);
        default: return "platform";
    }
}

std::string Proximity::describe(double clearance) const {
    const std::string other_name = obstacle >= 0 ? "obstacle " + std::to_string(obstacle + 1) : other.name();
    return body.name() + " and " + other_name + " are " + format(distance) + " apart (clearance " + format(clearance) +
           ")";
}

Feasibility::Model::Model(const Mechanism& m, std::shared_ptr<const Scene> s) : mechanism(m), scene(std::move(s)) {
    limited = !mechanism.geometry().joint_limits.empty();
    for (const Vec2& c : mechanism.geometry().platform_points) max_platform_radius = std::max(max_platform_radius, c.norm());
    if (!scene) return;
    scene->validate();
    const Body::Kind kinds[3] = {Body::Kind::Proximal, Body::Kind::Distal, Body::Kind::Platform};
    for (std::size_t k = 0; k < scene->obstacles.size(); ++k) {
        const Obstacle& o = scene->obstacles[k];
        Box box{o.center.x() - o.radius, o.center.y() - o.radius, o.center.x() + o.radius, o.center.y() + o.radius};
        if (o.shape == Obstacle::Shape::Polygon) {
            box = Box{INFINITY, INFINITY, -INFINITY, -INFINITY};
            for (const Vec2& v : o.polygon)
                box = Box{std::min(box.lo_x, v.x()), std::min(box.lo_y, v.y()), std::max(box.hi_x, v.x()),
                          std::max(box.hi_y, v.y())};
        }
        boxes.push_back(box);
        for (int kind = 0; kind < 3; ++kind)
            if (o.on_layer(layer(kinds[kind]))) obstacles_of_kind[kind].push_back(static_cast<int>(k));
    }
    if (scene->obstacles.size() > detail::kRtreeThreshold) {
        std::vector<Entry> entries;
        for (std::size_t k = 0; k < scene->obstacles.size(); ++k) {
            const Box& b = boxes[k];
            entries.emplace_back(BgBox(BgPoint(b.lo_x, b.lo_y), BgPoint(b.hi_x, b.hi_y)), static_cast<int>(k));
        }
        rtree = std::make_unique<bgi::rtree<Entry, bgi::quadratic<16>>>(entries);  // packed construction
    }
    if (!scene->self_interference) return;
    // Pairs that share no joint (docs/conventions.md section 7): A_iB_i-B_iC_i share B_i and every
    // B_iC_i shares C_i with the platform; the rest are tested when on one layer.
    std::vector<Body> bodies;
    for (int i = 0; i < 3; ++i) bodies.push_back({Body::Kind::Proximal, i});
    for (int i = 0; i < 3; ++i) bodies.push_back({Body::Kind::Distal, i});
    bodies.push_back({Body::Kind::Platform, 0});
    for (std::size_t i = 0; i < bodies.size(); ++i)
        for (std::size_t j = i + 1; j < bodies.size(); ++j) {
            const Body &a = bodies[i], &b = bodies[j];
            if (layer(a.kind) != layer(b.kind)) continue;
            const bool shared = (a.kind == Body::Kind::Proximal && b.kind == Body::Kind::Distal && a.leg == b.leg) ||
                                (a.kind == Body::Kind::Distal && b.kind == Body::Kind::Platform);
            if (!shared) self_pairs.emplace_back(a, b);
        }
}

double Feasibility::Model::radius(Body::Kind kind) const {
    return kind == Body::Kind::Platform ? scene->platform_radius : scene->link_radius;
}

int Feasibility::Model::layer(Body::Kind kind) const {
    switch (kind) {
        case Body::Kind::Proximal: return scene->layers.proximal;
        case Body::Kind::Distal: return scene->layers.distal;
        default: return scene->layers.platform;
    }
}

void detail::nearest_pairs(const Feasibility::Model& m, const Posture& q, double horizon, Proximity& obstacle,
                           Proximity& self) {
    obstacle = Proximity{};
    self = Proximity{};
    if (!m.scene) return;
    const Cores c = cores_of(q);
    const Body::Kind kinds[3] = {Body::Kind::Proximal, Body::Kind::Distal, Body::Kind::Platform};
    for (int kind = 0; kind < 3; ++kind) {
        const std::vector<int>& on_layer = m.obstacles_of_kind[kind];
        if (on_layer.empty()) continue;
        const int legs = kinds[kind] == Body::Kind::Platform ? 1 : 3;
        for (int leg = 0; leg < legs; ++leg) {
            const Body b{kinds[kind], leg};
            const double r = m.radius(b.kind);
            const Box body_box = envelope_of(c, b);
            auto consider = [&](int k) {
                // The boxes bound the distance from below: an obstacle that cannot be
                // nearer than the nearest so far is skipped, exactly.
                if (box_distance(body_box, m.boxes[k]) - r >= obstacle.distance) return;
                const double d = core_obstacle_distance(m, c, b, k) - r;
                if (d < obstacle.distance) obstacle = Proximity{d, b, k, Body{}};
            };
            if (!m.rtree) {
                for (int k : on_layer) consider(k);
                continue;
            }
            const double grow = r + horizon;
            const BgBox box(BgPoint(body_box.lo_x - grow, body_box.lo_y - grow),
                            BgPoint(body_box.hi_x + grow, body_box.hi_y + grow));
            const int layer = m.layer(b.kind);
            m.rtree->query(bgi::intersects(box), boost::make_function_output_iterator([&](const Feasibility::Model::Entry& e) {
                               if (m.scene->obstacles[e.second].on_layer(layer)) consider(e.second);
                           }));
            if (obstacle.distance > horizon) obstacle.distance = horizon;  // nothing nearer than the horizon
        }
    }
    for (const auto& pair : m.self_pairs) {
        const double d = core_body_distance(c, pair.first, pair.second) - m.radius(pair.first.kind) -
                         m.radius(pair.second.kind);
        if (d < self.distance) self = Proximity{d, pair.first, -1, pair.second};
    }
}

Feasibility::Feasibility(const Mechanism& mechanism, std::shared_ptr<const Scene> scene)
    : model_(std::make_shared<const Model>(mechanism, std::move(scene))) {}

bool Feasibility::active() const noexcept { return model_->limited || model_->scene; }
const Mechanism& Feasibility::mechanism() const noexcept { return model_->mechanism; }
const Scene* Feasibility::scene() const noexcept { return model_->scene.get(); }

FeasibilityReport Feasibility::check(const Pose& pose) const {
    Posture q;
    if (!inverse_kinematics(model_->mechanism, pose, q)) {
        FeasibilityReport r;
        r.reach = reachability(model_->mechanism, pose);
        r.cause = r.reach.describe();
        if (r.cause.empty()) r.cause = "the pose is not reachable";
        return r;
    }
    return check(q);
}

FeasibilityReport Feasibility::check(const Posture& q) const {
    FeasibilityReport r;
    r.reachable = true;
    if (model_->limited) r.violation = first_limit_violation(model_->mechanism, q);
    r.within_limits = !r.violation;
    detail::nearest_pairs(*model_, q, std::numeric_limits<double>::infinity(), r.obstacle, r.self);
    r.distance = std::min(r.obstacle.distance, r.self.distance);
    const double clearance = model_->scene ? model_->scene->clearance : 0.0;
    const bool obstacle_ok = !(r.obstacle.distance <= clearance), self_ok = !(r.self.distance <= clearance);
    r.collision_free = obstacle_ok && self_ok;
    if (r.violation) r.cause = r.violation->describe();
    else if (!obstacle_ok) r.cause = r.obstacle.describe(clearance);
    else if (!self_ok) r.cause = r.self.describe(clearance);
    return r;
}

bool Feasibility::feasible(const Posture& q) const { return within_limits(q) && collision_free(q); }

bool Feasibility::within_limits(const Posture& q) const {
    return !model_->limited || within_joint_limits(model_->mechanism, q);
}

bool Feasibility::collision_free(const Posture& q) const {
    if (!model_->scene) return true;
    Proximity obstacle, self;
    const double clearance = model_->scene->clearance;
    // Obstacles beyond the horizon are left out; any horizon above the clearance
    // keeps the answer exact.
    detail::nearest_pairs(*model_, q, clearance + 1e-6, obstacle, self);
    return obstacle.distance > clearance && self.distance > clearance;
}

}  // namespace vam
