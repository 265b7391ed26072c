// The geometry file's "dynamics" object: read, checked key by key, written back.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "input_errors.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/geometry.hpp"

namespace test_dynamics_parameters {

using namespace vam;

namespace {

const auto error_of = test::geometry_error;

const char* kFull = R"({"drive": "parallelogram", "dynamics": {
    "length_unit_m": 0.05,
    "proximal": {"mass": 0.2, "com": [0.5, 0.4, 0.6], "inertia": 1e-3},
    "distal": {"mass": [0.2, 0.25, 0.3]},
    "platform": {"mass": 0.5, "inertia": 4e-3},
    "payload": {"mass": 0.1, "inertia": 1e-5, "offset": [0.5, -0.25]},
    "rotor_inertia": [1e-4, 2e-4, 3e-4],
    "parallelogram": {"crank_length": 1.0, "crank_mass": 0.05, "coupler_mass": [0.1, 0.1, 0.2]},
    "gravity": [0, -9.81],
    "max_torque": 2.5}})";

}  // namespace

TEST_CASE("dynamics JSON: absent by default, nothing else changes", "[dynamics][geometry]") {
    const Geometry g = Geometry::from_json("{}");
    CHECK_FALSE(g.dynamics.has_value());
    CHECK(g.to_json().find("dynamics") == std::string::npos);
    CHECK(Geometry::from_json(R"({"drive": "parallelogram"})").to_json() == Geometry::from_json(
                                  R"({"drive": "parallelogram", "distal_lengths": [3, 3, 3]})").to_json());
}

TEST_CASE("dynamics JSON: every key read, numbers apply to every leg", "[dynamics][geometry]") {
    const Geometry g = Geometry::from_json(kFull);
    REQUIRE(g.dynamics);
    const DynamicsParameters& d = *g.dynamics;
    CHECK(d.length_unit_m == 0.05);
    CHECK(d.proximal.mass == LegValues{{0.2, 0.2, 0.2}});
    CHECK(d.proximal.com == LegValues{{0.5, 0.4, 0.6}});
    CHECK(*d.proximal.inertia == LegValues{{1e-3, 1e-3, 1e-3}});
    CHECK(d.distal.mass == LegValues{{0.2, 0.25, 0.3}});
    CHECK(d.distal.com == LegValues{{0.5, 0.5, 0.5}});
    CHECK_FALSE(d.distal.inertia);
    CHECK(d.platform.mass == 0.5);
    CHECK(*d.platform.inertia == 4e-3);
    CHECK(d.payload.offset.y() == -0.25);
    CHECK(d.rotor_inertia[2] == 3e-4);
    REQUIRE(d.parallelogram);
    CHECK((*d.parallelogram->crank_length)[1] == 1.0);
    CHECK(d.parallelogram->coupler_mass[2] == 0.2);
    CHECK(d.gravity.y() == -9.81);
    CHECK((*d.max_torque)[0] == 2.5);
    // Partial objects keep the defaults of the rest.
    const Geometry p = Geometry::from_json(R"({"dynamics": {"platform": {"mass": 1}}})");
    CHECK(p.dynamics->length_unit_m == 1.0);
    CHECK(p.dynamics->proximal.mass == LegValues{});
    CHECK_FALSE(p.dynamics->platform.inertia);
    CHECK_FALSE(p.dynamics->max_torque);
    CHECK(Geometry::from_json(R"({"dynamics": {}})").dynamics.has_value());
}

TEST_CASE("dynamics JSON: to_json round trip", "[dynamics][geometry]") {
    for (const char* text : {kFull, R"({"dynamics": {}})", R"({"dynamics": {"proximal": {"com": [0.1, 1.5, -0.2]}}})"}) {
        const Geometry g = Geometry::from_json(text);
        const std::string once = g.to_json();
        const Geometry back = Geometry::from_json(once);
        CHECK(back.to_json() == once);
        REQUIRE(back.dynamics);
        CHECK(back.dynamics->distal.mass == g.dynamics->distal.mass);
        CHECK(back.dynamics->proximal.com == g.dynamics->proximal.com);
        CHECK(back.dynamics->payload.offset == g.dynamics->payload.offset);
        CHECK(back.dynamics->parallelogram.has_value() == g.dynamics->parallelogram.has_value());
        CHECK(back.dynamics->max_torque == g.dynamics->max_torque);
        CHECK(back.dynamics->platform.inertia == g.dynamics->platform.inertia);
    }
}

TEST_CASE("dynamics JSON: bad inputs name their key", "[dynamics][geometry][bad-input]") {
    const std::vector<std::pair<std::string, std::string>> cases{
        {R"({"dynamics": 1})", "g.dynamics: must be an object"},
        {R"({"dynamics": {"mass": 1}})", "g.dynamics.mass: unknown key"},
        {R"({"dynamics": {"proximal": {"mass": [0.1, 0.1, -0.1]}}})", "g.dynamics.proximal.mass[2]: must be >= 0"},
        {R"({"dynamics": {"proximal": {"mass": -1}}})", "g.dynamics.proximal.mass: must be >= 0"},
        {R"({"dynamics": {"proximal": {"mass": [1, 1]}}})", "g.dynamics.proximal.mass: must be a number"},
        {R"({"dynamics": {"distal": {"inertia": [1, "x", 1]}}})", "g.dynamics.distal.inertia[1]: must be a number"},
        {R"({"dynamics": {"distal": {"length": 1}}})", "g.dynamics.distal.length: unknown key"},
        {R"({"dynamics": {"distal": {"com": true}}})", "g.dynamics.distal.com: must be a number"},
        {R"({"dynamics": {"platform": {"mass": [1, 1, 1]}}})", "g.dynamics.platform.mass: must be a number"},
        {R"({"dynamics": {"platform": {"inertia": -1e-9}}})", "g.dynamics.platform.inertia: must be >= 0"},
        {R"({"dynamics": {"payload": {"offset": [1]}}})", "g.dynamics.payload.offset: must be a pair"},
        {R"({"dynamics": {"payload": {"offset": [1, null]}}})", "g.dynamics.payload.offset[1]: must be a number"},
        {R"({"dynamics": {"payload": {"inertia": -1}}})", "g.dynamics.payload.inertia: must be >= 0"},
        {R"({"dynamics": {"rotor_inertia": [0, -1, 0]}})", "g.dynamics.rotor_inertia[1]: must be >= 0"},
        {R"({"dynamics": {"length_unit_m": 0}})", "g.dynamics.length_unit_m: must be > 0"},
        {R"({"dynamics": {"length_unit_m": "1"}})", "g.dynamics.length_unit_m: must be a number"},
        {R"({"dynamics": {"gravity": [0, 0, -9.81]}})", "g.dynamics.gravity: must be a pair"},
        {R"({"dynamics": {"max_torque": 0}})", "g.dynamics.max_torque: must be > 0"},
        {R"({"dynamics": {"max_torque": [1, 2, -3]}})", "g.dynamics.max_torque[2]: must be > 0"},
        {R"({"dynamics": {"parallelogram": {"crank_mass": 1}}})", "g.dynamics.parallelogram: only applies"},
        {R"({"drive": "parallelogram", "dynamics": {"parallelogram": {"crank_length": 0}}})",
         "g.dynamics.parallelogram.crank_length: must be > 0"},
        {R"({"drive": "parallelogram", "dynamics": {"parallelogram": {"crank": 1}}})",
         "g.dynamics.parallelogram.crank: unknown key"},
        // Accepted before, they gave "time scaling stalls" or a torque of -nan N m.
        {R"({"dynamics": {"platform": {"mass": 1e300}}})",
         "g.dynamics.platform.mass: magnitude above the bound 1e+09 (the torques would overflow), got 1e+300"},
        {R"({"dynamics": {"gravity": [0, -1e10]}})", "g.dynamics.gravity[1]: magnitude above the bound 1e+09"},
        {R"({"dynamics": {"max_torque": 1e-300}})", "g.dynamics.max_torque: below the bound 1e-09"},
        {R"({"dynamics": {"length_unit_m": 1e-12}})", "g.dynamics.length_unit_m: below the bound 1e-09"},
    };
    for (const auto& [text, message] : cases) {
        INFO(text);
        const std::string what = error_of(text);
        CHECK(what.substr(0, message.size()) == message);
    }
}

TEST_CASE("dynamics parameters: non-finite values set in code are rejected by name", "[dynamics][geometry][bad-input]") {
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    auto field_of = [](const Geometry& g) {
        try {
            Mechanism{g};
        } catch (const Error& e) {
            return e.field();
        }
        return std::string("(accepted)");
    };
    Geometry g;
    g.dynamics = DynamicsParameters{};
    CHECK(field_of(g) == "(accepted)");
    g.dynamics->distal.com[1] = nan;
    CHECK(field_of(g) == "dynamics.distal.com[1]");
    g.dynamics = DynamicsParameters{};
    g.dynamics->gravity.x() = inf;
    CHECK(field_of(g) == "dynamics.gravity[0]");
    g.dynamics = DynamicsParameters{};
    g.dynamics->payload.mass = -inf;
    CHECK(field_of(g) == "dynamics.payload.mass");
    g.dynamics = DynamicsParameters{};
    g.dynamics->proximal.inertia = LegValues{{0.0, 0.0, nan}};
    CHECK(field_of(g) == "dynamics.proximal.inertia[2]");
}

TEST_CASE("dynamics: the table-top example geometry loads and needs torques within its limit", "[dynamics][geometry]") {
    const Geometry g = Geometry::load(VAM_SOURCE_DIR "/examples/geometries/tabletop.json");
    REQUIRE(g.dynamics);
    CHECK(g.drive == DriveModel::Parallelogram);
    CHECK(g.dynamics->length_unit_m == 0.05);
    REQUIRE(g.dynamics->max_torque);
    const Mechanism m(g);
    const DynamicsModel model(m);
    DynamicsData data;
    // 1 m/s^2 and 10 rad/s^2 from rest at a central pose: well within 3 N m in every mode.
    const Pose centre{5.0, 3.0, 0.3};
    const auto& all = inverse_dynamics(model, data, centre, Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.0, 10.0),
                                       Eigen::Vector3d::Zero());
    for (ActuatingMode mode : all_actuating_modes()) {
        INFO("mode " << mode.number() << " torques " << all[mode.number() - 1].torque.transpose());
        REQUIRE(all[mode.number() - 1].valid());
        CHECK(all[mode.number() - 1].torque.cwiseAbs().maxCoeff() < (*g.dynamics->max_torque)[0]);
        CHECK(all[mode.number() - 1].torque.cwiseAbs().maxCoeff() > 0.0);
    }
}

}  // namespace test_dynamics_parameters
