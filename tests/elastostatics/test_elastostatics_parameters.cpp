// The geometry file's "elastostatics" object: read, checked key by key, written back,
// and resolved by ElastostaticModel (defaults, units).

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "input_errors.hpp"
#include "vam/elastostatics/compliance.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/geometry.hpp"

namespace test_elastostatics_parameters {

using namespace vam;

namespace {

const char* kFull = R"({"elastostatics": {
    "length_unit_m": 0.05,
    "actuator_stiffness": [1500, 2000, 2500],
    "proximal": {"EA": 7.8e6, "EI": [320, 330, 340]},
    "distal": {"EI": 250}}})";

}  // namespace

TEST_CASE("elastostatics JSON: absent by default and nothing else changes", "[elastostatics][geometry]") {
    const Geometry g = Geometry::from_json("{}");
    CHECK_FALSE(g.elastostatics.has_value());
    CHECK(g.to_json().find("elastostatics") == std::string::npos);
    CHECK(Geometry::from_json(R"({"elastostatics": {}})").elastostatics.has_value());
}

TEST_CASE("elastostatics JSON: every key read and a number applies to every leg", "[elastostatics][geometry]") {
    const Geometry g = Geometry::from_json(kFull);
    REQUIRE(g.elastostatics);
    const ElastostaticsParameters& e = *g.elastostatics;
    CHECK(*e.length_unit_m == 0.05);
    CHECK(*e.actuator_stiffness == LegValues{{1500, 2000, 2500}});
    CHECK(*e.proximal.axial == LegValues{{7.8e6, 7.8e6, 7.8e6}});
    CHECK(*e.proximal.bending == LegValues{{320, 330, 340}});
    CHECK_FALSE(e.distal.axial);
    CHECK(*e.distal.bending == LegValues{{250, 250, 250}});
    const Geometry empty = Geometry::from_json(R"({"elastostatics": {}})");
    CHECK_FALSE(empty.elastostatics->length_unit_m);
    CHECK_FALSE(empty.elastostatics->actuator_stiffness);
    CHECK(empty.elastostatics->proximal.rigid());
    CHECK(empty.elastostatics->distal.rigid());
}

TEST_CASE("elastostatics JSON: to_json round trip", "[elastostatics][geometry]") {
    for (const char* text : {kFull, R"({"elastostatics": {}})", R"({"elastostatics": {"distal": {"EA": [1, 2, 3]}}})",
                             R"({"drive": "parallelogram", "elastostatics": {"actuator_stiffness": 10}})"}) {
        const Geometry g = Geometry::from_json(text);
        const std::string once = g.to_json();
        const Geometry back = Geometry::from_json(once);
        CHECK(back.to_json() == once);
        REQUIRE(back.elastostatics);
        CHECK(back.elastostatics->actuator_stiffness == g.elastostatics->actuator_stiffness);
        CHECK(back.elastostatics->proximal.axial == g.elastostatics->proximal.axial);
        CHECK(back.elastostatics->proximal.bending == g.elastostatics->proximal.bending);
        CHECK(back.elastostatics->distal.axial == g.elastostatics->distal.axial);
        CHECK(back.elastostatics->distal.bending == g.elastostatics->distal.bending);
        CHECK(back.elastostatics->length_unit_m == g.elastostatics->length_unit_m);
    }
}

TEST_CASE("elastostatics JSON: bad input names the key", "[elastostatics][geometry][errors]") {
    const std::vector<std::pair<std::string, std::string>> cases{
        {R"({"elastostatics": 3})", "g.elastostatics"},
        {R"({"elastostatics": {"stiffness": 1}})", "g.elastostatics.stiffness"},
        {R"({"elastostatics": {"actuator_stiffness": -1}})", "g.elastostatics.actuator_stiffness"},
        {R"({"elastostatics": {"actuator_stiffness": 0}})", "g.elastostatics.actuator_stiffness"},
        {R"({"elastostatics": {"actuator_stiffness": [1, 2]}})", "g.elastostatics.actuator_stiffness"},
        {R"({"elastostatics": {"actuator_stiffness": [1, -2, 3]}})", "g.elastostatics.actuator_stiffness[1]"},
        {R"({"elastostatics": {"actuator_stiffness": "stiff"}})", "g.elastostatics.actuator_stiffness"},
        {R"({"elastostatics": {"length_unit_m": 0}})", "g.elastostatics.length_unit_m"},
        {R"({"elastostatics": {"proximal": {"EA": -5}}})", "g.elastostatics.proximal.EA"},
        {R"({"elastostatics": {"proximal": {"ea": 5}}})", "g.elastostatics.proximal.ea"},
        {R"({"elastostatics": {"proximal": []}})", "g.elastostatics.proximal"},
        {R"({"elastostatics": {"distal": {"EI": [1, 2, -3]}}})", "g.elastostatics.distal.EI[2]"},
        {R"({"elastostatics": {"distal": {"EI": [1, 2, null]}}})", "g.elastostatics.distal.EI[2]"},
        {R"({"elastostatic": {}})", "g.elastostatic"},
    };
    for (const auto& [json, field] : cases) {
        INFO(json);
        CHECK(test::geometry_error_field(json) == field);
    }
    CHECK(test::contains(test::geometry_error(R"({"elastostatics": {"distal": {"EI": 0}}})"), "must be > 0"));
    // A number beyond the range of a double is refused by the JSON reader itself.
    CHECK(test::geometry_error_field(R"({"elastostatics": {"length_unit_m": 1e999}})") != "(accepted)");
    CHECK(test::contains(test::geometry_error(R"({"elastostatics": {"x": 0}})"), "unknown key"));
}

TEST_CASE("elastostatics parameters: validate names non-finite and non-positive values", "[elastostatics][errors]") {
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    auto field_of = [](const ElastostaticsParameters& p) {
        return test::invalid_input([&] {
            const ElastostaticModel model(Mechanism(), p);
            (void)model;
        }, true);
    };
    ElastostaticsParameters p;
    p.actuator_stiffness = LegValues{{1, nan, 1}};
    CHECK(field_of(p) == "elastostatics.actuator_stiffness[1]");
    p = {};
    p.length_unit_m = inf;
    CHECK(field_of(p) == "elastostatics.length_unit_m");
    p = {};
    p.proximal.bending = LegValues{{1, 1, -inf}};
    CHECK(field_of(p) == "elastostatics.proximal.EI[2]");
    p = {};
    p.distal.axial = LegValues{{0, 1, 1}};
    CHECK(field_of(p) == "elastostatics.distal.EA[0]");
    p = {};
    CHECK(field_of(p) == "(accepted)");
    // The geometry's own validate() checks the object as well.
    Geometry g;
    g.elastostatics = ElastostaticsParameters{};
    g.elastostatics->distal.bending = LegValues{{1, nan, 1}};
    CHECK(test::invalid_input([&] {
              const Mechanism m(g);
              (void)m;
          }, true) == "elastostatics.distal.EI[1]");
}

TEST_CASE("elastostatic model: the length unit comes from the object, else the dynamics, else 1", "[elastostatics]") {
    CHECK(ElastostaticModel(Mechanism(Geometry::from_json(R"({"elastostatics": {}})"))).length_unit() == 1.0);
    CHECK(ElastostaticModel(Mechanism(Geometry::from_json(R"({"dynamics": {"length_unit_m": 0.02},
        "elastostatics": {}})"))).length_unit() == 0.02);
    CHECK(ElastostaticModel(Mechanism(Geometry::from_json(R"({"dynamics": {"length_unit_m": 0.02},
        "elastostatics": {"length_unit_m": 0.1}})"))).length_unit() == 0.1);
    // The resolved compliances: l / EA and l / (3 EI) with l in metres, 1 / k.
    const ElastostaticModel m(Mechanism(Geometry::from_json(kFull)));
    const double l = 0.05 * 3.0;
    CHECK(m.actuator_compliance(2) == Approx(1.0 / 2500).epsilon(1e-15));
    CHECK(m.proximal(1).axial == Approx(l / 7.8e6).epsilon(1e-15));
    CHECK(m.proximal(1).bending == Approx(l / (3 * 330)).epsilon(1e-15));
    CHECK(m.distal(0).axial == 0.0);
    CHECK(m.distal(0).bending == Approx(l / (3 * 250)).epsilon(1e-15));
    // Without an object: a rigid mechanism, C = 0 at a reachable pose.
    const ElastostaticModel rigid{Mechanism()};
    ElastostaticData data;
    const ModeCompliance c = compliance(rigid, data, Pose{5.0, 2.5, 0.3}, ActuatingMode::from_number(3));
    REQUIRE(c.bounded());
    CHECK(c.matrix.isZero(0.0));
}

}  // namespace test_elastostatics_parameters
