#include "curve_timing.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "vam/base/error.hpp"
#include "vam/trajectory/jerk_optimal.hpp"
#include "vam/trajectory/jerk_profile.hpp"
#include "vam/trajectory/torque_constraint.hpp"

namespace vam::detail {
namespace {

// The share of each limit that the sampled checks of a jerk-limited candidate hold it to:
// the samples are every kJerkSampleStep at most, and the motion between them may exceed
// what they see by a little.
constexpr double kSampledLimitShare = 0.995;
// The sampling step of a jerk-limited candidate's checks (s), at most the output's: finer
// than any output rate, so that every output passes.
constexpr double kJerkSampleStep = 0.002;
// The variations of the local speed bound at which the S-curve candidates cut the curve's
// pieces (jerk_limited_scaling; 0: the pieces whole): tighter bounds per part, more
// junctions at zero acceleration; neither always wins.
constexpr double kVariations[] = {0.0, 2.0, 1.25};
// The share of each limit that the optimised candidate is solved under (its limits hold
// where they are read, five states an interval; the sampled checks then dilate it within
// kSampledLimitShare).
constexpr double kOptimisedShare = 0.98;
// The averaged candidate's moving windows, as multiples of the shortest joint ramp a / j.
constexpr double kWindowFactors[] = {0.5, 1.0, 2.0, 4.0};
// The share of each joint's jerk limit that its path term |q'''| sdot^3 may take in the
// averaged candidate's TOPP-RA (JointJerkSpeedConstraint): the rest is left to the terms
// the averaging and the dilation handle.
constexpr double kJerkSpeedShare = 0.5;
// Rounds of speed caps of the averaged candidate (each caps sdot^2 where the sampled peaks
// exceed a limit and recomputes the profile).
constexpr int kCapRounds = 12;
// A cap takes sdot^2 this far below what the excess calls for: close to 1, so that the
// caps slow the curve little more than its excesses need (on the demonstration query's
// long blended curve among pegs.json, a share of 0.9 cost 1.3 % more than 0.97), with
// more rounds to settle.
constexpr double kCapShare = 0.97;
// A cap reaches this many windows of motion either side of the excess (the averaging
// spreads a grid point's speed over one window each way), plus kCapSlack in s.
constexpr double kCapReachWindows = 2.0;
constexpr double kCapSlack = 1e-6;
// The torque limit's checks between TOPP-RA's grid points: kTorqueChecksPerSample per
// output sample period, at least every kTorqueSampleStep seconds (and inside every
// interval of the profile).
constexpr double kTorqueChecksPerSample = 3.0;
constexpr double kTorqueSampleStep = 1e-3;
// Where the static torques come close to the limit, the dynamic share they leave changes
// fast along the curve and the grid points miss its narrowest place: a uniform dilation
// of the whole piece is then far longer than needed. The piece is timed again on grids
// this many times finer while its dilation exceeds kFinerGridWorth times TOPP-RA's
// duration (below that a finer grid cannot gain enough to pay its cost).
constexpr double kFinerGrids[] = {4.0, 16.0};
constexpr double kFinerGridWorth = 1.01;
// The largest grid_per_motion of a finer grid (an int for any option).
constexpr double kMaxGridPerMotion = 1e6;

// The shortest of the candidates that fit.
class Shortest {
public:
    void keep(const std::optional<TimeScaling>& t) {
        if (t && (!best_ || t->duration() < best_->duration())) best_ = t;
    }
    const std::optional<TimeScaling>& best() const { return best_; }

private:
    std::optional<TimeScaling> best_;
};

// The averaged candidate's profile for one window: `optimal` with sdot^2 capped on the
// grid where the sampled peaks of the averaged profile exceed a limit, recomputed for a
// few rounds.
TimeScaling capped_profile(const Mechanism& m, const SmoothCurve& c, const std::vector<PathGridPoint>& grid,
                           const std::vector<std::shared_ptr<const PathConstraint>>& constraints,
                           const TimeScaling& optimal, double window, const JointRateLimits& limits, double h) {
    std::vector<double> caps(grid.size(), std::numeric_limits<double>::infinity());
    TimeScaling base = optimal;
    for (int round = 0; round < kCapRounds; ++round) {
        const SampledPeaks p = sampled_peaks(m, c, base.with_smoothing(window, 1.0), h, &limits);
        if (p.over.empty()) break;
        const auto& gs = base.grid_s();
        const auto& gx = base.grid_x();
        for (const auto& [s_over, ratio] : p.over) {
            const auto k = static_cast<std::size_t>(std::lower_bound(gs.begin(), gs.end(), s_over) - gs.begin());
            const double reach = kCapReachWindows * window * std::sqrt(gx[std::min(k, gx.size() - 1)]) + kCapSlack;
            for (std::size_t i = 0; i < gs.size(); ++i)
                if (std::abs(gs[i] - s_over) <= reach) caps[i] = std::min(caps[i], kCapShare * gx[i] / (ratio * ratio));
        }
        std::vector<std::shared_ptr<const PathConstraint>> capped = constraints;
        capped.push_back(std::make_shared<SpeedCapConstraint>(gs, caps));
        base = time_optimal_scaling(grid, capped);
    }
    return base;
}

}  // namespace

CurveTiming::CurveTiming(const Mechanism& m, const TrajectoryOptions& o, const Eigen::Vector3d& wrench)
    : mechanism_(m), options_(o), model_(dynamics_model_of(m)), torque_(torque_limit_of(m, model_, wrench)) {}

TimeScaling CurveTiming::time(const SmoothCurve& c) const { return time_with(c, options_); }

TimeScaling CurveTiming::time_with(const SmoothCurve& c, const TrajectoryOptions& o) const {
    const Mechanism& m = mechanism_;
    // Each joint within its own limits (TrajectoryOptions: the limits in force).
    const JointRateLimits fraction = joint_rate_limits(o, o.limit_fraction);
    std::vector<std::shared_ptr<const PathConstraint>> constraints{
        std::make_shared<JointVelocityConstraint>(fraction.velocity),
        std::make_shared<JointAccelerationConstraint>(fraction.acceleration)};
    // The torque limit (docs/dynamics.md): a constraint beside the joint limits, with the
    // same safety factor.
    if (torque_)
        constraints.push_back(
            std::make_shared<JointTorqueConstraint>(torque_->model, c, torque_->limit, o.limit_fraction, torque_->wrench));
    std::vector<PathGridPoint> grid = joint_path_grid(m, c, o);
    if (!o.has_jerk_limit()) return time_optimal_scaling(grid, constraints);

    // q''' by differences of q'' along the grid (the jerk's path term).
    for (std::size_t i = 0; i < grid.size(); ++i) {
        const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(grid.size() - 1, i + 1);
        grid[i].qppp = (grid[hi].qpp - grid[lo].qpp) / (grid[hi].s - grid[lo].s);
    }
    // The sampled limits every candidate is dilated within.
    const JointRateLimits limits = joint_rate_limits(o, kSampledLimitShare);
    const double h = std::min(o.dt, kJerkSampleStep);
    const SampledJointRates rates(m, limits, h);
    std::optional<SampledTorque> torque;
    if (torque_) torque.emplace(*torque_, kSampledLimitShare, h);
    std::vector<const SampledConstraint*> sampled{&rates};
    if (torque) sampled.push_back(&*torque);

    // The candidates, the shortest within the sampled limits winning: the third-order
    // profile of jerk_profile.hpp under limit_fraction of the limits, each piece within
    // conservative bounds of its own (the curve's pieces whole, and cut where the local
    // speed bound varies by more than each kVariations factor); and the averaged TOPP-RA
    // profile, which follows the path's varying bounds (and the torque limit) where a long
    // piece's conservative bound is slow.
    std::vector<std::function<void(Shortest&)>> candidates;
    for (const double variation : kVariations)
        candidates.emplace_back([&, variation](Shortest& out) {
            try {
                out.keep(dilate_within(c,
                                       jerk_limited_scaling(grid, c.junctions(), fraction.velocity,
                                                            fraction.acceleration, fraction.jerk, variation),
                                       0.0, sampled));
            } catch (const Error& e) {
                if (e.kind() != Error::Kind::Internal) throw;  // no such profile: the other candidates remain
            }
        });
    // The averaged profile: TOPP-RA with JointJerkSpeedConstraint, s(t) averaged over a
    // moving window w (each jump of sddot becomes a ramp of duration w), sdot^2 capped
    // where the sampled peaks exceed a limit, then time dilated; several windows (the
    // shortest joint ramp a / j at these limits times kWindowFactors), each profile plain
    // and capped.
    candidates.emplace_back([&](Shortest& out) {
        const double a_over_j = (fraction.acceleration.array() / fraction.jerk.array()).minCoeff();
        std::vector<std::shared_ptr<const PathConstraint>> jerk_constraints = constraints;
        jerk_constraints.push_back(
            std::make_shared<JointJerkSpeedConstraint>(joint_rate_limits(o, 1.0).jerk, kJerkSpeedShare));
        const TimeScaling optimal = time_optimal_scaling(grid, jerk_constraints);
        for (const double factor : kWindowFactors) {
            const double window = factor * a_over_j;
            const TimeScaling capped = capped_profile(m, c, grid, jerk_constraints, optimal, window, limits, h);
            out.keep(dilate_within(c, optimal, window, sampled));
            out.keep(dilate_within(c, capped, window, sampled));
        }
    });
    Shortest best;
    for (const auto& candidate : candidates) candidate(best);
    // The path speed optimised under the joint limits at knots of s, the curve's
    // junctions among them (jerk_optimal.hpp), started from the best so far: kept only if
    // shorter.
    if (best.best()) {
        const JointRateLimits l = joint_rate_limits(o, kOptimisedShare);
        try {
            best.keep(dilate_within(c, jerk_optimised_scaling(grid, c.junctions(), *best.best(), l.velocity,
                                                           l.acceleration, l.jerk),
                                    0.0, sampled));
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::Internal) throw;  // no such profile: the best so far remains
        }
    }
    if (!best.best()) throw Error(Error::Kind::Internal, "trajectory", "the jerk limit could not be met on a piece");
    return *best.best();
}

TimeScaling CurveTiming::between_grid_points(const SmoothCurve& c, const TimeScaling& scaling) const {
    const TrajectoryOptions& o = options_;
    if (!torque_ || o.has_jerk_limit()) return scaling;
    const double h = std::min(o.dt / kTorqueChecksPerSample, kTorqueSampleStep);
    const SampledTorque torque(*torque_, 1.0, h, true);
    auto within = [&](const TimeScaling& t) {
        const std::optional<TimeScaling> out = dilate_within(c, t, 0.0, {&torque});
        if (!out)
            throw Error(Error::Kind::Internal, "trajectory",
                        "the torque limit could not be met between the timing's grid points on a piece");
        return *out;
    };
    // The candidates: TOPP-RA's profile, then the piece timed on finer grids while the
    // best so far is much longer than TOPP-RA's (kFinerGridWorth); the shortest wins.
    TimeScaling best = within(scaling);
    for (const double refine : kFinerGrids) {
        if (best.duration() <= kFinerGridWorth * scaling.duration()) break;
        TrajectoryOptions finer = o;
        finer.grid_step = o.grid_step / refine;
        finer.grid_per_motion = static_cast<int>(std::min(kMaxGridPerMotion, o.grid_per_motion * refine));
        const TimeScaling candidate = within(time_with(c, finer));
        if (candidate.duration() < best.duration()) best = candidate;
    }
    return best;
}

}  // namespace vam::detail
