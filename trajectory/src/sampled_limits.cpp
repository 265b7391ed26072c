#include "sampled_limits.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "sample_torques.hpp"

namespace vam::detail {
namespace {

// Each dilation aims this much beyond what the samples need, so that the motion between
// the samples stays within the limits too.
constexpr double kDilationMargin = 2e-3;
// The rounds of the dilation loop: the dilations multiply, and each round measures the
// profile dilated so far, so a few rounds settle (more than this means a limit that no
// dilation meets, such as a static torque).
constexpr int kDilationRounds = 12;
// Where a torque check probes each interval of a grid profile, as shares of the interval:
// near both ends (sddot jumps at the knots, so each side is probed on its own) and at the
// middle.
constexpr double kKnotProbes[] = {1e-3, 1.0 - 1e-3};

}  // namespace

std::shared_ptr<const DynamicsModel> dynamics_model_of(const Mechanism& m) {
    if (!m.geometry().dynamics) return nullptr;
    return std::make_shared<const DynamicsModel>(m);
}

std::optional<TorqueLimit> torque_limit_of(const Mechanism& m, std::shared_ptr<const DynamicsModel> model,
                                           const Eigen::Vector3d& wrench) {
    const auto& d = m.geometry().dynamics;
    if (!d || !d->max_torque || !model) return std::nullopt;
    TorqueLimit t;
    t.model = std::move(model);
    t.limit = Eigen::Vector3d((*d->max_torque)[0], (*d->max_torque)[1], (*d->max_torque)[2]);
    t.wrench = wrench;
    return t;
}

double SampledJointRates::dilation(const SmoothCurve& curve, const TimeScaling& scaling) const {
    return sampled_peaks(mechanism_, curve, scaling, h_, &limits_, false).ratio;
}

double SampledTorque::dilation(const SmoothCurve& curve, const TimeScaling& scaling) const {
    double mu = 1.0;
    DynamicsData data;
    const double duration = scaling.duration();
    auto probe = [&](double t) {
        double sdot = 0.0, sddot = 0.0;
        scaling.rates_at(t, sdot, sddot);
        // The sample's torques (as the output computes them) and the static ones at its pose.
        const double s = scaling.s_at(t);
        const Pose pose = curve.pose(s);
        Eigen::Vector3d d1, d2;
        curve.derivatives(s, d1, d2);
        const std::array<double, 3> tau = sample_torques(*limit_.model, data, pose, curve.mode(), d1 * sdot,
                                                         d2 * (sdot * sdot) + d1 * sddot, limit_.wrench);
        const ModeTorques stat = mode_static_torques(*limit_.model, data, curve.mode(), limit_.wrench);
        if (!stat.valid()) return;  // not where sample_torques found torques
        for (int i = 0; i < 3; ++i) {
            const double c = stat.torque[i], d = tau[i] - c, l = limit_.limit[i];
            if (!(std::abs(c) < l)) continue;
            const double bound = d > 0.0 ? share_ * (l - c) : -share_ * (l + c);
            if (std::abs(d) <= std::abs(bound)) continue;
            mu = std::min(mu, bound / d);
        }
    };
    const long n = static_cast<long>(std::ceil(duration / h_));
    for (long j = 0; j <= n; ++j) probe(std::min(static_cast<double>(j) * h_, duration));
    const std::vector<double>& knots = scaling.grid_t();
    if (at_knots_ && !scaling.piecewise_cubic() && knots.size() >= 2 && knots.back() > 0.0) {
        const double lambda = duration / knots.back();  // the dilation (no averaging window)
        for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
            const double t0 = lambda * knots[k], dt = lambda * (knots[k + 1] - knots[k]);
            if (!(dt > 0.0)) continue;
            for (const double share : kKnotProbes) probe(std::min(t0 + share * dt, duration));
        }
    }
    return mu >= 1.0 ? 1.0 : 1.0 / std::sqrt(mu);
}

std::optional<TimeScaling> dilate_within(const SmoothCurve& curve, const TimeScaling& base, double window,
                                         const std::vector<const SampledConstraint*>& constraints) {
    double lambda = 1.0;
    for (int round = 0; round < kDilationRounds; ++round) {
        TimeScaling candidate = base.with_smoothing(window, lambda);
        double need = 0.0;
        for (const SampledConstraint* c : constraints) need = std::max(need, c->dilation(curve, candidate));
        if (need <= 1.0) return candidate;
        lambda *= need * (1.0 + kDilationMargin);
    }
    return std::nullopt;
}

}  // namespace vam::detail
