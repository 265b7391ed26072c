// The torque plot (vam/render/torque_plot.hpp) read back: its axes, recovered from their
// ticks, cover the data within a factor of two and carry units; each actuator's curve,
// mapped back through the axes, is its samples; the limits and switch holds sit where
// the trajectory puts them. Random trajectories, so the axis rounding meets many spans.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "svg_parse.hpp"
#include "vam/base/error.hpp"
#include "vam/render/torque_plot.hpp"

namespace test_torque_plot_svg {

using namespace vam;
using vam::test::SvgNode;

namespace {

// A trajectory of `n` samples over `duration` s whose torques are random smooth curves
// of amplitude `scale` around `offset` (N m), with dynamics so that the plot applies.
Trajectory random_trajectory(std::mt19937& rng, int n, double duration, double scale, double offset) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Trajectory tr;
    tr.dynamic_torques = true;
    tr.duration = duration;
    std::array<double, 3> a{}, b{}, w{};
    for (int i = 0; i < 3; ++i) {
        a[i] = u(rng);
        b[i] = u(rng);
        w[i] = 1.0 + 3.0 * std::abs(u(rng));
    }
    for (int k = 0; k < n; ++k) {
        TrajectorySample s;
        s.t = duration * k / (n - 1);
        for (int i = 0; i < 3; ++i) {
            s.torque[i] = offset + scale * (a[i] * std::sin(w[i] * s.t) + b[i] * std::cos(0.5 * w[i] * s.t));
            tr.peak_torque[i] = std::max(tr.peak_torque[i], std::abs(s.torque[i]));
        }
        tr.samples.push_back(s);
    }
    return tr;
}

// An axis read back from its tick groups: the value printed in each tick against the
// tick's pixel position, and the straight line through them.
struct ReadAxis {
    std::vector<std::pair<double, double>> ticks;  // (value, pixel)
    double lo = 0, hi = 0;                          // the smallest and largest tick values
    double slope = 0, intercept = 0;                // pixel = intercept + slope * value

    double value_at(double pixel) const { return (pixel - intercept) / slope; }
};

ReadAxis read_axis(const SvgNode& svg, const std::string& tick_class, bool vertical) {
    ReadAxis a;
    for (const SvgNode* g : svg.find_all("g")) {
        if (!g->has_class(tick_class)) continue;
        const auto at = vam::test::svg_translate(g->attr("transform"));
        const auto texts = g->find_all("text");
        REQUIRE(texts.size() == 1);
        a.ticks.emplace_back(std::stod(texts[0]->all_text()), vertical ? at.second : at.first);
    }
    REQUIRE(a.ticks.size() >= 2);
    std::sort(a.ticks.begin(), a.ticks.end());
    a.lo = a.ticks.front().first;
    a.hi = a.ticks.back().first;
    a.slope = (a.ticks.back().second - a.ticks.front().second) / (a.hi - a.lo);
    a.intercept = a.ticks.front().second - a.slope * a.lo;
    // Every tick on that line (to the 0.01 px the picture is written in), evenly spaced.
    const double step = (a.hi - a.lo) / static_cast<double>(a.ticks.size() - 1);
    for (std::size_t k = 0; k < a.ticks.size(); ++k) {
        INFO(tick_class << " " << a.ticks[k].first);
        CHECK(a.ticks[k].second == Approx(a.intercept + a.slope * a.ticks[k].first).margin(0.02));
        CHECK(a.ticks[k].first == Approx(a.lo + step * static_cast<double>(k)).margin(1e-9 * (a.hi - a.lo)));
    }
    return a;
}

std::vector<const SvgNode*> with_class(const SvgNode& svg, const std::string& tag, const std::string& c) {
    std::vector<const SvgNode*> out;
    for (const SvgNode* n : svg.find_all(tag))
        if (n->has_class(c)) out.push_back(n);
    return out;
}

}  // namespace

TEST_CASE("the torque plot's axes cover the data within a factor of two and its curves are the samples", "[render][torque]") {
    std::mt19937 rng(20261224);
    std::uniform_real_distribution<double> log_scale(-2.0, 3.0), u(0.0, 1.0);
    for (int trial = 0; trial < 40; ++trial) {
        const double scale = std::pow(10.0, log_scale(rng));
        const double offset = (u(rng) - 0.5) * 4.0 * scale;
        const double duration = std::pow(10.0, 2.0 * u(rng) - 0.5);
        Trajectory tr = random_trajectory(rng, 20 + trial * 7, duration, scale, offset);
        if (trial % 3 == 1) tr.max_torque = std::array<double, 3>{1.5 * scale, 1.5 * scale, 1.5 * scale};
        if (trial % 3 == 2) tr.max_torque = std::array<double, 3>{0.5 * scale, 2.0 * scale, 3.0 * scale};
        INFO("trial " << trial << ": scale " << scale << ", offset " << offset << ", duration " << duration);
        const auto svg = vam::test::parse_svg(torque_plot_svg(tr));
        REQUIRE(svg->name == "svg");

        // What the plot must show: every torque and zero, and each side of a limit that
        // lies within three times the data's extent on that side of zero.
        double lo = 0.0, hi = 0.0;
        for (const TrajectorySample& s : tr.samples)
            for (double v : s.torque) lo = std::min(lo, v), hi = std::max(hi, v);
        std::vector<double> marked;  // the limit values drawn, sorted
        if (tr.max_torque) {
            const bool same = (*tr.max_torque)[0] == (*tr.max_torque)[1] && (*tr.max_torque)[1] == (*tr.max_torque)[2];
            for (int i = 0; i < (same ? 1 : 3); ++i) {
                const double l = (*tr.max_torque)[i];
                if (hi > 0.0 && l <= 3.0 * hi) marked.push_back(l);
                if (lo < 0.0 && l <= -3.0 * lo) marked.push_back(-l);
            }
        }
        for (double v : marked) lo = std::min(lo, v), hi = std::max(hi, v);
        std::sort(marked.begin(), marked.end());
        const ReadAxis y = read_axis(*svg, "ytick", true);
        const ReadAxis x = read_axis(*svg, "xtick", false);
        CHECK(y.slope < 0.0);  // torque grows up the page
        CHECK(x.slope > 0.0);
        CHECK(y.lo <= lo);
        CHECK(y.hi >= hi);
        CHECK(y.hi - y.lo <= 2.0 * (hi - lo));
        CHECK(x.lo == 0.0);
        CHECK(x.hi >= tr.duration);
        CHECK(x.hi <= 2.0 * tr.duration);

        // Every axis says what it shows and in which unit.
        const auto xlabel = with_class(*svg, "text", "xlabel"), ylabel = with_class(*svg, "text", "ylabel");
        REQUIRE(xlabel.size() == 1);
        REQUIRE(ylabel.size() == 1);
        CHECK_THAT(xlabel[0]->all_text(), Catch::Contains("time") && Catch::Contains("(s)"));
        CHECK_THAT(ylabel[0]->all_text(), Catch::Contains("torque") && Catch::Contains("(N\u00b7m)"));

        // One curve per actuator, each through every sample.
        const auto curves = with_class(*svg, "polyline", "torque");
        REQUIRE(curves.size() == 3);
        std::vector<std::string> colours;
        for (const SvgNode* c : curves) {
            const int leg = std::stoi(c->attr("data-leg"));
            REQUIRE((leg >= 1 && leg <= 3));
            colours.push_back(c->attr("stroke"));
            const auto points = vam::test::svg_points(c->attr("points"));
            REQUIRE(points.size() == tr.samples.size());
            const double px_t = 0.01 / x.slope, px_tau = 0.01 / -y.slope;  // one unit of the last digit
            for (std::size_t k = 0; k < points.size(); ++k) {
                const TrajectorySample& s = tr.samples[k];
                CHECK(x.value_at(points[k].first) == Approx(s.t).margin(3 * px_t));
                CHECK(y.value_at(points[k].second) == Approx(s.torque[leg - 1]).margin(3 * px_tau));
            }
        }
        std::sort(colours.begin(), colours.end());
        CHECK(std::unique(colours.begin(), colours.end()) == colours.end());  // the legs told apart

        // The legend has one entry per actuator, in its curve's colour.
        for (const SvgNode* e : with_class(*svg, "g", "actuator")) {
            const auto lines = e->find_all("line");
            REQUIRE(lines.size() == 1);
            const int leg = std::stoi(e->attr("data-leg"));
            for (const SvgNode* c : curves)
                if (std::stoi(c->attr("data-leg")) == leg) CHECK(lines[0]->attr("stroke") == c->attr("stroke"));
        }
        CHECK(with_class(*svg, "g", "actuator").size() == 3);

        // The limits: a dashed line at each marked side; the others named off the scale.
        const auto limits = with_class(*svg, "line", "limit");
        std::vector<double> drawn;
        for (const SvgNode* l : limits) {
            CHECK(l->number("y1") == l->number("y2"));
            drawn.push_back(y.value_at(l->number("y1")));
        }
        std::sort(drawn.begin(), drawn.end());
        REQUIRE(drawn.size() == marked.size());
        for (std::size_t k = 0; k < drawn.size(); ++k) CHECK(drawn[k] == Approx(marked[k]).margin(0.01 / -y.slope * 3));
        for (const SvgNode* e : with_class(*svg, "g", "limit")) {
            const bool off = e->attr("data-marked") == "false";
            CHECK(with_class(*e, "text", "off-scale").size() == (off ? 1u : 0u));
        }
        // Each motor's peak (and margin to its limit) is the data's.
        for (const SvgNode* e : with_class(*svg, "g", "actuator")) {
            const int leg = std::stoi(e->attr("data-leg"));
            double peak = 0.0;
            for (const TrajectorySample& s : tr.samples) peak = std::max(peak, std::abs(s.torque[leg - 1]));
            CHECK(e->number("data-peak") == Approx(peak).epsilon(5e-3));
            if (tr.max_torque) {
                const double l = (*tr.max_torque)[leg - 1];
                CHECK(e->number("data-margin") == Approx(l - peak).epsilon(5e-3).margin(5e-3 * l));
            }
        }
    }
}

TEST_CASE("the torque plot scales to small torques under a far limit and says where the limit lies", "[render][torque]") {
    std::mt19937 rng(11);
    Trajectory tr = random_trajectory(rng, 41, 0.4, 0.02, 0.06);  // about 0.06 N m against 4 N m
    tr.max_torque = std::array<double, 3>{4.0, 4.0, 4.0};
    const auto svg = vam::test::parse_svg(torque_plot_svg(tr));
    const ReadAxis y = read_axis(*svg, "ytick", true);
    double hi = 0.0;
    for (const TrajectorySample& s : tr.samples)
        for (double v : s.torque) hi = std::max(hi, std::abs(v));
    CHECK(y.hi >= hi);
    CHECK(y.hi - y.lo <= 2.0 * hi);
    CHECK(with_class(*svg, "line", "limit").empty());
    const auto note = with_class(*svg, "text", "off-scale");
    REQUIRE(note.size() == 1);
    CHECK_THAT(note[0]->all_text(), Catch::Contains("off the scale") && Catch::Contains("%"));
}

TEST_CASE("the torque plot shades each switch hold over its time span", "[render][torque]") {
    std::mt19937 rng(7);
    Trajectory tr = random_trajectory(rng, 101, 4.0, 10.0, 0.0);
    SwitchEvent e;
    e.t_start = 1.25;
    e.t_end = 1.75;
    e.from = ActuatingMode::from_number(2);
    e.to = ActuatingMode::from_number(5);
    tr.switches.push_back(e);
    const auto svg = vam::test::parse_svg(torque_plot_svg(tr));
    const ReadAxis x = read_axis(*svg, "xtick", false);
    const auto holds = with_class(*svg, "g", "switch-hold");
    REQUIRE(holds.size() == 1);
    const auto rects = holds[0]->find_all("rect");
    REQUIRE(rects.size() == 1);
    const double px = 0.01 / x.slope;
    CHECK(x.value_at(rects[0]->number("x")) == Approx(1.25).margin(3 * px));
    CHECK(x.value_at(rects[0]->number("x") + rects[0]->number("width")) == Approx(1.75).margin(3 * px));
    CHECK_THAT(holds[0]->all_text(), Catch::Contains("2") && Catch::Contains("5"));
    // The legend names the hold.
    CHECK(with_class(*svg, "g", "switches").size() == 1);
}

TEST_CASE("the torque plot element has a cursor at t = 0 and the scale a script needs", "[render][torque]") {
    std::mt19937 rng(3);
    const Trajectory tr = random_trajectory(rng, 50, 2.5, 1.0, 0.5);
    const auto svg = vam::test::parse_svg(torque_plot_element(tr));
    const ReadAxis x = read_axis(*svg, "xtick", false);
    // data-x0 and data-px-per-s are the time axis the ticks show.
    CHECK(svg->number("data-x0") == Approx(x.intercept).margin(0.02));
    CHECK(svg->number("data-px-per-s") == Approx(x.slope).epsilon(1e-3));
    const auto lines = svg->find_all("line");
    const auto cursor = std::find_if(lines.begin(), lines.end(), [](const SvgNode* l) {
        return l->has("id") && l->attr("id") == "torque-cursor";
    });
    REQUIRE(cursor != lines.end());
    CHECK(x.value_at((*cursor)->number("x1")) == Approx(0.0).margin(0.01));
}

TEST_CASE("a trajectory with no dynamics has no torque plot", "[render][torque]") {
    Trajectory tr;
    CHECK_FALSE(has_torque_plot(tr));
    CHECK_THROWS_AS(torque_plot_svg(tr), vam::Error);
    std::mt19937 rng(5);
    tr = random_trajectory(rng, 10, 1.0, 1.0, 0.0);
    tr.dynamic_torques = false;
    CHECK_FALSE(has_torque_plot(tr));
    CHECK_THROWS_AS(torque_plot_svg(tr), vam::Error);
}

}  // namespace test_torque_plot_svg
