// The batch evaluator against the scalar ModeEvaluator: the same bits, pose by pose,
// in every mode, for both indices and both drive models, whatever the batch size and
// the thread count.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "test_support.hpp"
#include "vam/validity/batch.hpp"
#include "vam/base/error.hpp"
#include "vam/collision/joint_limit_checks.hpp"
#include "vam/validity/workspace.hpp"

namespace test_batch {

using namespace vam;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Poses over the reachable box at any phi (about half unreachable), seeded, plus the
// awkward ones: stretched legs (serial singularities), non-finite coordinates.
PoseBatch mixed_poses(const Mechanism& m, int count, unsigned seed) {
    std::mt19937 rng(seed);
    const Box2 box = m.reachable_box();
    std::uniform_real_distribution<double> ux(box.lo.x(), box.hi.x()), uy(box.lo.y(), box.hi.y()), uphi(-3.2, 3.2);
    PoseBatch b;
    for (int i = 0; i < count; ++i) b.push_back(Pose{ux(rng), uy(rng), uphi(rng)});
    for (int leg = 0; leg < 3; ++leg) b.push_back(test::stretched_leg_pose(m, leg));
    b.push_back(Pose{std::numeric_limits<double>::quiet_NaN(), 5.0, 0.1});
    b.push_back(Pose{5.0, std::numeric_limits<double>::infinity(), 0.1});
    return b;
}

void require_same_as_scalar(const BatchEvaluator& batch, const PoseBatch& poses, int threads) {
    BatchEvaluation out;
    batch.evaluate(poses, out, kBatchValid | kBatchCriteria | kBatchIndices, threads);
    REQUIRE(out.size() == poses.size());
    const ModeEvaluator& scalar = batch.scalar();
    const double min_cos_psi = std::cos(deg_to_rad(scalar.thresholds().max_psi_deg));
    std::size_t mismatches = 0, valid_count = 0, reachable_but_invalid = 0, outside_limits = 0;
    PoseEvaluation e;
    for (std::size_t i = 0; i < poses.size(); ++i) {
        scalar.evaluate(poses.at(i), e);
        const bool feasible = e.reachable && e.within_limits;
        bool same = out.feasible[i] == (feasible ? 1 : 0) && out.valid[i] == scalar.valid_modes(poses.at(i)) &&
                    out.valid[i] == e.valid;
        ModeSet psi, kappa;
        for (int n = 1; n <= 8; ++n) {
            const ModeIndices& m = e.modes[n - 1];
            same = same && same_bits(out.inv_kappa[(n - 1) * poses.size() + i], m.inv_kappa) &&
                   same_bits(out.cos_psi[(n - 1) * poses.size() + i], m.cos_psi);
            if (feasible && m.cos_psi > min_cos_psi) psi.insert(ActuatingMode::from_number(n));
            if (feasible && m.inv_kappa > scalar.thresholds().min_inv_kappa) kappa.insert(ActuatingMode::from_number(n));
        }
        same = same && out.psi_holds[i] == psi && out.kappa_holds[i] == kappa;
        valid_count += static_cast<std::size_t>(e.valid.size());
        reachable_but_invalid += e.reachable && e.valid.size() < 8;
        outside_limits += e.reachable && !e.within_limits;
        // The joint-limit test compares directions, the scalar one angles: they may
        // disagree by rounding at a limit's end, nowhere else.
        Posture q;
        const bool at_limit_end = e.reachable && inverse_kinematics(scalar.mechanism(), poses.at(i), q) &&
                                  std::abs(joint_limit_margin(scalar.mechanism().geometry().joint_limits,
                                                              joint_angles(scalar.mechanism(), q))) < 1e-9;
        if (!same && !at_limit_end) {
            ++mismatches;
            UNSCOPED_INFO("pose " << i << ": " << poses.x[i] << ", " << poses.y[i] << ", " << poses.phi[i]);
        }
    }
    CHECK(mismatches == 0);
    // The criteria alone (decided by products away from the thresholds): the same sets.
    BatchEvaluation alone;
    batch.evaluate(poses, alone, kBatchCriteria, threads);
    CHECK(alone.psi_holds == out.psi_holds);
    CHECK(alone.kappa_holds == out.kappa_holds);
    // The workload exercises valid and invalid modes alike.
    CHECK(valid_count > poses.size() / 8);
    CHECK(reachable_but_invalid > poses.size() / 20);
    if (!scalar.mechanism().geometry().joint_limits.empty()) CHECK(outside_limits > poses.size() / 50);
}

}  // namespace

TEST_CASE("batch evaluator: the scalar evaluator's bits in every mode", "[batch]") {
    INFO("SIMD target " << BatchEvaluator::simd_target());
    Geometry parallelogram;
    parallelogram.drive = DriveModel::Parallelogram;
    Geometry other;  // unequal legs, another working mode
    other.proximal_lengths = {3.5, 2.5, 3.0};
    other.distal_lengths = {2.5, 3.5, 3.2};
    other.working_mode = WorkingMode::parse("+-+");
    Geometry limited;  // every kind of joint limit, some legs only
    limited.joint_limits.elbow = {AngleInterval{-160.0, 160.0}, AngleInterval{-160.0, 160.0}, AngleInterval{-160.0, 160.0}};
    limited.joint_limits.alpha[0] = AngleInterval{-90.0, 170.0};
    limited.joint_limits.absolute_distal[1] = AngleInterval{100.0, 350.0};
    limited.joint_limits.platform[2] = AngleInterval{-150.0, 150.0};
    unsigned seed = 11;
    for (const Geometry& g : {Geometry{}, parallelogram, other, limited}) {
        const Mechanism m(g);
        for (ConditionIndex index : {ConditionIndex::J, ConditionIndex::A}) {
            IndexOptions o;
            o.index = index;
            const BatchEvaluator batch(m, o, Thresholds{0.2, 60.0});
            require_same_as_scalar(batch, mixed_poses(m, 3000, seed++), 1);
        }
    }
    // Default thresholds, the grid of Table 2, two threads.
    const Mechanism m;
    PoseBatch grid;
    const PositionGrid g = PositionGrid::covering(m.reachable_box(deg_to_rad(17.5)), 120);
    for (int iy = 0; iy < g.ny; ++iy) {
        for (int ix = 0; ix < g.nx; ++ix) grid.push_back(Pose{g.node(ix, iy).x(), g.node(ix, iy).y(), deg_to_rad(17.5)});
    }
    require_same_as_scalar(BatchEvaluator(m), grid, 2);
}

TEST_CASE("batch evaluator: results do not depend on batch size, offset or threads", "[batch]") {
    const Mechanism m;
    const BatchEvaluator batch(m);
    const PoseBatch all = mixed_poses(m, 9000, 5);
    BatchEvaluation whole, two;
    batch.evaluate(all, whole, kBatchValid | kBatchIndices, 1);
    batch.evaluate(all, two, kBatchValid | kBatchIndices, 2);
    CHECK(whole.valid == two.valid);
    CHECK(whole.inv_kappa == two.inv_kappa);
    for (std::size_t first : {0u, 1u, 3u, 7u}) {
        for (std::size_t count : {0u, 1u, 2u, 5u, 9u, 17u}) {
            BatchEvaluation part;
            batch.evaluate(all.x.data() + first, all.y.data() + first, all.phi.data() + first, count, part, kBatchValid);
            REQUIRE(part.size() == count);
            for (std::size_t i = 0; i < count; ++i) CHECK(part.valid[i] == whole.valid[first + i]);
        }
    }
    const auto in_mode = whole.poses_valid_in(ActuatingMode::from_number(5));
    REQUIRE(!in_mode.empty());
    for (std::size_t i : in_mode) CHECK(whole.valid[i].contains(ActuatingMode::from_number(5)));
}

TEST_CASE("batch evaluator: bad input is rejected", "[batch]") {
    const BatchEvaluator batch{Mechanism{}};
    PoseBatch b;
    b.push_back(Pose{5.0, 3.0, 0.0});
    b.phi.push_back(0.0);
    BatchEvaluation out;
    CHECK_THROWS_AS(batch.evaluate(b, out), Error);
    b.phi.pop_back();
    CHECK_THROWS_AS(batch.evaluate(b, out, kBatchValid, 0), Error);
    CHECK_THROWS_AS(batch.evaluate(b, out, 8u), Error);
    batch.evaluate(b, out);
    CHECK(out.size() == 1);
}

TEST_CASE("workspace maps on the batch evaluator: the scalar criteria, node by node", "[batch][workspace]") {
    const Mechanism m;
    WorkspaceOptions o;
    o.grid = 61;
    const OrientationSweep sweep{5.0, 25.0, 2.0};
    const DextrousMap map = compute_dextrous_map(m, sweep, o);
    const CriteriaEvaluator scalar(m, o);
    const std::vector<double> phis = sweep.samples_rad();
    std::size_t differing = 0, good_nodes = 0;
    for (int iy = 0; iy < map.grid.ny; ++iy) {
        for (int ix = 0; ix < map.grid.nx; ++ix) {
            const Vec2 p = map.grid.node(ix, iy);
            const std::size_t node = map.grid.index(ix, iy);
            const bool sweepable = sweep_reachable(m, p, phis.front(), phis.back());
            CriterionModes good{ModeSet::all(), ModeSet::all(), ModeSet::all()};
            unsigned vam = 0x7u;
            for (double phi : phis) {  // every criterion at every phi: no early exit
                const CriterionModes holds = scalar.evaluate(Pose{p.x(), p.y(), phi});
                for (int c = 0; c < kWorkspaceCriterionCount; ++c) {
                    good[c] = good[c] & holds[c];
                    if (holds[c].empty()) vam &= ~(1u << c);
                }
            }
            if (!sweepable) good = CriterionModes{}, vam = 0;
            good_nodes += vam != 0;
            const bool same = map.sweepable[node] == sweepable && map.good_vam[node] == vam &&
                              map.good_modes[node][0] == good[0] && map.good_modes[node][1] == good[1] &&
                              map.good_modes[node][2] == good[2];
            differing += !same;
        }
    }
    CHECK(differing == 0);
    CHECK(good_nodes > 100);

    const WorkspaceSlice slice = compute_workspace_slice(m, deg_to_rad(17.5), o);
    differing = 0;
    for (int iy = 0; iy < slice.grid.ny; ++iy) {
        for (int ix = 0; ix < slice.grid.nx; ++ix) {
            const Vec2 p = slice.grid.node(ix, iy);
            const CriterionModes holds = scalar.evaluate(Pose{p.x(), p.y(), slice.phi});
            const CriterionModes& got = slice.holds[slice.grid.index(ix, iy)];
            differing += !(got[0] == holds[0] && got[1] == holds[1] && got[2] == holds[2]);
        }
    }
    CHECK(differing == 0);
}

TEST_CASE("batch evaluator: criteria at poses right on the thresholds", "[batch]") {
    // Thresholds taken from the poses' own values put those poses within rounding of
    // them, where the batch kernel decides by the values themselves.
    const Mechanism m;
    const auto poses = test::random_reachable_poses(m, 40, 9);
    PoseBatch batch;
    for (const Pose& p : poses) batch.push_back(p);
    const ModeEvaluator reference(m);
    std::size_t checked = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
        PoseEvaluation e;
        reference.evaluate(poses[i], e);
        const ModeIndices& v = e.modes[i % 8];
        if (!(v.inv_kappa > 0.0 && v.inv_kappa < 1.0 && v.cos_psi > 0.0 && v.cos_psi < 1.0)) continue;
        const Thresholds t{v.inv_kappa, rad_to_deg(std::acos(v.cos_psi))};
        if (t.max_psi_deg <= 0.0 || t.max_psi_deg > 90.0) continue;
        const BatchEvaluator ev(m, IndexOptions{}, t);
        BatchEvaluation out;
        ev.evaluate(batch, out, kBatchCriteria);
        const double min_cos_psi = std::cos(deg_to_rad(t.max_psi_deg));
        for (std::size_t j = 0; j < poses.size(); ++j) {
            PoseEvaluation f;
            ev.scalar().evaluate(poses[j], f);
            ModeSet psi, kappa;
            for (int n = 1; n <= 8; ++n) {
                if (f.modes[n - 1].cos_psi > min_cos_psi) psi.insert(ActuatingMode::from_number(n));
                if (f.modes[n - 1].inv_kappa > t.min_inv_kappa) kappa.insert(ActuatingMode::from_number(n));
            }
            CHECK(out.psi_holds[j] == psi);
            CHECK(out.kappa_holds[j] == kappa);
        }
        ++checked;
    }
    CHECK(checked > 10);
}

TEST_CASE("batch evaluator: a second index in the same pass decides as its own evaluator", "[batch]") {
    Geometry limited;
    limited.joint_limits.elbow = {AngleInterval{-150.0, 150.0}, std::nullopt, AngleInterval{-150.0, 150.0}};
    for (const Geometry& g : {Geometry{}, limited}) {
        const Mechanism m(g);
        const PoseBatch poses = mixed_poses(m, 4000, 21);
        IndexOptions j, a;
        a.index = ConditionIndex::A;
        a.normalizing_length = 7.0;
        for (const auto& [first, second] : {std::pair{j, a}, std::pair{a, j}}) {
            const Thresholds t{0.15, 75.0};
            BatchEvaluation both, alone_first, alone_second;
            BatchEvaluator(m, first, t, second).evaluate(poses, both, kBatchCriteria | kBatchSecondKappa | kBatchValid);
            BatchEvaluator(m, first, t).evaluate(poses, alone_first, kBatchCriteria | kBatchValid);
            BatchEvaluator(m, second, t).evaluate(poses, alone_second, kBatchCriteria);
            CHECK(both.valid == alone_first.valid);
            CHECK(both.psi_holds == alone_first.psi_holds);
            CHECK(both.kappa_holds == alone_first.kappa_holds);
            CHECK(both.second_kappa_holds == alone_second.kappa_holds);
            CHECK(both.second_kappa_holds != both.kappa_holds);  // the two indices do differ here
        }
    }
    BatchEvaluation out;
    CHECK_THROWS_AS(BatchEvaluator(Mechanism{}).evaluate(PoseBatch{}, out, kBatchSecondKappa), Error);
}

}  // namespace test_batch
