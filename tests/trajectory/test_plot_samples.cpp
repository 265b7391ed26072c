// The plot samples of a trajectory (Trajectory::plot_samples, for the torque plot): on
// request only, at least 1000 points or one every 1 ms (whichever is fewer), every output
// sample among them with the same state and torques, every rest instant included, and
// between the output samples the torques of the full inverse dynamics at their own state.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "vam/dynamics/dynamics.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_plot_samples {

using namespace vam;

namespace {

Mechanism tabletop() { return Mechanism(Geometry::load(std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop.json")); }

// vamrm's path (300 iterations, seed 1) for the table-top query of docs/dynamics.md
// ("Torque plots"): one switch.
ModePath query() {
    ModePath p;
    const auto add = [&](double x, double y, double phi_deg, int mode) {
        p.waypoints.push_back({Pose{x, y, deg_to_rad(phi_deg)}, ActuatingMode::from_number(mode)});
    };
    add(3.151, 5.142, 13.8, 2);
    add(2.589336419199887, 3.4223682430021594, 20.367617014173675, 2);
    add(2.2424235374266344, 2.360233256563826, 24.424118470200927, 2);
    add(2.2424235374266344, 2.360233256563826, 24.424118470200927, 3);
    add(2.088, 1.791, 24.900000000000002, 3);
    return p;
}

}  // namespace

TEST_CASE("plot samples refine the output samples on request", "[trajectory][plot]") {
    PlanningSettings s;
    s.mechanism = tabletop();
    for (const double rate : {100.0, 20.0, 1000.0}) {
        INFO("rate " << rate << " Hz");
        TrajectoryOptions o;
        o.dt = 1.0 / rate;
        o.max_velocity_deg_s = 2000;
        o.max_acceleration_deg_s2 = 100000;
        o.switch_duration_s = 0.1;
        const Trajectory plain = time_parameterize(s, query(), o);
        CHECK(plain.plot_samples.empty());
        o.plot_samples = true;
        const Trajectory tr = time_parameterize(s, query(), o);
        REQUIRE(tr.samples.size() == plain.samples.size());  // the output itself is unchanged
        CHECK(tr.duration == plain.duration);
        const double wanted = std::min(1000.0, tr.duration / 1e-3);
        if (o.dt <= std::max(tr.duration / 1000.0, 1e-3)) {
            CHECK(tr.plot_samples.empty());  // the output is already as fine
            CHECK(&tr.plot_points() == &tr.samples);
            continue;
        }
        const auto& p = tr.plot_samples;
        CHECK(static_cast<double>(p.size()) >= wanted);
        CHECK(static_cast<double>(p.size()) <= 2.0 * wanted + 10.0);
        for (std::size_t k = 1; k < p.size(); ++k) REQUIRE(p[k].t > p[k - 1].t);
        // Every output sample is a plot point with the same state and torques.
        for (const TrajectorySample& s0 : tr.samples) {
            const auto at = std::lower_bound(p.begin(), p.end(), s0.t - 1e-9,
                                             [](const TrajectorySample& a, double t) { return a.t < t; });
            REQUIRE(at != p.end());
            INFO("t = " << s0.t);
            CHECK(at->t == Approx(s0.t).margin(1e-9));
            CHECK(at->mode == s0.mode);
            for (int i = 0; i < 3; ++i) CHECK(at->torque[i] == Approx(s0.torque[i]).margin(1e-9));
        }
        // The rest instants: each switch's start and end.
        for (const SwitchEvent& e : tr.switches)
            for (const double t : {e.t_start, e.t_end})
                CHECK(std::any_of(p.begin(), p.end(), [&](const TrajectorySample& q) { return std::abs(q.t - t) < 1e-9; }));
        // Between the output samples: tau = J^T (M xddot + c + grad V) at the point's own state.
        const DynamicsModel model(s.mechanism);
        DynamicsData data;
        const double unit = model.length_unit();
        for (std::size_t k = 1; k < p.size(); k += 7) {
            const TrajectorySample& q = p[k];
            const Eigen::Vector3d v(q.velocity[0] * unit, q.velocity[1] * unit, q.velocity[2]);
            const Eigen::Vector3d a(q.acceleration[0] * unit, q.acceleration[1] * unit, q.acceleration[2]);
            const auto& t = inverse_dynamics(model, data, q.pose, v, a, Eigen::Vector3d::Zero());
            REQUIRE(t[static_cast<std::size_t>(q.mode.number() - 1)].valid());
            for (int i = 0; i < 3; ++i)
                CHECK(q.torque[i] == Approx(t[static_cast<std::size_t>(q.mode.number() - 1)].torque[i]).margin(1e-9));
        }
    }
}

}  // namespace test_plot_samples
