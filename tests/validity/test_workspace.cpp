// Workspace analysis: Table 2 area ratios, Table 3 RDW radii, the distance transform
// and the exact orientation-sweep reachability.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "vam/base/error.hpp"
#include "vam/validity/workspace.hpp"
#include "vam/render/workspace_svg.hpp"

namespace test_workspace {

using namespace vam;

namespace {

WorkspaceOptions options_with_grid(int grid) {
    WorkspaceOptions o;
    o.grid = grid;
    return o;
}

ModeChoice mode(int n) { return ModeChoice::single(ActuatingMode::from_number(n)); }

// Brute force: distance from each node to the nearest bad node or outside node.
Disc brute_force_disc(const PositionGrid& g, const std::vector<std::uint8_t>& good) {
    Disc best;
    double best_d2 = 0.0;
    for (int iy = 0; iy < g.ny; ++iy) {
        for (int ix = 0; ix < g.nx; ++ix) {
            if (!good[g.index(ix, iy)]) continue;
            double d2 = 1e300;
            for (int jy = -1; jy <= g.ny; ++jy) {
                for (int jx = -1; jx <= g.nx; ++jx) {
                    const bool outside = jx < 0 || jy < 0 || jx >= g.nx || jy >= g.ny;
                    if (!outside && good[g.index(jx, jy)]) continue;
                    d2 = std::min(d2, double(jx - ix) * (jx - ix) + double(jy - iy) * (jy - iy));
                }
            }
            if (d2 > best_d2) {
                best_d2 = d2;
                best.centre = g.node(ix, iy);
            }
        }
    }
    best.found = best_d2 > 0.0;
    best.radius = g.step * std::sqrt(best_d2);
    return best;
}

}  // namespace

TEST_CASE("Table 2's psi column is reproduced within 0.3 points", "[workspace][table2]") {
    // Paper Table 2, phi = 17.5 deg, psi < 75 deg (docs/conventions.md section 4); within
    // about 0.1 on a fine grid, 0.3 on this coarse one.
    const double paper[8] = {83.16, 71.93, 71.93, 71.93, 70.76, 70.76, 70.76, 71.86};
    const WorkspaceSlice slice = compute_workspace_slice(Mechanism{}, deg_to_rad(17.5), options_with_grid(251));
    const auto ratios = slice.area_ratio_percent(WorkspaceCriterion::Psi);
    for (int n = 0; n < 8; ++n) {
        INFO("mode " << n + 1);
        CHECK(ratios[n] == Approx(paper[n]).margin(0.3));
    }
}

TEST_CASE("Symmetric actuating modes have equal area ratios", "[workspace][table2]") {
    // Paper section 3: AMs 2,3,4 and 5,6,7 are alike by the mechanism's symmetry.
    const WorkspaceSlice slice = compute_workspace_slice(Mechanism{}, deg_to_rad(17.5), options_with_grid(301));
    for (WorkspaceCriterion c : kWorkspaceCriteria) {
        const auto r = slice.area_ratio_percent(c);
        INFO(to_string(c));
        CHECK(r[1] == Approx(r[2]).margin(0.1));
        CHECK(r[1] == Approx(r[3]).margin(0.1));
        CHECK(r[4] == Approx(r[5]).margin(0.1));
        CHECK(r[4] == Approx(r[6]).margin(0.1));
        for (double v : r) CHECK((v > 0.0 && v <= 100.0));
        // Every ratio is over the union, so the union is at least the largest one.
        CHECK(slice.area(c, ModeSet::all()) >= slice.area(c, ModeSet(1)));
    }
}

TEST_CASE("The slice does not depend on the thread count", "[workspace]") {
    WorkspaceOptions one = options_with_grid(80), two = options_with_grid(80);
    one.threads = 1;
    two.threads = 3;
    const auto a = compute_workspace_slice(Mechanism{}, 0.3, one);
    const auto b = compute_workspace_slice(Mechanism{}, 0.3, two);
    REQUIRE(a.holds.size() == b.holds.size());
    for (std::size_t i = 0; i < a.holds.size(); ++i) REQUIRE(a.holds[i] == b.holds[i]);
}

TEST_CASE("Grid sizes outside the guard are rejected", "[workspace]") {
    const Box2 box{Vec2(0, 0), Vec2(2, 1)};
    CHECK_THROWS_AS(PositionGrid::covering(box, 9), Error);
    CHECK_THROWS_AS(PositionGrid::covering(box, 4002), Error);
    CHECK_THROWS_AS(compute_workspace_slice(Mechanism{}, 0.3, options_with_grid(5)), Error);
    const PositionGrid g = PositionGrid::covering(box, 21);
    CHECK(g.nx == 21);
    CHECK(g.ny == 11);
    CHECK(g.step == Approx(0.1));
    CHECK(g.node(0, 0).x() == Approx(0.0));
    CHECK(g.node(20, 10).y() == Approx(1.0));
}

TEST_CASE("Orientation samples include both ends", "[workspace]") {
    OrientationSweep s;
    auto phis = s.samples_rad();
    REQUIRE(phis.size() == 21);
    CHECK(phis.front() == deg_to_rad(5.0));
    CHECK(phis.back() == deg_to_rad(25.0));
    s.step_deg = 3.0;
    phis = s.samples_rad();
    REQUIRE(phis.size() == 8);  // 5, 8, ..., 23, then 25
    CHECK(phis[6] == Approx(deg_to_rad(23.0)));
    s.step_deg = 0.0;
    CHECK_THROWS_AS(s.samples_rad(), Error);
}

TEST_CASE("The distance transform finds the largest inscribed disc", "[workspace][rdw]") {
    const PositionGrid g = PositionGrid::covering(Box2{Vec2(-2, -1.5), Vec2(3, 2.5)}, 201);
    std::vector<std::uint8_t> mask(g.size());
    SECTION("a disc-shaped good set gives its own radius and centre") {
        const Vec2 c(0.4137, 0.2919);
        const double r = 1.3;
        for (int iy = 0; iy < g.ny; ++iy)
            for (int ix = 0; ix < g.nx; ++ix) mask[g.index(ix, iy)] = (g.node(ix, iy) - c).norm() < r;
        const Disc d = largest_inscribed_disc(g, mask);
        REQUIRE(d.found);
        CHECK(d.radius == Approx(r).margin(g.step));
        CHECK((d.centre - c).norm() < g.step);
    }
    SECTION("a good-everywhere mask is bounded by the grid's edge") {
        std::fill(mask.begin(), mask.end(), 1);
        const Disc d = largest_inscribed_disc(g, mask);
        // Smaller side: 4 units; the outside starts one step beyond the last node.
        CHECK(d.radius == Approx(2.0 + g.step).margin(1e-9));
        CHECK(d.centre.y() == Approx(0.5).margin(g.step));
    }
    SECTION("no good node gives no disc") {
        const Disc d = largest_inscribed_disc(g, mask);
        CHECK_FALSE(d.found);
        CHECK(d.radius == 0.0);
    }
}

TEST_CASE("The distance transform matches brute force on random masks", "[workspace][rdw]") {
    std::mt19937 rng(20240611);
    const PositionGrid g = PositionGrid::covering(Box2{Vec2(0, 0), Vec2(3, 2)}, 31);
    for (int trial = 0; trial < 20; ++trial) {
        std::bernoulli_distribution good(0.6 + 0.02 * trial);
        std::vector<std::uint8_t> mask(g.size());
        for (auto& m : mask) m = good(rng);
        const Disc fast = largest_inscribed_disc(g, mask), slow = brute_force_disc(g, mask);
        INFO("trial " << trial);
        CHECK(fast.found == slow.found);
        CHECK(fast.radius == Approx(slow.radius).margin(1e-12));
    }
}

TEST_CASE("Sweep reachability is exact against dense sampling", "[workspace]") {
    const Mechanism m;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> x(1.0, 9.0), y(-0.5, 7.5);
    const double lo = deg_to_rad(5.0), hi = deg_to_rad(25.0);
    int sampled_only = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const Vec2 p(x(rng), y(rng));
        bool all = true;
        for (int k = 0; k <= 400 && all; ++k) {
            all = reachability(m, Pose{p.x(), p.y(), lo + (hi - lo) * k / 400.0}).reachable;
        }
        const bool exact = sweep_reachable(m, p, lo, hi);
        if (exact) REQUIRE(all);                  // never claims a sweep that a sample refutes
        if (all && !exact) ++sampled_only;        // only a gap between samples may explain this
    }
    CHECK(sampled_only <= 2);
}

TEST_CASE("Table 3: reachability bound and RDW ordering", "[workspace][table3]") {
    OrientationSweep sweep;
    sweep.step_deg = 2.0;
    const DextrousMap map = compute_dextrous_map(Mechanism{}, sweep, options_with_grid(301));
    const RdwTable table = regular_dextrous_workspace_table(map, 2);
    // docs/conventions.md section 4: with the default geometry the bound is 2.615, centred at O.
    CHECK(table.reachability.radius == Approx(2.615).margin(1.5 * map.grid.step));
    CHECK((table.reachability.centre - Vec2(5.0, 5.0 / std::sqrt(3.0))).norm() < 2.0 * map.grid.step);
    for (WorkspaceCriterion c : kWorkspaceCriteria) {
        INFO(to_string(c));
        const Disc& vam = table.at(c, ModeChoice::vam());
        CHECK(vam.radius <= table.reachability.radius + 1e-12);
        for (int n = 1; n <= 8; ++n) {
            INFO("mode " << n);
            CHECK(table.at(c, mode(n)).radius <= vam.radius + 1e-12);
            CHECK(table.at(c, mode(n)).radius > 0.5);
        }
        // AMs 2,3,4 and 5,6,7 alike by symmetry (paper Table 3), within a few steps.
        CHECK(table.at(c, mode(2)).radius == Approx(table.at(c, mode(3)).radius).margin(2 * map.grid.step));
        CHECK(table.at(c, mode(5)).radius == Approx(table.at(c, mode(7)).radius).margin(2 * map.grid.step));
    }
    // A good node is always one where phi can sweep the range.
    const auto good = map.good_mask(WorkspaceCriterion::Psi, ModeChoice::vam());
    for (std::size_t i = 0; i < good.size(); ++i) {
        if (good[i]) REQUIRE(map.sweepable[i]);
    }
}

TEST_CASE("The tables are computable under the parallelogram drive", "[workspace]") {
    Geometry g;
    g.drive = DriveModel::Parallelogram;
    const Mechanism m(g);
    const WorkspaceSlice slice = compute_workspace_slice(m, deg_to_rad(17.5), options_with_grid(101));
    const auto relative = compute_workspace_slice(Mechanism{}, deg_to_rad(17.5), options_with_grid(101));
    // AM 1 drives no delta, so its region is the same; AM 8 drives only deltas, and the
    // parallelogram turns its force lines from A_iC_i to A_iB_i (docs/conventions.md section 1).
    for (WorkspaceCriterion c : kWorkspaceCriteria) {
        INFO(to_string(c));
        CHECK(slice.area(c, ModeSet(0x01)) == Approx(relative.area(c, ModeSet(0x01))).epsilon(1e-12));
        CHECK(slice.area(c, ModeSet(0x80)) != Approx(relative.area(c, ModeSet(0x80))).epsilon(0.01));
        for (double v : slice.area_ratio_percent(c)) CHECK((v > 0.0 && v <= 100.0));
    }
}

TEST_CASE("SVG maps are well-formed and carry the RDW circle", "[workspace][svg]") {
    OrientationSweep sweep;
    sweep.step_deg = 5.0;
    const DextrousMap map = compute_dextrous_map(Mechanism{}, sweep, options_with_grid(60));
    const Disc rdw = regular_dextrous_workspace(map, WorkspaceCriterion::Psi, mode(1));
    const std::string svg = dextrous_map_svg(map, WorkspaceCriterion::Psi, mode(1), rdw, "AM 1 & <psi>");
    CHECK(svg.rfind("<svg ", 0) == 0);
    CHECK(svg.find("</svg>") != std::string::npos);
    CHECK(svg.find("<circle") != std::string::npos);
    CHECK(svg.find("AM 1 &amp; &lt;psi&gt;") != std::string::npos);

    const ModeEvaluator evaluator{Mechanism{}};
    SvgMap background = workspace_map_at(evaluator, 0.3, ModeSet::all(), 40);
    const Vec2 px = background.frame().to_pixel(background.frame().world.lo);
    CHECK(px.x() == Approx(background.frame().offset.x()));
    CHECK(px.y() > background.frame().offset.y());  // y grows up the page
    background.add_polyline({Vec2(4, 2), Vec2(5, 3)}, "blue");
    CHECK(background.str().find("<polyline") != std::string::npos);
}

}  // namespace test_workspace
