#include "vam/kinematics/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "collision_model.hpp"
#include "vam/kinematics/error.hpp"

namespace vam {
namespace {

namespace bg = boost::geometry;
using detail::BgBox;
using detail::BgPoint;
using detail::BgSegment;
using detail::to_bg;

double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

// The bodies' cores at a posture: segments for the links, the triangle for the platform.
struct Cores {
    std::array<BgSegment, 3> proximal, distal, edges;  // edges: C_iC_{i+1}
    std::array<Vec2, 3> tri;
};

Cores cores_of(const Posture& q) {
    Cores c;
    for (int i = 0; i < 3; ++i) {
        c.proximal[i] = BgSegment(to_bg(q.a[i]), to_bg(q.b[i]));
        c.distal[i] = BgSegment(to_bg(q.b[i]), to_bg(q.c[i]));
        c.edges[i] = BgSegment(to_bg(q.c[i]), to_bg(q.c[(i + 1) % 3]));
        c.tri[i] = q.c[i];
    }
    return c;
}

bool in_triangle(const std::array<Vec2, 3>& t, const Vec2& p) {
    const double d0 = cross(t[1] - t[0], p - t[0]), d1 = cross(t[2] - t[1], p - t[1]), d2 = cross(t[0] - t[2], p - t[2]);
    return (d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0);
}

Vec2 from_bg(const BgPoint& p) { return Vec2(p.x(), p.y()); }

// Distance from the platform triangle (filled) to a geometry `g` whose filled
// interior may contain the triangle or lie inside it: min over the edges, 0 when
// `inside` reports containment.
template <class G>
double triangle_distance(const Cores& c, const G& g, bool g_point_inside_triangle) {
    if (g_point_inside_triangle) return 0.0;
    double d = std::numeric_limits<double>::infinity();
    for (const BgSegment& e : c.edges) d = std::min(d, static_cast<double>(bg::distance(e, g)));
    return d;
}

// Core distance from a body to obstacle k: >= 0 for a polygon (0 when they meet),
// negative for a disc the core enters (minus the depth of its nearest point).
double core_obstacle_distance(const Feasibility::Model& m, const Cores& c, const Body& b, int k) {
    const Obstacle& o = m.scene->obstacles[k];
    if (o.shape == Obstacle::Shape::Circle) {
        const BgPoint centre = to_bg(o.center);
        double d;
        if (b.kind == Body::Kind::Platform)
            d = in_triangle(c.tri, o.center) ? 0.0 : triangle_distance(c, centre, false);
        else
            d = bg::distance(centre, b.kind == Body::Kind::Proximal ? c.proximal[b.leg] : c.distal[b.leg]);
        return d - o.radius;
    }
    const detail::BgPolygon& poly = m.polygons[k];
    if (b.kind == Body::Kind::Platform) {
        // A triangle containing the polygon has a polygon vertex inside it.
        // A triangle inside the polygon meets it along its edges (bg::distance is 0 then).
        return triangle_distance(c, poly, in_triangle(c.tri, o.polygon.front()));
    }
    return bg::distance(b.kind == Body::Kind::Proximal ? c.proximal[b.leg] : c.distal[b.leg], poly);
}

const BgSegment& segment_of(const Cores& c, const Body& b) {
    return b.kind == Body::Kind::Proximal ? c.proximal[b.leg] : c.distal[b.leg];
}

double core_body_distance(const Cores& c, const Body& a, const Body& b) {
    if (b.kind == Body::Kind::Platform) {
        const BgSegment& s = segment_of(c, a);
        return triangle_distance(c, s, in_triangle(c.tri, from_bg(s.first)));
    }
    return bg::distance(segment_of(c, a), segment_of(c, b));
}

BgBox envelope_of(const Cores& c, const Body& b) {
    BgBox box;
    if (b.kind == Body::Kind::Platform) {
        bg::envelope(c.edges[0], box);
        bg::expand(box, c.edges[1].second);
    } else {
        bg::envelope(segment_of(c, b), box);
    }
    return box;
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
        polygons.push_back(o.shape == Obstacle::Shape::Polygon ? detail::make_polygon(o.polygon) : detail::BgPolygon{});
        for (int kind = 0; kind < 3; ++kind)
            if (o.on_layer(layer(kinds[kind]))) obstacles_of_kind[kind].push_back(static_cast<int>(k));
    }
    if (scene->obstacles.size() > detail::kRtreeThreshold) {
        std::vector<Entry> entries;
        for (std::size_t k = 0; k < scene->obstacles.size(); ++k) {
            const Obstacle& o = scene->obstacles[k];
            BgBox box;
            if (o.shape == Obstacle::Shape::Polygon) {
                bg::envelope(polygons[k], box);
            } else {
                box = BgBox(BgPoint(o.center.x() - o.radius, o.center.y() - o.radius),
                            BgPoint(o.center.x() + o.radius, o.center.y() + o.radius));
            }
            entries.emplace_back(box, static_cast<int>(k));
        }
        rtree = std::make_unique<bgi::rtree<Entry, bgi::quadratic<16>>>(entries);  // packed construction
    }
    if (!scene->self_interference) return;
    // Pairs that share no joint (SPEC section 7): A_iB_i-B_iC_i share B_i and every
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
            auto consider = [&](int k) {
                const double d = core_obstacle_distance(m, c, b, k) - r;
                if (d < obstacle.distance) obstacle = Proximity{d, b, k, Body{}};
            };
            if (!m.rtree) {
                for (int k : on_layer) consider(k);
                continue;
            }
            BgBox box = envelope_of(c, b);
            const double grow = r + horizon;
            box.min_corner() = BgPoint(box.min_corner().x() - grow, box.min_corner().y() - grow);
            box.max_corner() = BgPoint(box.max_corner().x() + grow, box.max_corner().y() + grow);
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
