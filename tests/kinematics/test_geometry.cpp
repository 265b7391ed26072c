#include <catch2/catch.hpp>

#include <cmath>

#include "input_errors.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/geometry.hpp"

namespace test_geometry {

using namespace vam;

namespace {

const auto field_of = test::geometry_error_field;

}  // namespace

TEST_CASE("the default geometry is the paper's mechanism") {
    const Mechanism m;
    const Geometry& g = m.geometry();
    CHECK((g.base_points[1] - g.base_points[0]).norm() == Approx(10.0));
    CHECK((g.base_points[2] - g.base_points[0]).norm() == Approx(10.0));
    CHECK((g.platform_points[1] - g.platform_points[0]).norm() == Approx(5.0));
    CHECK((g.platform_points[2] - g.platform_points[1]).norm() == Approx(5.0));
    // The platform points are centred on P.
    CHECK((g.platform_points[0] + g.platform_points[1] + g.platform_points[2]).norm() == Approx(0.0).margin(1e-12));
    CHECK(m.characteristic_length() == Approx(5.0 / std::sqrt(3.0)));
    CHECK(g.working_mode.str() == "+++");
    CHECK(g.drive == DriveModel::Relative);
    // Equal links fold onto themselves: |A1C1| at most 1e-9 (l1 + l2) is unreachable.
    CHECK(m.min_reach(0) == Approx(6e-9).epsilon(1e-12));
    CHECK(m.max_reach(2) == 6.0);
}

TEST_CASE("geometry JSON: every key optional, values read") {
    const Geometry g = Geometry::from_json(R"({"distal_lengths": [3, 3.5, 3], "working_mode": "+-+",
                                              "drive": "parallelogram"})");
    CHECK(g.distal_lengths[1] == 3.5);
    CHECK(g.working_mode.str() == "+-+");
    CHECK(g.drive == DriveModel::Parallelogram);
    CHECK(g.base_points[1].x() == 10.0);
    const Geometry back = Geometry::from_json(g.to_json());
    CHECK(back.distal_lengths == g.distal_lengths);
    CHECK(back.working_mode == g.working_mode);
    CHECK(back.drive == g.drive);
    CHECK(Geometry::from_json("{}").proximal_lengths[0] == 3.0);
}

TEST_CASE("geometry JSON: bad values name their field") {
    CHECK(field_of(R"({"colour": 1})") == "g.colour");
    CHECK(field_of(R"({"proximal_lengths": [3, -1, 3]})") == "g.proximal_lengths[1]");
    CHECK(field_of(R"({"distal_lengths": [3, 0, 3]})") == "g.distal_lengths[1]");
    CHECK(field_of(R"({"distal_lengths": [3, 3]})") == "g.distal_lengths");
    CHECK(field_of(R"({"distal_lengths": [3, "x", 3]})") == "g.distal_lengths[1]");
    CHECK(field_of(R"({"base_points": [[0,0],[1,1],[2,2]]})") == "g.base_points");
    CHECK(field_of(R"({"platform_points": [[0,0],[1,0]]})") == "g.platform_points");
    CHECK(field_of(R"({"working_mode": "++"})") == "g.working_mode");
    CHECK(field_of(R"({"drive": "belt"})") == "g.drive");
    CHECK(field_of(R"([1, 2])") == "g");
    CHECK(field_of(R"({"drive": )") == "g");
    CHECK(field_of(R"({"proximal_lengths": [3, 1e999, 3]})") == "g");  // JSON cannot hold inf
}

TEST_CASE("a missing geometry file is an I/O error") {
    try {
        Geometry::load("/nonexistent/geometry.json");
        FAIL("loaded a missing file");
    } catch (const Error& e) {
        CHECK(e.kind() == Error::Kind::Io);
    }
}

TEST_CASE("non-finite values are rejected by validate") {
    Geometry g;
    g.proximal_lengths[2] = std::nan("");
    CHECK_THROWS_AS(Mechanism(g), Error);
    g = Geometry{};
    g.base_points[0].x() = INFINITY;
    CHECK_THROWS_AS(Mechanism(g), Error);
}

TEST_CASE("the reachable box contains every reachable position") {
    const Mechanism m;
    const Box2 all = m.reachable_box();
    const Box2 at = m.reachable_box(0.3);
    CHECK(all.lo.x() <= at.lo.x());
    CHECK(all.hi.y() >= at.hi.y());
    CHECK(at.lo.x() < at.hi.x());
}

}  // namespace test_geometry
