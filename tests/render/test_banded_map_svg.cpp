// The banded maps of vam/render/banded_map_svg.hpp: 1-2-5 band edges around any value,
// one shade per band, grey where a value is not finite, bad sizes and edges refused.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "vam/base/error.hpp"
#include "vam/render/banded_map_svg.hpp"

namespace test_banded_map_svg {

using namespace vam;

namespace {

std::size_t occurrences(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

}  // namespace

TEST_CASE("one_two_five_edges starts at the largest 1-2-5 value not above the smallest", "[render][banded]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> exponent(-9.0, 9.0);
    for (int trial = 0; trial < 2000; ++trial) {
        const double smallest = std::pow(10.0, exponent(rng));
        const std::vector<double> e = one_two_five_edges(smallest, 7);
        INFO(smallest);
        REQUIRE(e.size() == 7);
        REQUIRE(e[0] <= smallest * (1.0 + 1e-12));
        // The next 1-2-5 value is above it: steps of 2, 2.5 and 2 (x 10 per three).
        REQUIRE(e[1] > smallest);
        for (std::size_t k = 1; k < e.size(); ++k) {
            const double ratio = e[k] / e[k - 1];
            REQUIRE((std::fabs(ratio - 2.0) < 1e-9 || std::fabs(ratio - 2.5) < 1e-9));
        }
        REQUIRE(e[3] / e[0] == Approx(10.0).epsilon(1e-12));
    }
    REQUIRE(one_two_five_edges(0.2, 3) == std::vector<double>{0.2, 0.5, 1.0});
    REQUIRE_THROWS_AS(one_two_five_edges(0.0, 3), Error);
    REQUIRE_THROWS_AS(one_two_five_edges(std::numeric_limits<double>::infinity(), 3), Error);
}

TEST_CASE("banded_map_svg shades each cell by its band and greys what is not finite", "[render][banded]") {
    PositionGrid grid;
    grid.origin = Vec2(0.0, 0.0);
    grid.step = 1.0;
    grid.nx = 4;
    grid.ny = 1;
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<double> edges{1.0, 2.0, 5.0};
    // Bands 0, 1, 3 and the grey: each colour once (runs of one cell, none the background twice).
    const std::string svg = banded_map_svg(grid, {0.5, 1.0, 7.0, inf}, edges, "T", "mm", "unbounded");
    const std::vector<std::string>& c = band_colours();
    for (const std::string& colour : {c[0], c[1], c[3], std::string("#3c3c3c")}) {
        INFO(colour);
        CHECK(occurrences(svg, "fill=\"" + colour + "\"") >= 2);  // a cell and its legend swatch
    }
    CHECK(occurrences(svg, "fill=\"" + c[2] + "\"") == 1);  // only the legend: no value in [2, 5)
    CHECK(svg.find("below 1 mm") != std::string::npos);
    CHECK(svg.find("2 to 5 mm") != std::string::npos);
    CHECK(svg.find("5 mm and more") != std::string::npos);
    CHECK(svg.find("unbounded") != std::string::npos);
    REQUIRE_THROWS_AS(banded_map_svg(grid, {1.0, 2.0}, edges, "T", "mm", "u"), Error);
    REQUIRE_THROWS_AS(banded_map_svg(grid, {1.0, 2.0, 3.0, 4.0}, {2.0, 1.0}, "T", "mm", "u"), Error);
    REQUIRE_THROWS_AS(banded_map_svg(grid, {1.0, 2.0, 3.0, 4.0}, {}, "T", "mm", "u"), Error);
}

}  // namespace test_banded_map_svg
