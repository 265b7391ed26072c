// What smoothing saves under a jerk limit (docs/planner.md, "Smoothing never loses to
// stopping"): on the demonstration query's path among examples/scenes/pegs.json (vamrm,
// 3000 roadmap samples, seed 1: seven blended corners), smoothing under 5000 deg/s^3
// keeps at least half of the saving it makes without a jerk limit, every sample of all
// four trajectories within every limit by divided differences of the sampled joints, and
// time_curve() gives each curve what time_parameterize gives it.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "vam/base/error.hpp"
#include "vam/collision/scene.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/curve_validator.hpp"
#include "vam/trajectory/time_curve.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_jerk_blend_saving {

using namespace vam;

namespace {

// The path `vam plan --scene examples/scenes/pegs.json --iterations 3000 --seed 1` plans
// (plan.json's waypoints): the test's input, not an expected output.
ModePath pegs_path() {
    struct Row {
        double x, y, phi_deg;
        int mode;
    };
    const Row rows[] = {
        {4.2, 0.25, 10.0, 4},
        {4.2913741313628515, 0.4280832333872222, 9.2183780533829, 4},
        {5.409368769298545, 2.6061080958550606, -0.33672054805377316, 4},
        {5.540721538947581, 2.6876881982221876, 0.16230199740746637, 4},
        {5.545829201860569, 2.6906394256015878, 0.18284909983729772, 4},
        {5.59359332786763, 2.718232142166837, 0.37502343556226153, 4},
        {7.020739791765708, 3.3765157499544025, 6.874067457261984, 4},
        {7.046798332214682, 3.388534424620893, 6.992738847250175, 4},
        {7.0655444195714825, 3.3971770400772088, 7.078122447703999, 4},
        {7.0655444195714825, 3.3971770400772088, 7.078122447703999, 3},
        {7.65, 3.6, 10.0, 3},
    };
    ModePath p;
    for (const Row& r : rows) p.waypoints.push_back({Pose{r.x, r.y, deg_to_rad(r.phi_deg)}, ActuatingMode::from_number(r.mode)});
    return p;
}

PlanningSettings pegs_settings() {
    PlanningSettings s;
    s.scene = std::make_shared<const Scene>(Scene::load(std::string(VAM_SOURCE_DIR) + "/examples/scenes/pegs.json"));
    return s;
}

// The largest ratio of the sampled joints' divided differences to the limits (velocity,
// acceleration, jerk: max over joints of |d^k q / dt^k| / limit), over the uniform samples.
double worst_ratio(const Trajectory& tr, const TrajectoryOptions& o) {
    const double v = deg_to_rad(o.max_velocity_deg_s), a = deg_to_rad(o.max_acceleration_deg_s2),
                 j = deg_to_rad(o.max_jerk_deg_s3);
    double worst = 0.0;
    const auto& s = tr.samples;
    for (std::size_t k = 3; k < s.size(); ++k) {
        const double h = s[k].t - s[k - 1].t;
        // Divided differences need equal steps: the rest instants between samples are skipped.
        if (std::abs(s[k - 1].t - s[k - 2].t - h) > 1e-9 || std::abs(s[k - 2].t - s[k - 3].t - h) > 1e-9 || h < 1e-6)
            continue;
        if (s[k].mode != s[k - 3].mode) continue;
        for (int i = 0; i < 3; ++i) {
            const double d1 = (s[k].q[i] - s[k - 1].q[i]) / h;
            const double d2 = (s[k].q[i] - 2 * s[k - 1].q[i] + s[k - 2].q[i]) / (h * h);
            const double d3 = (s[k].q[i] - 3 * s[k - 1].q[i] + 3 * s[k - 2].q[i] - s[k - 3].q[i]) / (h * h * h);
            worst = std::max(worst, std::abs(d1) / v);
            worst = std::max(worst, std::abs(d2) / a);
            if (j > 0.0) worst = std::max(worst, std::abs(d3) / j);
        }
    }
    return worst;
}

}  // namespace

TEST_CASE("under 5000 deg/s^3 smoothing keeps half of its saving on the pegs demonstration path") {
    const PlanningSettings settings = pegs_settings();
    const ModePath path = pegs_path();
    double duration[2][2] = {};  // [jerk limited][smoothed]
    for (const int limited : {0, 1}) {
        for (const int smoothed : {0, 1}) {
            TrajectoryOptions o;
            o.max_jerk_deg_s3 = limited ? 5000.0 : 0.0;
            if (!smoothed) o.blend = 0.0;
            const Trajectory tr = time_parameterize(settings, path, o);
            INFO("jerk limited " << limited << ", smoothed " << smoothed);
            if (smoothed) CHECK(tr.blends == 7);
            CHECK(worst_ratio(tr, o) <= 1.0);
            duration[limited][smoothed] = tr.duration;
        }
    }
    const double saving = 1.0 - duration[0][1] / duration[0][0];
    const double saving_limited = 1.0 - duration[1][1] / duration[1][0];
    INFO("saving without a jerk limit " << saving << ", under 5000 deg/s^3 " << saving_limited);
    CHECK(saving > 0.2);
    CHECK(saving_limited >= 0.5 * saving);
}

TEST_CASE("time_curve gives a curve the duration time_parameterize gives it") {
    const PlanningSettings settings = pegs_settings();
    const ModePath full = pegs_path();
    // The first run (mode 4) alone, rest to rest: one smoothed curve.
    ModePath run;
    for (const Waypoint& w : full.waypoints)
        if (w.mode.number() == 4) run.waypoints.push_back(w);
    for (const double jerk : {0.0, 500.0}) {
        TrajectoryOptions o;
        o.max_jerk_deg_s3 = jerk;
        const Trajectory tr = time_parameterize(settings, run, o);
        const SmoothRun r = smooth_run(make_curve_validator(settings), [&] {
            std::vector<Pose> poses;
            for (const Waypoint& w : run.waypoints) poses.push_back(w.pose);
            return poses;
        }(), ActuatingMode::from_number(4), o.blend);
        REQUIRE(r.curves.size() == 1);
        INFO("jerk " << jerk);
        if (tr.stops.empty()) CHECK(time_curve(settings, r.curves[0], o).duration() == Approx(tr.duration).epsilon(1e-12));
        TrajectoryOptions bad = o;
        bad.max_velocity_deg_s = -1.0;
        CHECK_THROWS_AS(time_curve(settings, r.curves[0], bad), Error);
    }
}

}  // namespace test_jerk_blend_saving
