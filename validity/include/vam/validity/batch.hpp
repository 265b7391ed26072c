#pragma once
// Many poses at once (docs/conventions.md sections 3 and 7): the eight actuating modes of every pose
// of a batch, SIMD across poses (Google Highway, the widest vector unit of the machine
// chosen at run time) and optionally split over threads. The arithmetic is the scalar
// ModeEvaluator's, operation for operation and without fused multiply-adds, so the
// validity bits and the indices are the same bits as ModeEvaluator's (tested); only the
// joint-limit test may differ, by rounding, within 1e-9 rad of a limit's end (it
// compares directions by dot products instead of angles by atan2; tested).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "vam/validity/mode_evaluator.hpp"

namespace vam {

namespace detail {
struct BatchConstants;  // batch_kernel.hpp
}

/// Poses as a structure of arrays: x, y and phi (radians) of pose i at index i.
struct PoseBatch {
    std::vector<double> x, y, phi;

    std::size_t size() const noexcept { return x.size(); }
    void clear() noexcept;
    void push_back(const Pose& pose);
    Pose at(std::size_t i) const { return Pose{x[i], y[i], phi[i]}; }
    /// Throws vam::Error unless the three arrays have the same length.
    void validate() const;
};

/// What BatchEvaluator::evaluate fills besides `feasible`; flags, or-ed together.
enum BatchOutput : unsigned {
    kBatchValid = 1u,     ///< `valid`: ModeEvaluator::valid_modes
    kBatchCriteria = 2u,  ///< `psi_holds`, `kappa_holds`: each threshold alone, as Tables 2-3 use them
    kBatchIndices = 4u,   ///< `inv_kappa`, `cos_psi`: the values, as ModeEvaluator::evaluate gives them
    kBatchSecondKappa = 8u,  ///< `second_kappa_holds`: kappa_F^-1 > min of the second index
};

/// Results of one batch. Vectors not asked for are left empty; the others have one
/// entry per pose, or 8 per pose for the indices, mode-major: mode n of pose i at
/// [(n - 1) * size + i]. Reuse one object across calls: evaluate allocates nothing
/// once the vectors have grown.
struct BatchEvaluation {
    std::vector<std::uint8_t> feasible;  ///< 1: reachable and within the joint limits
    std::vector<ModeSet> valid;          ///< kappa_F^-1 > min and psi < max in the mode
    std::vector<ModeSet> psi_holds;      ///< cos psi > cos max_psi (psi alone)
    std::vector<ModeSet> kappa_holds;    ///< kappa_F^-1 > min (the evaluator's index alone)
    std::vector<ModeSet> second_kappa_holds;  ///< the same for the second index
    /// As ModeEvaluator::evaluate: 0 for an unreachable pose (computed outside the
    /// joint limits too), never NaN.
    std::vector<double> inv_kappa, cos_psi;

    std::size_t size() const noexcept { return feasible.size(); }
    /// The poses valid in `mode`, in increasing order (needs kBatchValid).
    std::vector<std::size_t> poses_valid_in(ActuatingMode mode) const;

    // Scratch: cos and sin of each pose's phi (kept to avoid reallocating).
    std::vector<double> cos_phi, sin_phi;
};

/// Evaluates batches of poses like ModeEvaluator, for one mechanism, index and
/// thresholds. Joint limits of the geometry, when it has any, make a pose outside them
/// infeasible (invalid in every mode, worst indices). With a torque limit and gravity in
/// the geometry, `valid` also applies the static torque criterion as ModeEvaluator does
/// (psi_holds and kappa_holds stay the indices alone). Thread-safe (const).
class BatchEvaluator {
public:
    explicit BatchEvaluator(const Mechanism& mechanism, const IndexOptions& options = {},
                            const Thresholds& thresholds = {});
    /// With a second condition index whose kappa criterion (kBatchSecondKappa) comes
    /// from the same pass, as a CriteriaEvaluator's A evaluator gives it beside J:
    /// the inverse kinematics and the force lines are computed once for both.
    BatchEvaluator(const Mechanism& mechanism, const IndexOptions& options, const Thresholds& thresholds,
                   const IndexOptions& second_index);

    /// Fills `out` for every pose of `batch` with what `wanted` asks for (BatchOutput
    /// flags). `threads` > 1 splits a large batch over that many threads; the results
    /// do not depend on it.
    void evaluate(const PoseBatch& batch, BatchEvaluation& out, unsigned wanted = kBatchValid, int threads = 1) const;
    /// The same for poses given by pointers (x, y, phi of pose i at index i); `out` gets
    /// `count` entries. For rows of a grid: no copy into a PoseBatch.
    void evaluate(const double* x, const double* y, const double* phi, std::size_t count, BatchEvaluation& out,
                  unsigned wanted = kBatchValid, int threads = 1) const;

    const ModeEvaluator& scalar() const noexcept { return scalar_; }
    /// The SIMD target chosen at run time, e.g. "AVX3" (Highway's name).
    static const char* simd_target();

private:
    void apply_torque_limit(const double* x, const double* y, const double* phi, std::size_t begin, std::size_t end,
                            std::vector<ModeSet>& valid) const;

    ModeEvaluator scalar_;  // the same settings, for tests and callers that mix both
    std::shared_ptr<const detail::BatchConstants> constants_;
};

}  // namespace vam
