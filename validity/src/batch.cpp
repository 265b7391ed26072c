// BatchEvaluator: the constants of the SIMD kernel (batch_kernel.cpp), the cosines of
// the orientations, and the split of a batch over threads.

#include "vam/validity/batch.hpp"

#include <algorithm>
#include <cmath>

#include "batch_kernel.hpp"
#include "vam/base/error.hpp"
#include "vam/base/parallel.hpp"

namespace vam {

void PoseBatch::clear() noexcept {
    x.clear();
    y.clear();
    phi.clear();
}

void PoseBatch::push_back(const Pose& pose) {
    x.push_back(pose.x);
    y.push_back(pose.y);
    phi.push_back(pose.phi);
}

void PoseBatch::validate() const {
    if (y.size() != x.size() || phi.size() != x.size()) {
        throw_invalid("pose batch", "x, y and phi must have the same length, got " + std::to_string(x.size()) + ", " +
                                        std::to_string(y.size()) + ", " + std::to_string(phi.size()));
    }
}

std::vector<std::size_t> BatchEvaluation::poses_valid_in(ActuatingMode mode) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < valid.size(); ++i) {
        if (valid[i].contains(mode)) out.push_back(i);
    }
    return out;
}

namespace {

// The geometry's joint limits as the kernel tests them: by the middle and half-width
// of each interval (batch_kernel.hpp). A full turn holds every angle and is dropped.
void add_joint_limits(const JointLimits& limits, detail::BatchConstants& k) {
    using detail::LimitedAngle;
    const std::array<std::pair<LimitedAngle, const std::array<std::optional<AngleInterval>, 3>*>, 4> joints{{
        {LimitedAngle::Alpha, &limits.alpha},
        {LimitedAngle::Elbow, &limits.elbow},
        {LimitedAngle::AbsoluteDistal, &limits.absolute_distal},
        {LimitedAngle::Platform, &limits.platform},
    }};
    for (const auto& joint : joints) {
        for (int leg = 0; leg < 3; ++leg) {
            const auto& interval = (*joint.second)[leg];
            if (!interval || interval->hi_deg - interval->lo_deg >= 360.0) continue;
            detail::AngleLimit& l = k.limits[static_cast<std::size_t>(k.limit_count++)];
            l.angle = joint.first;
            l.leg = leg;
            const double mid = deg_to_rad(0.5 * (interval->lo_deg + interval->hi_deg));
            l.interval = {std::cos(mid), std::sin(mid), std::cos(deg_to_rad(0.5 * (interval->hi_deg - interval->lo_deg)))};
        }
    }
}

std::shared_ptr<const detail::BatchConstants> constants_of(const ModeEvaluator& e, const IndexOptions* second) {
    auto k = std::make_shared<detail::BatchConstants>();
    const Mechanism& m = e.mechanism();
    const Geometry& g = m.geometry();
    for (int i = 0; i < 3; ++i) {
        k->ax[i] = g.base_points[i].x();
        k->ay[i] = g.base_points[i].y();
        k->cix[i] = g.platform_points[i].x();
        k->ciy[i] = g.platform_points[i].y();
        const double l1_sq = g.proximal_lengths[i] * g.proximal_lengths[i];
        const double l2_sq = g.distal_lengths[i] * g.distal_lengths[i];
        k->l1_sq[i] = l1_sq;
        k->l1_sq_minus_l2_sq[i] = l1_sq - l2_sq;
        k->sign[i] = g.working_mode.sign[i];
        k->min_reach[i] = m.min_reach(i);
        k->max_reach[i] = m.max_reach(i);
    }
    k->relative = g.drive == DriveModel::Relative;
    k->use_b = e.options().index == ConditionIndex::J;
    const double l = e.normalizing_length();
    k->length_sq = l * l;
    k->kappa_factor = 9.0 * k->length_sq;
    // The thresholds exactly as ModeEvaluator and CriteriaEvaluator derive them.
    const Thresholds& t = e.thresholds();
    k->min_inv_kappa = t.min_inv_kappa;
    k->min_cos_psi = t.max_psi_deg >= 90.0 ? 0.0 : std::cos(deg_to_rad(t.max_psi_deg));
    k->min_inv_kappa_sq = t.min_inv_kappa * t.min_inv_kappa;
    k->min_cos_psi_sq = k->min_cos_psi * k->min_cos_psi;
    for (unsigned mask = 0; mask < 8; ++mask) {
        k->mode_bit[mask] = static_cast<double>(1u << (ActuatingMode::mask_to_number(mask) - 1));
    }
    if (second) {
        second->validate();
        const double l2 = second->length(m);
        k->second = true;
        k->second_use_b = second->index == ConditionIndex::J;
        k->second_length_sq = l2 * l2;
        k->second_kappa_factor = 9.0 * k->second_length_sq;
    }
    add_joint_limits(g.joint_limits, *k);
    return k;
}

template <class T>
T* data_if(std::vector<T>& v, bool wanted, std::size_t n) {
    if (!wanted) {
        v.clear();
        return nullptr;
    }
    v.resize(n);
    return v.data();
}

}  // namespace

BatchEvaluator::BatchEvaluator(const Mechanism& mechanism, const IndexOptions& options, const Thresholds& thresholds)
    : scalar_(mechanism, options, thresholds), constants_(constants_of(scalar_, nullptr)) {}

BatchEvaluator::BatchEvaluator(const Mechanism& mechanism, const IndexOptions& options, const Thresholds& thresholds,
                               const IndexOptions& second_index)
    : scalar_(mechanism, options, thresholds), constants_(constants_of(scalar_, &second_index)) {}

// The static torque criterion (docs/conventions.md section 11) on the modes the kernel
// found valid, as ModeEvaluator applies it; nothing to do without a load.
void BatchEvaluator::apply_torque_limit(const double* x, const double* y, const double* phi, std::size_t begin,
                                        std::size_t end, std::vector<ModeSet>& valid) const {
    const StaticTorqueLimit* limit = scalar_.torque_limit();
    if (!limit || !limit->loaded()) return;
    for (std::size_t i = begin; i < end; ++i) {
        if (valid[i].empty()) continue;
        valid[i] = valid[i] & ModeSet(static_cast<std::uint8_t>(limit->within_modes(Pose{x[i], y[i], phi[i]})));
    }
}

const char* BatchEvaluator::simd_target() { return detail::batch_kernel_target(); }

void BatchEvaluator::evaluate(const PoseBatch& batch, BatchEvaluation& out, unsigned wanted, int threads) const {
    batch.validate();
    evaluate(batch.x.data(), batch.y.data(), batch.phi.data(), batch.size(), out, wanted, threads);
}

void BatchEvaluator::evaluate(const double* x, const double* y, const double* phi, std::size_t count,
                              BatchEvaluation& out, unsigned wanted, int threads) const {
    if (threads < 1 || threads > 256) throw_invalid("threads", "must lie in [1, 256], got " + std::to_string(threads));
    if (wanted & ~15u) throw_invalid("wanted", "unknown BatchOutput flags");
    if ((wanted & kBatchSecondKappa) && !constants_->second) {
        throw_invalid("wanted", "kBatchSecondKappa needs an evaluator built with a second index");
    }
    detail::BatchSpan span;
    span.count = count;
    span.wanted = wanted;
    span.stride = count;
    out.feasible.resize(count);
    span.feasible = out.feasible.data();
    span.valid = data_if(out.valid, wanted & kBatchValid, count);
    span.psi_holds = data_if(out.psi_holds, wanted & kBatchCriteria, count);
    span.kappa_holds = data_if(out.kappa_holds, wanted & kBatchCriteria, count);
    span.second_kappa_holds = data_if(out.second_kappa_holds, wanted & kBatchSecondKappa, count);
    span.inv_kappa = data_if(out.inv_kappa, wanted & kBatchIndices, 8 * count);
    span.cos_psi = data_if(out.cos_psi, wanted & kBatchIndices, 8 * count);
    out.cos_phi.resize(count);
    out.sin_phi.resize(count);
    span.x = x;
    span.y = y;
    span.cos_phi = out.cos_phi.data();
    span.sin_phi = out.sin_phi.data();
    if (count == 0) return;

    // Poses [begin, end): the orientations' cosines (once per run of equal phi, as grid
    // rows have), then the kernel. Outputs are disjoint between chunks.
    const auto run = [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            if (i > begin && phi[i] == phi[i - 1]) {
                out.cos_phi[i] = out.cos_phi[i - 1];
                out.sin_phi[i] = out.sin_phi[i - 1];
            } else {
                out.cos_phi[i] = std::cos(phi[i]);
                out.sin_phi[i] = std::sin(phi[i]);
            }
        }
        detail::BatchSpan part = span;
        part.x += begin;
        part.y += begin;
        part.cos_phi += begin;
        part.sin_phi += begin;
        part.count = end - begin;
        part.feasible += begin;
        if (part.valid) part.valid += begin;
        if (part.psi_holds) part.psi_holds += begin;
        if (part.kappa_holds) part.kappa_holds += begin;
        if (part.second_kappa_holds) part.second_kappa_holds += begin;
        if (part.inv_kappa) part.inv_kappa += begin;
        if (part.cos_psi) part.cos_psi += begin;
        detail::evaluate_batch_kernel(*constants_, part);
        if (part.valid) apply_torque_limit(x, y, phi, begin, end, out.valid);
    };
    // Threads only pay for themselves on large batches (starting one costs about as
    // much as a few hundred poses).
    constexpr std::size_t kMinPerThread = 2048;
    parallel_for_ranges(count, threads, kMinPerThread, [&](std::size_t begin, std::size_t end, int) { run(begin, end); });
}

}  // namespace vam
