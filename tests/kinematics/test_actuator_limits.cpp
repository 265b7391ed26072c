// The geometry file's actuator_limits object: read back as written (to_json then
// from_json gives the same limits, and a geometry without them writes no key), one number
// for every leg or three, and every bad value named by its key.

#include <catch2/catch.hpp>

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "vam/base/error.hpp"
#include "vam/kinematics/geometry.hpp"

namespace test_actuator_limits {

using namespace vam;

namespace {

std::string refused_field(const std::string& text) {
    try {
        Geometry::from_json(text, "g.json");
    } catch (const Error& e) {
        return e.field();
    }
    return "(accepted)";
}

}  // namespace

TEST_CASE("actuator limits read one number for every leg or three and write back the same") {
    const Geometry g = Geometry::from_json(
        R"({"actuator_limits": {"max_velocity_deg_s": [200, 200, 150], "max_acceleration_deg_s2": 900,
                                "max_jerk_deg_s3": [0, 0, 0]}})");
    REQUIRE(g.actuator_limits.max_velocity_deg_s);
    CHECK(*g.actuator_limits.max_velocity_deg_s == LegValues{200.0, 200.0, 150.0});
    CHECK(*g.actuator_limits.max_acceleration_deg_s2 == LegValues{900.0, 900.0, 900.0});
    CHECK(*g.actuator_limits.max_jerk_deg_s3 == LegValues{0.0, 0.0, 0.0});
    const Geometry back = Geometry::from_json(g.to_json());
    CHECK(back.actuator_limits.max_velocity_deg_s == g.actuator_limits.max_velocity_deg_s);
    CHECK(back.actuator_limits.max_acceleration_deg_s2 == g.actuator_limits.max_acceleration_deg_s2);
    CHECK(back.actuator_limits.max_jerk_deg_s3 == g.actuator_limits.max_jerk_deg_s3);
    CHECK(back.to_json() == g.to_json());
    // Only the keys given: a geometry without the object writes none.
    CHECK_FALSE(Geometry::from_json(R"({"actuator_limits": {"max_velocity_deg_s": 60}})")
                    .actuator_limits.max_acceleration_deg_s2.has_value());
    CHECK(Geometry().to_json().find("actuator_limits") == std::string::npos);
    CHECK(Geometry::from_json("{}").actuator_limits.empty());
}

TEST_CASE("bad actuator limits are named by their key") {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {R"({"actuator_limits": 5})", "g.json.actuator_limits"},
        {R"({"actuator_limits": {"max_speed": 5}})", "g.json.actuator_limits.max_speed"},
        {R"({"actuator_limits": {"max_velocity_deg_s": [1, 2]}})", "g.json.actuator_limits.max_velocity_deg_s"},
        {R"({"actuator_limits": {"max_velocity_deg_s": "fast"}})", "g.json.actuator_limits.max_velocity_deg_s"},
        {R"({"actuator_limits": {"max_velocity_deg_s": [1, "x", 2]}})", "g.json.actuator_limits.max_velocity_deg_s[1]"},
        {R"({"actuator_limits": {"max_velocity_deg_s": [1, 2, 0]}})", "g.json.actuator_limits.max_velocity_deg_s[2]"},
        {R"({"actuator_limits": {"max_acceleration_deg_s2": -1}})", "g.json.actuator_limits.max_acceleration_deg_s2[0]"},
        {R"({"actuator_limits": {"max_jerk_deg_s3": [100, -1, 100]}})", "g.json.actuator_limits.max_jerk_deg_s3[1]"},
        {R"({"actuator_limits": {"max_jerk_deg_s3": [100, 100, 0]}})", "g.json.actuator_limits.max_jerk_deg_s3[2]"},
    };
    for (const auto& [text, field] : cases) {
        CAPTURE(text);
        CHECK(refused_field(text) == field);
    }
    // Validated in the struct as well as in the file (a value JSON cannot write too).
    const auto struct_field = [](const Geometry& g) {
        try {
            g.validate();
        } catch (const Error& e) {
            return e.field();
        }
        return std::string("(accepted)");
    };
    Geometry g;
    g.actuator_limits.max_velocity_deg_s = LegValues{10.0, -1.0, 10.0};
    CHECK(struct_field(g) == "actuator_limits.max_velocity_deg_s[1]");
    CHECK_THROWS_AS(Mechanism(g), Error);
    g.actuator_limits.max_velocity_deg_s.reset();
    g.actuator_limits.max_acceleration_deg_s2 = LegValues{1.0, std::numeric_limits<double>::infinity(), 1.0};
    CHECK(struct_field(g) == "actuator_limits.max_acceleration_deg_s2[1]");
    g.actuator_limits.max_acceleration_deg_s2 = LegValues{1.0, std::numeric_limits<double>::quiet_NaN(), 1.0};
    CHECK(struct_field(g) == "actuator_limits.max_acceleration_deg_s2[1]");
}

}  // namespace test_actuator_limits
