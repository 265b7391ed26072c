#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <random>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/segment.hpp>

#include "sanitizers.hpp"
#include "test_support.hpp"
#include "vam/collision/feasibility.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "../../collision/src/distance_kernel.hpp"

namespace test_feasibility {

using namespace vam;

namespace {


double point_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - (a + t * d)).norm();
}

// Reference distance from a point to a filled obstacle, by the crossing-number rule
// and the edges: independent of the library's Boost.Geometry code.
double point_obstacle(const Vec2& p, const Obstacle& o) {
    if (o.shape == Obstacle::Shape::Circle) return std::max(0.0, (p - o.center).norm() - o.radius);
    bool inside = false;
    double d = 1e300;
    const auto& v = o.polygon;
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
        if ((v[i].y() > p.y()) != (v[j].y() > p.y()) &&
            p.x() < (v[j].x() - v[i].x()) * (p.y() - v[i].y()) / (v[j].y() - v[i].y()) + v[i].x())
            inside = !inside;
        d = std::min(d, point_segment(p, v[i], v[j]));
    }
    return inside ? 0.0 : d;
}

// Dense points of each body's core: links sampled along their segment, the platform
// over its filled triangle.
std::vector<std::pair<Body, Vec2>> body_points(const Posture& q, int n) {
    std::vector<std::pair<Body, Vec2>> pts;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k <= n; ++k) {
            const double t = static_cast<double>(k) / n;
            pts.push_back({{Body::Kind::Proximal, i}, q.a[i] + t * (q.b[i] - q.a[i])});
            pts.push_back({{Body::Kind::Distal, i}, q.b[i] + t * (q.c[i] - q.b[i])});
        }
    for (int u = 0; u <= n; ++u)
        for (int v = 0; u + v <= n; ++v) {
            const double s = static_cast<double>(u) / n, t = static_cast<double>(v) / n;
            pts.push_back({{Body::Kind::Platform, 0}, q.c[0] + s * (q.c[1] - q.c[0]) + t * (q.c[2] - q.c[0])});
        }
    return pts;
}

Obstacle random_obstacle(std::mt19937& rng) {
    std::uniform_real_distribution<double> ux(-1.0, 11.0), uy(-1.0, 9.5), ur(0.05, 1.0), ua(0.0, 2 * kPi);
    Obstacle o;
    const Vec2 c(ux(rng), uy(rng));
    if (rng() % 3 == 0) {
        o.shape = Obstacle::Shape::Circle;
        o.center = c;
        o.radius = ur(rng);
        return o;
    }
    // A star-shaped polygon about c: simple, possibly concave.
    const int n = 3 + static_cast<int>(rng() % 5);
    const double a0 = ua(rng);
    for (int k = 0; k < n; ++k) {
        const double a = a0 + 2 * kPi * k / n;
        const double r = ur(rng);
        o.polygon.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
    }
    return o;
}

std::shared_ptr<const Scene> scene_with(std::vector<Obstacle> obstacles, double link_radius = 0.01,
                                        double platform_radius = 0.0) {
    auto s = std::make_shared<Scene>();
    s->obstacles = std::move(obstacles);
    s->link_radius = link_radius;
    s->platform_radius = platform_radius;
    s->self_interference = false;
    return s;
}

// A thin wall: a 0.01 x `length` rectangle centred at c, long side along `along`.
Obstacle wall(const Vec2& c, const Vec2& along, double length, std::vector<int> layers) {
    const Vec2 u = along.normalized() * (0.5 * length), w = Vec2(-along.y(), along.x()).normalized() * 0.005;
    Obstacle o;
    o.polygon = {c - u - w, c + u - w, c + u + w, c - u + w};
    o.layers = std::move(layers);
    return o;
}

Posture posture_at(const Mechanism& m, const Pose& p) {
    Posture q;
    REQUIRE(inverse_kinematics(m, p, q));
    return q;
}

}  // namespace

TEST_CASE("body-obstacle distances agree with a dense independent reference on random poses") {
    const Mechanism m;
    std::mt19937 rng(2024);
    // Points per body of the reference; under the sanitizers, where the reference's loops
    // are most of the test's time, fewer (its tolerance, the spacing, grows with them).
    const int n = test::kSanitized ? 100 : 400;
    int compared = 0, overlapping = 0;
    for (const Pose& pose : test::random_reachable_poses(m, 60, 5)) {
        std::vector<Obstacle> obs;
        for (int k = 0; k < 3; ++k) obs.push_back(random_obstacle(rng));
        // Many obstacles exercise the R-tree path too.
        if (compared % 2 == 1)
            for (int k = 0; k < 20; ++k) obs.push_back(random_obstacle(rng));
        const auto scene = scene_with(obs, 0.05, 0.1);
        const Feasibility f(m, scene);
        const Posture q = posture_at(m, pose);
        const FeasibilityReport r = f.check(q);
        double ref = 1e300;
        for (const auto& bp : body_points(q, n)) {
            const double radius = bp.first.kind == Body::Kind::Platform ? 0.1 : 0.05;
            for (const Obstacle& o : scene->obstacles) ref = std::min(ref, point_obstacle(bp.second, o) - radius);
        }
        // The reference samples the bodies, so it can only overstate the distance, by
        // at most the sampling's spacing; overlaps are reported <= -radius by both.
        const double spacing = 6.0 / n;
        if (ref > 0.0) {
            CHECK(r.obstacle.distance <= ref + 1e-9);
            CHECK(r.obstacle.distance >= ref - spacing);
            CHECK(r.collision_free == (r.obstacle.distance > 0.0));
        } else {
            ++overlapping;
            CHECK(r.obstacle.distance <= 1e-9);
            CHECK_FALSE(r.collision_free);
            CHECK(r.cause.find("apart (clearance 0)") != std::string::npos);
        }
        ++compared;
    }
    CHECK(overlapping > 3);        // both cases occur
    CHECK(overlapping < compared - 3);
}

TEST_CASE("self-interference: non-adjacent bodies on one layer, adjacent ones never") {
    const Mechanism m;
    auto s = std::make_shared<Scene>();
    s->link_radius = 0.1;
    const Pose home{5.0, 2.8867513459481287, 0.0};
    const Feasibility f(m, s);
    const FeasibilityReport r = f.check(home);
    CHECK(r.feasible());
    // Adjacent bodies always touch at their joint, yet they are not tested.
    CHECK(r.self.distance > 0.0);
    // Every body on one layer: proximal and distal links of different legs are tested.
    auto flat = std::make_shared<Scene>(*s);
    flat->layers = {0, 0, 0};
    const FeasibilityReport rf = Feasibility(m, flat).check(home);
    CHECK(rf.self.distance <= r.self.distance);
    // The distance between two capsules (docs/conventions.md section 7): core distance minus both radii.
    const Posture q = posture_at(m, home);
    auto seg_seg = [](const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
        double best = 1e300;
        for (int k = 0; k <= 2000; ++k) {
            const double t = k / 2000.0;
            best = std::min({best, point_segment(a + t * (b - a), c, d), point_segment(c + t * (d - c), a, b)});
        }
        return best;
    };
    double expected = 1e300;
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) {
            expected = std::min(expected, seg_seg(q.a[i], q.b[i], q.a[j], q.b[j]) - 0.2);
            expected = std::min(expected, seg_seg(q.b[i], q.c[i], q.b[j], q.c[j]) - 0.2);
        }
    CHECK(r.self.distance == Approx(expected).margin(1e-3));
    auto off = std::make_shared<Scene>(*s);
    off->self_interference = false;
    CHECK(std::isinf(Feasibility(m, off).check(home).self.distance));
}

TEST_CASE("infeasible poses name their cause with the wording of docs/conventions.md section 7") {
    const Mechanism m;
    const Pose home{5.0, 2.8867513459481287, 0.0};
    const Posture q = posture_at(m, home);
    // A disc whose edge is 0.04 from distal link 2's capsule, with clearance 0.05.
    const Vec2 mid = 0.5 * (q.b[1] + q.c[1]);
    const Vec2 normal = Vec2(-(q.c[1] - q.b[1]).y(), (q.c[1] - q.b[1]).x()).normalized();
    Obstacle disc;
    disc.shape = Obstacle::Shape::Circle;
    disc.radius = 0.2;
    disc.center = mid + normal * (0.1 + 0.04 + 0.2);
    Obstacle far = disc;
    far.center = Vec2(-50, -50);
    auto s = std::make_shared<Scene>();
    s->obstacles = {far, far, disc};
    s->clearance = 0.05;
    s->layers = {0, 1, 2};
    const FeasibilityReport r = Feasibility(m, s).check(home);
    CHECK_FALSE(r.collision_free);
    CHECK(r.within_limits);
    CHECK(r.obstacle.obstacle == 2);
    CHECK(r.obstacle.distance == Approx(0.04).margin(1e-9));
    CHECK(r.cause == "distal link 2 and obstacle 3 are 0.04 apart (clearance 0.05)");
    // Overlap reads as a negative distance.
    auto deep = std::make_shared<Scene>(*s);
    deep->obstacles[2].center = mid + normal * 0.25;
    const FeasibilityReport rd = Feasibility(m, deep).check(home);
    CHECK(rd.obstacle.distance == Approx(-0.05).margin(1e-9));
    CHECK(rd.cause.find(" -0.05 apart") != std::string::npos);
    // Unreachable poses say so.
    CHECK(Feasibility(m, s).check(Pose{50, 50, 0}).cause.find("cannot reach") != std::string::npos);
}

TEST_CASE("the evaluator applies the scene: infeasible poses are invalid in every mode") {
    const Mechanism m;
    std::mt19937 rng(99);
    std::vector<Obstacle> obs;
    for (int k = 0; k < 6; ++k) obs.push_back(random_obstacle(rng));
    const auto scene = scene_with(obs, 0.1, 0.05);
    const ModeEvaluator plain(m), with_scene(m, {}, {}, scene);
    const Feasibility f(m, scene);
    int infeasible = 0;
    for (const Pose& pose : test::random_reachable_poses(m, 300, 8)) {
        const bool feasible = f.check(pose).feasible();
        infeasible += !feasible;
        const ModeSet expected = feasible ? plain.valid_modes(pose) : ModeSet{};
        CHECK(with_scene.valid_modes(pose) == expected);
        PoseEvaluation e;
        with_scene.evaluate(pose, e);
        CHECK(e.collision_free == feasible);
        CHECK(e.valid == expected);
        for (ActuatingMode mode : all_actuating_modes()) CHECK(with_scene.is_valid(pose, mode) == expected.contains(mode));
    }
    CHECK(infeasible > 10);
}

TEST_CASE("no tunnelling: a wall 0.01 wide across a motion is never stepped over") {
    const Mechanism m;
    struct Case {
        const char* name;
        Pose a, b;
        Body::Kind kind;
        int layer;
    };
    const double y0 = 2.8867513459481287;
    const Case cases[] = {
        {"proximal link, translation", {4.8, y0, 0.0}, {5.2, y0, 0.0}, Body::Kind::Proximal, 0},
        {"distal link, translation", {5.0, y0 - 0.2, 0.1}, {5.0, y0 + 0.2, 0.1}, Body::Kind::Distal, 1},
        {"platform, translation", {4.8, y0 - 0.2, 0.0}, {5.2, y0 + 0.2, 0.0}, Body::Kind::Platform, 2},
        {"platform, rotation alone", {5.0, y0, deg_to_rad(-10.0)}, {5.0, y0, deg_to_rad(10.0)}, Body::Kind::Platform, 2},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        const Pose mid = interpolate(c.a, c.b, 0.5);
        const Posture q = posture_at(m, mid), qa = posture_at(m, c.a);
        // The wall stands where the body's far point is halfway, across its path.
        Vec2 point, path;
        if (c.kind == Body::Kind::Proximal) {
            point = q.b[0];
            path = q.b[0] - qa.b[0];
        } else if (c.kind == Body::Kind::Distal) {
            point = 0.5 * (q.b[1] + q.c[1]);
            path = point - 0.5 * (qa.b[1] + qa.c[1]);
        } else {
            point = q.c[2];
            path = q.c[2] - qa.c[2];
        }
        const Vec2 across(-path.y(), path.x());
        const Obstacle w = wall(point, across, 0.05, {c.layer});
        const Feasibility f(m, scene_with({w}));
        REQUIRE(f.check(c.a).feasible());
        REQUIRE(f.check(c.b).feasible());
        REQUIRE_FALSE(f.check(mid).feasible());
        const MotionFeasibility mf = f.check_motion(c.a, c.b);
        CHECK_FALSE(mf.feasible);
        CHECK(mf.certified < 0.5);
        CHECK(mf.blocked);  // it enters the wall: not a graze
        // The same wall 0.3 beside the path lets the motion through, with few checks.
        // Beside the path, on the side away from P.
        const Vec2 away = across.normalized() * (across.dot(point - Vec2(mid.x, mid.y)) < 0.0 ? -1.0 : 1.0);
        const Obstacle beside = wall(point + 0.36 * away, across, 0.05, {c.layer});
        const Feasibility fb(m, scene_with({beside}));
        const MotionFeasibility ok = fb.check_motion(c.a, c.b);
        CHECK(ok.feasible);
        CHECK(ok.certified == 1.0);
        CHECK(ok.checks < 200);
        CHECK_FALSE(ok.blocked);
        // And a body on another layer ignores the wall.
        Obstacle other = w;
        other.layers = std::vector<int>{c.layer + 10};
        CHECK(Feasibility(m, scene_with({other})).check_motion(c.a, c.b).feasible);
    }
}

TEST_CASE("no tunnelling through a joint limit: a joint cannot leave and re-enter its interval between checks") {
    // The elbow of leg 1 along a motion: limit its interval to exclude a 0.02 degree band
    // that only the motion's middle crosses.
    const Mechanism free_mech;
    const double y0 = 2.8867513459481287;
    const Pose a{4.9, y0, 0.0}, b{5.1, y0, 0.0};
    auto elbow1 = [&](const Pose& p) {
        return rad_to_deg(joint_angles(free_mech, posture_at(free_mech, p)).elbow[0]);
    };
    const double ea = elbow1(a), emid = elbow1(interpolate(a, b, 0.5)), eb = elbow1(b);
    REQUIRE(std::abs(ea - eb) > 1.0);
    // [emid + 0.01, emid - 0.01 + 360] excludes the middle only.
    Geometry g;
    g.joint_limits.elbow[0] = AngleInterval{emid + 0.01, emid - 0.01 + 360.0};
    const Mechanism m(g);
    const Feasibility f(m, nullptr);
    REQUIRE(f.active());
    REQUIRE(f.check(a).feasible());
    REQUIRE(f.check(b).feasible());
    CHECK_FALSE(f.check_motion(a, b).feasible);
    g.joint_limits.elbow[0] = AngleInterval{std::min(ea, eb) - 1.0, std::max(ea, eb) + 1.0};
    CHECK(Feasibility(Mechanism(g), nullptr).check_motion(a, b).feasible);
}

// The hand-written distance kernel (collision/src/distance_kernel.hpp) against
// Boost.Geometry on random segments, triangles and polygons.
TEST_CASE("the distance kernel agrees with Boost.Geometry on random cases") {
    namespace bg = boost::geometry;
    using Pt = bg::model::d2::point_xy<double>;
    using Seg = bg::model::segment<Pt>;
    using Poly = bg::model::polygon<Pt, false, true>;
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    auto pt = [](const Vec2& v) { return Pt(v.x(), v.y()); };
    int zero = 0;
    for (int k = 0; k < 3000; ++k) {
        const Obstacle o = random_obstacle(rng);
        if (o.shape != Obstacle::Shape::Polygon) continue;
        Poly poly;
        for (const Vec2& v : o.polygon) poly.outer().push_back(pt(v));
        bg::correct(poly);
        const Vec2 c = o.polygon.front();
        const Vec2 a = c + Vec2(u(rng), u(rng)), b = c + Vec2(u(rng), u(rng));
        const double seg_kernel = detail::segment_polygon(a, b, o.polygon);
        const double seg_boost = bg::distance(Seg(pt(a), pt(b)), poly);
        CHECK(seg_kernel == Approx(seg_boost).margin(1e-12));
        zero += seg_kernel == 0.0;
        const std::array<Vec2, 3> tri{a, b, c + Vec2(u(rng), u(rng))};
        Poly tp;
        for (const Vec2& v : tri) tp.outer().push_back(pt(v));
        bg::correct(tp);
        CHECK(detail::triangle_polygon(tri, o.polygon) == Approx(static_cast<double>(bg::distance(tp, poly))).margin(1e-12));
        const Vec2 d = c + Vec2(u(rng), u(rng)), e = c + Vec2(u(rng), u(rng));
        CHECK(detail::segment_segment(a, b, d, e) == Approx(static_cast<double>(bg::distance(Seg(pt(a), pt(b)), Seg(pt(d), pt(e))))).margin(1e-12));
        CHECK(detail::triangle_point(tri, d) == Approx(static_cast<double>(bg::distance(pt(d), tp))).margin(1e-12));
        CHECK(detail::triangle_segment(tri, d, e) == Approx(static_cast<double>(bg::distance(Seg(pt(d), pt(e)), tp))).margin(1e-12));
    }
    CHECK(zero > 100);  // both overlapping and separate cases occur
}

TEST_CASE("a motion the walk accepts is feasible at every point of a dense sampling", "[tunnelling]") {
    const Mechanism m;
    std::mt19937 rng(77);
    std::uniform_real_distribution<double> step(-0.3, 0.3), turn(-0.2, 0.2);
    int accepted = 0, dense_feasible = 0;
    for (int scene_k = 0; scene_k < 8; ++scene_k) {
        std::vector<Obstacle> obs;
        for (int k = 0; k < 8; ++k) obs.push_back(random_obstacle(rng));
        auto s = std::make_shared<Scene>();
        s->obstacles = obs;
        s->link_radius = 0.05;
        s->clearance = 0.01;
        s->layers = {0, 0, 0};  // every pair of non-adjacent bodies is tested too
        const Feasibility f(m, s);
        for (const Pose& a : test::random_reachable_poses(m, 200, 100 + scene_k, 0.2)) {
            const Pose b{a.x + step(rng), a.y + step(rng), a.phi + turn(rng)};
            if (!f.check(a).feasible() || !f.check(b).feasible()) continue;
            bool all = true;
            for (int k = 0; k <= 1000 && all; ++k) all = f.check(interpolate(a, b, k / 1000.0)).feasible();
            dense_feasible += all;
            if (!f.check_motion(a, b).feasible) continue;
            ++accepted;
            CHECK(all);
        }
    }
    // Not so conservative that it refuses most feasible motions.
    CHECK(accepted > 0.7 * dense_feasible);
    CHECK(accepted > 50);
}

}  // namespace test_feasibility
