// Per-mode criteria on the evaluator (vam/kinematics/mode_criterion.hpp): with a criterion
// added, every method's verdict is the plain evaluator's and the criterion's, at seeded
// poses; the criterion is not consulted where the indices already fail everything.

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"

namespace test_mode_criterion {

using namespace vam;

namespace {

// Passes the modes of `bits` where x < `edge`, nothing elsewhere; counts its calls.
class HalfPlane final : public ModeCriterion {
public:
    HalfPlane(unsigned bits, double edge) : bits_(bits), edge_(edge) {}
    unsigned within_modes(const Pose& pose) const override {
        ++calls;
        return pose.x < edge_ ? bits_ : 0u;
    }
    std::string why_fails(const Pose& pose, ActuatingMode mode) const override {
        return (within_modes(pose) >> (mode.number() - 1)) & 1u ? "" : "outside the half-plane";
    }
    mutable std::atomic<int> calls{0};

private:
    unsigned bits_;
    double edge_;
};

unsigned expected(const HalfPlane& c, const Pose& p) {
    const int before = c.calls.load();
    const unsigned bits = c.within_modes(p);
    c.calls = before;
    return bits;
}

}  // namespace

TEST_CASE("a criterion added to the evaluator narrows every method alike", "[kinematics][criterion]") {
    const Mechanism mech;
    const ModeEvaluator plain(mech);
    const auto criterion = std::make_shared<HalfPlane>(0b10110101u, 6.0);
    const ModeEvaluator narrowed = plain.with_criterion(criterion);
    REQUIRE(narrowed.criteria().size() == plain.criteria().size() + 1);
    const Box2 box = mech.reachable_box();
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> ux(box.lo.x(), box.hi.x()), uy(box.lo.y(), box.hi.y()), uphi(-1.0, 1.0);
    int narrowed_poses = 0;
    for (int i = 0; i < 3000; ++i) {
        const Pose p{ux(rng), uy(rng), uphi(rng)};
        const ModeSet base = plain.valid_modes(p);
        const ModeSet want = base & ModeSet(static_cast<std::uint8_t>(expected(*criterion, p)));
        CHECK(narrowed.valid_modes(p) == want);
        CHECK(narrowed.index_valid_modes(p) == (plain.index_valid_modes(p) & ModeSet(static_cast<std::uint8_t>(expected(*criterion, p)))));
        PoseEvaluation e;
        narrowed.evaluate(p, e);
        CHECK(e.valid == want);
        for (ActuatingMode m : all_actuating_modes()) {
            CHECK(narrowed.is_valid(p, m) == want.contains(m));
            CHECK(e.modes[m.number() - 1].valid == want.contains(m));
            CHECK(narrowed.evaluate(p, m).valid == want.contains(m));
            // The indices themselves are the plain evaluator's.
            CHECK(narrowed.evaluate(p, m).inv_kappa == plain.evaluate(p, m).inv_kappa);
        }
        if (!(want == base)) ++narrowed_poses;
    }
    CHECK(narrowed_poses > 100);
    // Where the indices fail every mode, valid_modes does not ask the criterion.
    const int calls = criterion->calls.load();
    CHECK(narrowed.valid_modes(Pose{100.0, 100.0, 0.0}).empty());
    CHECK(criterion->calls.load() == calls);
    // A restricted copy keeps its criteria.
    CHECK(narrowed.restricted_to(ModeSet::all()).criteria().size() == narrowed.criteria().size());
    REQUIRE_THROWS_WITH(plain.with_criterion(nullptr), Catch::Contains("criterion"));
}

}  // namespace test_mode_criterion
