// Forward kinematics and tracking (docs/forward-kinematics.md), checked against what
// does not come from the solver: the inverse kinematics, random poses, an independent
// sweep over phi, and paths built from poses.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/forward_kinematics.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/jacobian.hpp"

namespace test_forward_kinematics {

using namespace vam;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Unequal links, a scalene base and a platform whose operation point is off its centre.
Geometry other_geometry() {
    Geometry g;
    g.base_points = {Vec2(0.0, 0.0), Vec2(12.0, 1.0), Vec2(4.0, 9.0)};
    g.platform_points = {Vec2(-2.0, -1.0), Vec2(3.0, -0.5), Vec2(0.5, 2.5)};
    g.proximal_lengths = {3.5, 2.5, 4.0};
    g.distal_lengths = {2.8, 3.6, 3.0};
    return g;
}

std::vector<Geometry> test_geometries() {
    std::vector<Geometry> out;
    for (Geometry g : {Geometry(), other_geometry()}) {
        g.drive = DriveModel::Relative;
        out.push_back(g);
        g.drive = DriveModel::Parallelogram;
        out.push_back(g);
    }
    return out;
}

std::string describe(const Geometry& g) {
    return std::string(g.base_points[1].y() == 0.0 ? "paper" : "other") + " geometry, " + to_string(g.drive) +
           " drive, working mode " + g.working_mode.str();
}

WorkingMode working_mode_number(int k) {
    WorkingMode w;
    for (int i = 0; i < 3; ++i) w.sign[i] = ((k >> i) & 1) ? -1 : +1;
    return w;
}

Reading reading_at(const Mechanism& m, const Pose& pose, ActuatingMode mode) {
    Posture q;
    REQUIRE(inverse_kinematics(m, pose, q));
    return {mode, actuated_joints(m, q, mode)};
}

double angle_gap(double a, double b) { return std::abs(shortest_angle(a, b)); }

// The test's own check of a solution: the library's inverse kinematics in the
// solution's working mode gives the reading back.
void require_reproduces(const Mechanism& m, const Reading& r, const ForwardSolution& s) {
    Posture q;
    REQUIRE(inverse_kinematics(m, s.pose, s.working_mode, q));
    const auto back = actuated_joints(m, q, r.mode);
    for (int i = 0; i < 3; ++i) REQUIRE(angle_gap(back[i], r.q[i]) <= 1e-9);
}

// The independent count: with phi fixed, C_1 lies on circle 1 and on circle 2 moved by
// -R(phi)(c_2 - c_1); each of their (up to two) intersections gives C_3, whose
// distance to circle 3's centre minus its radius is the residual. Over phi the two
// branches join where the circles touch, so each closed loop of branches is swept and
// its sign changes counted, with a local search where |residual| dips without a sign
// change (two roots between samples).
struct Circle {
    Vec2 m;
    double r;
};

std::array<Circle, 3> circles_of(const Geometry& g, const Reading& reading) {
    std::array<Circle, 3> out;
    for (int i = 0; i < 3; ++i) {
        const double l1 = g.proximal_lengths[i], l2 = g.distal_lengths[i], q = reading.q[i];
        const Vec2 u(std::cos(q), std::sin(q));
        if (!reading.mode.drives_delta(i)) out[i] = {g.base_points[i] + l1 * u, l2};
        else if (g.drive == DriveModel::Relative) out[i] = {g.base_points[i], std::abs(l1 + l2 * std::polar(1.0, q))};
        else out[i] = {g.base_points[i] + l2 * u, l1};
    }
    return out;
}

class Sweep {
public:
    Sweep(const Geometry& g, const Reading& r) : g_(g), c_(circles_of(g, r)) {}

    // Half-width squared of the intersection (negative: the circles do not meet).
    double h_sq(double phi) const {
        double d;
        Vec2 e;
        return chord(phi, d, e);
    }
    // Residual on branch sigma (+1 / -1), with h clamped at 0.
    double residual(double phi, int sigma) const {
        double d;
        Vec2 e;
        const double hh = chord(phi, d, e);
        const double a = (d * d + c_[0].r * c_[0].r - c_[1].r * c_[1].r) / (2.0 * d);
        const double h = std::sqrt(std::max(0.0, hh));
        const Vec2 c1 = c_[0].m + a * e + sigma * h * Vec2(-e.y(), e.x());
        const Vec2 c3 = c1 + rot(phi, g_.platform_points[2] - g_.platform_points[0]);
        return (c3 - c_[2].m).norm() - c_[2].r;
    }

    int count(int samples) const {
        const double step = 2.0 * kPi / samples;
        std::vector<double> phi(samples), hh(samples);
        for (int k = 0; k < samples; ++k) {
            phi[k] = -kPi + step * (k + 0.5);
            hh[k] = h_sq(phi[k]);
        }
        int first_out = -1;
        for (int k = 0; k < samples && first_out < 0; ++k)
            if (hh[k] < 0.0) first_out = k;
        int roots = 0;
        if (first_out < 0) {  // the circles meet at every phi: two periodic branches
            for (int sigma : {+1, -1}) {
                std::vector<double> loop;
                for (int k = 0; k < samples; ++k) loop.push_back(residual(phi[k], sigma));
                roots += loop_sign_changes(loop, phi, sigma, true);
            }
            return roots;
        }
        // Walk once round from a sample where they do not meet. Each run of meeting
        // samples is one loop: branch + forward, branch - back, joined where the
        // circles touch. Where h^2 peaks between samples without reaching zero at
        // them, a golden-section search finds islands narrower than a step.
        for (int offset = 1; offset <= samples; ++offset) {
            const int k0 = (first_out + offset) % samples;
            const int before = (k0 + samples - 1) % samples, after = (k0 + 1) % samples;
            if (hh[k0] < 0.0) {
                if (!(hh[k0] >= hh[before] && hh[k0] >= hh[after])) continue;
                double a = phi[k0] - step, b = phi[k0] + step;
                for (int it = 0; it < 80; ++it) {
                    const double x1 = a + 0.382 * (b - a), x2 = a + 0.618 * (b - a);
                    if (h_sq(x1) > h_sq(x2)) b = x2;
                    else a = x1;
                }
                const double top = 0.5 * (a + b);
                if (h_sq(top) < 0.0) continue;
                const double start = tangency(phi[k0] - step, top), end = tangency(phi[k0] + step, top);
                std::vector<double> inside;
                for (int j = 1; j < 64; ++j) inside.push_back(start + (end - start) * j / 64.0);
                roots += island_roots(start, end, inside);
                continue;
            }
            if (hh[before] >= 0.0) continue;
            std::vector<double> inside;
            for (int k = k0; hh[k] >= 0.0; k = (k + 1) % samples) inside.push_back(phi[k]);
            // Unwrap the run's angles so that they increase through +-pi.
            for (std::size_t j = 1; j < inside.size(); ++j)
                while (inside[j] < inside[j - 1]) inside[j] += 2.0 * kPi;
            const double start = tangency(inside.front() - step, inside.front());
            const double end = tangency(inside.back() + step, inside.back());
            roots += island_roots(start, end, inside);
        }
        return roots;
    }

private:
    static Vec2 rot(double phi, const Vec2& v) {
        return Vec2(std::cos(phi) * v.x() - std::sin(phi) * v.y(), std::sin(phi) * v.x() + std::cos(phi) * v.y());
    }
    double chord(double phi, double& d, Vec2& e) const {
        const Vec2 n = c_[1].m - rot(phi, g_.platform_points[1] - g_.platform_points[0]);
        const Vec2 v = n - c_[0].m;
        d = v.norm();
        e = v / d;
        const double a = (d * d + c_[0].r * c_[0].r - c_[1].r * c_[1].r) / (2.0 * d);
        return c_[0].r * c_[0].r - a * a;
    }
    // The roots on one loop: branch + from the tangency at `start` through `inside`
    // to the tangency at `end`, and branch - back.
    int island_roots(double start, double end, const std::vector<double>& inside) const {
        std::vector<double> values, angles;
        std::vector<int> branch;
        auto add = [&](double a, int sigma) {
            angles.push_back(a);
            branch.push_back(sigma);
            values.push_back(residual(a, sigma == 0 ? +1 : sigma));
        };
        add(start, 0);  // where the branches join: on both
        for (double a : inside) add(a, +1);
        add(end, 0);
        for (auto it = inside.rbegin(); it != inside.rend(); ++it) add(*it, -1);
        return loop_sign_changes(values, angles, branch);
    }
    // The phi between `inside` (meeting) and `outside` where the circles touch.
    double tangency(double outside, double inside) const {
        if (h_sq(outside) >= 0.0) std::swap(outside, inside);
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (outside + inside);
            (h_sq(mid) >= 0.0 ? inside : outside) = mid;
        }
        return inside;
    }
    int loop_sign_changes(const std::vector<double>& v, const std::vector<double>& angles, const std::vector<int>& sigma,
                          bool periodic = false) const {
        const int n = static_cast<int>(v.size());
        int changes = 0;
        for (int k = 0; k < n; ++k) {
            const int next = (k + 1) % n;
            if ((v[k] < 0.0) != (v[next] < 0.0)) ++changes;
            // A dip towards zero between two samples of one branch without a sign change.
            const int prev = (k + n - 1) % n;
            if ((v[prev] < 0.0) != (v[k] < 0.0) || (v[next] < 0.0) != (v[k] < 0.0)) continue;
            if (!(std::abs(v[k]) < std::abs(v[prev]) && std::abs(v[k]) <= std::abs(v[next]))) continue;
            double a = angles[prev], b = angles[next];
            if (periodic && k == 0) a -= 2.0 * kPi;
            if (periodic && k == n - 1) b += 2.0 * kPi;
            const double sign = v[k] < 0.0 ? -1.0 : 1.0;
            if (sigma[k] != 0) {
                if ((sigma[prev] != 0 && sigma[prev] != sigma[k]) || (sigma[next] != 0 && sigma[next] != sigma[k])) continue;
                changes += dip_crosses(a, b, sigma[k], sign) ? 2 : 0;
            } else {  // at a junction: the dip may lie on either branch
                changes += dip_crosses(a, angles[k], sigma[prev], sign) ? 2 : 0;
                changes += dip_crosses(angles[k], b, sigma[next], sign) ? 2 : 0;
            }
        }
        return changes;
    }
    // Whether sign * residual on branch sigma, minimised over [a, b] by golden
    // section, goes below zero.
    bool dip_crosses(double a, double b, int sigma, double sign) const {
        if (sigma == 0) return false;
        for (int it = 0; it < 80; ++it) {
            const double x1 = a + 0.382 * (b - a), x2 = a + 0.618 * (b - a);
            if (sign * residual(x1, sigma) < sign * residual(x2, sigma)) b = x2;
            else a = x1;
        }
        return sign * residual(0.5 * (a + b), sigma) < 0.0;
    }
    int loop_sign_changes(const std::vector<double>& v, const std::vector<double>& angles, int sigma,
                          bool periodic) const {
        return loop_sign_changes(v, angles, std::vector<int>(v.size(), sigma), periodic);
    }

    const Geometry& g_;
    std::array<Circle, 3> c_;
};

// A straight motion of `rows` + 1 poses, reachable throughout, away from serial
// singularities, along which det A of `mode` changes sign exactly once (at row
// `crossing`): a forward singularity crossed.
struct Crossing {
    std::vector<Pose> poses;
    int crossing = -1;
};

Crossing crossing_motion(const Mechanism& m, ActuatingMode mode, int rows, unsigned seed) {
    std::mt19937 rng(seed);
    for (int attempt = 0; attempt < 10000; ++attempt) {
        const Pose a = test::random_reachable_poses(m, 1, rng(), 0.1)[0];
        std::uniform_real_distribution<double> turn(-0.5, 0.5);
        const Pose b{a.x + turn(rng), a.y + turn(rng), a.phi + turn(rng)};
        Crossing c;
        double previous = 0.0;
        bool ok = true;
        for (int k = 0; k <= rows && ok; ++k) {
            const Pose p = interpolate(a, b, static_cast<double>(k) / rows);
            Posture q;
            if (!inverse_kinematics(m, p, q) || singularity_report(m, q, mode, 1.0).serial < 0.05) {
                ok = false;
                break;
            }
            const double det = direct_jacobian(m, q, mode).determinant();
            if (k > 0 && (det < 0.0) != (previous < 0.0)) {
                if (c.crossing >= 0) ok = false;
                c.crossing = k;
            }
            previous = det;
            c.poses.push_back(p);
        }
        if (ok && c.crossing > rows / 4 && c.crossing < 3 * rows / 4) return c;
    }
    return {};
}

}  // namespace

TEST_CASE("a random pose is among the solutions of its own readings") {
    int checked = 0;
    for (const Geometry& base : test_geometries()) {
        for (int w = 0; w < 8; ++w) {
            Geometry g = base;
            g.working_mode = working_mode_number(w);
            const Mechanism m(g);
            const double rho = m.characteristic_length();
            std::mt19937 rng(100 + w);
            for (const Pose& pose : test::random_reachable_poses(m, 150, 7 * w + (g.drive == DriveModel::Relative), 0.02)) {
                const ActuatingMode mode = ActuatingMode::from_number(1 + static_cast<int>(rng() % 8));
                Posture q;
                REQUIRE(inverse_kinematics(m, pose, q));
                // Where the readings barely determine the pose, 1e-9 in the readings is more in the pose.
                if (singularity_report(m, q, mode, rho).parallel < 1e-3) continue;
                const Reading r{mode, actuated_joints(m, q, mode)};
                const ForwardResult result = forward_kinematics(m, r);
                INFO(describe(g) << ", mode " << mode.number() << ", pose (" << pose.x << ", " << pose.y << ", "
                                 << pose.phi << ")");
                REQUIRE(result.solutions.size() <= 6);
                double nearest = std::numeric_limits<double>::infinity();
                WorkingMode nearest_mode;
                for (const ForwardSolution& s : result.solutions) {
                    require_reproduces(m, r, s);
                    const double d = pose_distance(s.pose, pose, rho);
                    if (d < nearest) {
                        nearest = d;
                        nearest_mode = s.working_mode;
                    }
                }
                CHECK(nearest <= 1e-9);
                CHECK(nearest_mode == g.working_mode);
                ++checked;
            }
        }
    }
    CHECK(checked > 4000);
}

TEST_CASE("each solution reports the indices of its own working mode") {
    for (const Geometry& g : test_geometries()) {
        const Mechanism m(g);
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> angle(-kPi, kPi);
        int solutions = 0;
        for (int k = 0; k < 400; ++k) {
            const Reading r{ActuatingMode::from_number(1 + k % 8), {angle(rng), angle(rng), angle(rng)}};
            for (const ForwardSolution& s : forward_kinematics(m, r).solutions) {
                // The same indices through a mechanism built in the solution's working mode.
                Geometry gs = g;
                gs.working_mode = s.working_mode;
                const Mechanism ms(gs);
                const ModeIndices expected = ModeEvaluator(ms).evaluate(s.pose, r.mode);
                CHECK(s.inv_kappa == Approx(expected.inv_kappa).margin(1e-12));
                CHECK(s.psi_deg == Approx(expected.psi_deg()).margin(1e-9));
                Posture q;
                REQUIRE(inverse_kinematics(ms, s.pose, q));
                CHECK(s.parallel_singularity ==
                      Approx(singularity_report(ms, q, r.mode, ms.characteristic_length()).parallel).margin(1e-12));
                CHECK(s.residual <= 1e-9);
                const auto again = forward_solution(m, r, s.pose, s.working_mode);
                REQUIRE(again.has_value());
                CHECK(again->inv_kappa == s.inv_kappa);
                ++solutions;
            }
        }
        CHECK(solutions > 100);
    }
}

TEST_CASE("the solution count equals that of an independent sweep in phi on 10000 readings") {
    const std::vector<Geometry> geometries = test_geometries();
    std::vector<Mechanism> mechanisms;
    for (const Geometry& g : geometries) mechanisms.emplace_back(g);
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    std::array<int, 7> histogram{};
    int mismatches = 0;
    std::ostringstream report;
    for (int k = 0; k < 10000; ++k) {
        const Mechanism& m = mechanisms[k % mechanisms.size()];
        const ActuatingMode mode = ActuatingMode::from_number(1 + static_cast<int>(rng() % 8));
        Reading r{mode, {angle(rng), angle(rng), angle(rng)}};
        if (k % 2) {  // half from reachable poses, so that most have solutions
            const Pose pose = test::random_reachable_poses(m, 1, static_cast<unsigned>(k), 0.0)[0];
            r = reading_at(m, pose, mode);
        }
        const ForwardResult result = forward_kinematics(m, r);
        const int swept = Sweep(m.geometry(), r).count(2000);
        if (static_cast<int>(result.solutions.size()) != swept) {
            ++mismatches;
            report.precision(17);
            report << "reading " << k << ": " << describe(m.geometry()) << ", mode " << mode.number() << ", q = ("
                   << r.q[0] << ", " << r.q[1] << ", " << r.q[2] << "): forward kinematics " << result.solutions.size()
                   << " (near singularity " << result.near_singularity << ", min separation " << result.min_separation
                   << "), sweep " << swept << "\n";
        }
        for (const ForwardSolution& s : result.solutions) require_reproduces(m, r, s);
        ++histogram[std::min<std::size_t>(6, result.solutions.size())];
    }
    INFO(report.str());
    CHECK(mismatches == 0);
    // The readings are not all of one kind: none, two, four and six solutions occur.
    CHECK(histogram[0] > 0);
    CHECK(histogram[2] > 0);
    CHECK(histogram[4] > 0);
    CHECK(histogram[6] > 0);
}

TEST_CASE("the working-mode filter keeps exactly the solutions in that working mode") {
    const Mechanism m;
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (int k = 0; k < 300; ++k) {
        const Reading r{ActuatingMode::from_number(1 + k % 8), {angle(rng), angle(rng), angle(rng)}};
        const ForwardResult all = forward_kinematics(m, r);
        for (int w = 0; w < 8; ++w) {
            ForwardOptions o;
            o.working_mode = working_mode_number(w);
            const ForwardResult some = forward_kinematics(m, r, o);
            std::size_t expected = 0;
            for (const ForwardSolution& s : all.solutions) expected += s.working_mode == *o.working_mode;
            CHECK(some.solutions.size() == expected);
            for (const ForwardSolution& s : some.solutions) CHECK(s.working_mode == *o.working_mode);
        }
    }
}

TEST_CASE("the batch gives each reading the solutions of a single call") {
    const Mechanism m(other_geometry());
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    std::vector<Reading> readings;
    for (int k = 0; k < 1000; ++k) readings.push_back({ActuatingMode::from_number(1 + k % 8), {angle(rng), angle(rng), angle(rng)}});
    for (int threads : {1, 2}) {
        const ForwardBatch batch = forward_kinematics(m, readings, ForwardOptions{}, threads);
        REQUIRE(batch.offsets.size() == readings.size() + 1);
        REQUIRE(batch.near_singularity.size() == readings.size());
        for (std::size_t k = 0; k < readings.size(); ++k) {
            const ForwardResult one = forward_kinematics(m, readings[k]);
            REQUIRE(batch.offsets[k + 1] - batch.offsets[k] == one.solutions.size());
            for (std::size_t s = 0; s < one.solutions.size(); ++s) {
                const ForwardSolution& b = batch.solutions[batch.offsets[k] + s];
                CHECK(b.pose.x == one.solutions[s].pose.x);
                CHECK(b.pose.phi == one.solutions[s].pose.phi);
            }
            CHECK((batch.near_singularity[k] != 0) == one.near_singularity);
        }
    }
}

TEST_CASE("two solutions merging at a forward singularity are reported") {
    // Along a motion whose det A changes sign the readings fold back: near the crossing
    // two solutions lie close together and the flag is raised.
    const Mechanism m;
    const double rho = m.characteristic_length();
    for (int n : {1, 5, 8}) {
        const ActuatingMode mode = ActuatingMode::from_number(n);
        const Crossing c = crossing_motion(m, mode, 2000, 40 + n);
        REQUIRE(c.crossing > 0);
        const ForwardResult r = forward_kinematics(m, reading_at(m, c.poses[c.crossing], mode));
        INFO("mode " << n);
        CHECK(r.near_singularity);
        CHECK(r.min_parallel_singularity < 1e-2);
        CHECK(r.min_separation < 0.01 * rho);
        // Far from it the flag is down.
        const ForwardResult far = forward_kinematics(m, reading_at(m, c.poses[c.crossing / 4], mode));
        CHECK(far.min_separation > 0.01 * rho);
    }
}

namespace {

// A closed path of `rows` poses about `centre`, each row read in a mode valid there (the
// previous row's while it stays valid), with a forced switch at the middle row (the
// pose held, the clutches changed). Empty when some pose has no valid mode.
struct TrackPath {
    std::vector<Pose> poses;
    std::vector<Reading> readings;
    int switches = 0;
};

TrackPath valid_path(const Mechanism& m, const Pose& centre, double size, int rows) {
    const ModeEvaluator ev(m);
    TrackPath path;
    std::optional<ActuatingMode> mode;
    for (int k = 0; k < rows; ++k) {
        const double s = 2.0 * kPi * k / rows;
        const Pose p{centre.x + size * std::cos(3.0 * s), centre.y + size * std::sin(2.0 * s),
                     centre.phi + 0.3 * std::sin(s)};
        const bool force = k == rows / 2;
        if (!mode || !ev.is_valid(p, *mode) || force) {
            std::optional<ActuatingMode> next;
            for (const ActuatingMode c : all_actuating_modes())
                if (ev.is_valid(p, c) && (!force || !mode || c != *mode)) {
                    next = c;
                    break;
                }
            if (!next) return {};
            if (force && mode) {  // the switch: the same pose in the old mode, then the new one
                path.poses.push_back(p);
                path.readings.push_back(reading_at(m, p, *mode));
            }
            path.switches += mode.has_value();
            mode = next;
        }
        path.poses.push_back(p);
        path.readings.push_back(reading_at(m, p, *mode));
    }
    return path;
}

}  // namespace

TEST_CASE("tracking gives back a path read through a mode switch") {
    int tracked_paths = 0;
    for (const Geometry& base : test_geometries()) {
        for (int w : {0, 2}) {  // "+++" and "+-+"
            Geometry g = base;
            g.working_mode = working_mode_number(w);
            const Mechanism m(g);
            const double rho = m.characteristic_length();
            const ModeEvaluator ev(m);
            std::mt19937 rng(3 + w);
            int found = 0;
            for (int attempt = 0; attempt < 400 && found < 2; ++attempt) {
                const Box2 box = m.reachable_box();
                std::uniform_real_distribution<double> ux(box.lo.x(), box.hi.x()), uy(box.lo.y(), box.hi.y()),
                    uphi(-kPi, kPi);
                const Pose centre{ux(rng), uy(rng), uphi(rng)};
                if (ev.valid_modes(centre).empty()) continue;
                const TrackPath path = valid_path(m, centre, 0.3, 1500);
                if (path.poses.empty()) continue;
                ++found;
                INFO(describe(g) << ", centre (" << centre.x << ", " << centre.y << ", " << centre.phi << ")");
                REQUIRE(path.switches >= 1);
                const TrackingResult r = track_forward(m, path.poses[0], path.readings);
                INFO(r.message);
                REQUIRE(r.status == TrackStatus::Ok);
                REQUIRE(r.poses.size() == path.poses.size());
                double worst = 0.0;
                for (std::size_t k = 0; k < r.poses.size(); ++k) {
                    worst = std::max(worst, pose_distance(r.poses[k].pose, path.poses[k], rho));
                    CHECK(r.poses[k].working_mode == g.working_mode);
                }
                CHECK(worst <= 1e-9);
                ++tracked_paths;
            }
        }
    }
    CHECK(tracked_paths >= 12);
}

TEST_CASE("each tracked pose is the full solve's solution nearest the previous pose") {
    const Mechanism m(other_geometry());
    const ModeEvaluator ev(m);
    const double rho = m.characteristic_length();
    std::mt19937 rng(17);
    int compared = 0;
    for (int attempt = 0; attempt < 400 && compared < 3; ++attempt) {
        const Box2 box = m.reachable_box();
        std::uniform_real_distribution<double> ux(box.lo.x(), box.hi.x()), uy(box.lo.y(), box.hi.y()), uphi(-kPi, kPi);
        const Pose centre{ux(rng), uy(rng), uphi(rng)};
        if (ev.valid_modes(centre).empty()) continue;
        const TrackPath path = valid_path(m, centre, 0.5, 120);  // coarse rows
        if (path.poses.empty()) continue;
        ForwardTracker tracker(m, path.poses[0], path.readings[0]);
        for (std::size_t k = 1; k < path.readings.size(); ++k) {
            const Pose previous = tracker.current().pose;
            const TrackStatus status = tracker.update(path.readings[k]);
            const ForwardResult all = forward_kinematics(m, path.readings[k]);
            std::vector<double> d;
            for (const ForwardSolution& s : all.solutions) d.push_back(pose_distance(previous, s.pose, rho));
            std::sort(d.begin(), d.end());
            REQUIRE_FALSE(d.empty());
            if (status == TrackStatus::Ok) {
                CHECK(pose_distance(previous, tracker.current().pose, rho) == Approx(d[0]).margin(1e-9));
                CHECK((d.size() < 2 || d[1] > 3.0 * d[0]));
            } else {  // refused: the rule says why
                CHECK((d[0] > 0.25 * rho || (d.size() > 1 && d[1] <= 3.0 * d[0])));
                break;
            }
        }
        ++compared;
    }
    CHECK(compared == 3);
}

TEST_CASE("tracking refuses a path that crosses a forward singularity and names the row") {
    const double rho = Mechanism().characteristic_length();
    for (const Geometry& g : test_geometries()) {
        const Mechanism m(g);
        for (int n : {1, 4, 8}) {
            const ActuatingMode mode = ActuatingMode::from_number(n);
            const Crossing c = crossing_motion(m, mode, 600, 60 + n);
            REQUIRE(c.crossing > 0);
            std::vector<Reading> readings;
            for (const Pose& p : c.poses) readings.push_back(reading_at(m, p, mode));
            const TrackingResult r = track_forward(m, c.poses[0], readings);
            INFO(describe(g) << ", mode " << n << ", crossing at row " << c.crossing << ": " << r.message);
            CHECK(r.status != TrackStatus::Ok);
            CHECK(r.failed_row > 0);
            CHECK(r.failed_row <= static_cast<std::size_t>(c.crossing) + 1);
            CHECK(r.message.find("row " + std::to_string(r.failed_row + 1) + ":") == 0);
            REQUIRE(r.poses.size() == r.failed_row);
            for (std::size_t k = 0; k < r.poses.size(); ++k)
                CHECK(pose_distance(r.poses[k].pose, c.poses[k], rho) <= 1e-9);
        }
    }
}

TEST_CASE("tracking refuses a reading with no nearby solution and names the row") {
    const Mechanism m;
    const ActuatingMode mode = ActuatingMode::from_number(1);
    std::vector<Reading> readings;
    Pose start{5.0, 2.887, 0.2};
    for (int k = 0; k < 10; ++k) readings.push_back(reading_at(m, Pose{5.0 + 0.01 * k, 2.887, 0.2}, mode));
    readings.push_back(reading_at(m, Pose{6.5, 3.5, 0.6}, mode));  // a jump
    const TrackingResult r = track_forward(m, start, readings);
    CHECK(r.status == TrackStatus::NoNearbySolution);
    CHECK(r.failed_row == 10);
    CHECK(r.message.find("row 11:") == 0);
    CHECK(r.poses.size() == 10);
    CHECK(r.message.find("no nearby solution") != std::string::npos);
}

TEST_CASE("bad forward kinematics input is refused naming the field") {
    const Mechanism m;
    auto field_of = [](auto&& f) -> std::string {
        try {
            f();
        } catch (const Error& e) {
            CHECK(e.kind() == Error::Kind::InvalidInput);
            CHECK_FALSE(e.reason().empty());
            return e.field();
        }
        return "(accepted)";
    };
    const ActuatingMode mode = ActuatingMode::from_number(3);
    CHECK(field_of([&] { forward_kinematics(m, mode, {0.1, kNaN, 0.2}); }) == "q2");
    CHECK(field_of([&] { forward_kinematics(m, mode, {std::numeric_limits<double>::infinity(), 0.0, 0.2}); }) == "q1");
    CHECK(field_of([&] { Reading::from(9, {0.0, 0.0, 0.0}); }) == "mode");
    CHECK(field_of([&] { Reading::from(0, {0.0, 0.0, 0.0}); }) == "mode");
    CHECK(field_of([&] { Reading::from(2, {0.0, 0.0, kNaN}); }) == "q3");
    CHECK(field_of([&] { Reading::from(2, {0.0, 0.0, 1.0}); }) == "(accepted)");
    ForwardOptions o;
    o.tolerance = -1.0;
    CHECK(field_of([&] { forward_kinematics(m, mode, {0.0, 0.0, 0.0}, o); }) == "tolerance");
    o = {};
    o.index.normalizing_length = kNaN;
    CHECK(field_of([&] { forward_kinematics(m, mode, {0.0, 0.0, 0.0}, o); }) == "normalizing length");
    std::vector<Reading> readings(4, reading_at(m, Pose{5.0, 2.887, 0.2}, mode));
    readings[3].q[0] = kNaN;
    CHECK(field_of([&] { forward_kinematics(m, readings); }) == "readings[3].q1");
    CHECK(field_of([&] { track_forward(m, Pose{5.0, 2.887, 0.2}, readings); }) == "readings[3].q1");
    CHECK(field_of([&] { track_forward(m, Pose{5.0, 2.887, 0.2}, {}); }) == "readings");
    readings[3] = readings[0];
    CHECK(field_of([&] { track_forward(m, Pose{5.0, 2.887, 0.2}, readings); }) == "(accepted)");
    CHECK(field_of([&] { track_forward(m, Pose{5.0, 2.9, 0.2}, readings); }) == "start");
    CHECK(field_of([&] { track_forward(m, Pose{kNaN, 2.887, 0.2}, readings); }) == "start.x");
    TrackingOptions t;
    t.ambiguity_ratio = 0.5;
    CHECK(field_of([&] { track_forward(m, Pose{5.0, 2.887, 0.2}, readings, t); }) == "ambiguity_ratio");
    t = {};
    t.max_step = -1.0;
    CHECK(field_of([&] { track_forward(m, Pose{5.0, 2.887, 0.2}, readings, t); }) == "max_step");
    ForwardTracker tracker(m, Pose{5.0, 2.887, 0.2}, readings[0]);
    Reading bad = readings[0];
    bad.q[1] = kNaN;
    CHECK(field_of([&] { tracker.update(bad); }) == "q2");
    CHECK(tracker.update(readings[0]) == TrackStatus::Ok);  // the refusal left it where it was
}

TEST_CASE("the driven joints of each mode are the paper's Table 1") {
    // Table 1 (docs/conventions.md): which legs drive delta in modes 1-8.
    const char* const table[8] = {"aaa", "aad", "ada", "daa", "add", "dda", "dad", "ddd"};
    for (int n = 1; n <= 8; ++n) {
        const auto joints = ActuatingMode::from_number(n).driven_joints();
        for (int leg = 0; leg < 3; ++leg) {
            CHECK((joints[leg] == Actuation::Delta) == (table[n - 1][leg] == 'd'));
            CHECK(std::string(to_string(joints[leg])) == (table[n - 1][leg] == 'd' ? "delta" : "alpha"));
        }
    }
}

}  // namespace test_forward_kinematics
