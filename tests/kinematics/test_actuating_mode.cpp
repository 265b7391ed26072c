#include <catch2/catch.hpp>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/base/error.hpp"

namespace test_actuating_mode {

using namespace vam;

TEST_CASE("actuating modes are numbered as the paper's Table 1") {
    // Table 1, "active angles" column, transcribed from the paper.
    const char* table1[8] = {"(alpha1, alpha2, alpha3)", "(alpha1, alpha2, delta3)", "(alpha1, delta2, alpha3)",
                             "(delta1, alpha2, alpha3)", "(alpha1, delta2, delta3)", "(delta1, delta2, alpha3)",
                             "(delta1, alpha2, delta3)", "(delta1, delta2, delta3)"};
    for (int n = 1; n <= 8; ++n) {
        const ActuatingMode m = ActuatingMode::from_number(n);
        CHECK(m.number() == n);
        CHECK(m.active_joints() == table1[n - 1]);
        CHECK(ActuatingMode::from_mask(m.mask()) == m);
        CHECK(all_actuating_modes()[n - 1] == m);
    }
}

TEST_CASE("mode numbers outside 1-8 are rejected with the value named") {
    for (int bad : {0, 9, -1, 100}) {
        try {
            ActuatingMode::from_number(bad);
            FAIL("accepted " << bad);
        } catch (const Error& e) {
            CHECK(e.kind() == Error::Kind::InvalidInput);
            CHECK(e.field() == "actuating mode");
            CHECK_THAT(e.reason(), Catch::Contains(std::to_string(bad)));
        }
    }
    CHECK_THROWS_AS(ActuatingMode::from_mask(8), Error);
}

TEST_CASE("clutch changes count the legs whose driven joint differs") {
    const auto m = [](int n) { return ActuatingMode::from_number(n); };
    CHECK(m(1).clutch_changes_to(m(8)) == 3);
    CHECK(m(1).clutch_changes_to(m(2)) == 1);
    CHECK(m(2).clutch_changes_to(m(3)) == 2);
    CHECK(m(5).clutch_changes_to(m(5)) == 0);
}

TEST_CASE("mode sets") {
    ModeSet s;
    CHECK(s.empty());
    s.insert(ActuatingMode::from_number(3));
    s.insert(ActuatingMode::from_number(8));
    CHECK(s.size() == 2);
    CHECK(s.contains(ActuatingMode::from_number(8)));
    CHECK_FALSE(s.contains(ActuatingMode::from_number(1)));
    CHECK(s.str() == "{3, 8}");
    CHECK(ModeSet::all().size() == 8);
}

TEST_CASE("working modes parse three signs") {
    CHECK(WorkingMode::parse("+-+").sign == std::array<int, 3>{{1, -1, 1}});
    CHECK(WorkingMode::parse("---").str() == "---");
    CHECK_THROWS_AS(WorkingMode::parse("++"), Error);
    CHECK_THROWS_AS(WorkingMode::parse("+x+"), Error);
}

}  // namespace test_actuating_mode
