// format_double: the shortest text that reads back to the same double.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "vam/io/number_format.hpp"
#include "vam/base/number_text.hpp"
#include "vam/kinematics/pose_text.hpp"

namespace test_number_format {

namespace {

/// Significant digits of a %g-style text.
std::size_t digits(const std::string& text) {
    std::string d;
    for (char c : text) {
        if (c == 'e' || c == 'E') break;
        if (c >= '0' && c <= '9') d += c;
    }
    const std::size_t first = d.find_first_not_of('0');
    if (first == std::string::npos) return 1;
    d = d.substr(first);
    return d.find_last_not_of('0') + 1;
}

/// The fewest significant digits with which %.*g reads back to v (an independent search).
std::size_t fewest(double v) {
    for (int p = 1; p <= 17; ++p) {
        char b[40];
        std::snprintf(b, sizeof b, "%.*g", p, v);
        if (std::strtod(b, nullptr) == v) return static_cast<std::size_t>(p);
    }
    return 17;
}

}  // namespace

TEST_CASE("format_double reads back exactly with the fewest digits", "[io][numbers]") {
    CHECK(vam::io::format_double(3.2) == "3.2");
    CHECK(vam::io::format_double(0.03) == "0.03");
    CHECK(vam::io::format_double(0.15) == "0.15");
    CHECK(vam::io::format_double(-0.0) == "-0");
    CHECK(vam::io::format_double(100.0) == "100");
    CHECK(vam::io::format_double(std::numeric_limits<double>::infinity()) == "inf");
    CHECK(vam::io::format_double(std::nan("")) == "nan");
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-30, 30);
    for (int i = 0; i < 20000; ++i) {
        const double v = i % 3 == 0 ? std::round(unit(rng) * 1e4) / 100.0  // typed-looking numbers
                                    : std::ldexp(unit(rng), exponent(rng));
        const std::string text = vam::io::format_double(v);
        INFO(text);
        REQUIRE(std::strtod(text.c_str(), nullptr) == v);
        REQUIRE(digits(text) == fewest(v));
        REQUIRE(vam::number_text(v) == text);  // messages write numbers alike
    }
    // The extremes read back too.
    for (double v : {std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min(),
                     std::numeric_limits<double>::min(), -std::numeric_limits<double>::epsilon()}) {
        const std::string text = vam::io::format_double(v);
        CHECK(std::strtod(text.c_str(), nullptr) == v);
    }
}

TEST_CASE("pose_text writes a pose as typed", "[io][numbers]") {
    CHECK(vam::pose_text(vam::Pose{4.2, 0.25, 0.0}) == "(4.2, 0.25, 0 deg)");
    CHECK(vam::pose_text(vam::Pose{-1.5, 3.2, vam::deg_to_rad(90.0)}) == "(-1.5, 3.2, 90 deg)");
}

}  // namespace test_number_format
